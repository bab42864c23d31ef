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
#include "uosSpheres.h"
#include "itkMeshFileReader.h"
#include "itkMeshIOFactory.h"
#include "itkMeshToUnionOfSpheresFilter.h"
#include "itksys/SystemTools.hxx"
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace uos
{

GreySpheres::Pointer
BuildGreySpheres(const GreyImage * image, const Arguments & args, Json & json, unsigned int workUnits)
{
  auto builder = GreyBuilder::New();
  builder->SetInput(image);
  builder->SetHeightScale(args.GetNumberAtLeast("height-scale", 0.0, 0.0));
  builder->SetHeightOffset(args.GetNumberAtLeast("height-offset", -1.0, 0.0));
  builder->SetInvertIntensity(args.Has("invert"));
  if (workUnits > 0)
  {
    builder->SetNumberOfWorkUnits(workUnits);
  }
  WatchProgress(builder, "spheres");
  Stopwatch watch;
  builder->Update();
  const double         seconds = watch.Seconds();
  GreySpheres::Pointer spheres = builder->GetOutput();
  spheres->DisconnectPipeline();

  const auto fidelity = itk::MeasureHeightFieldFidelity(image, builder.GetPointer(), spheres.GetPointer());
  json.Add("spheres", static_cast<double>(spheres->GetNumberOfSpheres()));
  json.Add("points", static_cast<double>(builder->GetNumberOfBoundaryPoints()));
  json.Add("seconds", seconds);
  json.Add("sampling_seconds", builder->GetSamplingSeconds());
  json.Add("triangulation_seconds", builder->GetTriangulationSeconds());
  json.Add("sphere_seconds", builder->GetSphereSeconds());
  json.Add("height_scale", builder->GetEffectiveHeightScale());
  json.Add("height_offset", builder->GetEffectiveHeightOffset());
  json.Add("height_rmse", fidelity.HeightRMSE);
  json.Add("coverage", fidelity.Coverage);
  return SimplifyIfAsked(spheres.GetPointer(), args, json);
}

bool
IsMeshFile(const std::string & fileName)
{
  // Before ITK's readers are asked: some abort the process on a damaged file.
  CheckImageFileIsWhole(fileName);
  return !itk::ImageIOFactory::CreateImageIO(fileName.c_str(), itk::IOFileModeEnum::ReadMode) &&
         itk::MeshIOFactory::CreateMeshIO(fileName.c_str(), itk::IOFileModeEnum::ReadMode);
}

namespace
{
/** What a mesh file's header claims: its points and cells, and the fewest bytes that hold them. */
struct MeshClaims
{
  std::uint64_t Points{ 0 };
  std::uint64_t Cells{ 0 };
  const char *  CellsAre{ "cells" };
  std::uint64_t LeastBytes{ 0 };
};

/** An OFF file's counts (ITK's OFFMeshIO): ASCII holds a point in at least "0 0 0\n" and a cell in
 * "0\n"; binary a point in 3 floats and a cell in one count. */
MeshClaims
OffClaims(std::istream & file)
{
  std::string first;
  std::getline(file, first);
  const bool    binary = first.find("BINARY") != std::string::npos;
  MeshClaims    claims;
  std::uint64_t cells = 0;
  if (binary)
  {
    std::uint32_t counts[2] = { 0, 0 };
    file.read(reinterpret_cast<char *>(counts), sizeof(counts));
    // OFF BINARY is big endian.
    for (auto & count : counts)
    {
      count = (count >> 24) | ((count >> 8) & 0xff00u) | ((count << 8) & 0xff0000u) | (count << 24);
    }
    claims.Points = counts[0];
    cells = counts[1];
    claims.LeastBytes = 12 * claims.Points + 4 * cells;
  }
  else
  {
    std::string line;
    while (std::getline(file, line) && line.find('#') != std::string::npos)
    {}
    std::istringstream counts(line);
    counts >> claims.Points >> cells;
    claims.LeastBytes = 6 * claims.Points + 2 * cells;
  }
  claims.Cells = cells;
  return claims;
}

/** A legacy VTK file's counts (ITK's VTKPolyDataMeshIO): POINTS n, and the index counts of
 * VERTICES, LINES, POLYGONS and TRIANGLE_STRIPS; ASCII holds a coordinate or an index in at least
 * two bytes, binary in four. */
MeshClaims
VtkClaims(std::istream & file)
{
  MeshClaims claims;
  claims.CellsAre = "cell indices";
  bool        binary = false;
  std::string line;
  while (std::getline(file, line))
  {
    std::istringstream words(line);
    std::string        keyword;
    words >> keyword;
    std::uint64_t count = 0;
    std::uint64_t indices = 0;
    if (keyword == "BINARY")
    {
      binary = true;
    }
    else if (keyword == "POINTS" && words >> count)
    {
      claims.Points += count;
      claims.LeastBytes += 3 * count * (binary ? 4 : 2);
    }
    else if ((keyword == "VERTICES" || keyword == "LINES" || keyword == "POLYGONS" || keyword == "TRIANGLE_STRIPS") &&
             words >> count >> indices)
    {
      claims.Cells += indices;
      claims.LeastBytes += indices * (binary ? 4 : 2);
    }
  }
  return claims;
}
} // namespace

void
CheckMeshFile(const std::string & fileName)
{
  std::ifstream file(fileName, std::ios::binary);
  if (!file)
  {
    throw std::runtime_error("cannot read " + fileName + ": no such file, or it is not readable");
  }
  std::string first;
  std::getline(file, first);
  file.seekg(0);
  MeshClaims claims;
  if (first.find("OFF") != std::string::npos)
  {
    claims = OffClaims(file);
  }
  else if (first.rfind("# vtk DataFile", 0) == 0)
  {
    claims = VtkClaims(file);
  }
  else
  {
    return; // OBJ and the rest count what they find instead of trusting a header
  }
  const std::uint64_t held = itksys::SystemTools::FileLength(fileName);
  // The sums above cannot overflow for counts that fit the readers' 32-bit fields.
  if (claims.Points > std::numeric_limits<std::uint32_t>::max() ||
      claims.Cells > std::numeric_limits<std::uint32_t>::max() || claims.LeastBytes > held)
  {
    throw std::runtime_error(fileName + " is damaged or cut short: its header claims " + std::to_string(claims.Points) +
                             " points and " + std::to_string(claims.Cells) + " " + claims.CellsAre +
                             ", which need at least " + std::to_string(claims.LeastBytes) + " bytes; the file holds " +
                             std::to_string(held));
  }
}

TriangleMesh::Pointer
ReadMesh(const std::string & fileName)
{
  CheckMeshFile(fileName);
  const auto reader = itk::MeshFileReader<TriangleMesh>::New();
  reader->SetFileName(fileName);
  reader->Update();
  return reader->GetOutput();
}

MeshSpheres::Pointer
BuildMeshSpheres(const TriangleMesh * mesh, double samplingSpacing, Json & json)
{
  const auto builder = itk::MeshToUnionOfSpheresFilter<TriangleMesh, MeshSpheres>::New();
  builder->SetInput(mesh);
  builder->SetSamplingSpacing(samplingSpacing);
  WatchProgress(builder, "mesh spheres");
  Stopwatch watch;
  builder->Update();
  json.Add("spheres", static_cast<double>(builder->GetOutput()->GetNumberOfSpheres()));
  json.Add("points", static_cast<double>(builder->GetNumberOfSurfaceSamples()));
  json.Add("sampling_spacing", builder->GetEffectiveSamplingSpacing());
  json.Add("seconds", watch.Seconds());
  MeshSpheres::Pointer spheres = builder->GetOutput();
  spheres->DisconnectPipeline();
  return spheres;
}

int
Spheres(int argc, char ** argv)
{
  const Arguments args(argc, argv, 2, Join(greyUnionOptions, { { "binary", true }, { "label" }, { "mesh-spacing" } }));
  if (args.Has("help"))
  {
    std::cout << "usage: uos spheres INPUT OUTPUT.vtk [--binary] [--label V] [--height-scale S]\n"
                 "                   [--height-offset O] [--invert] [--mesh-spacing S]\n"
                 "                   [--sphericity S | --target N] [--json]\n"
                 "Builds the union of spheres of an image or of a closed triangle mesh and writes it as VTK\n"
                 "polydata (a 'radius' point array; in ParaView, Glyph with a sphere scaled by radius shows\n"
                 "it).\n"
                 "  grey (default): a 2D image as a height field; --height-scale is the height of the\n"
                 "      whole intensity range in physical units (default 16 pixel spacings),\n"
                 "      --height-offset the height of the darkest pixel (default 1 spacing),\n"
                 "      --invert makes dark features peaks.\n"
                 "  --binary: the object of a 2D or 3D binary image (non-zero pixels, or those equal\n"
                 "      to --label V) as a union of circles or spheres.\n"
                 "  a mesh (OFF, OBJ, VTK polydata, ...): the solid inside it; its surface is sampled\n"
                 "      --mesh-spacing S apart (default: the bounding box's diagonal / 100).\n"
                 "  --sphericity S: simplify by clustering at sphericity S in (0, 1] (0.65 is usual);\n"
                 "  --target N: simplify to about N spheres (the sphericity is searched).\n"
                 "  --json: one JSON object on stdout: spheres, points, seconds (building only),\n"
                 "      coverage, and height_rmse (grey, intensity units) or area_ratio (binary), or\n"
                 "      sampling_spacing (mesh);\n"
                 "      with simplification also simplified_spheres, simplify_seconds, sphericity.\n";
    return 0;
  }
  args.Expect(2);
  CheckOutputs({ args.Positionals()[0] }, { args.Positionals()[1] });
  CheckFileOutput(args.Positionals()[1]);
  Json json;
  json.Add("input", args.Positionals()[0]);
  if (IsMeshFile(args.Positionals()[0]))
  {
    const auto spheres = BuildMeshSpheres(ReadMesh(args.Positionals()[0]), args.GetNumber("mesh-spacing", 0.0), json);
    WriteSpheres(SimplifyIfAsked(spheres.GetPointer(), args, json).GetPointer(), args.Positionals()[1]);
    json.Print(std::cout, args.Has("json"));
    return 0;
  }
  const unsigned int dimension = ImageDimensionOf(args.Positionals()[0]);
  if (args.Has("binary") || args.Has("label"))
  {
    if (dimension == 2)
    {
      WriteSpheres(BuildBinarySpheres<2>(args.Positionals()[0], args, json).GetPointer(), args.Positionals()[1]);
    }
    else if (dimension == 3)
    {
      WriteSpheres(BuildBinarySpheres<3>(args.Positionals()[0], args, json).GetPointer(), args.Positionals()[1]);
    }
    else
    {
      throw std::invalid_argument("binary images must be 2D or 3D, this one is " + std::to_string(dimension) + "D");
    }
  }
  else
  {
    if (dimension != 2)
    {
      throw std::invalid_argument("grey mode takes a 2D image, this one is " + std::to_string(dimension) +
                                  "D (use --binary for 3D shapes)");
    }
    auto image = ReadImage<GreyImage>(args.Positionals()[0], args);
    WriteSpheres(BuildGreySpheres(image, args, json).GetPointer(), args.Positionals()[1]);
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
