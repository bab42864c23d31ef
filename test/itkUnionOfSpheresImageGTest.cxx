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
#include "itkMultiThreaderBase.h"
#include "itkUnionOfSpheresDelaunay.h"
#include "itkUnionOfSpheresFidelity.h"
#include "itkUnionOfSpheresVTKWriter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <utility>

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

namespace
{
/** A lattice of nx x ny x nz points of spacing 1, each moved by up to `jitter` along each axis. */
std::vector<double>
LatticePoints(unsigned int nx, unsigned int ny, unsigned int nz, double jitter)
{
  std::mt19937                           random(7);
  std::uniform_real_distribution<double> move(-jitter, jitter);
  std::vector<double>                    points;
  for (unsigned int z = 0; z < nz; ++z)
  {
    for (unsigned int y = 0; y < ny; ++y)
    {
      for (unsigned int x = 0; x < nx; ++x)
      {
        points.insert(points.end(), { x + move(random), y + move(random), z + move(random) });
      }
    }
  }
  return points;
}

/** A sphere as integers (micrometres of a unit of length), so that sets of them compare exactly
 * while rounding-level differences between equal spheres vanish. */
using SphereKey = std::array<long long, 4>;

SphereKey
KeyOf(const itk::DelaunaySpheres & spheres, itk::SizeValueType s)
{
  const auto round = [](double v) { return std::llround(v * 1e6); };
  return { { round(spheres.Spheres.Centers[3 * s]),
             round(spheres.Spheres.Centers[3 * s + 1]),
             round(spheres.Spheres.Centers[3 * s + 2]),
             round(spheres.Spheres.Radii[s]) } };
}

/** The spheres and their neighbour pairs, independent of their order. */
std::pair<std::set<SphereKey>, std::set<std::pair<SphereKey, SphereKey>>>
UnorderedUnion(const itk::DelaunaySpheres & spheres)
{
  std::set<SphereKey>                       keys;
  std::set<std::pair<SphereKey, SphereKey>> pairs;
  for (itk::SizeValueType s = 0; s < spheres.Spheres.GetNumberOfSpheres(); ++s)
  {
    keys.insert(KeyOf(spheres, s));
    for (const auto t : spheres.Neighbors[s])
    {
      pairs.emplace(KeyOf(spheres, s), KeyOf(spheres, t));
    }
  }
  return { keys, pairs };
}

} // namespace

TEST(ComputeDelaunaySpheres, TilesGiveExactlyTheWholeTriangulation)
{
  // A jittered lattice (general position) and a plain one (co-spherical cubes of eight points,
  // whose cells merge across the tiles' seam). Every point of the box is within half a cube's
  // diagonal of a lattice node, so no kept sphere is larger than that plus the jitter.
  auto threader = itk::MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(2);
  for (const double jitter : { 0.3, 0.0 })
  {
    const auto points = LatticePoints(70, 60, 6, jitter);
    const auto inside = [](const double * c) {
      return c[0] > 1.0 && c[0] < 68.0 && c[1] > 1.0 && c[1] < 58.0 && c[2] > 1.0 && c[2] < 4.0;
    };
    itk::DelaunayTiling tiling;
    tiling.LargestRadius = (0.5 + jitter) * std::sqrt(3.0);
    tiling.Threader = threader;
    const auto whole = itk::ComputeDelaunaySpheres(3, points, inside);
    const auto tiled = itk::ComputeDelaunaySpheres(3, points, inside, {}, tiling);
    ASSERT_GT(whole.Spheres.GetNumberOfSpheres(), 1000u);
    // Tiles list their spheres tile by tile: another order shows that the points were tiled.
    EXPECT_NE(tiled.Spheres.Centers, whole.Spheres.Centers) << "jitter " << jitter;
    EXPECT_EQ(tiled.NumberOfKeptCells, whole.NumberOfKeptCells) << "jitter " << jitter;
    EXPECT_EQ(tiled.Spheres.GetNumberOfSpheres(), whole.Spheres.GetNumberOfSpheres()) << "jitter " << jitter;
    const auto a = UnorderedUnion(whole);
    const auto b = UnorderedUnion(tiled);
    EXPECT_TRUE(a.first == b.first) << "jitter " << jitter;
    EXPECT_TRUE(a.second == b.second) << "jitter " << jitter;

    // A bound that is too small is caught (spheres of the jittered lattice cross the seam by
    // more than it), and the points are triangulated whole instead.
    if (jitter > 0.0)
    {
      tiling.LargestRadius = 0.05;
      const auto fallback = itk::ComputeDelaunaySpheres(3, points, inside, {}, tiling);
      EXPECT_EQ(fallback.Spheres.Radii, whole.Spheres.Radii);
      EXPECT_EQ(fallback.Neighbors.Items, whole.Neighbors.Items);
    }
  }
}

TEST(ImageToUnionOfSpheres, SameUnionForAnyNumberOfThreads)
{
  const auto image = ReadInput("BrainProtonDensitySliceBorder20.png");
  const auto build = [&image](unsigned int workUnits) {
    auto builder = BuilderType::New();
    builder->SetInput(image);
    builder->SetNumberOfWorkUnits(workUnits);
    builder->Update();
    return SpheresType::Pointer(builder->GetOutput());
  };
  const auto one = build(1);
  const auto two = build(2);
  ASSERT_EQ(one->GetNumberOfSpheres(), two->GetNumberOfSpheres());
  for (itk::SizeValueType s = 0; s < one->GetNumberOfSpheres(); ++s)
  {
    ASSERT_EQ(one->GetCenter(s), two->GetCenter(s)) << "sphere " << s;
    ASSERT_EQ(one->GetRadius(s), two->GetRadius(s)) << "sphere " << s;
  }
  EXPECT_EQ(one->GetNeighbors().Items, two->GetNeighbors().Items);
  EXPECT_EQ(one->GetNeighbors().Offsets, two->GetNeighbors().Offsets);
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
  const auto direction = UnionOfSpheresTest::TurnedDirection<ImageType>(30.0 * UnionOfSpheresTest::Pi / 180.0);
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

TEST(ImageToUnionOfSpheres, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    BuilderType::New().GetPointer(),
    "ImageToUnionOfSpheresFilter",
    "ImageToMeshFilter",
    { "HeightScale", "HeightOffset", "IntensityWindow", "InvertIntensity", "BottomSampleStride" });
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    SpheresType::New().GetPointer(), "UnionOfSpheres", "PointSet", { "NumberOfSpheres", "NeighborLists" });
}

TEST(UnionOfSpheresVTKWriter, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(itk::UnionOfSpheresVTKWriter<SpheresType>::New().GetPointer(),
                                               "UnionOfSpheresVTKWriter",
                                               "ProcessObject",
                                               { "FileName", "WriteNeighbors" });
}
