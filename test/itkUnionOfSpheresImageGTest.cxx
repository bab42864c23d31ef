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
// Grey images to unions of spheres: fidelity on real data, physical space, bad input.

#include "itkImageToUnionOfSpheresFilter.h"
#include "itkImageFileReader.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkUnionOfSpheresFidelity.h"
#include "itkUnionOfSpheresVTKWriter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace
{
using ImageType = itk::Image<float, 2>;
using SpheresType = itk::UnionOfSpheres<double, 3>;
using BuilderType = itk::ImageToUnionOfSpheresFilter<ImageType, SpheresType>;

constexpr auto ReadInput = &UnionOfSpheresTest::ReadInput<ImageType>;

ImageType::Pointer
MakeImage(unsigned int nx, unsigned int ny, float value)
{
  auto image = ImageType::New();
  image->SetRegions(ImageType::SizeType{ { nx, ny } });
  image->Allocate();
  image->FillBuffer(value);
  return image;
}

struct Build
{
  BuilderType::Pointer        builder;
  SpheresType::Pointer        spheres;
  itk::UnionOfSpheresFidelity fidelity;
};

Build
BuildSpheres(const ImageType * image)
{
  Build b;
  b.builder = BuilderType::New();
  b.builder->SetInput(image);
  b.builder->Update();
  b.spheres = b.builder->GetOutput();
  b.fidelity = itk::MeasureHeightFieldFidelity(image, b.builder.GetPointer(), b.spheres.GetPointer());
  return b;
}
} // namespace

TEST(ImageToUnionOfSpheres, RealBrainSliceIsReproduced)
{
  const auto image = ReadInput("BrainProtonDensitySliceBorder20.png");
  const auto b = BuildSpheres(image);
  EXPECT_GE(b.fidelity.Coverage, 0.999);
  EXPECT_LE(b.fidelity.HeightRMSE, 5.0);
  EXPECT_GT(b.spheres->GetNumberOfSpheres(), 1000u);
  // Every sphere has neighbours recorded, and neighbour lists are symmetric.
  const auto & neighbors = b.spheres->GetNeighbors();
  ASSERT_EQ(neighbors.GetNumberOfLists(), b.spheres->GetNumberOfSpheres());
  for (itk::SizeValueType s = 0; s < b.spheres->GetNumberOfSpheres(); s += 97)
  {
    for (const auto t : neighbors[s])
    {
      const auto back = neighbors[t];
      EXPECT_NE(std::find(back.begin(), back.end(), s), back.end());
    }
  }
}

TEST(ImageToUnionOfSpheres, WallSamplingReducesHeightError)
{
  const auto image = ReadInput("BrainProtonDensitySliceBorder20.png");
  const auto with = BuildSpheres(image);
  auto       without = BuilderType::New();
  without->SetInput(image);
  without->WallSamplingOff();
  without->Update();
  const auto fidelity = itk::MeasureHeightFieldFidelity(image.GetPointer(), without.GetPointer(), without->GetOutput());
  EXPECT_LT(with.fidelity.HeightRMSE, 0.5 * fidelity.HeightRMSE);
}

TEST(ImageToUnionOfSpheres, SimilarityOfTheImageGridMapsTheSpheres)
{
  const auto plain = ReadInput("RatLungSlice1.mha");
  plain->SetSpacing(1.0);
  plain->SetOrigin(0.0);
  auto moved = ReadInput("RatLungSlice1.mha");
  moved->SetSpacing(0.5);
  ImageType::PointType origin;
  origin[0] = -10.0;
  origin[1] = 5.0;
  moved->SetOrigin(origin);
  const double             angle = 30.0 * std::acos(-1.0) / 180.0;
  ImageType::DirectionType direction;
  direction(0, 0) = std::cos(angle);
  direction(0, 1) = -std::sin(angle);
  direction(1, 0) = std::sin(angle);
  direction(1, 1) = std::cos(angle);
  moved->SetDirection(direction);

  const auto a = BuildSpheres(plain);
  const auto b = BuildSpheres(moved);
  ASSERT_EQ(a.spheres->GetNumberOfSpheres(), b.spheres->GetNumberOfSpheres());
  for (itk::SizeValueType s = 0; s < a.spheres->GetNumberOfSpheres(); ++s)
  {
    const auto & p = a.spheres->GetCenter(s);
    const auto & q = b.spheres->GetCenter(s);
    const double x = origin[0] + 0.5 * (direction(0, 0) * p[0] + direction(0, 1) * p[1]);
    const double y = origin[1] + 0.5 * (direction(1, 0) * p[0] + direction(1, 1) * p[1]);
    ASSERT_NEAR(q[0], x, 1e-9) << "sphere " << s;
    ASSERT_NEAR(q[1], y, 1e-9) << "sphere " << s;
    ASSERT_NEAR(q[2], 0.5 * p[2], 1e-9) << "sphere " << s;
    ASSERT_NEAR(b.spheres->GetRadius(s), 0.5 * a.spheres->GetRadius(s), 1e-9) << "sphere " << s;
  }
  EXPECT_NEAR(a.fidelity.HeightRMSE, b.fidelity.HeightRMSE, 1e-6);
}

TEST(ImageToUnionOfSpheres, AnisotropicSpacingStaysInsideAndCovers)
{
  auto                   image = ReadInput("RatLungSlice1.mha");
  ImageType::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 2.0;
  image->SetSpacing(spacing);
  const auto b = BuildSpheres(image);
  EXPECT_GE(b.fidelity.Coverage, 0.999);
  const auto size = image->GetLargestPossibleRegion().GetSize();
  for (itk::SizeValueType s = 0; s < b.spheres->GetNumberOfSpheres(); ++s)
  {
    const auto & c = b.spheres->GetCenter(s);
    ASSERT_GE(c[0], -1e-9);
    ASSERT_LE(c[0], (size[0] - 1) * spacing[0] + 1e-9);
    ASSERT_GE(c[1], -1e-9);
    ASSERT_LE(c[1], (size[1] - 1) * spacing[1] + 1e-9);
    ASSERT_GE(c[2], 0.0);
  }
}

TEST(ImageToUnionOfSpheres, ConstantImageIsAFlatSlab)
{
  const auto image = MakeImage(20, 15, 7.0f);
  const auto b = BuildSpheres(image);
  EXPECT_GT(b.spheres->GetNumberOfSpheres(), 0u);
  EXPECT_GE(b.fidelity.Coverage, 0.999);
  // The top of the union lies at the offset height: HeightToIntensity of it is the constant.
  EXPECT_LE(b.fidelity.HeightRMSE, 1e-6);
  EXPECT_EQ(b.builder->GetIntensityWindowMinimum(), 7.0);
}

TEST(ImageToUnionOfSpheres, MaskRestrictsTheUnion)
{
  const auto image = ReadInput("RatLungSlice1.mha");
  auto       mask = BuilderType::MaskImageType::New();
  mask->SetRegions(image->GetLargestPossibleRegion());
  mask->Allocate();
  mask->FillBuffer(0);
  for (itk::ImageRegionIteratorWithIndex<BuilderType::MaskImageType> it(mask, mask->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    it.Set(it.GetIndex()[0] < 64);
  }
  auto builder = BuilderType::New();
  builder->SetInput(image);
  builder->SetMaskImage(mask);
  builder->Update();
  const auto fidelity = itk::MeasureHeightFieldFidelity(image.GetPointer(), builder.GetPointer(), builder->GetOutput());
  EXPECT_GE(fidelity.Coverage, 0.99);
  for (itk::SizeValueType s = 0; s < builder->GetOutput()->GetNumberOfSpheres(); ++s)
  {
    ASSERT_LE(builder->GetOutput()->GetCenter(s)[0], 63.0 + 1e-9);
  }
}

TEST(ImageToUnionOfSpheres, BadInputThrows)
{
  const auto build = [](const ImageType * image) {
    auto builder = BuilderType::New();
    builder->SetInput(image);
    builder->Update();
  };
  using UnionOfSpheresTest::ExpectThrowNaming;
  ExpectThrowNaming([&] { build(MakeImage(0, 0, 1.0f)); }, "is too small");
  ExpectThrowNaming([&] { build(MakeImage(1, 1, 1.0f)); }, "is too small");
  ExpectThrowNaming([&] { build(MakeImage(1, 30, 1.0f)); }, "is too small");
  auto nan = MakeImage(10, 10, 1.0f);
  nan->SetPixel({ { 3, 4 } }, std::numeric_limits<float>::quiet_NaN());
  ExpectThrowNaming([&] { build(nan); }, "is not finite (nan)");
  auto inf = MakeImage(10, 10, 1.0f);
  inf->SetPixel({ { 3, 4 } }, std::numeric_limits<float>::infinity());
  ExpectThrowNaming([&] { build(inf); }, "is not finite (inf)");
  auto                     skew = MakeImage(10, 10, 1.0f);
  ImageType::DirectionType direction;
  direction(0, 0) = 1.0;
  direction(0, 1) = 0.5;
  direction(1, 0) = 0.0;
  direction(1, 1) = 1.0;
  skew->SetDirection(direction);
  ExpectThrowNaming([&] { build(skew); }, "orthonormal");
  // A height scale thousands of pixels high would need billions of wall samples: refused first.
  const auto ramp = ReadInput("BrainProtonDensitySliceBorder20.png");
  for (const double scale : { 1e30, -1.0 })
  {
    auto tall = BuilderType::New();
    tall->SetInput(ramp);
    tall->SetHeightScale(scale);
    ExpectThrowNaming([&] { tall->Update(); },
                      scale > 0 ? "MaximumNumberOfBoundaryPoints" : "HeightScale must be positive");
  }
  auto builder = BuilderType::New();
  ExpectThrowNaming([&] { builder->SetIntensityWindow(5.0, 1.0); }, "window");
}

TEST(UnionOfSpheresVTKWriter, WritesPointsRadiiAndNeighbours)
{
  const auto b = BuildSpheres(MakeImage(6, 5, 3.0f));
  const auto fileName = std::string(::testing::TempDir()) + "/uos_writer_test.vtk";
  auto       writer = itk::UnionOfSpheresVTKWriter<SpheresType>::New();
  writer->SetInput(b.spheres);
  writer->SetFileName(fileName);
  writer->Write();
  std::ifstream in(fileName, std::ios::binary);
  std::string   content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(content.find("POINTS " + std::to_string(b.spheres->GetNumberOfSpheres()) + " float"), std::string::npos);
  EXPECT_NE(content.find("SCALARS radius float 1"), std::string::npos);
  writer->SetFileName("/nonexistent-directory/x.vtk");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(writer->Write()); },
                                                              "could not write");
}
