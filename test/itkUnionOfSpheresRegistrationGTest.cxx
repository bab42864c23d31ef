/*=========================================================================
 *
 *  Copyright NumFOCUS and the UnionOfSpheres contributors
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkGradientDescentOptimizerv4.h"
#include "itkImageRegistrationMethodv4.h"
#include "itkRegistrationParameterScalesFromPhysicalShift.h"
#include "itkTranslationTransform.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkSimilarity3DTransform.h"
#include "itkVersorRigid3DTransform.h"
#include "itkRigid3DTransform.h"
#include "itkScaleVersor3DTransform.h"
#include "itkEuler3DTransform.h"
#include "itkAffineTransform.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkUnionOfSpheresPointSetToPointSetMetricv4.h"
#include "itkUnionOfSpheresIntensityRefinement.h"
#include "itkEuler2DTransform.h"
#include "itkImageFileReader.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkUnionOfSpheresBinaryImageRegistrationMethod.h"
#include "itkUnionOfSpheresImageRegistrationMethod.h"
#include "itkUnionOfSpheresMirrorSymmetry.h"
#include "itkUnionOfSpheresRegistrationMethod.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <array>
#include <cmath>
#include <sstream>
#include <tuple>
#include <vector>

namespace
{
using Image = itk::Image<float, 2>;
using Spheres = itk::UnionOfSpheres<double, 3>;
using Rigid2D = itk::Euler2DTransform<double>;

constexpr double DegreesPerRadian = 57.295779513082320876798;

constexpr auto ReadInput = &UnionOfSpheresTest::ReadInput<Image>;

/** `image` moved by `truth` (fixed to moving points): the moving image whose content at
 * truth(x) is the fixed image's at x. */
Image::Pointer
Moved(const Image * image, const Rigid2D * truth)
{
  auto resampler = itk::ResampleImageFilter<Image, Image>::New();
  resampler->SetInput(image);
  resampler->SetTransform(truth->GetInverseTransform());
  resampler->SetOutputParametersFromImage(image);
  resampler->Update();
  return resampler->GetOutput();
}

/** Root mean square distance between two transforms' images of the pixel centres of `image`. */
template <typename TA, typename TB>
double
MappingRMS(const Image * image, const TA * a, const TB * b)
{
  double     sum = 0.0;
  const auto region = image->GetLargestPossibleRegion();
  for (itk::ImageRegionConstIteratorWithIndex<Image> it(image, region); !it.IsAtEnd(); ++it)
  {
    Image::PointType p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    sum += a->TransformPoint(p).SquaredEuclideanDistanceTo(b->TransformPoint(p));
  }
  return std::sqrt(sum / static_cast<double>(region.GetNumberOfPixels()));
}

/** The image registration at the levels of `shrinkFactors`: every start on the first, or only
 * `initial` if given, each later level from the one before. */
Rigid2D::ConstPointer
RegisterLevels(const Image * fixed, const Image * moving, const std::vector<unsigned int> & shrinkFactors,
               const Rigid2D * initial = nullptr)
{
  auto method = itk::UnionOfSpheresImageRegistrationMethod<Image, Rigid2D>::New();
  method->SetFixedImage(fixed);
  method->SetMovingImage(moving);
  method->SetShrinkFactorsPerLevel(shrinkFactors);
  method->SetInitialTransform(initial);
  method->Update();
  return method->GetTransform(); // made anew by each update, so it outlives the method
}

/** Coarse to fine, the method's default: every start on images binned 2 x 2, then one on the full
 * images. */
Rigid2D::ConstPointer
Register(const Image * fixed, const Image * moving)
{
  return RegisterLevels(fixed, moving, { 2, 1 });
}
} // namespace

TEST(UnionOfSpheresRegistration, RecoversRotationsOfAnySize)
{
  const auto              fixed = ReadInput("BrainProtonDensitySliceBorder20.png");
  Rigid2D::InputPointType center;
  center[0] = 110.5;
  center[1] = 128.5;
  for (const double degrees : { 30.0, 90.0, 150.0, 180.0 })
  {
    auto truth = Rigid2D::New();
    truth->SetCenter(center);
    truth->SetAngle(degrees / DegreesPerRadian);
    Rigid2D::OutputVectorType shift;
    shift[0] = 13;
    shift[1] = 17;
    truth->SetTranslation(shift);
    const auto   moving = Moved(fixed, truth);
    const auto   coarse = RegisterLevels(fixed, moving, { 2 });
    const auto   found = RegisterLevels(fixed, moving, { 1 }, coarse);
    const double angle = std::remainder(found->GetAngle() * DegreesPerRadian - degrees, 360.0);
    std::cout << degrees << " degrees: angle error " << angle << ", mapping RMS "
              << MappingRMS(fixed.GetPointer(), found.GetPointer(), truth.GetPointer()) << " mm" << std::endl;
    EXPECT_NEAR(angle, 0.0, 0.2) << degrees << " degrees";
    EXPECT_LT(MappingRMS(fixed.GetPointer(), found.GetPointer(), truth.GetPointer()), 0.5) << degrees << " degrees";
    // As the start of ITK's v4 intensity registration, which cannot find these rotations alone.
    const auto   refined = itk::RefineTransformByIntensity(fixed.GetPointer(), moving.GetPointer(), found.GetPointer());
    const double refinedError = std::remainder(refined->GetAngle() * DegreesPerRadian - degrees, 360.0);
    std::cout << "  refined by intensity: angle error " << refinedError << std::endl;
    EXPECT_NEAR(refinedError, 0.0, 0.05) << degrees << " degrees";
    // uos register --refine: the binned images' spheres only, then the intensity registration.
    const auto fromCoarse =
      itk::RefineTransformByIntensity(fixed.GetPointer(), moving.GetPointer(), coarse.GetPointer());
    const double fromCoarseError = std::remainder(fromCoarse->GetAngle() * DegreesPerRadian - degrees, 360.0);
    std::cout << "  refined by intensity from the binned images' spheres: angle error " << fromCoarseError
              << ", mapping RMS " << MappingRMS(fixed.GetPointer(), fromCoarse.GetPointer(), truth.GetPointer())
              << " mm" << std::endl;
    EXPECT_NEAR(fromCoarseError, 0.0, 0.05) << degrees << " degrees";
    EXPECT_LT(MappingRMS(fixed.GetPointer(), fromCoarse.GetPointer(), truth.GetPointer()), 0.5) << degrees;
  }
}

TEST(UnionOfSpheresRegistration, RealRotatedAndShiftedPairs)
{
  const auto              fixed = ReadInput("BrainProtonDensitySliceBorder20.png");
  Rigid2D::InputPointType center;
  center[0] = 110.5;
  center[1] = 128.5;
  auto rotated = Rigid2D::New(); // the data's documented truth: 10 degrees about the centre
  rotated->SetCenter(center);
  rotated->SetAngle(10.0 / DegreesPerRadian);
  auto                      shifted = Rigid2D::New();
  Rigid2D::OutputVectorType shift;
  shift[0] = 13;
  shift[1] = 17;
  shifted->SetTranslation(shift);
  const std::pair<const char *, Rigid2D::Pointer> pairs[] = { { "BrainProtonDensitySliceRotated10.png", rotated },
                                                              { "BrainProtonDensitySliceShifted13x17y.png", shifted } };
  for (const auto & pair : pairs)
  {
    const auto found = Register(fixed, ReadInput(pair.first));
    std::cout << pair.first << ": angle " << found->GetAngle() * DegreesPerRadian << ", mapping RMS "
              << MappingRMS(fixed.GetPointer(), found.GetPointer(), pair.second.GetPointer()) << " mm" << std::endl;
    EXPECT_NEAR(found->GetAngle() * DegreesPerRadian, pair.second->GetAngle() * DegreesPerRadian, 0.2) << pair.first;
    EXPECT_LT(MappingRMS(fixed.GetPointer(), found.GetPointer(), pair.second.GetPointer()), 0.5) << pair.first;
    // As the start of ITK's v4 intensity registration. (On the rotated pair, the mean squares
    // optimum lies at 10.18 degrees, not at the documented 10, so only the shifted pair is held
    // to 0.05 degree here; the synthetic rotations above are.)
    const auto refined =
      itk::RefineTransformByIntensity(fixed.GetPointer(), ReadInput(pair.first).GetPointer(), found.GetPointer());
    std::cout << "  refined by intensity: angle " << refined->GetAngle() * DegreesPerRadian << ", mapping RMS "
              << MappingRMS(fixed.GetPointer(), refined.GetPointer(), pair.second.GetPointer()) << " mm" << std::endl;
    if (pair.second == shifted)
    {
      EXPECT_NEAR(refined->GetAngle() * DegreesPerRadian, 0.0, 0.05);
    }
  }
}

TEST(UnionOfSpheresRegistration, RecoversRotationsOfARoundSliceWithIllDefinedPrincipalAxes)
{
  // The rat chest fills its frame and is nearly round, so its principal axes say little about its
  // orientation: from the four quarter turns of the moments' alignment alone, 150 degrees ended
  // 120 degrees off. The starts of the rotation sweep find every turn. Shifted by (13, 17) mm, a
  // sixth of the chest leaves the frame; ranked by the mean cost of all matches instead of the kept
  // ones, a start that ended 61 degrees off won (and 150 degrees unshifted ended 6 degrees off).
  // With the swept rotations placed by the centres of mass instead of by the translation votes,
  // which that lost content moves, 150 and -60 degrees shifted ended 2.8 and 8.5 degrees off and
  // 120 degrees shifted by (-20, 10) mm 9.2 degrees off. Without the outlier factor (only the
  // worst fifth of the matches trimmed), what leaves the frame biased the fit by up to 0.66 mm.
  const auto fixed = ReadInput("RatLungSlice1.mha");
  const auto turned = [](const std::array<double, 3> & turn) {
    auto                    truth = Rigid2D::New();
    Rigid2D::InputPointType center;
    center.Fill(63.5);
    truth->SetCenter(center);
    truth->SetAngle(turn[0] / DegreesPerRadian);
    Rigid2D::OutputVectorType shift;
    shift[0] = turn[1];
    shift[1] = turn[2];
    truth->SetTranslation(shift);
    return truth;
  };
  for (const auto & turn : std::vector<std::array<double, 3>>{
         { 30, 0, 0 }, { 150, 0, 0 }, { 30, 13, 17 }, { 150, 13, 17 }, { -60, 13, 17 }, { 120, -20, 10 } })
  {
    const auto   truth = turned(turn);
    const auto   found = Register(fixed, Moved(fixed, truth));
    const double angle = std::remainder(found->GetAngle() * DegreesPerRadian - turn[0], 360.0);
    const double rms = MappingRMS(fixed.GetPointer(), found.GetPointer(), truth.GetPointer());
    std::cout << turn[0] << " degrees, shift (" << turn[1] << ", " << turn[2] << "): angle error " << angle
              << ", mapping RMS " << rms << " mm" << std::endl;
    EXPECT_NEAR(angle, 0.0, 0.5) << turn[0] << " degrees";
    EXPECT_LT(rms, 0.5) << turn[0] << " degrees";
  }
  const auto truth = turned({ -60, 13, 17 });
  auto       method = itk::UnionOfSpheresImageRegistrationMethod<Image, Rigid2D>::New();
  method->SetFixedImage(fixed);
  method->SetMovingImage(Moved(fixed, truth));
  auto options = method->GetSphereRegistration()->GetOptions();
  options.OutlierFactor = 0.0;
  method->GetModifiableSphereRegistration()->SetOptions(options);
  method->Update();
  const double rms = MappingRMS(fixed.GetPointer(), method->GetTransform(), truth.GetPointer());
  std::cout << "-60 degrees, shift (13, 17), no outlier factor: mapping RMS " << rms << " mm" << std::endl;
  EXPECT_GT(rms, 0.5);
}

TEST(UnionOfSpheresRegistration, ImageMethodRunsItsLevelsAlikeOnAnyThreadCountAndReRunsOnlyWhenChanged)
{
  const auto                fixed = ReadInput("BrainProtonDensitySliceBorder20.png");
  const auto                moving = ReadInput("BrainProtonDensitySliceShifted13x17y.png");
  auto                      truth = Rigid2D::New();
  Rigid2D::OutputVectorType shift;
  shift[0] = 13;
  shift[1] = 17;
  truth->SetTranslation(shift);
  using Method = itk::UnionOfSpheresImageRegistrationMethod<Image, Rigid2D>;
  auto method = Method::New();
  method->SetFixedImage(fixed);
  method->SetMovingImage(moving);
  method->SetShrinkFactorsPerLevel({ 4, 2 });
  unsigned int runs = 0;
  method->AddObserver(itk::StartEvent(), [&runs](const itk::EventObject &) { ++runs; });
  method->Update();
  ASSERT_EQ(method->GetLevelResults().size(), 2u);
  for (unsigned int l = 0; l < 2; ++l)
  {
    const auto & level = method->GetLevelResults()[l];
    EXPECT_EQ(level.ShrinkFactor, 4u >> l);
    EXPECT_GT(level.NumberOfFixedSpheres, 100u);
    EXPECT_GT(level.NumberOfMovingSpheres, 100u);
    EXPECT_GT(level.NumberOfPairsKept, level.NumberOfFixedSpheres / 2);
    EXPECT_GE(level.NumberOfIterations, 1u);
  }
  // The finer level has about four times the spheres of the coarser and lands closer to the truth.
  EXPECT_GT(method->GetLevelResults()[1].NumberOfFixedSpheres, 2 * method->GetLevelResults()[0].NumberOfFixedSpheres);
  auto found = Rigid2D::New();
  found->SetParameters(method->GetTransform()->GetParameters());
  const double rms = MappingRMS(fixed.GetPointer(), found.GetPointer(), truth.GetPointer());
  std::cout << "levels 4, 2: angle " << found->GetAngle() * DegreesPerRadian << ", mapping RMS " << rms << " mm"
            << std::endl;
  EXPECT_NEAR(found->GetAngle() * DegreesPerRadian, 0.0, 0.5);
  EXPECT_LT(rms, 1.5);

  // The same transform, to the last bit, when the filters inside (binning, building, simplifying)
  // have one thread.
  const auto before = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  auto single = Method::New();
  single->SetFixedImage(fixed);
  single->SetMovingImage(moving);
  single->SetShrinkFactorsPerLevel({ 4, 2 });
  single->Update();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(before);
  EXPECT_EQ(single->GetTransform()->GetParameters(), method->GetTransform()->GetParameters());
  EXPECT_EQ(single->GetTransform()->GetFixedParameters(), method->GetTransform()->GetFixedParameters());

  // Nothing changed: no new run. A parameter of the sphere registration is a change.
  method->Update();
  EXPECT_EQ(runs, 1u);
  auto options = method->GetSphereRegistration()->GetOptions();
  options.MaximumNumberOfIterations = 1;
  method->GetModifiableSphereRegistration()->SetOptions(options);
  method->Update();
  EXPECT_EQ(runs, 2u);
  EXPECT_EQ(method->GetLevelResults()[1].NumberOfIterations, 1u);

  std::ostringstream printed;
  method->Print(printed);
  EXPECT_NE(printed.str().find("ShrinkFactorsPerLevel: 4 2"), std::string::npos);
  EXPECT_NE(printed.str().find("MaximumNumberOfIterations 1,"), std::string::npos);

  // Bad input: no levels, a zero factor, a binning that leaves less than 2x2 pixels, no moving image.
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(method->SetShrinkFactorsPerLevel({})); }, "ShrinkFactorsPerLevel needs at least one level");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] {
      static_cast<void>(method->SetShrinkFactorsPerLevel({ 2, 0 }));
    },
    "every factor at least 1");
  method->SetShrinkFactorsPerLevel({ 200 });
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(method->Update()); },
                                                              "is smaller than the 2x2 pixels a union needs");
  auto alone = Method::New();
  alone->SetFixedImage(fixed);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(alone->Update()); },
                                                              "inputs are required");
  // A constant image: any rotation maps its flat union onto itself, so there is no answer to give.
  auto blank = Image::New();
  blank->CopyInformation(fixed);
  blank->SetRegions(fixed->GetLargestPossibleRegion());
  blank->Allocate();
  blank->FillBuffer(9.0f);
  alone->SetMovingImage(blank);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(alone->Update()); },
                                                              "the moving image is constant");
}

TEST(UnionOfSpheresRegistration, ClosedFormFitsRecoverKnownMaps)
{
  // Points of a 3D shape mapped by a similarity (scale 1.2) and by an affine map.
  std::vector<double> fixed = { 0, 0, 0, 4, 0, 0, 0, 3, 0, 0, 0, 2, 1, 2, 3, 5, 1, 2 };
  const double        angle = 0.7;
  const double rotation[9] = { std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1 };
  const double affine[9] = { 1.1, 0.2, 0, -0.1, 0.9, 0.3, 0.05, 0, 1.3 };
  for (const auto kind : { itk::UnionOfSpheresTransformKind::Similarity, itk::UnionOfSpheresTransformKind::Affine })
  {
    const bool          similar = kind == itk::UnionOfSpheresTransformKind::Similarity;
    std::vector<double> moving;
    for (std::size_t i = 0; i < fixed.size() / 3; ++i)
    {
      for (unsigned int r = 0; r < 3; ++r)
      {
        double x = 5.0 * r - 2.0;
        for (unsigned int c = 0; c < 3; ++c)
        {
          x += (similar ? 1.2 * rotation[r * 3 + c] : affine[r * 3 + c]) * fixed[i * 3 + c];
        }
        moving.push_back(x);
      }
    }
    const auto fit = itk::FitTransform(3, kind, fixed.data(), moving.data(), nullptr, fixed.size() / 3);
    for (unsigned int e = 0; e < 9; ++e)
    {
      EXPECT_NEAR(fit.Matrix[e], similar ? 1.2 * rotation[e] : affine[e], 1e-9);
    }
    EXPECT_NEAR(fit.Offset[2], 8.0, 1e-9);
    if (similar)
    {
      EXPECT_NEAR(fit.Scale, 1.2, 1e-12);
    }
  }
}

TEST(UnionOfSpheresRegistration, BadInputThrows)
{
  const double two[] = { 0, 0, 0, 1, 0, 0 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Rigid, two, two, nullptr, 2)); },
    "FitTransform: 2 pairs are too few for this transform"); // too few for 3D
  const double line[] = { 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Rigid, line, line, nullptr, 4)); },
    "all on one line"); // collinear
  const double plane[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] {
      static_cast<void>(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Affine, plane, plane, nullptr, 4));
    },
    "all on one plane"); // coplanar: no 3D affine map
  EXPECT_NO_THROW(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Rigid, plane, plane, nullptr, 4));

  // Mismatched dimensions, and a 3D fit of height-field models, in the core.
  itk::SphereArrays plane2D;
  plane2D.Dimension = 2;
  plane2D.Centers = { 0, 0, 4, 0, 0, 3 };
  plane2D.Radii = { 1, 1, 1 };
  itk::SphereArrays solid3D;
  solid3D.Centers = { 0, 0, 0, 4, 0, 0, 0, 3, 0, 0, 0, 2 };
  solid3D.Radii = { 1, 1, 1, 1 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::RegisterSpheres(plane2D, solid3D, itk::RegistrationOptions{})); },
    "RegisterSpheres: the models must have the same dimension, 2 or 3");
  itk::RegistrationOptions threeInTwo;
  threeInTwo.FitDimension = 3;
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::RegisterSpheres(plane2D, plane2D, threeInTwo)); },
    "RegisterSpheres: the fit dimension must be the models'");
  itk::RegistrationOptions belowMedian;
  belowMedian.OutlierFactor = 0.5; // would leave out the median pair itself
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::RegisterSpheres(solid3D, solid3D, belowMedian)); }, "RegisterSpheres: bad options");

  auto empty = Spheres::New();
  auto method = itk::UnionOfSpheresRegistrationMethod<Spheres, Spheres, Rigid2D>::New();
  method->SetFixedSpheres(empty);
  method->SetMovingSpheres(empty);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(method->Update()); }, "the fixed and the moving unions of spheres must not be empty");
  auto               one = Spheres::New();
  Spheres::PointType center;
  center.Fill(1.0);
  one->AddSphere(center, 2.0);
  method->SetFixedSpheres(one);
  method->SetMovingSpheres(one);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(method->Update()); },
    "too few spheres for the transform"); // one sphere cannot fix a rotation
}

namespace
{
using Shape = itk::UnionOfSpheres<double, 2>;

/** The simplified union of the C shape and a copy moved by `shift` (same radii). */
std::pair<Shape::Pointer, Shape::Pointer>
ShapeAndShiftedCopy(double dx, double dy)
{
  using Label = itk::Image<unsigned char, 2>;
  auto reader = itk::ImageFileReader<Label>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/ShapeC.png");
  auto builder = itk::BinaryImageToUnionOfSpheresFilter<Label, Shape>::New();
  builder->SetInput(reader->GetOutput());
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<Shape>::New();
  simplifier->SetInput(builder->GetOutput());
  simplifier->Update();
  Shape::Pointer fixed = simplifier->GetOutput();
  fixed->DisconnectPipeline();
  auto moving = Shape::New();
  for (Shape::PointIdentifier i = 0; i < fixed->GetNumberOfSpheres(); ++i)
  {
    Shape::PointType center = fixed->GetCenter(i);
    center[0] += dx;
    center[1] += dy;
    moving->AddSphere(center, fixed->GetRadius(i));
  }
  return { fixed, moving };
}
} // namespace

TEST(UnionOfSpheresPointSetMetric, GradientDescentFindsTheShift)
{
  const auto spheres = ShapeAndShiftedCopy(3.0, -2.0);
  using Metric = itk::UnionOfSpheresPointSetToPointSetMetricv4<itk::PointSet<double, 2>>;
  using Translation = itk::TranslationTransform<double, 2>;
  auto transform = Translation::New();
  transform->SetIdentity();
  auto metric = Metric::New();
  metric->SetFixedPointSet(itk::UnionOfSpheresToMetricPointSet(spheres.first.GetPointer()));
  metric->SetMovingPointSet(itk::UnionOfSpheresToMetricPointSet(spheres.second.GetPointer()));
  metric->SetMovingTransform(transform);
  metric->Initialize();
  const double before = metric->GetValue();

  auto optimizer = itk::GradientDescentOptimizerv4::New();
  optimizer->SetMetric(metric);
  optimizer->SetLearningRate(0.2);
  optimizer->SetNumberOfIterations(200);
  optimizer->SetMinimumConvergenceValue(1e-10);
  optimizer->StartOptimization();
  EXPECT_NEAR(transform->GetOffset()[0], 3.0, 0.05);
  EXPECT_NEAR(transform->GetOffset()[1], -2.0, 0.05);
  EXPECT_LT(metric->GetValue(), 1e-3 * before);
}

TEST(UnionOfSpheresPointSetMetric, ImageRegistrationMethodv4RegistersTheSpheres)
{
  const auto spheres = ShapeAndShiftedCopy(-4.0, 2.5);
  using Points = itk::PointSet<double, 2>;
  using Metric = itk::UnionOfSpheresPointSetToPointSetMetricv4<Points>;
  using Domain = itk::Image<double, 2>;
  using Registration = itk::ImageRegistrationMethodv4<Domain, Domain, Rigid2D, Domain, Points>;
  auto domain = Domain::New(); // the virtual domain: the shape's grid
  domain->SetRegions(Domain::SizeType{ { 256, 256 } });
  domain->Allocate();
  const auto fixed = itk::UnionOfSpheresToMetricPointSet(spheres.first.GetPointer());
  const auto moving = itk::UnionOfSpheresToMetricPointSet(spheres.second.GetPointer());
  auto       initial = Rigid2D::New();
  auto       metric = Metric::New();
  metric->SetFixedPointSet(fixed);
  metric->SetMovingPointSet(moving);
  metric->SetVirtualDomainFromImage(domain);
  metric->SetMovingTransform(initial);
  metric->Initialize();
  auto scales = itk::RegistrationParameterScalesFromPhysicalShift<Metric>::New();
  scales->SetMetric(metric);
  scales->SetTransformForward(true);
  scales->SetVirtualDomainPointSet(metric->GetVirtualTransformedPointSet());
  auto optimizer = itk::GradientDescentOptimizerv4::New();
  optimizer->SetNumberOfIterations(2000);
  optimizer->SetScalesEstimator(scales);
  optimizer->SetMaximumStepSizeInPhysicalUnits(1.0);
  optimizer->SetMinimumConvergenceValue(1e-10);
  auto registration = Registration::New();
  registration->SetFixedPointSet(fixed);
  registration->SetMovingPointSet(moving);
  registration->SetInitialTransform(initial);
  registration->SetMetric(metric);
  registration->SetOptimizer(optimizer);
  registration->SetNumberOfLevels(1);
  registration->Update();
  const auto * found = registration->GetTransform();
  EXPECT_NEAR(found->GetParameters()[0] * DegreesPerRadian, 0.0, 0.05);
  Image::PointType origin;
  origin.Fill(0.0);
  EXPECT_NEAR(found->TransformPoint(origin)[0], -4.0, 0.05);
  EXPECT_NEAR(found->TransformPoint(origin)[1], 2.5, 0.05);
}

TEST(UnionOfSpheresRegistration, MirrorRegistrationFindsTheSymmetryLine)
{
  // An exactly symmetric image (the left half of the abdominal slice and its mirror image, about
  // x = 127.5), turned by 7 degrees about its centre: its symmetry line is the turned vertical.
  const auto half = ReadInput("FatMRISlice.png");
  auto       symmetric = Image::New();
  symmetric->SetRegions(half->GetLargestPossibleRegion());
  symmetric->Allocate();
  for (itk::ImageRegionIterator<Image> it(symmetric, symmetric->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    index[0] = std::min<itk::IndexValueType>(index[0], 255 - index[0]);
    it.Set(half->GetPixel(index));
  }
  Rigid2D::InputPointType center;
  center.Fill(127.5);
  auto turn = Rigid2D::New();
  turn->SetCenter(center);
  turn->SetAngle(7.0 / DegreesPerRadian);
  const auto image = Moved(symmetric, turn);

  // Its reflection about the vertical centre line, registered to it.
  using Affine = itk::AffineTransform<double, 2>;
  auto               reflection = Affine::New();
  Affine::MatrixType flip;
  flip.SetIdentity();
  flip[0][0] = -1.0;
  reflection->SetCenter(center);
  reflection->SetMatrix(flip);
  auto reflector = itk::ResampleImageFilter<Image, Image>::New();
  reflector->SetInput(image);
  reflector->SetTransform(reflection);
  reflector->SetOutputParametersFromImage(image);
  reflector->Update();
  const auto found = Register(image, reflector->GetOutput());
  const auto registration =
    itk::UnionOfSpheresRegistrationMethod<Spheres, Spheres, Rigid2D>::ToAlignment(found.GetPointer());
  const auto line = itk::SymmetryFromMirrorRegistration(registration, { { 127.5, 127.5, 0.0 } }, { { 1.0, 0.0, 0.0 } });
  // The line's angle from +y is its normal's from +x.
  double angle = std::atan2(line.Normal[1], line.Normal[0]) * DegreesPerRadian;
  angle = angle > 90 ? angle - 180 : angle <= -90 ? angle + 180 : angle;
  std::cout << "mirror: symmetry line at " << angle << " degrees (true 7)";
  EXPECT_NEAR(angle, 7.0, 0.3);
  // Distance of the found point from the true line through the centre.
  const double distance = std::abs((line.Point[0] - 127.5) * std::cos(7.0 / DegreesPerRadian) +
                                   (line.Point[1] - 127.5) * std::sin(7.0 / DegreesPerRadian));
  std::cout << ", " << distance << " mm from the true line" << std::endl;
  EXPECT_LT(distance, 0.5);
}

namespace
{
using Volume = itk::Image<unsigned char, 3>;
using Solid = itk::UnionOfSpheres<double, 3>;

/** An asymmetric solid in a 64^3 volume: an ellipsoid (semi-axes 14, 9, 6) with two balls. */
Volume::Pointer
MakeSolid()
{
  auto volume = Volume::New();
  volume->SetRegions(Volume::SizeType{ { 64, 64, 64 } });
  volume->Allocate();
  for (itk::ImageRegionIterator<Volume> it(volume, volume->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto & i = it.GetIndex();
    const double x = i[0] - 32.0;
    const double y = i[1] - 32.0;
    const double z = i[2] - 32.0;
    const bool   inside = x * x / 196 + y * y / 81 + z * z / 36 <= 1 || std::hypot(x - 13, y - 5, z + 2) <= 5 ||
                        std::hypot(x + 7, y + 10, z - 5) <= 4;
    it.Set(inside ? 255 : 0);
  }
  return volume;
}

/** The solid's union of spheres, as built or simplified (by the simplifier's default sphericity). */
Solid::Pointer
SolidSpheres(const Volume * volume, bool simplified)
{
  auto builder = itk::BinaryImageToUnionOfSpheresFilter<Volume, Solid>::New();
  builder->SetInput(volume);
  builder->SetForegroundValue(255);
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<Solid>::New();
  simplifier->SetInput(builder->GetOutput());
  Solid::Pointer spheres = simplified ? simplifier->GetOutput() : builder->GetOutput();
  spheres->Update();
  spheres->DisconnectPipeline();
  return spheres;
}

/** The solid moved by `truth` (nearest neighbour: it stays binary). */
template <typename TTransform>
Volume::Pointer
MovedSolid(const Volume * volume, const TTransform * truth)
{
  auto resampler = itk::ResampleImageFilter<Volume, Volume>::New();
  resampler->SetInput(volume);
  resampler->SetTransform(truth->GetInverseTransform());
  resampler->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<Volume, double>::New());
  resampler->SetOutputParametersFromImage(volume);
  resampler->Update();
  return resampler->GetOutput();
}

/** Angle in degrees of the rotation between two matrices' rotation parts (scale divided out). */
template <typename TMatrix>
double
RotationDifferenceDegrees(const TMatrix & a, const TMatrix & b, double scaleA, double scaleB)
{
  const auto   product = a.GetVnlMatrix() * b.GetVnlMatrix().transpose();
  const double cosine = ((product(0, 0) + product(1, 1) + product(2, 2)) / (scaleA * scaleB) - 1.0) / 2.0;
  return std::acos(std::max(-1.0, std::min(1.0, cosine))) * DegreesPerRadian;
}

/** Root mean square distance between two maps of the voxel centres of the object. */
template <typename TA, typename TB>
double
ObjectMappingRMS(const Volume * volume, const TA * a, const TB * b)
{
  double             sum = 0.0;
  itk::SizeValueType n = 0;
  for (itk::ImageRegionConstIteratorWithIndex<Volume> it(volume, volume->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    if (it.Get())
    {
      Volume::PointType p;
      volume->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      sum += a->TransformPoint(p).SquaredEuclideanDistanceTo(b->TransformPoint(p));
      ++n;
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}
} // namespace

// The spheres' fit pins the pose to a few degrees, the refinement on the unions' boundaries to a
// fraction of one: as exact as the unions' surfaces, so the unsimplified unions (1759 spheres)
// meet the goals (0.5 degree, 0.5 voxel, scale within 1%) and the simplified ones (47 spheres, each
// surface off the solid's by up to 3 voxels) come within about 1 degree and 2%.
TEST(UnionOfSpheresRegistration, RecoversA3DRigidMotionAndASimilarity)
{
  const auto            solid = MakeSolid();
  itk::Point<double, 3> center;
  center.Fill(32.0);
  itk::Vector<double, 3> shift;
  shift[0] = 3;
  shift[1] = -2;
  shift[2] = 4;
  auto euler = itk::Euler3DTransform<double>::New();
  euler->SetCenter(center);
  euler->SetRotation(20.0 / DegreesPerRadian, -35.0 / DegreesPerRadian, 60.0 / DegreesPerRadian);
  euler->SetTranslation(shift);
  using Similarity3D = itk::Similarity3DTransform<double>;
  auto truth = Similarity3D::New();
  truth->SetCenter(center);
  truth->SetMatrix(euler->GetMatrix());
  truth->SetScale(1.2);
  truth->SetTranslation(shift);
  const auto rotated = MovedSolid(solid.GetPointer(), euler.GetPointer());
  const auto scaled = MovedSolid(solid.GetPointer(), truth.GetPointer());

  for (const bool simplified : { false, true })
  {
    const auto fixedSpheres = SolidSpheres(solid, simplified);
    using Rigid3D = itk::VersorRigid3DTransform<double>;
    auto rigid = itk::UnionOfSpheresRegistrationMethod<Solid, Solid, Rigid3D>::New();
    rigid->SetFixedSpheres(fixedSpheres);
    rigid->SetMovingSpheres(SolidSpheres(rotated, simplified));
    rigid->Update();
    const double rigidAngle = RotationDifferenceDegrees(rigid->GetTransform()->GetMatrix(), euler->GetMatrix(), 1, 1);
    const double rigidRMS = ObjectMappingRMS(solid.GetPointer(), rigid->GetTransform(), euler.GetPointer());

    auto similar = itk::UnionOfSpheresRegistrationMethod<Solid, Solid, Similarity3D>::New();
    similar->SetFixedSpheres(fixedSpheres);
    similar->SetMovingSpheres(SolidSpheres(scaled, simplified));
    similar->Update();
    const double scale = similar->GetTransform()->GetScale();
    const double similarAngle =
      RotationDifferenceDegrees(similar->GetTransform()->GetMatrix(), truth->GetMatrix(), scale, 1.2);
    std::cout << "3D, " << fixedSpheres->GetNumberOfSpheres() << " spheres: rigid (" << rigid->GetNumberOfIterations()
              << " iterations) rotation error " << rigidAngle << " degrees, mapping RMS " << rigidRMS
              << " voxels; similarity scale " << scale << " (true 1.2), rotation error " << similarAngle << " degrees"
              << std::endl;
    EXPECT_LT(rigidAngle, simplified ? 1.5 : 0.5);
    EXPECT_LT(rigidRMS, simplified ? 0.5 : 0.2);
    EXPECT_NEAR(scale, 1.2, simplified ? 0.036 : 0.012);
    EXPECT_LT(similarAngle, simplified ? 1.5 : 0.5);
    if (!simplified)
    {
      // Without the refinement the spheres' fit alone is several times off.
      auto options = rigid->GetOptions();
      options.RefineBySurfaces = false;
      rigid->SetOptions(options);
      rigid->Update();
      EXPECT_GT(RotationDifferenceDegrees(rigid->GetTransform()->GetMatrix(), euler->GetMatrix(), 1, 1),
                2.0 * rigidAngle);
    }
  }
}

TEST(UnionOfSpheresRegistration, TransformTypesChooseTheirFitByKindNotParameterCount)
{
  // Rigid3DTransform has 12 parameters and CenteredSimilarity2DTransform 6, as affine maps do, and
  // QuaternionRigidTransform 7, as a 3D similarity does; each fits by what it is.
  using Kind = itk::UnionOfSpheresTransformKind;
  EXPECT_EQ(itk::UnionOfSpheresTransformTraits<itk::Rigid3DTransform<double>>::Kind, Kind::Rigid);
  EXPECT_EQ(itk::UnionOfSpheresTransformTraits<itk::QuaternionRigidTransform<double>>::Kind, Kind::Rigid);
  EXPECT_EQ(itk::UnionOfSpheresTransformTraits<itk::CenteredSimilarity2DTransform<double>>::Kind, Kind::Similarity);
  EXPECT_EQ((itk::UnionOfSpheresTransformTraits<itk::AffineTransform<double, 3>>::Kind), Kind::Affine);
  EXPECT_FALSE(itk::UnionOfSpheresTransformTraits<itk::ScaleVersor3DTransform<double>>::IsSupported);

  // A rigid fit to a solid grown by 1.2 stays a rotation.
  const auto            solid = MakeSolid();
  itk::Point<double, 3> center;
  center.Fill(32.0);
  auto grow = itk::Similarity3DTransform<double>::New();
  grow->SetCenter(center);
  grow->SetScale(1.2);
  using Rigid3D = itk::Rigid3DTransform<double>;
  auto rigid = itk::UnionOfSpheresRegistrationMethod<Solid, Solid, Rigid3D>::New();
  rigid->SetFixedSpheres(SolidSpheres(solid, true));
  rigid->SetMovingSpheres(SolidSpheres(MovedSolid(solid.GetPointer(), grow.GetPointer()), true));
  auto options = rigid->GetOptions();
  options.RefineBySurfaces = false;
  rigid->SetOptions(options);
  rigid->Update();
  const auto matrix = rigid->GetTransform()->GetMatrix();
  const auto gram = matrix.GetTranspose() * matrix.GetVnlMatrix();
  double     offOrthonormal = 0.0;
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      offOrthonormal = std::max(offOrthonormal, std::abs(gram[r][c] - (r == c ? 1.0 : 0.0)));
    }
  }
  std::cout << "Rigid3DTransform fit to a solid grown 1.2: |M^T M - I| " << offOrthonormal << std::endl;
  EXPECT_LT(offOrthonormal, 1e-6);
}

TEST(UnionOfSpheresRegistration, ClosestLabelledPointsTurnARoundShapeWithInnerStructure)
{
  // A disc's rim (label 1) with an off-centre ellipse inside (label 2); B is A turned by 15 degrees
  // about (1, 2) and shifted by (3, -2). The outline alone cannot tell the turn.
  const double pi = UnionOfSpheresTest::Pi;
  const double turn = 15.0 * pi / 180.0;
  const auto   toB = [&](double x, double y, double * out) {
    const double u = x - 1.0;
    const double v = y - 2.0;
    out[0] = 1.0 + std::cos(turn) * u - std::sin(turn) * v + 3.0;
    out[1] = 2.0 + std::sin(turn) * u + std::cos(turn) * v - 2.0;
  };
  std::vector<double>             pointsA;
  std::vector<double>             pointsB;
  std::vector<itk::SizeValueType> labelsA;
  std::vector<itk::SizeValueType> labelsB;
  for (const auto & [radiusX, radiusY, centerX, label, count] :
       { std::make_tuple(20.0, 20.0, 0.0, 1u, 400), std::make_tuple(8.0, 2.0, 6.0, 2u, 400) })
  {
    for (int i = 0; i < count; ++i)
    {
      const double a = 2.0 * pi * i / count;
      pointsA.insert(pointsA.end(), { centerX + radiusX * std::cos(a), radiusY * std::sin(a) });
      labelsA.push_back(label);
    }
    // B is sampled more finely and at other angles, as another scan would be.
    for (int i = 0; i < 4 * count; ++i)
    {
      const double a = 2.0 * pi * (i + 0.5) / (4 * count);
      double       b[2];
      toB(centerX + radiusX * std::cos(a), radiusY * std::sin(a), b);
      pointsB.insert(pointsB.end(), { b[0], b[1] });
      labelsB.push_back(label);
    }
  }
  // The start: the outline's centres matched, no turn (what moments give a round shape).
  itk::SphereAlignment start;
  start.Dimension = 2;
  start.Matrix = { { 1, 0, 0, 1 } };
  double centre[2];
  toB(0.0, 0.0, centre);
  start.Offset = { { centre[0], centre[1], 0.0 } };
  // Point-to-point ICP creeps along a round outline, so it comes within a fraction of a degree.
  const itk::SphereAlignment refined = itk::RefineAlignmentByClosestPoints(
    start, pointsA, labelsA, pointsB, labelsB, 200, 0.0, itk::UnionOfSpheresTransformKind::Rigid);
  const double degrees = std::atan2(refined.Matrix[2], refined.Matrix[0]) * 180.0 / pi;
  EXPECT_NEAR(degrees, 15.0, 0.5);
  EXPECT_NEAR(refined.Offset[0], centre[0], 0.2);
  EXPECT_NEAR(refined.Offset[1], centre[1], 0.2);
  EXPECT_DOUBLE_EQ(refined.Scale, 1.0);

  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] {
      static_cast<void>(itk::RefineAlignmentByClosestPoints(
        start, pointsA, labelsA, pointsB, {}, 50, 0.1, itk::UnionOfSpheresTransformKind::Rigid));
    },
    "bad dimension, arrays or trim fraction");
  const std::vector<itk::SizeValueType> otherLabels(labelsB.size(), 7);
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] {
      static_cast<void>(itk::RefineAlignmentByClosestPoints(
        start, pointsA, labelsA, pointsB, otherLabels, 50, 0.1, itk::UnionOfSpheresTransformKind::Rigid));
    },
    "the shapes have no label in common");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] {
      static_cast<void>(itk::RefineAlignmentByClosestPoints(
        start, pointsA, labelsA, pointsB, labelsB, 50, 0.95, itk::UnionOfSpheresTransformKind::Rigid));
    },
    "bad dimension, arrays or trim fraction");
}

TEST(UnionOfSpheresRegistration, UnionBoundarySamplesLieOnTheOutlineOnly)
{
  // Two circles of radius 2, 3 apart: the samples lie on one circle or the other, outside the
  // other, and reach both far ends.
  itk::SphereArrays circles;
  circles.Dimension = 2;
  circles.Centers = { 0, 0, 3, 0 };
  circles.Radii = { 2, 2 };
  const std::vector<double> samples = itk::SampleUnionBoundary(circles, 500);
  ASSERT_GE(samples.size(), 2u * 100u);
  ASSERT_LE(samples.size(), 2u * 500u);
  double lowest = 0.0;
  double highest = 0.0;
  for (std::size_t k = 0; k < samples.size(); k += 2)
  {
    const double toFirst = std::hypot(samples[k], samples[k + 1]);
    const double toSecond = std::hypot(samples[k] - 3, samples[k + 1]);
    EXPECT_NEAR(std::min(toFirst, toSecond), 2.0, 1e-9);
    EXPECT_GE(std::max(toFirst, toSecond), 2.0 - 1e-9);
    lowest = std::min(lowest, samples[k]);
    highest = std::max(highest, samples[k]);
  }
  EXPECT_LT(lowest, -1.99);
  EXPECT_GT(highest, 4.99);

  // One ball: evenly spread samples have their mean at its centre.
  itk::SphereArrays ball;
  ball.Centers = { 1, 2, 3 };
  ball.Radii = { 5 };
  const std::vector<double> onBall = itk::SampleUnionBoundary(ball, 2000);
  ASSERT_GT(onBall.size(), 3u * 1000u);
  std::array<double, 3> mean{ { 0, 0, 0 } };
  for (std::size_t k = 0; k < onBall.size(); k += 3)
  {
    EXPECT_NEAR(std::hypot(onBall[k] - 1, onBall[k + 1] - 2, onBall[k + 2] - 3), 5.0, 1e-9);
    for (unsigned int d = 0; d < 3; ++d)
    {
      mean[d] += onBall[k + d] / static_cast<double>(onBall.size() / 3);
    }
  }
  EXPECT_NEAR(mean[0], 1.0, 0.01);
  EXPECT_NEAR(mean[1], 2.0, 0.01);
  EXPECT_NEAR(mean[2], 3.0, 0.01);

  ball.Radii = { 0 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SampleUnionBoundary(ball, 10)); },
    "SampleUnionBoundary: radii must be positive and finite");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SampleUnionBoundary(circles, 0)); },
    "SampleUnionBoundary: bad dimension, arrays or number of samples");
}

namespace
{
/** The voxels of CraniumCTInferior above `threshold` HU, 1 inside and 0 outside. */
Volume::Pointer
CraniumAbove(double threshold)
{
  const auto ct = UnionOfSpheresTest::ReadInput<itk::Image<short, 3>>("CraniumCTInferior.mha");
  auto       mask = Volume::New();
  mask->CopyInformation(ct);
  mask->SetRegions(ct->GetLargestPossibleRegion());
  mask->Allocate();
  itk::ImageRegionConstIterator<itk::Image<short, 3>> in(ct, ct->GetLargestPossibleRegion());
  for (itk::ImageRegionIterator<Volume> out(mask, mask->GetLargestPossibleRegion()); !out.IsAtEnd(); ++in, ++out)
  {
    out.Set(in.Get() > threshold);
  }
  return mask;
}
} // namespace

// A real head CT's bone (thin, detailed) and head (a smooth outline whose spheres pin its pose to a
// few degrees only), turned 20 degrees about z and 10 about x and shifted, parts of them out of the
// field of view: the spheres find the pose from the moments' starts, the boundary fit on the
// overlap of the grids makes it exact.
TEST(UnionOfSpheresRegistration, BinaryVolumesOfARealHeadFitToATenthOfADegree)
{
  using Rigid3D = itk::VersorRigid3DTransform<double>;
  using Method = itk::UnionOfSpheresBinaryImageRegistrationMethod<Volume, Rigid3D>;
  for (const double threshold : { 300.0, -300.0 })
  {
    const auto                      fixed = CraniumAbove(threshold);
    const auto &                    size = fixed->GetLargestPossibleRegion().GetSize();
    itk::ContinuousIndex<double, 3> middle;
    for (unsigned int d = 0; d < 3; ++d)
    {
      middle[d] = 0.5 * (static_cast<double>(size[d]) - 1.0);
    }
    itk::Point<double, 3> center;
    fixed->TransformContinuousIndexToPhysicalPoint(middle, center);
    auto truth = itk::Euler3DTransform<double>::New();
    truth->SetCenter(center);
    truth->SetRotation(10.0 / DegreesPerRadian, 0.0, 20.0 / DegreesPerRadian);
    truth->SetTranslation(itk::Vector<double, 3>(std::array<double, 3>{ { 6, -4, 3 } }.data()));
    const auto moving = MovedSolid(fixed.GetPointer(), truth.GetPointer());

    Rigid3D::ConstPointer found[2];
    for (const unsigned int workUnits : { 1u, 2u })
    {
      auto method = Method::New();
      method->SetFixedImage(fixed);
      method->SetMovingImage(moving);
      method->SetNumberOfWorkUnits(workUnits);
      method->Update();
      found[workUnits - 1] = method->GetTransform();
      if (workUnits == 1)
      {
        const double angle = RotationDifferenceDegrees(found[0]->GetMatrix(), truth->GetMatrix(), 1, 1);
        const double rms = ObjectMappingRMS(fixed.GetPointer(), found[0].GetPointer(), truth.GetPointer());
        const double spheresAngle =
          RotationDifferenceDegrees(method->GetSpheresTransform()->GetMatrix(), truth->GetMatrix(), 1, 1);
        std::cout << "above " << threshold << " HU, binned by " << method->GetEffectiveShrinkFactor() << ": "
                  << method->GetNumberOfFixedSpheres() << " spheres, the spheres' fit " << spheresAngle
                  << " degrees off, after the boundary fit " << angle << " degrees and " << rms << " mm ("
                  << method->GetModelSeconds() << " + " << method->GetRegistrationSeconds() << " + "
                  << method->GetSurfaceFitSeconds() << " s)" << std::endl;
        EXPECT_LT(angle, 0.2);
        EXPECT_LT(rms, 0.3);
        UnionOfSpheresTest::ExpectBasicObjectMethods(method.GetPointer(),
                                                     "UnionOfSpheresBinaryImageRegistrationMethod",
                                                     "UnionOfSpheresImageRegistrationBase",
                                                     { "ForegroundValue",
                                                       "ShrinkFactor",
                                                       "TargetNumberOfSpheres",
                                                       "NumberOfSurfaceSamples",
                                                       "SurfaceTrimFraction",
                                                       "SphereRegistration" });
      }
    }
    // The same for any number of threads.
    EXPECT_EQ(found[0]->GetParameters(), found[1]->GetParameters());
  }

  // An image without the object is refused, naming what is missing.
  auto method = Method::New();
  method->SetFixedImage(CraniumAbove(300.0));
  method->SetMovingImage(CraniumAbove(1e4));
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { method->Update(); },
                                                              "the moving image has no pixel of ForegroundValue 1");
}

// The skull made exactly symmetric about the grid's mid-plane x = 127.5 voxels (its left half
// reflected onto the right), turned 10 degrees about z and 5 about y and shifted: the plane found
// is the turned mid-plane.
TEST(UnionOfSpheresRegistration, MirrorSymmetryFindsTheSymmetryPlaneOfAVolume)
{
  const auto bone = CraniumAbove(300.0);
  auto       symmetric = Volume::New();
  symmetric->CopyInformation(bone);
  symmetric->SetRegions(bone->GetLargestPossibleRegion());
  symmetric->Allocate();
  const auto width = static_cast<itk::IndexValueType>(bone->GetLargestPossibleRegion().GetSize(0));
  for (itk::ImageRegionIterator<Volume> it(symmetric, symmetric->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    index[0] = std::min(index[0], width - 1 - index[0]);
    it.Set(bone->GetPixel(index));
  }
  const auto &                    size = bone->GetLargestPossibleRegion().GetSize();
  itk::ContinuousIndex<double, 3> middle;
  for (unsigned int d = 0; d < 3; ++d)
  {
    middle[d] = 0.5 * (static_cast<double>(size[d]) - 1.0);
  }
  itk::Point<double, 3> center;
  bone->TransformContinuousIndexToPhysicalPoint(middle, center);
  auto turn = itk::Euler3DTransform<double>::New();
  turn->SetCenter(center);
  turn->SetRotation(0.0, 5.0 / DegreesPerRadian, 10.0 / DegreesPerRadian);
  turn->SetTranslation(itk::Vector<double, 3>(std::array<double, 3>{ { 4, -3, 2 } }.data()));
  const auto image = MovedSolid(symmetric.GetPointer(), turn.GetPointer());

  auto mirror = itk::UnionOfSpheresMirrorSymmetry<Volume>::New();
  mirror->SetInput(image);
  mirror->Update();
  const auto & plane = mirror->GetSymmetryPlane();
  // The true plane: the mid-plane's normal (the x axis) and centre, turned and shifted.
  itk::Vector<double, 3> xAxis;
  xAxis.Fill(0.0);
  xAxis[0] = 1.0;
  const auto trueNormal = turn->TransformVector(xAxis);
  const auto truePoint = turn->TransformPoint(center);
  double     cosine = 0.0;
  double     offset = 0.0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    cosine += plane.Normal[d] * trueNormal[d];
    offset += (plane.Point[d] - truePoint[d]) * trueNormal[d];
  }
  const double angle = std::acos(std::min(1.0, std::abs(cosine))) * DegreesPerRadian;
  std::cout << "mirror symmetry of a volume: plane " << angle << " degrees and " << std::abs(offset)
            << " mm off the true one" << std::endl;
  EXPECT_LT(angle, 0.3);
  EXPECT_LT(std::abs(offset), 0.5);
  UnionOfSpheresTest::ExpectBasicObjectMethods(mirror.GetPointer(),
                                               "UnionOfSpheresMirrorSymmetry",
                                               "ProcessObject",
                                               { "MirrorAxis", "Registration", "SymmetryPlane" });

  mirror->SetMirrorAxis(3);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { mirror->Update(); },
                                                              "MirrorAxis must be below the image's dimension 3");
}

// Two legs: the solid on the left, and on the right the mirror image of the solid turned 8 degrees
// about z and 4 about y. The left one against the mirror image of the right is that turn.
TEST(UnionOfSpheresRegistration, MirrorSymmetryOfTwoObjectsIsTheirRigidDifference)
{
  const auto            solid = MakeSolid();
  itk::Point<double, 3> center;
  center.Fill(32.0);
  auto turn = itk::Euler3DTransform<double>::New();
  turn->SetCenter(center);
  turn->SetRotation(0.0, 4.0 / DegreesPerRadian, 8.0 / DegreesPerRadian);
  const auto turned = MovedSolid(solid.GetPointer(), turn.GetPointer());
  auto       legs = Volume::New();
  legs->SetRegions(Volume::SizeType{ { 128, 64, 64 } });
  legs->Allocate();
  for (itk::ImageRegionIterator<Volume> it(legs, legs->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    auto       index = it.GetIndex();
    const bool left = index[0] < 64;
    index[0] = left ? index[0] : 127 - index[0];
    it.Set(((left ? solid : turned)->GetPixel(index) ? 1 : 0));
  }
  auto mirror = itk::UnionOfSpheresMirrorSymmetry<Volume>::New();
  mirror->SetInput(legs);
  mirror->SplitObjectsOn();
  mirror->Update();
  const double angle = RotationDifferenceDegrees(mirror->GetTransform()->GetMatrix(), turn->GetMatrix(), 1, 1);
  const double rms = ObjectMappingRMS(solid.GetPointer(), mirror->GetTransform(), turn.GetPointer());
  std::cout << "two objects: their rigid difference " << angle << " degrees and " << rms << " voxels off the true turn"
            << std::endl;
  EXPECT_LT(angle, 1.0);
  EXPECT_LT(rms, 0.5);

  // One object is refused, naming what is missing.
  mirror->SetInput(solid);
  mirror->GetModifiableRegistration()->SetForegroundValue(255);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { mirror->Update(); },
                                                              "SplitObjects needs two separate objects");
}

TEST(UnionOfSpheresRegistration, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresRegistrationMethod<Spheres, Spheres, Rigid2D>::New().GetPointer(),
    "UnionOfSpheresRegistrationMethod",
    "ProcessObject",
    { "Kind", "Options", "NumberOfIterations" });
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresImageRegistrationMethod<Image, Rigid2D>::New().GetPointer(),
    "UnionOfSpheresImageRegistrationMethod",
    "UnionOfSpheresImageRegistrationBase",
    { "ShrinkFactorsPerLevel", "ModelOptions" });
}

TEST(UnionOfSpheresPointSetMetric, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresPointSetToPointSetMetricv4<itk::PointSet<double, 2>>::New().GetPointer(),
    "UnionOfSpheresPointSetToPointSetMetricv4",
    "PointSetToPointSetMetricv4",
    { "RadiusWeight", "NumberOfNeighbors" });
}
