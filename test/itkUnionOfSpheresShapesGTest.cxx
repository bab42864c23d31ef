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
#include "itkConnectedComponentImageFilter.h"
#include "itkConstantPadImageFilter.h"
#include "itkEuler3DTransform.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkAffineTransform.h"
#include "itkUnionOfSpheresShapeInterpolationImageFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <cmath>
#include <limits>
#include <map>

namespace
{
using Image2 = itk::Image<unsigned char, 2>;
using Image3 = itk::Image<unsigned char, 3>;

template <typename TImage>
typename TImage::Pointer
ReadShape(const std::string & name)
{
  const auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/" + name);
  reader->Update();
  return reader->GetOutput();
}

/** Pixels of `label`, their centroid (physical) and connected components (face-connected). */
template <typename TImage>
struct ShapeFigures
{
  double                     Count{ 0 };
  typename TImage::PointType Centroid{};
  itk::SizeValueType         Components{ 0 };
  itk::SizeValueType         BackgroundComponents{ 0 };
};

template <typename TImage>
ShapeFigures<TImage>
Measure(const TImage * image, typename TImage::PixelType label)
{
  ShapeFigures<TImage> figures;
  const auto           inside = TImage::New();
  inside->CopyInformation(image);
  inside->SetRegions(image->GetLargestPossibleRegion());
  inside->Allocate();
  const auto outside = TImage::New();
  outside->CopyInformation(image);
  outside->SetRegions(image->GetLargestPossibleRegion());
  outside->Allocate();
  itk::ImageRegionIterator<TImage>       in(inside, inside->GetLargestPossibleRegion());
  itk::ImageRegionIterator<TImage>       out(outside, outside->GetLargestPossibleRegion());
  typename TImage::PointType::VectorType sum{};
  for (itk::ImageRegionConstIteratorWithIndex<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it, ++in, ++out)
  {
    const bool isLabel = it.Get() == label;
    in.Set(isLabel);
    out.Set(!isLabel);
    if (isLabel)
    {
      typename TImage::PointType p;
      image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      sum += p.GetVectorFromOrigin();
      ++figures.Count;
    }
  }
  for (unsigned int d = 0; d < TImage::ImageDimension; ++d)
  {
    figures.Centroid[d] = figures.Count > 0 ? sum[d] / figures.Count : 0.0;
  }
  for (auto * mask : { inside.GetPointer(), outside.GetPointer() })
  {
    const auto components =
      itk::ConnectedComponentImageFilter<TImage, itk::Image<unsigned int, TImage::ImageDimension>>::New();
    components->SetInput(mask);
    components->Update();
    (mask == inside ? figures.Components : figures.BackgroundComponents) = components->GetObjectCount();
  }
  return figures;
}

template <typename TImage>
itk::SizeValueType
CountDifferences(const TImage * a, const TImage * b)
{
  itk::SizeValueType                    differences = 0;
  itk::ImageRegionConstIterator<TImage> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<TImage> ib(b, b->GetLargestPossibleRegion());
  for (; !ia.IsAtEnd(); ++ia, ++ib)
  {
    differences += ia.Get() != ib.Get();
  }
  return differences;
}

template <typename TImage>
typename TImage::Pointer
Frame(itk::UnionOfSpheresShapeInterpolationImageFilter<TImage> * filter, double t)
{
  filter->SetT(t);
  filter->Update();
  typename TImage::Pointer frame = filter->GetOutput();
  frame->DisconnectPipeline();
  return frame;
}

TEST(UnionOfSpheresShapes, TheCBecomesTheDiscInOnePieceWithMonotoneArea)
{
  const auto c = ReadShape<Image2>("ShapeC.png");
  const auto disc = ReadShape<Image2>("ShapeCircle.png");
  const auto filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New();
  filter->SetInput1(c);
  filter->SetInput2(disc);
  const auto   figuresC = Measure<Image2>(c, 255);
  const auto   figuresDisc = Measure<Image2>(disc, 255);
  double       previous = figuresC.Count;
  const double direction = figuresDisc.Count > figuresC.Count ? 1.0 : -1.0;
  for (unsigned int i = 0; i <= 8; ++i)
  {
    const auto frame = Frame<Image2>(filter, i / 8.0);
    const auto figures = Measure<Image2>(frame, 255);
    if (i == 0)
    {
      EXPECT_EQ(CountDifferences<Image2>(frame, c), 0u);
    }
    if (i == 8)
    {
      EXPECT_EQ(CountDifferences<Image2>(frame, disc), 0u);
    }
    EXPECT_EQ(figures.Components, 1u) << "t = " << i / 8.0;
    EXPECT_EQ(figures.BackgroundComponents, 1u) << "a hole at t = " << i / 8.0;
    EXPECT_GE(direction * (figures.Count - previous), 0.0) << "t = " << i / 8.0;
    previous = figures.Count;
  }
  EXPECT_EQ(filter->GetNumberOfModelBuilds(), 1u);
}

/** A ball (radius r) or an ellipsoid (semi-axes) at `center` in a 72 x 40 x 32 volume, unit voxels. */
Image3::Pointer
MakeEllipsoid(const std::array<double, 3> & center, const std::array<double, 3> & semiAxes)
{
  auto image = Image3::New();
  image->SetRegions(Image3::SizeType{ { 72, 40, 32 } });
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<Image3> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    double sum = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double u = (it.GetIndex()[d] - center[d]) / semiAxes[d];
      sum += u * u;
    }
    it.Set(sum <= 1.0 ? 1 : 0);
  }
  return image;
}

TEST(UnionOfSpheresShapes, ABallBecomesAMovedEllipsoidGradually)
{
  const auto ball = MakeEllipsoid({ { 22, 20, 16 } }, { { 10, 10, 10 } });
  const auto ellipsoid = MakeEllipsoid({ { 37, 20, 16 } }, { { 20, 10, 6 } });
  const auto filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image3>::New();
  filter->SetInput1(ball);
  filter->SetInput2(ellipsoid);
  filter->SetAlignByMoments(false);
  const double ballCount = Measure<Image3>(ball, 1).Count;
  const double ellipsoidCount = Measure<Image3>(ellipsoid, 1).Count;
  double       previous = 0.0;
  for (unsigned int i = 0; i <= 10; ++i)
  {
    const double t = i / 10.0;
    const auto   frame = Frame<Image3>(filter, t);
    const auto   figures = Measure<Image3>(frame, 1);
    EXPECT_EQ(figures.Components, 1u) << "t = " << t;
    // The ideal in-between: the ellipsoid with semi-axes 10 (2, 1, 0.6)^t moved by 15 t.
    const auto ideal =
      MakeEllipsoid({ { 22 + 15 * t, 20, 16 } }, { { 10 * std::pow(2.0, t), 10, 10 * std::pow(0.6, t) } });
    const double idealCount = Measure<Image3>(ideal, 1).Count;
    const double dice = 1.0 - CountDifferences<Image3>(frame, ideal) / (figures.Count + idealCount);
    EXPECT_GE(dice, 0.95) << "t = " << t;
    // The volume goes linearly from the ball's to the ellipsoid's (LinearVolume), to within the
    // voxels that tie at the cut.
    EXPECT_GT(figures.Count, previous) << "t = " << t;
    EXPECT_NEAR(figures.Count, (1 - t) * ballCount + t * ellipsoidCount, 0.02 * ballCount) << "t = " << t;
    previous = figures.Count;
    if (i == 0 || i == 10)
    {
      EXPECT_EQ(CountDifferences<Image3>(frame, i == 0 ? ball : ellipsoid), 0u) << "t = " << t;
    }
    if (i == 5)
    {
      EXPECT_NEAR(figures.Centroid[0], 29.5, 1.0);
      EXPECT_NEAR(figures.Centroid[1], 20.0, 1.0);
      EXPECT_NEAR(figures.Centroid[2], 16.0, 1.0);
    }
    std::cout << "t = " << t << ": " << figures.Count << " voxels, ideal " << idealCount << ", Dice " << dice << "\n";
  }
  // Cut at 0 instead, shapes only 12 voxels tall gain or lose a whole layer of voxels as they
  // slide: the count steps back somewhere.
  filter->LinearVolumeOff();
  bool stepsBack = false;
  previous = 0.0;
  for (unsigned int i = 0; i <= 10; ++i)
  {
    const double count = Measure<Image3>(Frame<Image3>(filter, i / 10.0), 1).Count;
    stepsBack = stepsBack || count < previous;
    previous = count;
  }
  EXPECT_TRUE(stepsBack);
  EXPECT_EQ(filter->GetNumberOfModelBuilds(), 1u);
}

TEST(UnionOfSpheresShapes, LabelsKeepTheirVolumesThroughARotation)
{
  using LabelImage = itk::Image<unsigned char, 3>;
  // Padded with air, so that the turned head stays whole.
  const auto pad = itk::ConstantPadImageFilter<LabelImage, LabelImage>::New();
  pad->SetInput(ReadShape<LabelImage>("KmeansTest_T1KmeansPrelimSegmentation.nii.gz"));
  const LabelImage::SizeType margin{ { 24, 24, 0 } };
  pad->SetPadBound(margin);
  pad->SetConstant(1);
  pad->Update();
  const LabelImage::Pointer labels = pad->GetOutput();
  // B: the label map turned by 20 degrees about its centre's z axis (label 1 is the air around the head).
  const auto                      rotation = itk::Euler3DTransform<double>::New();
  const auto &                    region = labels->GetLargestPossibleRegion();
  itk::ContinuousIndex<double, 3> middle;
  for (unsigned int d = 0; d < 3; ++d)
  {
    middle[d] = region.GetIndex(d) + 0.5 * (region.GetSize(d) - 1.0);
  }
  LabelImage::PointType center;
  labels->TransformContinuousIndexToPhysicalPoint(middle, center);
  rotation->SetCenter(center);
  rotation->SetRotation(0.0, 0.0, 20.0 * UnionOfSpheresTest::Pi / 180.0);
  const auto resampler = itk::ResampleImageFilter<LabelImage, LabelImage>::New();
  resampler->SetInput(labels);
  resampler->SetTransform(rotation);
  resampler->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<LabelImage, double>::New());
  resampler->SetOutputParametersFromImage(labels);
  resampler->SetDefaultPixelValue(1);
  resampler->Update();
  const LabelImage::Pointer rotated = resampler->GetOutput();

  const auto filter = itk::UnionOfSpheresShapeInterpolationImageFilter<LabelImage>::New();
  filter->SetInput1(labels);
  filter->SetInput2(rotated);
  filter->SetBackgroundValue(1);
  const auto volumes = [](const LabelImage * image) {
    std::map<unsigned char, double> count;
    for (itk::ImageRegionConstIterator<LabelImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      ++count[it.Get()];
    }
    return count;
  };
  const auto volumesA = volumes(labels);
  const auto volumesB = volumes(rotated);
  // The largest relative error of a label's volume against (1 - t) V_A + t V_B over five frames.
  const auto worstVolumeError = [&]() {
    double worst = 0.0;
    for (const double t : { 0.0, 0.25, 0.5, 0.75, 1.0 })
    {
      auto frame = volumes(Frame<LabelImage>(filter, t));
      for (unsigned char label = 2; label <= 6; ++label)
      {
        const double expected = (1.0 - t) * volumesA.at(label) + t * volumesB.at(label);
        worst = std::max(worst, std::abs(frame[label] - expected) / expected);
      }
    }
    return worst;
  };
  // Aligned by moments and refined on the labels' boundaries (the defaults; B(x) = A(R x), so A
  // goes onto B by -20 degrees). The moments alone miss the turn of the nearly round head by 2.5
  // degrees, which thin labels feel (11% volume error).
  const double byMoments = worstVolumeError();
  const auto & m = filter->GetMatching().Alignment.Matrix;
  const double degrees = std::atan2(m[3], m[0]) * 180.0 / UnionOfSpheresTest::Pi;
  EXPECT_NEAR(degrees, -20.0, 0.5);
  EXPECT_LE(byMoments, 0.03);
  // Given the true turn, what is left is the sharing out of the head among its labels.
  const auto inverse = itk::Euler3DTransform<double>::New();
  rotation->GetInverse(inverse);
  filter->SetAlignmentTransform(inverse);
  const double given = worstVolumeError();
  EXPECT_LE(given, 0.03);
  std::cout << "turn " << degrees << " degrees; worst label volume error: aligned " << byMoments << ", given the turn "
            << given << "\n";
}

TEST(UnionOfSpheresShapes, TheSphereResidualKeepsTheEndsAndTheShapeWhole)
{
  const auto c = ReadShape<Image2>("ShapeC.png");
  const auto disc = ReadShape<Image2>("ShapeCircle.png");
  const auto filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New();
  filter->SetInput1(c);
  filter->SetInput2(disc);
  filter->SetUseSphereResidual(true);
  for (const double t : { 0.0, 0.25, 0.5, 0.75, 1.0 })
  {
    const auto frame = Frame<Image2>(filter, t);
    EXPECT_EQ(Measure<Image2>(frame, 255).Components, 1u) << "t = " << t;
    if (t == 0.0 || t == 1.0)
    {
      EXPECT_EQ(CountDifferences<Image2>(frame, t == 0.0 ? c : disc), 0u) << "t = " << t;
    }
  }
  ASSERT_NE(filter->GetSpheresA(), nullptr);
  EXPECT_GT(filter->GetMatching().Pairs.size(), 100u);
  EXPECT_GT(filter->GetEffectiveCorrespondenceSigma(), 0.0);
  EXPECT_EQ(filter->GetNumberOfModelBuilds(), 1u);
}

TEST(UnionOfSpheresShapes, TheOutputDoesNotDependOnTheThreads)
{
  const auto                   c = ReadShape<Image2>("ShapeC.png");
  const auto                   disc = ReadShape<Image2>("ShapeCircle.png");
  std::vector<Image2::Pointer> frames;
  for (const unsigned int threads : { 1u, 2u })
  {
    const auto filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New();
    filter->SetInput1(c);
    filter->SetInput2(disc);
    filter->SetNumberOfWorkUnits(threads);
    frames.push_back(Frame<Image2>(filter, 0.4));
  }
  EXPECT_EQ(CountDifferences<Image2>(frames[0], frames[1]), 0u);
}

TEST(UnionOfSpheresShapes, PhysicalSpaceGivesTheSameShapes)
{
  const auto c = ReadShape<Image2>("ShapeC.png");
  const auto disc = ReadShape<Image2>("ShapeCircle.png");
  const auto plain = itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New();
  plain->SetInput1(c);
  plain->SetInput2(disc);
  const auto reference = Frame<Image2>(plain, 0.5);

  // Both inputs on a grid with spacing 0.5, an origin and a 30 degree direction: the same pixels.
  const auto direction = UnionOfSpheresTest::TurnedDirection<Image2>(30.0 * UnionOfSpheresTest::Pi / 180.0);
  for (Image2 * image : { c.GetPointer(), disc.GetPointer() })
  {
    image->SetSpacing(0.5);
    const double origin[2] = { -10.0, 5.0 };
    image->SetOrigin(origin);
    image->SetDirection(direction);
  }
  const auto placed = itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New();
  placed->SetInput1(c);
  placed->SetInput2(disc);
  const auto moved = Frame<Image2>(placed, 0.5);
  EXPECT_LE(CountDifferences<Image2>(moved, reference), 0.005 * Measure<Image2>(reference, 255).Count);
}

TEST(UnionOfSpheresShapes, MomentsDoNotTurnARoundShape)
{
  // A disc's principal axes are arbitrary: aligning it onto an ellipse turned by 45 degrees must not
  // turn it (before, it turned by whatever angle the eigen solver's axes happened to have).
  const auto points = [](double a, double b, double angle) {
    itk::SphereArrays s;
    s.Dimension = 2;
    for (int y = -30; y <= 30; ++y)
    {
      for (int x = -30; x <= 30; ++x)
      {
        const double u = std::cos(angle) * x + std::sin(angle) * y;
        const double v = -std::sin(angle) * x + std::cos(angle) * y;
        if ((u / a) * (u / a) + (v / b) * (v / b) <= 1.0)
        {
          s.Centers.insert(s.Centers.end(), { static_cast<double>(x), static_cast<double>(y) });
          s.Radii.push_back(1.0);
        }
      }
    }
    return s;
  };
  const itk::SphereAlignment alignment = itk::AlignByMoments(points(20, 20, 0.0), points(24, 18, 0.785398));
  EXPECT_NEAR(alignment.Matrix[1], 0.0, 1e-9);
  EXPECT_NEAR(alignment.Matrix[2], 0.0, 1e-9);
  EXPECT_GT(alignment.Matrix[0], 0.0);
}

TEST(UnionOfSpheresShapes, BadInputIsRefused)
{
  const auto c = ReadShape<Image2>("ShapeC.png");
  auto       empty = Image2::New();
  empty->SetRegions(c->GetLargestPossibleRegion());
  empty->Allocate(true);
  const auto filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New();
  filter->SetInput1(c);
  filter->SetInput2(empty);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(filter->Update()); }, "a shape image has no shape: every pixel is BackgroundValue 0");

  // A label that neither input has.
  filter->SetInput2(c);
  filter->SetAllLabels(false);
  filter->SetLabel(7);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "a shape image has no shape: no pixel has Label 7");

  // An alignment that is not a similarity.
  filter->SetLabel(255);
  const auto shear = itk::AffineTransform<double, 2>::New();
  shear->Shear(0, 1, 0.3);
  filter->SetAlignmentTransform(shear);
  try
  {
    filter->Update();
    FAIL() << "a shear was accepted as an alignment";
  }
  catch (const itk::ExceptionObject & error)
  {
    EXPECT_NE(std::string(error.GetDescription()).find("not a similarity"), std::string::npos);
  }

  // NaN pixels.
  using FloatImage = itk::Image<float, 2>;
  auto nan = FloatImage::New();
  nan->SetRegions(FloatImage::SizeType{ { 16, 16 } });
  nan->Allocate(true);
  nan->SetPixel({ { 3, 4 } }, std::numeric_limits<float>::quiet_NaN());
  nan->SetPixel({ { 8, 8 } }, 1.0f);
  const auto floats = itk::UnionOfSpheresShapeInterpolationImageFilter<FloatImage>::New();
  floats->SetInput1(nan);
  floats->SetInput2(nan);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(floats->Update()); },
                                                              "a shape image has NaN pixels");
}

} // namespace

TEST(UnionOfSpheresShapes, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresShapeInterpolationImageFilter<Image2>::New().GetPointer(),
    "UnionOfSpheresShapeInterpolationImageFilter",
    "UnionOfSpheresTwoImageFilter",
    { "T", "BackgroundValue", "AllLabels", "Label", "AlignByMoments", "RefineAlignment", "TargetNumberOfSpheres" });
}
