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

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresFidelity.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include "itkUnionOfSpheresVTKWriter.h"

#include <cmath>
#include <iostream>

namespace uos
{

template <typename TSpheres>
typename TSpheres::Pointer
SimplifyIfAsked(TSpheres * spheres, const Arguments & args, Json & json)
{
  if (!args.Has("sphericity") && !args.Has("target"))
  {
    return spheres;
  }
  if (args.Has("sphericity") && args.Has("target"))
  {
    throw std::invalid_argument("give --sphericity or --target, not both");
  }
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<TSpheres>::New();
  simplifier->SetInput(spheres);
  simplifier->SetSphericity(args.GetNumber("sphericity", 0.65));
  const double target = args.GetNumber("target", 0.0);
  if (args.Has("target") && (target < 1.0 || target != std::floor(target)))
  {
    throw std::invalid_argument("--target takes a whole number of spheres, at least 1");
  }
  simplifier->SetTargetNumberOfSpheres(static_cast<itk::SizeValueType>(target));
  WatchProgress(simplifier, "simplify");
  Stopwatch watch;
  simplifier->Update();
  json.Add("simplified_spheres", static_cast<double>(simplifier->GetOutput()->GetNumberOfSpheres()));
  json.Add("simplify_seconds", watch.Seconds());
  json.Add("sphericity", simplifier->GetEffectiveSphericity());
  typename TSpheres::Pointer simplified = simplifier->GetOutput();
  simplified->DisconnectPipeline();
  return simplified;
}

GreySpheres::Pointer
BuildGreySpheres(const GreyImage * image, const Arguments & args, Json & json)
{
  auto builder = GreyBuilder::New();
  builder->SetInput(image);
  builder->SetHeightScale(args.GetNumber("height-scale", 0.0));
  builder->SetHeightOffset(args.GetNumber("height-offset", -1.0));
  builder->SetInvertIntensity(args.Has("invert"));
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

namespace
{

template <unsigned int VDimension>
int
BinarySpheres(const Arguments & args, Json & json)
{
  using LabelImage = itk::Image<int, VDimension>;
  using Spheres = itk::UnionOfSpheres<double, VDimension>;
  auto image = ReadImage<LabelImage>(args.Positionals()[0]);
  int  foreground = 1;
  if (args.Has("label"))
  {
    foreground = static_cast<int>(args.GetNumber("label", 1));
  }
  else
  {
    // Without --label every non-zero pixel is the object.
    for (itk::ImageRegionIterator<LabelImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      it.Set(it.Get() != 0);
    }
  }
  auto builder = itk::BinaryImageToUnionOfSpheresFilter<LabelImage, Spheres>::New();
  builder->SetInput(image);
  builder->SetForegroundValue(foreground);
  WatchProgress(builder, "spheres");
  Stopwatch watch;
  builder->Update();
  const double seconds = watch.Seconds();
  const auto   fidelity = itk::MeasureBinaryFidelity(image.GetPointer(), foreground, builder->GetOutput());

  json.Add("spheres", static_cast<double>(builder->GetOutput()->GetNumberOfSpheres()));
  json.Add("points", static_cast<double>(builder->GetNumberOfBoundaryPoints()));
  json.Add("seconds", seconds);
  json.Add("coverage", fidelity.Coverage);
  json.Add("area_ratio", fidelity.AreaRatio);
  const auto spheres = SimplifyIfAsked(builder->GetOutput(), args, json);

  auto writer = itk::UnionOfSpheresVTKWriter<Spheres>::New();
  writer->SetInput(spheres);
  writer->SetFileName(args.Positionals()[1]);
  writer->Write();
  return 0;
}

} // namespace

int
Spheres(int argc, char ** argv)
{
  const Arguments args(argc, argv, 2, { "binary", "invert", "json", "help" });
  if (args.Has("help"))
  {
    std::cout << "usage: uos spheres INPUT OUTPUT.vtk [--binary] [--label V] [--height-scale S]\n"
                 "                   [--height-offset O] [--invert] [--sphericity S | --target N] [--json]\n"
                 "Builds the union of spheres of an image and writes it as VTK polydata (a 'radius'\n"
                 "point array; in ParaView, Glyph with a sphere scaled by radius shows it).\n"
                 "  grey (default): a 2D image as a height field; --height-scale is the height of the\n"
                 "      whole intensity range in physical units (default 32 pixel spacings),\n"
                 "      --height-offset the height of the darkest pixel (default 1 spacing),\n"
                 "      --invert makes dark features peaks.\n"
                 "  --binary: the object of a 2D or 3D binary image (non-zero pixels, or those equal\n"
                 "      to --label V) as a union of circles or spheres.\n"
                 "  --sphericity S: simplify by clustering at sphericity S in (0, 1] (0.65 is usual);\n"
                 "  --target N: simplify to about N spheres (the sphericity is searched).\n"
                 "  --json: one JSON object on stdout: spheres, points, seconds (building only),\n"
                 "      coverage, and height_rmse (grey, intensity units) or area_ratio (binary);\n"
                 "      with simplification also simplified_spheres, simplify_seconds, sphericity.\n";
    return 0;
  }
  args.Expect(2, { "binary", "label", "height-scale", "height-offset", "invert", "sphericity", "target", "json" });
  Json json;
  json.Add("input", args.Positionals()[0]);
  const unsigned int dimension = ImageDimensionOf(args.Positionals()[0]);
  if (args.Has("binary") || args.Has("label"))
  {
    if (dimension == 2)
    {
      BinarySpheres<2>(args, json);
    }
    else if (dimension == 3)
    {
      BinarySpheres<3>(args, json);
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
    auto image = ReadImage<GreyImage>(args.Positionals()[0]);
    auto spheres = BuildGreySpheres(image, args, json);
    auto writer = itk::UnionOfSpheresVTKWriter<GreySpheres>::New();
    writer->SetInput(spheres);
    writer->SetFileName(args.Positionals()[1]);
    writer->Write();
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
