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
#include "itkBinaryThresholdImageFilter.h"
#include "itkUnionOfSpheresBinaryObjectUnion.h"
#include "itkUnionOfSpheresShapeInterpolationImageFilter.h"
#include "itkUnionOfSpheresToImageFilter.h"
#include "uosCommon.h"
#include "uosSpheres.h"

#include <iomanip>
#include <iostream>
#include <sstream>

namespace uos
{
namespace
{
using ByteVolume = itk::Image<unsigned char, 3>;

/** The inside of a closed mesh as 1 on `grid`'s grid, through its union of spheres. */
ByteVolume::Pointer
RasteriseMesh(const TriangleMesh * mesh, const itk::ImageBase<3> * grid, const Arguments & args, Json & json,
              const std::string & key)
{
  Json       figures;
  const auto spheres = BuildMeshSpheres(mesh, args.GetNumber("mesh-spacing", 0.0), figures);
  json.AddRaw(key + "_mesh", figures.Str());
  const auto raster = itk::UnionOfSpheresToImageFilter<MeshSpheres, ByteVolume>::New();
  raster->SetInput(spheres);
  raster->SetOutputParametersFromImage(grid);
  raster->Update();
  return raster->GetOutput();
}

/** A grid over both meshes' bounds and two voxels more, --spacing apart (default the largest
 * extent / 128), refused if the shapes on it would not fit in --max-memory. */
ByteVolume::Pointer
GridAround(const TriangleMesh * a, const TriangleMesh * b, const Arguments & args)
{
  double                spacing = args.GetNumber("spacing", 0.0);
  ByteVolume::PointType low;
  ByteVolume::PointType high;
  double                extent = 0.0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    low[d] = std::min(a->GetBoundingBox()->GetMinimum()[d], b->GetBoundingBox()->GetMinimum()[d]);
    high[d] = std::max(a->GetBoundingBox()->GetMaximum()[d], b->GetBoundingBox()->GetMaximum()[d]);
    extent = std::max(extent, high[d] - low[d]);
  }
  if (spacing == 0.0)
  {
    spacing = extent / 128.0;
  }
  if (!(spacing > 0.0 && std::isfinite(spacing)))
  {
    throw std::invalid_argument("--spacing must be positive (and the meshes not empty)");
  }
  double voxels = 1.0;
  for (unsigned int d = 0; d < 3; ++d)
  {
    voxels *= std::ceil((high[d] - low[d]) / spacing) + 5.0;
  }
  // Measured with the bundled box and sphere at the default spacing: about 60 bytes per voxel (two
  // rasterised shapes, their signed distances, the frames).
  std::ostringstream what;
  what << "the grid of " << std::setprecision(3) << voxels << " voxels at --spacing " << spacing;
  CheckMemory(args, 64.0 * voxels, what.str());
  const auto           grid = ByteVolume::New();
  ByteVolume::SizeType size;
  for (unsigned int d = 0; d < 3; ++d)
  {
    size[d] = static_cast<itk::SizeValueType>(std::ceil((high[d] - low[d]) / spacing)) + 5;
    low[d] -= 2.0 * spacing;
  }
  grid->SetRegions(size);
  grid->SetSpacing(spacing);
  grid->SetOrigin(low);
  return grid;
}

/** The two shapes: images as read, meshes rasterised on the other input's grid, or both meshes on
 * a grid around them (--spacing). */
template <typename TImage>
std::pair<typename TImage::Pointer, typename TImage::Pointer>
ReadShapes(const Arguments & args, Json & json)
{
  const std::string & a = args.Positionals()[0];
  const std::string & b = args.Positionals()[1];
  if constexpr (std::is_same_v<TImage, ByteVolume>)
  {
    const bool meshA = IsMeshFile(a);
    const bool meshB = IsMeshFile(b);
    if (meshA && meshB)
    {
      const auto mesh1 = ReadMesh(a);
      const auto mesh2 = ReadMesh(b);
      const auto grid = GridAround(mesh1, mesh2, args);
      return { RasteriseMesh(mesh1, grid, args, json, "a"), RasteriseMesh(mesh2, grid, args, json, "b") };
    }
    if (meshA || meshB)
    {
      const auto image = ReadImage<TImage>(meshA ? b : a, args);
      const auto shape = RasteriseMesh(ReadMesh(meshA ? a : b), image, args, json, meshA ? "a" : "b");
      return meshA ? std::make_pair(shape, image) : std::make_pair(image, shape);
    }
  }
  return { ReadImage<TImage>(a, args), ReadImage<TImage>(b, args) };
}

template <typename TPixel, unsigned int VDimension>
void
ShapeFrames(const Arguments & args, Json & json)
{
  using Image = itk::Image<TPixel, VDimension>;
  using Filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image>;
  const auto        frames = static_cast<unsigned int>(args.GetWholeNumber("frames", 0, 2, MaximumFrames));
  const std::string pattern = args.Positionals()[2];
  FrameFileName(pattern, 0);

  const auto filter = Filter::New();
  const auto [a, b] = ReadShapes<Image>(args, json);
  filter->SetInput1(a);
  filter->SetInput2(b);
  // Labels in the range of the images' pixel type, checked before the cast.
  const double lowest = static_cast<double>(itk::NumericTraits<TPixel>::NonpositiveMin());
  const double highest = static_cast<double>(itk::NumericTraits<TPixel>::max());
  filter->SetBackgroundValue(static_cast<TPixel>(args.GetWholeNumber("background", 0, lowest, highest)));
  if (args.Has("label"))
  {
    filter->SetAllLabels(false);
    filter->SetLabel(static_cast<TPixel>(args.GetWholeNumber("label", 1, lowest, highest)));
  }
  filter->SetAlignByMoments(!args.Has("no-align"));
  filter->SetRefineAlignment(!args.Has("no-refine"));
  filter->SetLinearVolume(!args.Has("no-linear-volume"));
  filter->SetTargetNumberOfSpheres(static_cast<itk::SizeValueType>(args.GetWholeNumber("target", 1000, 0, 1e9)));
  filter->SetUseSphereResidual(args.Has("sphere-residual"));
  filter->SetCorrespondenceSigma(args.GetNumber("sigma", 0.0));
  WatchProgress(filter, "shapes");

  // With --spheres each frame is written as its shape's union of spheres, simplified to --target.
  const auto writeSpheres = [&](const Image * frame, const std::string & fileName) {
    using Spheres = itk::UnionOfSpheres<double, VDimension>;
    const auto shape = itk::BinaryThresholdImageFilter<Image, Image>::New();
    shape->SetInput(frame);
    shape->SetLowerThreshold(filter->GetBackgroundValue());
    shape->SetUpperThreshold(filter->GetBackgroundValue());
    shape->SetInsideValue(0);
    shape->SetOutsideValue(1);
    shape->Update();
    // A frame with fewer spheres than --target is written as it is (the simplifier refuses to grow).
    const auto spheres =
      itk::BinaryObjectUnion<Image, Spheres>(shape->GetOutput(), 1, filter->GetTargetNumberOfSpheres());
    WriteSpheres(spheres.GetPointer(), fileName);
  };
  Stopwatch    total;
  const double renderSeconds = args.Has("spheres") ? WriteFrames(filter.GetPointer(), args, frames, writeSpheres)
                                                   : WriteFrames(filter.GetPointer(), args, frames);
  json.Add("frames", frames);
  json.Add("dimension", VDimension);
  json.Add("scale", filter->GetMatching().Alignment.Scale);
  if (filter->GetUseSphereResidual())
  {
    json.Add("spheres_a", static_cast<double>(filter->GetSpheresA()->GetNumberOfSpheres()));
    json.Add("spheres_b", static_cast<double>(filter->GetSpheresB()->GetNumberOfSpheres()));
    json.Add("sigma", filter->GetEffectiveCorrespondenceSigma());
  }
  json.Add("model_builds", static_cast<double>(filter->GetNumberOfModelBuilds()));
  json.Add("build_seconds", filter->GetBuildSeconds());
  json.Add("render_seconds", renderSeconds);
  json.Add("total_seconds", total.Seconds());
}

} // namespace


/** What `uos shapes --help` prints. */
const char * const shapesUsage =
  "usage: uos shapes A B OUT_PATTERN --frames N [--label V] [--background B] [--no-align]\n"
  "                 [--no-refine] [--no-linear-volume] [--spacing S] [--sphere-residual [--sigma S]]\n"
  "                 [--target N] [--spheres]\n"
  "                 [--montage FILE.png] [--json]\n"
  "In-between shapes of two binary or label images (2D or 3D, any grids) or closed triangle\n"
  "meshes (OFF, OBJ, VTK polydata, ...), written as frames 0..N-1 (t = i / (N - 1)) to\n"
  "OUT_PATTERN, a printf pattern such as out/shape%02d.nii.gz, on A's grid. A mesh becomes\n"
  "its union of spheres, rasterised on the other input's grid (two meshes: on a grid around\n"
  "both, --spacing S apart, default the largest extent / 128). A is aligned onto B by\n"
  "moments; the pose, the stretch between the shapes' second moments and (with\n"
  "--sphere-residual) the moves of their matched unions of spheres carry each pixel to A and\n"
  "B, where the signed distances are blended. Built once for all frames.\n"
  "  --label V       only label V (default: every label that is not the background)\n"
  "  --background B  the background value (default 0)\n"
  "  --no-align      no alignment by moments: the shapes interpolate where they are\n"
  "  --no-refine     the moments' alignment as it is, without closest-point refinement on\n"
  "                  the labels' boundaries\n"
  "  --no-linear-volume  cut the blended distances at 0 (default: at the level that makes\n"
  "                  the volume go linearly from A's to B's)\n"
  "  --sphere-residual  add the matched spheres' moves beyond the stretch (off: on real\n"
  "                  shapes they were noise that thinned labels and skewed the C)\n"
  "  --target N      spheres per model for the matching and per --spheres frame (default\n"
  "                  1000, 0 = all)\n"
  "  --spheres       write each frame as the union of spheres of its shape (every label as\n"
  "                  one), VTK polydata as uos spheres writes (OUT_PATTERN such as\n"
  "                  out/shape%02d.vtk), instead of as an image\n"
  "  --sigma S       how far a matched pair's move spreads, mm (default 0 = automatic)\n"
  "  --montage FILE.png  all frames side by side (3D: their middle slices), 8 bits\n"
  "  --mesh-spacing S  how far apart a mesh's surface is sampled (default: its diagonal / 100)\n"
  "  --json  frames, alignment scale, each mesh's figures (as uos spheres), spheres and sigma "
  "(--sphere-residual), "
  "model_builds,\n"
  "          seconds\n";

int
Shapes(int argc, char ** argv)
{
  Arguments args(argc,
                 argv,
                 2,
                 { { "frames" },
                   { "label" },
                   { "background" },
                   { "no-align", true },
                   { "no-refine", true },
                   { "no-linear-volume", true },
                   { "spacing" },
                   { "mesh-spacing" },
                   { "sphere-residual", true },
                   { "target" },
                   { "sigma" },
                   { "montage" },
                   { "spheres", true } });
  if (args.Has("help"))
  {
    std::cout << shapesUsage;
    return 0;
  }
  args.Expect(3);
  // --spheres frames are unions in VTK polydata, whatever their extension.
  CheckFrameOutputs(args, !args.Has("spheres"));
  // A mesh is a 3D shape of 8 bits; an image says what it is.
  std::array<unsigned int, 2> dimensions{ { 3, 3 } };
  bool                        bytes = true;
  for (unsigned int i = 0; i < 2; ++i)
  {
    const std::string & input = args.Positionals()[i];
    if (!IsMeshFile(input))
    {
      dimensions[i] = ImageDimensionOf(input);
      const auto io = CheckImageFile(input);
      bytes = bytes && io->GetComponentType() == itk::IOComponentEnum::UCHAR;
    }
  }
  const unsigned int dimension = dimensions[0];
  if (dimensions[1] != dimension || (dimension != 2 && dimension != 3))
  {
    throw std::invalid_argument("uos shapes takes two 2D or two 3D shapes (a mesh is 3D); these are " +
                                std::to_string(dimensions[0]) + "D and " + std::to_string(dimensions[1]) + "D");
  }
  Json json;
  json.Add("a_input", args.Positionals()[0]);
  json.Add("b_input", args.Positionals()[1]);
  if (dimension == 2)
  {
    bytes ? ShapeFrames<unsigned char, 2>(args, json) : ShapeFrames<unsigned short, 2>(args, json);
  }
  else
  {
    bytes ? ShapeFrames<unsigned char, 3>(args, json) : ShapeFrames<unsigned short, 3>(args, json);
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
