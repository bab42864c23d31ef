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
// Binary shapes to unions of circles and spheres, and rasterising them back.

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImageFileReader.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkUnionOfSpheresFidelity.h"
#include "itkUnionOfSpheresImageFrame.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>

namespace
{
template <unsigned int D>
using LabelImage = itk::Image<unsigned char, D>;

template <unsigned int D>
typename itk::UnionOfSpheres<double, D>::Pointer
BuildSpheres(const LabelImage<D> * image, unsigned char foreground)
{
  auto builder = itk::BinaryImageToUnionOfSpheresFilter<LabelImage<D>>::New();
  builder->SetInput(image);
  builder->SetForegroundValue(foreground);
  builder->Update();
  return builder->GetOutput();
}

/** A ball of `radius` (physical units) centred in a 3D image of the given spacing. */
LabelImage<3>::Pointer
MakeBall(double radius, const LabelImage<3>::SpacingType & spacing, unsigned int size[3])
{
  auto image = LabelImage<3>::New();
  image->SetRegions(LabelImage<3>::SizeType{ { size[0], size[1], size[2] } });
  image->SetSpacing(spacing);
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<LabelImage<3>> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    double r2 = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double x = (it.GetIndex()[d] - (size[d] - 1) / 2.0) * spacing[d];
      r2 += x * x;
    }
    it.Set(r2 <= radius * radius ? 1 : 0);
  }
  return image;
}
} // namespace

TEST(BinaryImageToUnionOfSpheres, DiscAreaIsReproduced)
{
  auto reader = itk::ImageFileReader<LabelImage<2>>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/ShapeCircle.png");
  reader->Update();
  const auto spheres = BuildSpheres<2>(reader->GetOutput(), 255);
  const auto fidelity = itk::MeasureBinaryFidelity(reader->GetOutput(), 255, spheres.GetPointer());
  EXPECT_NEAR(fidelity.AreaRatio, 1.0, 0.01);
  EXPECT_GE(fidelity.Coverage, 0.99);
  EXPECT_GT(spheres->GetNumberOfSpheres(), 10u);
}

TEST(BinaryImageToUnionOfSpheres, CShapeStaysInsideItsPixels)
{
  auto reader = itk::ImageFileReader<LabelImage<2>>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/ShapeC.png");
  reader->Update();
  const auto spheres = BuildSpheres<2>(reader->GetOutput(), 255);
  const auto fidelity = itk::MeasureBinaryFidelity(reader->GetOutput(), 255, spheres.GetPointer());
  EXPECT_NEAR(fidelity.AreaRatio, 1.0, 0.02);
  EXPECT_GE(fidelity.Coverage, 0.98);
  // Every centre lies in a foreground pixel.
  for (itk::SizeValueType s = 0; s < spheres->GetNumberOfSpheres(); ++s)
  {
    const auto index = reader->GetOutput()->TransformPhysicalPointToIndex(spheres->GetCenter(s));
    ASSERT_EQ(reader->GetOutput()->GetPixel(index), 255) << "sphere " << s;
  }
}

TEST(BinaryImageToUnionOfSpheres, BallVolumeWithAnisotropicSpacing)
{
  LabelImage<3>::SpacingType spacing;
  spacing[0] = 1.0;
  spacing[1] = 1.0;
  spacing[2] = 2.0;
  unsigned int size[3] = { 48, 48, 26 };
  const auto   ball = MakeBall(20.0, spacing, size);
  const auto   spheres = BuildSpheres<3>(ball, 1);
  const auto   fidelity = itk::MeasureBinaryFidelity(ball.GetPointer(), 1, spheres.GetPointer());
  // Volume of the rasterised union against the analytic ball (and the voxelised one).
  itk::SizeValueType voxels = 0;
  for (itk::ImageRegionConstIterator<LabelImage<3>> it(ball, ball->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    voxels += it.Get();
  }
  const double voxelVolume = spacing[0] * spacing[1] * spacing[2];
  const double unionVolume = fidelity.AreaRatio * voxels * voxelVolume;
  const double ballVolume = 4.0 / 3.0 * UnionOfSpheresTest::Pi * 20.0 * 20.0 * 20.0;
  EXPECT_NEAR(unionVolume / ballVolume, 1.0, 0.02);
  EXPECT_GE(fidelity.Coverage, 0.98);
}

TEST(BinaryImageToUnionOfSpheres, SinglePixelIsOneCircle)
{
  auto image = LabelImage<2>::New();
  image->SetRegions(LabelImage<2>::SizeType{ { 5, 5 } });
  image->Allocate();
  image->FillBuffer(0);
  image->SetPixel({ { 2, 3 } }, 1);
  const auto spheres = BuildSpheres<2>(image, 1);
  ASSERT_EQ(spheres->GetNumberOfSpheres(), 1u);
  EXPECT_NEAR(spheres->GetCenter(0)[0], 2.0, 1e-12);
  EXPECT_NEAR(spheres->GetCenter(0)[1], 3.0, 1e-12);
  EXPECT_NEAR(spheres->GetRadius(0), std::sqrt(0.5), 1e-12);
}

TEST(BinaryImageToUnionOfSpheres, NoForegroundGivesAnEmptyUnion)
{
  auto image = LabelImage<3>::New();
  image->SetRegions(LabelImage<3>::SizeType{ { 8, 8, 8 } });
  image->Allocate();
  image->FillBuffer(0);
  const auto spheres = BuildSpheres<3>(image, 1);
  EXPECT_EQ(spheres->GetNumberOfSpheres(), 0u);
}

TEST(BinaryImageToUnionOfSpheres, EmptyRegionThrows)
{
  auto image = LabelImage<2>::New();
  image->SetRegions(LabelImage<2>::SizeType{ { 0, 0 } });
  image->Allocate();
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(BuildSpheres<2>(image, 1)); },
                                                              "is too small");
}

TEST(BinaryImageToUnionOfSpheres, CoreRefusesMalformedMasks)
{
  itk::BinaryMaskArrays mask;
  mask.Size[0] = 4;
  mask.Size[1] = 3;
  mask.Foreground.assign(11, true);
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>([&] { itk::ComputeBinaryMaskSpheres(mask); },
                                                               "flag count");
  mask.Foreground.assign(12, true);
  mask.Spacing[1] = 0.0;
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>([&] { itk::ComputeBinaryMaskSpheres(mask); },
                                                               "spacing positive");
  mask.Spacing[1] = 1.0;
  mask.Dimension = 4;
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>([&] { itk::ComputeBinaryMaskSpheres(mask); },
                                                               "dimension must be 2 or 3");
  // One pixel twice as wide as high: its long sides get a middle sample, so it is two circles,
  // one over each half, in the pixel's own frame (its centre at the origin).
  mask.Dimension = 2;
  mask.Size[0] = 1;
  mask.Size[1] = 1;
  mask.Spacing[0] = 2.0;
  mask.Foreground.assign(1, true);
  const itk::BinaryMaskSpheres pixel = itk::ComputeBinaryMaskSpheres(mask);
  EXPECT_EQ(pixel.NumberOfBoundaryPoints, 6u);
  ASSERT_EQ(pixel.Delaunay.Spheres.GetNumberOfSpheres(), 2u);
  for (unsigned int s = 0; s < 2; ++s)
  {
    EXPECT_NEAR(std::abs(pixel.Delaunay.Spheres.Centers[2 * s]), 0.5, 1e-12);
    EXPECT_NEAR(pixel.Delaunay.Spheres.Centers[2 * s + 1], 0.0, 1e-12);
    EXPECT_NEAR(pixel.Delaunay.Spheres.Radii[s], std::sqrt(0.5), 1e-12);
  }
}

TEST(BinaryImageToUnionOfSpheres, AddSpheresChecksTheArrays)
{
  itk::SphereArrays arrays;
  arrays.Dimension = 2;
  arrays.Centers = { 1.0, 2.0, 3.0, 4.0 };
  arrays.Radii = { 0.5, 1.5 };
  auto spheres = itk::UnionOfSpheres<float, 2>::New();
  spheres->AddSpheres(arrays);
  spheres->AddSpheres(arrays);
  ASSERT_EQ(spheres->GetNumberOfSpheres(), 4u);
  EXPECT_EQ(spheres->GetCenter(3)[0], 3.0f);
  EXPECT_EQ(spheres->GetRadius(2), 0.5f);
  const itk::UnionOfSpheresImageFrame<3> frame(LabelImage<3>::New().GetPointer(), 0);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { frame.PlaceCenters(arrays); },
                                                              "in dimension 2, for a frame of dimension 3");
  auto solids = itk::UnionOfSpheres<double, 3>::New();
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { solids->AddSpheres(arrays); },
                                                              "in dimension 2, for a union of dimension 3");
  arrays.Radii.pop_back();
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { spheres->AddSpheres(arrays); },
                                                              "1 spheres with 4 coordinates");
}

TEST(UnionOfSpheresToImage, SameRasterForAnyThreadCount)
{
  LabelImage<3>::SpacingType spacing;
  spacing.Fill(1.0);
  unsigned int size[3] = { 30, 30, 30 };
  const auto   ball = MakeBall(12.0, spacing, size);
  const auto   spheres = BuildSpheres<3>(ball, 1);
  using Rasteriser = itk::UnionOfSpheresToImageFilter<itk::UnionOfSpheres<double, 3>, LabelImage<3>>;
  std::vector<LabelImage<3>::Pointer> rasters;
  for (const unsigned int threads : { 1u, 2u, 7u })
  {
    auto rasteriser = Rasteriser::New();
    rasteriser->SetInput(spheres);
    rasteriser->SetOutputParametersFromImage(ball);
    rasteriser->SetNumberOfWorkUnits(threads);
    rasteriser->Update();
    rasters.push_back(rasteriser->GetOutput());
  }
  const auto pixels = ball->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t k = 1; k < rasters.size(); ++k)
  {
    EXPECT_TRUE(std::equal(
      rasters[0]->GetBufferPointer(), rasters[0]->GetBufferPointer() + pixels, rasters[k]->GetBufferPointer()));
  }
}

TEST(BinaryImageToUnionOfSpheres, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::BinaryImageToUnionOfSpheresFilter<LabelImage<2>>::New().GetPointer(),
    "BinaryImageToUnionOfSpheresFilter",
    "ImageToMeshFilter",
    { "ForegroundValue", "NumberOfBoundaryPoints" });
}

TEST(UnionOfSpheresToImage, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresToImageFilter<itk::UnionOfSpheres<double, 2>, LabelImage<2>>::New().GetPointer(),
    "UnionOfSpheresToImageFilter",
    "ImageSource",
    { "Mode", "Size", "StartIndex", "Origin", "Spacing", "Direction", "InsideValue", "OutsideValue" });
}
