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
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMeshFileReader.h"
#include "itkMeshToUnionOfSpheresFilter.h"
#include "itkQuadEdgeMesh.h"
#include "itkQuadrilateralCell.h"
#include "itkRegularSphereMeshSource.h"
#include "itkTriangleCell.h"
#include "itkUnionOfSpheresToImageFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>

namespace
{
using MeshType = itk::Mesh<double, 3>;
using Spheres = itk::UnionOfSpheres<double, 3>;
using Image = itk::Image<unsigned char, 3>;
using Corner = std::array<double, 3>;

Corner
BoxCorner(const Corner & low, const Corner & high, unsigned int bits)
{
  return { { (bits & 1u) ? high[0] : low[0], (bits & 2u) ? high[1] : low[1], (bits & 4u) ? high[2] : low[2] } };
}

/** The twelve triangles of a box (corner bits: 0 = x high, 1 = y high, 2 = z high), facing out;
 * with `mixed`, every other one faces in. */
std::vector<std::array<unsigned int, 3>>
BoxTriangles(bool mixed)
{
  std::vector<std::array<unsigned int, 3>> triangles{ { 0, 2, 1 }, { 1, 3, 2 }, { 4, 5, 6 }, { 5, 6, 7 },
                                                      { 0, 1, 4 }, { 1, 4, 5 }, { 2, 6, 3 }, { 3, 6, 7 },
                                                      { 0, 4, 2 }, { 2, 4, 6 }, { 1, 3, 5 }, { 3, 5, 7 } };
  const Corner                             low{ { -1.0, -1.0, -1.0 } };
  const Corner                             high{ { 1.0, 1.0, 1.0 } };
  for (std::size_t i = 0; i < triangles.size(); ++i)
  {
    auto &       t = triangles[i];
    const Corner a = BoxCorner(low, high, t[0]);
    const Corner b = BoxCorner(low, high, t[1]);
    const Corner c = BoxCorner(low, high, t[2]);
    double       outward = 0.0; // (b - a) x (c - a) . (a + b + c), the centre at 0
    for (unsigned int d = 0; d < 3; ++d)
    {
      const unsigned int e = (d + 1) % 3;
      const unsigned int f = (d + 2) % 3;
      outward += ((b[e] - a[e]) * (c[f] - a[f]) - (b[f] - a[f]) * (c[e] - a[e])) * (a[d] + b[d] + c[d]);
    }
    if ((outward < 0.0) != (mixed && i % 2 == 1))
    {
      std::swap(t[1], t[2]);
    }
  }
  return triangles;
}

/** The box as an itk::Mesh, facing out; `triangles` of them (fewer leave it open). */
MeshType::Pointer
BoxMesh(const Corner & low, const Corner & high, unsigned int triangles = 12)
{
  const auto mesh = MeshType::New();
  for (unsigned int bits = 0; bits < 8; ++bits)
  {
    const Corner        c = BoxCorner(low, high, bits);
    MeshType::PointType p;
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
    mesh->SetPoint(bits, p);
  }
  itk::SizeValueType id = 0;
  for (const auto & t : BoxTriangles(false))
  {
    if (id == triangles)
    {
      break;
    }
    MeshType::CellAutoPointer cell;
    cell.TakeOwnership(new itk::TriangleCell<MeshType::CellType>);
    for (unsigned int k = 0; k < 3; ++k)
    {
      cell->SetPointId(k, t[k]);
    }
    mesh->SetCell(id++, cell);
  }
  return mesh;
}

/** An oblique, anisotropic grid over [-20, 20]^3 around `center`. */
Image::Pointer
Grid(const Corner & center)
{
  const auto         image = Image::New();
  Image::SpacingType spacing;
  Image::SizeType    size;
  Image::PointType   origin;
  const auto         direction = UnionOfSpheresTest::TurnedDirection<Image>(0.3);
  for (unsigned int d = 0; d < 3; ++d)
  {
    spacing[d] = 0.9 + 0.1 * d;
    size[d] = static_cast<itk::SizeValueType>(std::ceil(56.0 / spacing[d]));
  }
  image->SetSpacing(spacing);
  image->SetDirection(direction);
  image->SetRegions(size);
  // Put the grid's centre on `center`.
  Image::PointType middle;
  origin.Fill(0.0);
  image->SetOrigin(origin);
  itk::ContinuousIndex<double, 3> half;
  for (unsigned int d = 0; d < 3; ++d)
  {
    half[d] = 0.5 * (size[d] - 1);
  }
  image->TransformContinuousIndexToPhysicalPoint(half, middle);
  for (unsigned int d = 0; d < 3; ++d)
  {
    origin[d] = center[d] - middle[d];
  }
  image->SetOrigin(origin);
  image->Allocate(true);
  return image;
}

/** Dice of the rasterised union and the solid `inside`, on `grid`. */
double
DiceWithSolid(const Spheres * spheres, const Image * grid, const std::function<bool(const Image::PointType &)> & inside)
{
  const auto raster = itk::UnionOfSpheresToImageFilter<Spheres, Image>::New();
  raster->SetInput(spheres);
  raster->SetOutputParametersFromImage(grid);
  raster->Update();
  double both = 0;
  double inUnion = 0;
  double inSolid = 0;
  for (itk::ImageRegionConstIteratorWithIndex<Image> it(raster->GetOutput(), grid->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    Image::PointType p;
    grid->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const bool solid = inside(p);
    const bool covered = it.Get() != 0;
    both += solid && covered;
    inUnion += covered;
    inSolid += solid;
  }
  return 2.0 * both / (inUnion + inSolid);
}

Spheres::Pointer
SpheresOf(const MeshType * mesh, double spacing = 0.0)
{
  const auto filter = itk::MeshToUnionOfSpheresFilter<MeshType>::New();
  filter->SetInput(mesh);
  filter->SetSamplingSpacing(spacing);
  filter->Update();
  return filter->GetOutput();
}

std::string
WriteOff(const std::string & name, const Corner & low, const Corner & high, bool mixed)
{
  const std::string path = testing::TempDir() + name;
  std::ofstream     off(path);
  off << "OFF\n8 12 0\n";
  for (unsigned int bits = 0; bits < 8; ++bits)
  {
    const Corner c = BoxCorner(low, high, bits);
    off << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
  }
  for (const auto & t : BoxTriangles(mixed))
  {
    off << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  return path;
}
} // namespace

TEST(MeshToUnionOfSpheres, ASphereMeshFillsItsBall)
{
  const Corner center{ { 4.0, -3.0, 2.5 } };
  const double radius = 15.0;
  const auto   source = itk::RegularSphereMeshSource<MeshType>::New();
  source->SetResolution(4); // 2048 triangles, within 0.2% of the sphere
  MeshType::PointType c;
  c[0] = center[0];
  c[1] = center[1];
  c[2] = center[2];
  source->SetCenter(c);
  itk::RegularSphereMeshSource<MeshType>::VectorType scale;
  scale.Fill(radius);
  source->SetScale(scale);
  source->Update();

  const auto filter = itk::MeshToUnionOfSpheresFilter<MeshType>::New();
  filter->SetInput(source->GetOutput());
  filter->Update();
  const Spheres * spheres = filter->GetOutput();
  EXPECT_NEAR(filter->GetEffectiveSamplingSpacing(), 2.0 * std::sqrt(3.0) * radius / 100.0, 0.02);
  EXPECT_GT(filter->GetNumberOfSurfaceSamples(), 5000u);
  ASSERT_GT(spheres->GetNumberOfSpheres(), 0u);
  double largest = 0.0;
  for (itk::SizeValueType s = 0; s < spheres->GetNumberOfSpheres(); ++s)
  {
    largest = std::max(largest, spheres->GetRadius(s));
  }
  EXPECT_NEAR(largest, radius, 0.05 * radius); // the medial axis of a ball is its centre
  const double dice = DiceWithSolid(spheres, Grid(center), [&](const Image::PointType & p) {
    return std::hypot(p[0] - center[0], p[1] - center[1], p[2] - center[2]) < radius;
  });
  EXPECT_GE(dice, 0.97);
  std::cout << "sphere mesh: " << spheres->GetNumberOfSpheres() << " spheres, Dice " << dice << std::endl;
}

TEST(MeshToUnionOfSpheres, ABoxFromAnOffFileFillsTheBoxWhateverItsOrientation)
{
  const Corner low{ { -12.0, -7.0, -9.0 } };
  const Corner high{ { 12.0, 9.0, 10.0 } };
  const auto   reader = itk::MeshFileReader<MeshType>::New();
  reader->SetFileName(WriteOff("uos-box.off", low, high, true));
  reader->Update();
  ASSERT_EQ(reader->GetOutput()->GetNumberOfCells(), 12u);
  const auto spheres = SpheresOf(reader->GetOutput());
  const auto inBox = [&](const Image::PointType & p) {
    return p[0] > low[0] && p[0] < high[0] && p[1] > low[1] && p[1] < high[1] && p[2] > low[2] && p[2] < high[2];
  };
  const double dice = DiceWithSolid(spheres, Grid({ { 0.0, 1.0, 0.5 } }), inBox);
  EXPECT_GE(dice, 0.97);
  std::cout << "box mesh: " << spheres->GetNumberOfSpheres() << " spheres, Dice " << dice << std::endl;

  // No sphere reaches out of the box by more than half the sampling spacing (the default, a
  // hundredth of the diagonal), where it slips between the samples along an edge.
  const double slack = 0.5 * std::hypot(high[0] - low[0], high[1] - low[1], high[2] - low[2]) / 100.0;
  for (itk::SizeValueType s = 0; s < spheres->GetNumberOfSpheres(); ++s)
  {
    const auto & p = spheres->GetCenter(s);
    for (unsigned int d = 0; d < 3; ++d)
    {
      ASSERT_GE(p[d] - spheres->GetRadius(s), low[d] - slack);
      ASSERT_LE(p[d] + spheres->GetRadius(s), high[d] + slack);
    }
  }

  // The same box, facing out and built in memory, gives the same union.
  const auto again = SpheresOf(BoxMesh(low, high));
  ASSERT_EQ(again->GetNumberOfSpheres(), spheres->GetNumberOfSpheres());
  for (itk::SizeValueType s = 0; s < spheres->GetNumberOfSpheres(); ++s)
  {
    ASSERT_NEAR(again->GetRadius(s), spheres->GetRadius(s), 1e-9);
  }
}

TEST(MeshToUnionOfSpheres, AQuadEdgeMeshGivesTheSameUnion)
{
  const Corner low{ { 0.0, 0.0, 0.0 } };
  const Corner high{ { 10.0, 20.0, 5.0 } };
  using QuadEdgeMeshType = itk::QuadEdgeMesh<double, 3>;
  const auto reader = itk::MeshFileReader<QuadEdgeMeshType>::New();
  reader->SetFileName(WriteOff("uos-quadedge-box.off", low, high, false));
  const auto filter = itk::MeshToUnionOfSpheresFilter<QuadEdgeMeshType>::New();
  filter->SetInput(reader->GetOutput());
  filter->Update();
  const auto plain = SpheresOf(BoxMesh(low, high));
  EXPECT_EQ(filter->GetOutput()->GetNumberOfSpheres(), plain->GetNumberOfSpheres());
}

TEST(MeshToUnionOfSpheres, BadMeshesAreRefused)
{
  const Corner low{ { 0.0, 0.0, 0.0 } };
  const Corner high{ { 1.0, 1.0, 1.0 } };
  const auto   expectError = [](const MeshType * mesh, const std::string & words, double spacing = 0.0) {
    try
    {
      SpheresOf(mesh, spacing);
      ADD_FAILURE() << "no exception; expected one that says \"" << words << '"';
    }
    catch (const itk::ExceptionObject & error)
    {
      EXPECT_NE(std::string(error.GetDescription()).find(words), std::string::npos) << error.GetDescription();
    }
  };

  expectError(MeshType::New(), "at least four triangles");

  expectError(BoxMesh(low, high, 11), "not closed");

  const auto          nan = BoxMesh(low, high);
  MeshType::PointType p;
  p.Fill(std::numeric_limits<double>::quiet_NaN());
  nan->SetPoint(3, p);
  expectError(nan, "not finite");

  const auto                quad = BoxMesh(low, high);
  MeshType::CellAutoPointer cell;
  cell.TakeOwnership(new itk::QuadrilateralCell<MeshType::CellType>);
  for (unsigned int k = 0; k < 4; ++k)
  {
    cell->SetPointId(k, k);
  }
  quad->SetCell(12, cell);
  expectError(quad, "only triangles");

  expectError(BoxMesh(low, high), "more than", 1e-5);
  expectError(BoxMesh(low, high), "SamplingSpacing", -1.0);
}

TEST(MeshToUnionOfSpheres, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(itk::MeshToUnionOfSpheresFilter<MeshType>::New().GetPointer(),
                                               "MeshToUnionOfSpheresFilter",
                                               "MeshSource",
                                               { "SamplingSpacing", "MaximumNumberOfSamples" });
}
