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
#include "itkBinShrinkImageFilter.h"
#include "itkEuler2DTransform.h"
#include "itkImageFileReader.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkUnionOfSpheresRegistrationMethod.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include <gtest/gtest.h>
#include <cmath>

namespace
{
using Image = itk::Image<float, 2>;
using Spheres = itk::UnionOfSpheres<double, 3>;
using Rigid2D = itk::Euler2DTransform<double>;

constexpr double DegreesPerRadian = 57.295779513082320876798;

Image::Pointer
ReadInput(const std::string & name)
{
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/" + name);
  reader->Update();
  return reader->GetOutput();
}

/** The simplified height-field union of an image binned `shrink` x `shrink`, over [0, 255]. */
Spheres::Pointer
RegistrationSpheres(const Image * image, unsigned int shrink)
{
  auto binned = itk::BinShrinkImageFilter<Image, Image>::New();
  binned->SetInput(image);
  binned->SetShrinkFactors(shrink);
  auto builder = itk::ImageToUnionOfSpheresFilter<Image, Spheres>::New();
  builder->SetInput(binned->GetOutput());
  builder->SetIntensityWindow(0, 255);
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<Spheres>::New();
  simplifier->SetInput(builder->GetOutput());
  simplifier->Update();
  Spheres::Pointer spheres = simplifier->GetOutput();
  spheres->DisconnectPipeline();
  return spheres;
}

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

/** Coarse to fine: all starts on images binned 2 x 2, then one on the full images. */
Rigid2D::Pointer
Register(const Image * fixed, const Image * moving)
{
  Rigid2D::ConstPointer found;
  for (const unsigned int shrink : { 2u, 1u })
  {
    auto method = itk::UnionOfSpheresRegistrationMethod<Spheres, Spheres, Rigid2D>::New();
    method->SetFixedSpheres(RegistrationSpheres(fixed, shrink));
    method->SetMovingSpheres(RegistrationSpheres(moving, shrink));
    method->SetInitialTransform(found);
    method->Update();
    found = method->GetTransform();
  }
  auto result = Rigid2D::New();
  result->SetFixedParameters(found->GetFixedParameters());
  result->SetParameters(found->GetParameters());
  return result;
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
    const auto   found = Register(fixed, Moved(fixed, truth));
    const double angle = std::remainder(found->GetAngle() * DegreesPerRadian - degrees, 360.0);
    EXPECT_NEAR(angle, 0.0, 0.2) << degrees << " degrees";
    EXPECT_LT(MappingRMS(fixed.GetPointer(), found.GetPointer(), truth.GetPointer()), 0.5) << degrees << " degrees";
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
    EXPECT_NEAR(found->GetAngle() * DegreesPerRadian, pair.second->GetAngle() * DegreesPerRadian, 0.2) << pair.first;
    EXPECT_LT(MappingRMS(fixed.GetPointer(), found.GetPointer(), pair.second.GetPointer()), 0.5) << pair.first;
  }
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
  EXPECT_THROW(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Rigid, two, two, nullptr, 2),
               std::invalid_argument); // too few for 3D
  const double line[] = { 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3 };
  EXPECT_THROW(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Rigid, line, line, nullptr, 4),
               std::invalid_argument); // collinear
  const double plane[] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0 };
  EXPECT_THROW(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Affine, plane, plane, nullptr, 4),
               std::invalid_argument); // coplanar: no 3D affine map
  EXPECT_NO_THROW(itk::FitTransform(3, itk::UnionOfSpheresTransformKind::Rigid, plane, plane, nullptr, 4));

  auto empty = Spheres::New();
  auto method = itk::UnionOfSpheresRegistrationMethod<Spheres, Spheres, Rigid2D>::New();
  method->SetFixedSpheres(empty);
  method->SetMovingSpheres(empty);
  EXPECT_THROW(method->Update(), itk::ExceptionObject);
  auto               one = Spheres::New();
  Spheres::PointType center;
  center.Fill(1.0);
  one->AddSphere(center, 2.0);
  method->SetFixedSpheres(one);
  method->SetMovingSpheres(one);
  EXPECT_THROW(method->Update(), itk::ExceptionObject); // one sphere cannot fix a rotation
}
