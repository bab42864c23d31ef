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
#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"
#include "itkCommand.h"
#include "itkImageRegionIterator.h"
#include "itkRGBPixel.h"
#include "itkStreamingImageFilter.h"
#include "itkUnionOfSpheresColorSliceInterpolationImageFilter.h"
#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace
{
using Volume = itk::Image<float, 3>;
using Labels = itk::Image<unsigned char, 3>;
using GreySlices = itk::UnionOfSpheresSliceInterpolationImageFilter<Volume>;
using LabelSlices = itk::UnionOfSpheresSliceInterpolationImageFilter<Labels>;

/** A disc per slice that moves 3 px and grows 1 px per slice (radius 6 + z, centre 14 + 3 z, 20),
 * of value `inside` on a background ramp, 48 x 40 x `slices`, on a rotated and shifted grid. */
template <typename TImage>
typename TImage::Pointer
MakeMovingDisc(unsigned int slices, typename TImage::PixelType inside, bool ramp)
{
  auto image = TImage::New();
  image->SetRegions(typename TImage::SizeType{ { 48, 40, slices } });
  image->Allocate();
  const double spacing[3] = { 0.8, 0.9, 2.5 };
  const double origin[3] = { -12.0, 4.0, 30.0 };
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(UnionOfSpheresTest::TurnedDirection<TImage>(0.3));
  for (itk::ImageRegionIterator<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    const double z = static_cast<double>(index[2]);
    const bool   inDisc = std::hypot(index[0] - (14.0 + 3.0 * z), index[1] - 20.0) <= 6.0 + z;
    it.Set(inDisc ? inside : static_cast<typename TImage::PixelType>(ramp ? index[0] + index[1] : 0));
  }
  return image;
}

template <typename TImage>
bool
SameVoxels(const TImage * a, const TImage * b)
{
  if (a->GetLargestPossibleRegion() != b->GetLargestPossibleRegion())
  {
    return false;
  }
  itk::ImageRegionConstIterator<TImage> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<TImage> ib(b, b->GetLargestPossibleRegion());
  for (; !ia.IsAtEnd(); ++ia, ++ib)
  {
    if (ia.Get() != ib.Get())
    {
      std::cout << "differ at " << ia.GetIndex() << ": " << +ia.Get() << " " << +ib.Get() << std::endl;
      return false;
    }
  }
  return true;
}

/** Area (pixels) and centroid x of the voxels of slice z equal to `value` (or above it, `above`). */
template <typename TImage>
std::array<double, 2>
AreaAndCentroid(const TImage * image, itk::IndexValueType z, typename TImage::PixelType value, bool above)
{
  auto region = image->GetLargestPossibleRegion();
  region.SetIndex(2, z);
  region.SetSize(2, 1);
  double area = 0;
  double x = 0;
  for (itk::ImageRegionConstIterator<TImage> it(image, region); !it.IsAtEnd(); ++it)
  {
    if (above ? it.Get() > value : it.Get() == value)
    {
      ++area;
      x += it.GetIndex()[0];
    }
  }
  return { area, area > 0 ? x / area : 0.0 };
}
} // namespace

TEST(UnionOfSpheresSliceInterpolation, OutputGridAndOriginalSlicesBitExact)
{
  const auto input = MakeMovingDisc<Volume>(4, 200.0f, true);
  auto       filter = GreySlices::New();
  filter->SetInput(input);
  filter->SetNumberOfIntermediateSlices(2);
  filter->Update();
  const Volume * output = filter->GetOutput();
  EXPECT_EQ(filter->GetSliceFactor(), 3u);
  EXPECT_EQ(output->GetLargestPossibleRegion().GetSize(), (Volume::SizeType{ { 48, 40, 10 } }));
  EXPECT_EQ(output->GetOrigin(), input->GetOrigin());
  EXPECT_EQ(output->GetDirection(), input->GetDirection());
  EXPECT_DOUBLE_EQ(output->GetSpacing()[2], 2.5 / 3.0);
  EXPECT_DOUBLE_EQ(output->GetSpacing()[0], 0.8);
  // Output slice 3 k is input slice k, in the same physical place.
  for (itk::ImageRegionConstIterator<Volume> it(input, input->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    index[2] *= 3;
    ASSERT_EQ(output->GetPixel(index), it.Get());
    Volume::PointType inputPoint;
    Volume::PointType outputPoint;
    input->TransformIndexToPhysicalPoint(it.GetIndex(), inputPoint);
    output->TransformIndexToPhysicalPoint(index, outputPoint);
    ASSERT_LT(inputPoint.EuclideanDistanceTo(outputPoint), 1e-9);
  }
  EXPECT_EQ(filter->GetNumberOfSliceModels(), 4u);
}

TEST(UnionOfSpheresSliceInterpolation, GreyDiscMovesAndGrowsBetweenSlices)
{
  // Each new slice holds one bright disc between its neighbours' in place and size.
  const auto input = MakeMovingDisc<Volume>(3, 200.0f, false);
  auto       filter = GreySlices::New();
  filter->SetInput(input);
  filter->SetNumberOfIntermediateSlices(1);
  filter->Update();
  for (const itk::IndexValueType z : { 1, 3 })
  {
    const double inputSlice = 0.5 * static_cast<double>(z);
    const auto   disc = AreaAndCentroid<Volume>(filter->GetOutput(), z, 100.0f, true);
    const double radius = 6.0 + inputSlice;
    std::cout << "slice " << z << ": area " << disc[0] << " (disc " << UnionOfSpheresTest::Pi * radius * radius
              << "), centroid x " << disc[1] << " (" << 14.0 + 3.0 * inputSlice << ")" << std::endl;
    EXPECT_NEAR(disc[1], 14.0 + 3.0 * inputSlice, 1.0);
    EXPECT_NEAR(disc[0], UnionOfSpheresTest::Pi * radius * radius, 0.12 * UnionOfSpheresTest::Pi * radius * radius);
  }
}

TEST(UnionOfSpheresSliceInterpolation, SameOutputForAnyThreadCountAndWhenStreamed)
{
  const auto input = MakeMovingDisc<Volume>(5, 200.0f, true);
  auto       oneThread = GreySlices::New();
  oneThread->SetInput(input);
  oneThread->SetNumberOfIntermediateSlices(2);
  oneThread->SetNumberOfWorkUnits(1);
  oneThread->Update();
  auto twoThreads = GreySlices::New();
  twoThreads->SetInput(input);
  twoThreads->SetNumberOfIntermediateSlices(2);
  twoThreads->SetNumberOfWorkUnits(2);
  twoThreads->Update();
  EXPECT_TRUE(SameVoxels<Volume>(oneThread->GetOutput(), twoThreads->GetOutput()));
  EXPECT_EQ(twoThreads->GetNumberOfSliceModels(), 5u);

  auto streamed = GreySlices::New();
  streamed->SetInput(input);
  streamed->SetNumberOfIntermediateSlices(2);
  auto streamer = itk::StreamingImageFilter<Volume, Volume>::New();
  streamer->SetInput(streamed->GetOutput());
  streamer->SetNumberOfStreamDivisions(4);
  streamer->Update();
  EXPECT_TRUE(SameVoxels<Volume>(oneThread->GetOutput(), streamer->GetOutput()));

  const auto labels = MakeMovingDisc<Labels>(5, 3, false);
  auto       labelFilter = LabelSlices::New();
  labelFilter->SetInput(labels);
  labelFilter->SetLabelMode(true);
  labelFilter->SetNumberOfIntermediateSlices(2);
  labelFilter->Update();
  auto streamedLabels = LabelSlices::New();
  streamedLabels->SetInput(labels);
  streamedLabels->SetLabelMode(true);
  streamedLabels->SetNumberOfIntermediateSlices(2);
  auto labelStreamer = itk::StreamingImageFilter<Labels, Labels>::New();
  labelStreamer->SetInput(streamedLabels->GetOutput());
  labelStreamer->SetNumberOfStreamDivisions(4);
  labelStreamer->Update();
  EXPECT_TRUE(SameVoxels<Labels>(labelFilter->GetOutput(), labelStreamer->GetOutput()));
}

TEST(UnionOfSpheresSliceInterpolation, LabelShapesMoveAndNoLabelIsInvented)
{
  // Label 3: the moving, growing disc. Label 7: a square in slice 0 only. Label 5: a bar that moves
  // by 2 pixels. A linear blend of values would give 5 between 3 and 7.
  auto input = MakeMovingDisc<Labels>(2, 3, false);
  for (itk::IndexValueType y = 2; y < 10; ++y)
  {
    for (itk::IndexValueType x = 30; x < 38; ++x)
    {
      input->SetPixel({ { x, y, 0 } }, 7);
    }
    for (itk::IndexValueType x = 2; x < 46; ++x)
    {
      input->SetPixel({ { x, y + 28, 0 } }, 5);
      input->SetPixel({ { x, y + 30, 1 } }, 5);
    }
  }
  auto filter = LabelSlices::New();
  filter->SetInput(input);
  filter->SetLabelMode(true);
  filter->SetNumberOfIntermediateSlices(3);
  filter->Update();
  const Labels *          output = filter->GetOutput();
  std::set<unsigned char> values;
  for (itk::ImageRegionConstIterator<Labels> it(output, output->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    values.insert(it.Get());
  }
  EXPECT_EQ(values, (std::set<unsigned char>{ 0, 3, 5, 7 }));
  // Output slice 2 is t = 0.5.
  const auto disc = AreaAndCentroid<Labels>(output, 2, 3, false);
  std::cout << "label disc at t = 0.5: area " << disc[0] << " (disc r 6.5: " << UnionOfSpheresTest::Pi * 6.5 * 6.5
            << "), centroid x " << disc[1] << " (15.5)" << std::endl;
  EXPECT_NEAR(disc[1], 15.5, 1.0);
  EXPECT_NEAR(disc[0], UnionOfSpheresTest::Pi * 6.5 * 6.5, 0.15 * UnionOfSpheresTest::Pi * 6.5 * 6.5);
  // The square of slice 0 only recedes towards slice 1, steadily.
  double squareBefore = 64.0;
  for (itk::IndexValueType z = 1; z < 4; ++z)
  {
    const double square = AreaAndCentroid<Labels>(output, z, 7, false)[0];
    std::cout << "square at t = " << 0.25 * z << ": " << square << " pixels" << std::endl;
    EXPECT_LT(square, squareBefore);
    squareBefore = std::max(square, 1.0);
  }
  EXPECT_GT(AreaAndCentroid<Labels>(output, 1, 7, false)[0], 0.0);
  const auto bar = AreaAndCentroid<Labels>(output, 2, 5, false);
  EXPECT_NEAR(bar[0], 44.0 * 8.0, 0.1 * 44.0 * 8.0);
}

TEST(UnionOfSpheresSliceInterpolation, ReportsProgressAndRoundsIntoIntegerOutput)
{
  // Float in, unsigned char out: rendered values are rounded and clamped, progress ends at 1.
  using ByteVolume = itk::Image<unsigned char, 3>;
  auto filter = itk::UnionOfSpheresSliceInterpolationImageFilter<Volume, ByteVolume>::New();
  auto input = MakeMovingDisc<Volume>(4, 300.4f, true);
  filter->SetInput(input);
  std::vector<float> progress;
  auto               watcher = itk::CStyleCommand::New();
  watcher->SetClientData(&progress);
  watcher->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
  });
  filter->AddObserver(itk::ProgressEvent(), watcher);
  filter->SetNumberOfWorkUnits(1);
  filter->Update();
  ASSERT_GE(progress.size(), 3u);
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  const ByteVolume * output = filter->GetOutput();
  EXPECT_EQ(output->GetPixel({ { 14, 20, 0 } }), 255); // 300.4 clamped
  EXPECT_EQ(output->GetPixel({ { 44, 2, 0 } }), 46);   // the ramp, 44 + 2
  // A new slice's disc centre: 300.4 clamped to 255 (a plain cast would wrap it to 44).
  EXPECT_EQ(output->GetPixel({ { 16, 20, 1 } }), 255);
}

TEST(UnionOfSpheresSliceInterpolation, RealMRIBeatsLinearInterpolationOnLeftOutSlices)
{
  // KmeansTest T1 (62 slices): slices 0, 2, ..., 60 kept, the 30 between them rebuilt and scored
  // (the leave-out protocol of uos evaluate, K = 2).
  auto reader = itk::ImageFileReader<Volume>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/KmeansTest_T1UCharRaw.nii.gz");
  reader->Update();
  const Volume * truth = reader->GetOutput();
  auto           kept = Volume::New();
  kept->CopyInformation(truth);
  auto region = truth->GetLargestPossibleRegion();
  region.SetSize(2, 31);
  kept->SetRegions(region);
  auto spacing = truth->GetSpacing();
  spacing[2] *= 2;
  kept->SetSpacing(spacing);
  kept->Allocate();
  for (itk::ImageRegionIterator<Volume> it(kept, region); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    index[2] = 2 * index[2];
    it.Set(truth->GetPixel(index));
  }
  auto filter = GreySlices::New();
  filter->SetInput(kept);
  filter->Update();
  double uosError = 0;
  double linearError = 0;
  for (itk::IndexValueType z = 1; z < 60; z += 2)
  {
    auto slice = region;
    slice.SetIndex(2, z);
    slice.SetSize(2, 1);
    for (itk::ImageRegionConstIterator<Volume> it(filter->GetOutput(), slice); !it.IsAtEnd(); ++it)
    {
      auto         index = it.GetIndex();
      const double expected = truth->GetPixel(index);
      index[2] = z - 1;
      const double below = truth->GetPixel(index);
      index[2] = z + 1;
      const double linear = 0.5 * (below + truth->GetPixel(index));
      uosError += (it.Get() - expected) * (it.Get() - expected);
      linearError += (linear - expected) * (linear - expected);
    }
  }
  const double gain = 10 * std::log10(linearError / uosError);
  std::cout << "UoS over linear on the 30 left-out T1 slices: " << gain << " dB" << std::endl;
  EXPECT_GT(gain, 1.0);
}

TEST(UnionOfSpheresSliceInterpolation, ThinBrightShellIsRebuiltBetterThanByTracking)
{
  // A CT-like phantom: a thin bright shell (1000 over soft tissue 40, 2 px thick) round an ellipse
  // that shifts 2 px and grows 1.5 px per slice. Every other slice is kept and the rest rebuilt:
  // the field must rebuild the bone closer to the truth than linear interpolation and pixel
  // tracking, and with no more speckle than tracking.
  const auto shell = [](double x, double y, double z) {
    const double semiX = 24.0 + 1.5 * z;
    const double semiY = 16.0 + 1.5 * z;
    const double radial = std::hypot((x - 40.0 - 2.0 * z) / semiX, (y - 48.0) / semiY);
    const double depth = (1.0 - radial) * std::min(semiX, semiY); // about the distance to the rim
    return depth >= 0.0 && depth < 2.0 ? 1000.0f : (depth >= 0.0 ? 40.0f : 0.0f);
  };
  constexpr unsigned int slices = 9;
  auto                   truth = Volume::New();
  truth->SetRegions(Volume::SizeType{ { 96, 96, slices } });
  truth->Allocate();
  auto kept = Volume::New();
  kept->SetRegions(Volume::SizeType{ { 96, 96, (slices + 1) / 2 } });
  const double keptSpacing[3] = { 1.0, 1.0, 2.0 };
  kept->SetSpacing(keptSpacing);
  kept->Allocate();
  for (itk::ImageRegionIterator<Volume> it(truth, truth->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    it.Set(shell(index[0], index[1], index[2]));
    if (index[2] % 2 == 0)
    {
      kept->SetPixel({ { index[0], index[1], index[2] / 2 } }, it.Get());
    }
  }
  // Squared error over the rebuilt slices, and pixels far off (> 400) whose eight neighbours are
  // all close (< 150): speckle.
  const auto score = [&](itk::UnionOfSpheresRenderMode mode, double & squaredError, unsigned int & isolated) {
    auto filter = GreySlices::New();
    filter->SetInput(kept);
    filter->SetRenderMode(mode);
    filter->Update();
    const Volume * output = filter->GetOutput();
    squaredError = 0;
    isolated = 0;
    for (itk::IndexValueType z = 1; z < static_cast<itk::IndexValueType>(slices); z += 2)
    {
      const auto errorAt = [&](itk::IndexValueType x, itk::IndexValueType y) {
        return std::abs(output->GetPixel({ { x, y, z } }) - truth->GetPixel({ { x, y, z } }));
      };
      for (itk::IndexValueType y = 1; y < 95; ++y)
      {
        for (itk::IndexValueType x = 1; x < 95; ++x)
        {
          const double error = errorAt(x, y);
          squaredError += error * error;
          bool neighboursRight = true;
          for (itk::IndexValueType dy = -1; dy <= 1; ++dy)
          {
            for (itk::IndexValueType dx = -1; dx <= 1; ++dx)
            {
              neighboursRight = neighboursRight && ((dx == 0 && dy == 0) || errorAt(x + dx, y + dy) < 150.0);
            }
          }
          isolated += error > 400.0 && neighboursRight;
        }
      }
    }
  };
  double linearError = 0;
  for (itk::IndexValueType z = 1; z < static_cast<itk::IndexValueType>(slices); z += 2)
  {
    for (itk::IndexValueType y = 1; y < 95; ++y)
    {
      for (itk::IndexValueType x = 1; x < 95; ++x)
      {
        const double linear = 0.5 * (truth->GetPixel({ { x, y, z - 1 } }) + truth->GetPixel({ { x, y, z + 1 } })) -
                              truth->GetPixel({ { x, y, z } });
        linearError += linear * linear;
      }
    }
  }
  double       fieldError = 0;
  double       trackingError = 0;
  unsigned int fieldIsolated = 0;
  unsigned int trackingIsolated = 0;
  score(itk::UnionOfSpheresRenderMode::CorrespondenceField, fieldError, fieldIsolated);
  score(itk::UnionOfSpheresRenderMode::PixelTracking, trackingError, trackingIsolated);
  std::cout << "thin shell over linear: field " << 10 * std::log10(linearError / fieldError) << " dB, " << fieldIsolated
            << " isolated outliers; pixel tracking " << 10 * std::log10(linearError / trackingError) << " dB, "
            << trackingIsolated << " isolated outliers" << std::endl;
  EXPECT_GT(10 * std::log10(linearError / fieldError), 3.0);
  EXPECT_LT(fieldError, trackingError);
  EXPECT_LE(fieldIsolated, trackingIsolated);
}

TEST(UnionOfSpheresSliceInterpolation, OutputSliceSpacingRoundsToAWholeFactor)
{
  auto filter = GreySlices::New();
  filter->SetInput(MakeMovingDisc<Volume>(3, 200.0f, true));
  filter->SetOutputSliceSpacing(0.9);
  filter->UpdateOutputInformation();
  EXPECT_EQ(filter->GetSliceFactor(), 3u);
  EXPECT_EQ(filter->GetOutput()->GetLargestPossibleRegion().GetSize(2), 7u);
  filter->SetOutputSliceSpacing(2.5);
  filter->UpdateOutputInformation();
  EXPECT_EQ(filter->GetSliceFactor(), 1u);
}

TEST(UnionOfSpheresSliceInterpolation, OtherSliceAxis)
{
  // Slicing across x: the new slices lie between input columns.
  const auto input = MakeMovingDisc<Volume>(3, 200.0f, true);
  auto       filter = GreySlices::New();
  filter->SetInput(input);
  filter->SetSliceAxis(0);
  filter->Update();
  const Volume * output = filter->GetOutput();
  EXPECT_EQ(output->GetLargestPossibleRegion().GetSize(), (Volume::SizeType{ { 95, 40, 3 } }));
  EXPECT_DOUBLE_EQ(output->GetSpacing()[0], 0.4);
  EXPECT_EQ(output->GetPixel({ { 20, 7, 1 } }), input->GetPixel({ { 10, 7, 1 } }));
}

TEST(UnionOfSpheresSliceInterpolation, BadInputThrows)
{
  auto filter = GreySlices::New();
  filter->SetInput(MakeMovingDisc<Volume>(1, 200.0f, true));
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "the input has 1 slice(s) along axis 2");

  filter->SetInput(MakeMovingDisc<Volume>(3, 200.0f, true));
  filter->SetSliceAxis(3);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "SliceAxis is 3");
  filter->SetSliceAxis(2);
  filter->SetOutputSliceSpacing(-1.0);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "OutputSliceSpacing must be 0");
  filter->SetOutputSliceSpacing(std::numeric_limits<double>::quiet_NaN());
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "OutputSliceSpacing must be 0");

  filter->SetOutputSliceSpacing(0.0);
  auto withNaN = MakeMovingDisc<Volume>(3, 200.0f, true);
  withNaN->SetPixel({ { 3, 3, 1 } }, std::numeric_limits<float>::quiet_NaN());
  filter->SetInput(withNaN);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "is not finite (nan)");
  // Also where no union would meet the voxel: the fields from no motion.
  filter->SetUseSphereSamples(false);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(filter->Update()); },
                                                              "voxel [3, 3, 1] of the input is not finite (nan)");
}

namespace
{
using ColourVolume = itk::Image<itk::RGBPixel<unsigned char>, 3>;
using ColourSlices = itk::UnionOfSpheresColorSliceInterpolationImageFilter<ColourVolume>;
using ByteVolume = itk::Image<unsigned char, 3>;

/** A colour volume of the moving disc: red = v, green = v + 40, blue = v / 2 (grey: all v). */
ColourVolume::Pointer
MakeColourDisc(unsigned int slices, bool grey)
{
  const auto disc = MakeMovingDisc<ByteVolume>(slices, 200, true);
  auto       colour = ColourVolume::New();
  colour->CopyInformation(disc);
  colour->SetRegions(disc->GetLargestPossibleRegion());
  colour->Allocate();
  itk::ImageRegionConstIterator<ByteVolume> in(disc, disc->GetLargestPossibleRegion());
  for (itk::ImageRegionIterator<ColourVolume> it(colour, colour->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it, ++in)
  {
    const unsigned char          v = in.Get();
    itk::RGBPixel<unsigned char> pixel;
    pixel[0] = v;
    pixel[1] = grey ? v : static_cast<unsigned char>(v + 40);
    pixel[2] = grey ? v : static_cast<unsigned char>(v / 2);
    it.Set(pixel);
  }
  return colour;
}

/** Channel `channel` of a colour volume as bytes. */
ByteVolume::Pointer
ChannelOf(const ColourVolume * colour, unsigned int channel)
{
  auto bytes = ByteVolume::New();
  bytes->CopyInformation(colour);
  bytes->SetRegions(colour->GetLargestPossibleRegion());
  bytes->Allocate();
  itk::ImageRegionConstIterator<ColourVolume> in(colour, colour->GetLargestPossibleRegion());
  for (itk::ImageRegionIterator<ByteVolume> it(bytes, bytes->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it, ++in)
  {
    it.Set(in.Get()[channel]);
  }
  return bytes;
}
} // namespace

TEST(UnionOfSpheresSliceInterpolation, ColourVolumeChannelsMoveTogether)
{
  // A grey colour volume gives, in every channel, what the grey filter gives.
  auto grey = ColourSlices::New();
  grey->SetInput(MakeColourDisc(4, true));
  grey->GetModifiableSliceInterpolator()->SetNumberOfIntermediateSlices(2);
  grey->Update();
  auto scalar = itk::UnionOfSpheresSliceInterpolationImageFilter<ByteVolume>::New();
  scalar->SetInput(MakeMovingDisc<ByteVolume>(4, 200, true));
  scalar->SetNumberOfIntermediateSlices(2);
  scalar->Update();
  ASSERT_EQ(grey->GetOutput()->GetLargestPossibleRegion(), scalar->GetOutput()->GetLargestPossibleRegion());
  EXPECT_EQ(grey->GetOutput()->GetSpacing(), scalar->GetOutput()->GetSpacing());
  EXPECT_EQ(grey->GetOutput()->GetDirection(), scalar->GetOutput()->GetDirection());
  for (unsigned int c = 0; c < 3; ++c)
  {
    EXPECT_TRUE(SameVoxels<ByteVolume>(ChannelOf(grey->GetOutput(), c), scalar->GetOutput())) << "channel " << c;
  }

  // Coloured: the input slices come back bit for bit, and the new slices' channels hold the disc
  // in the same place, between its neighbours'.
  const auto input = MakeColourDisc(3, false);
  auto       colour = ColourSlices::New();
  colour->SetInput(input);
  colour->Update();
  const ColourVolume * output = colour->GetOutput();
  for (itk::ImageRegionConstIterator<ColourVolume> it(input, input->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    index[2] *= 2;
    ASSERT_EQ(output->GetPixel(index), it.Get());
  }
  for (const itk::IndexValueType z : { 1, 3 })
  {
    const auto red = AreaAndCentroid<ByteVolume>(ChannelOf(output, 0), z, 150, true);
    const auto green = AreaAndCentroid<ByteVolume>(ChannelOf(output, 1), z, 190, true);
    const auto blue = AreaAndCentroid<ByteVolume>(ChannelOf(output, 2), z, 75, true);
    std::cout << "slice " << z << ": centroid x red " << red[1] << ", green " << green[1] << ", blue " << blue[1]
              << std::endl;
    EXPECT_NEAR(red[1], 14.0 + 1.5 * static_cast<double>(z), 1.0);
    EXPECT_NEAR(green[1], red[1], 0.25);
    EXPECT_NEAR(blue[1], red[1], 0.25);
  }

  // Streamed, the same voxels.
  auto streamed = ColourSlices::New();
  streamed->SetInput(input);
  auto streamer = itk::StreamingImageFilter<ColourVolume, ColourVolume>::New();
  streamer->SetInput(streamed->GetOutput());
  streamer->SetNumberOfStreamDivisions(3);
  streamer->Update();
  for (unsigned int c = 0; c < 3; ++c)
  {
    EXPECT_TRUE(SameVoxels<ByteVolume>(ChannelOf(output, c), ChannelOf(streamer->GetOutput(), c))) << "channel " << c;
  }
}

TEST(UnionOfSpheresSliceInterpolation, ColourVolumeNeedsTheFieldMode)
{
  auto colour = ColourSlices::New();
  colour->SetInput(MakeColourDisc(3, false));
  colour->GetModifiableSliceInterpolator()->SetRenderMode(itk::UnionOfSpheresRenderMode::PixelTracking);
  try
  {
    colour->Update();
    FAIL() << "pixel tracking was accepted";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("RenderMode CorrespondenceField"), std::string::npos)
      << e.GetDescription();
  }
  // A grey filter that kept no fields has nothing to carry another volume along.
  auto grey = GreySlices::New();
  grey->SetInput(MakeMovingDisc<Volume>(3, 200.0f, true));
  grey->Update();
  try
  {
    grey->RenderAlongCorrespondenceFields(grey->GetInput());
    FAIL() << "rendered along fields that were not kept";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("KeepCorrespondenceFields"), std::string::npos)
      << e.GetDescription();
  }
  // Options set on the inner filter reach the output.
  colour->GetModifiableSliceInterpolator()->SetRenderMode(itk::UnionOfSpheresRenderMode::CorrespondenceField);
  colour->Update();
  colour->GetModifiableSliceInterpolator()->SetNumberOfIntermediateSlices(3);
  colour->Update();
  EXPECT_EQ(colour->GetOutput()->GetLargestPossibleRegion().GetSize(2), 9u);
}

TEST(UnionOfSpheresSliceInterpolation, BasicObjectMethodsPrintEveryOption)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(GreySlices::New().GetPointer(),
                                               "UnionOfSpheresSliceInterpolationImageFilter",
                                               "ImageToImageFilter",
                                               { "SliceAxis: ",
                                                 "NumberOfIntermediateSlices: ",
                                                 "ModelOptions: HeightScale",
                                                 "MatchingOptions: PositionWeight",
                                                 "FieldOptions: FitSigma",
                                                 "FieldSmoothingScale: ",
                                                 "FinestFieldSigma 2",
                                                 "TryStillStart 1",
                                                 "ModelShrinkFactor: ",
                                                 "MaximumModelSize: 48",
                                                 "UseSphereSamples: 1",
                                                 "KeepCorrespondenceFields: " });
  UnionOfSpheresTest::ExpectBasicObjectMethods(ColourSlices::New().GetPointer(),
                                               "UnionOfSpheresColorSliceInterpolationImageFilter",
                                               "ImageToImageFilter",
                                               { "SliceInterpolator:" });
}
