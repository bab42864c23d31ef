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
#include "itkUnionOfSpheresShapeInterpolationImageFilter.h"
#include "uosCommon.h"

#include <iostream>

namespace uos
{
namespace
{

template <typename TPixel, unsigned int VDimension>
void
ShapeFrames(const Arguments & args, Json & json)
{
  using Image = itk::Image<TPixel, VDimension>;
  using Filter = itk::UnionOfSpheresShapeInterpolationImageFilter<Image>;
  const double framesNumber = args.GetNumber("frames", 0);
  const auto   frames = static_cast<unsigned int>(framesNumber);
  if (frames < 2 || framesNumber != frames)
  {
    throw std::invalid_argument("--frames takes a whole number, at least 2");
  }
  const std::string pattern = args.Positionals()[2];
  FrameFileName(pattern, 0);

  const auto filter = Filter::New();
  filter->SetInput1(ReadImage<Image>(args.Positionals()[0]));
  filter->SetInput2(ReadImage<Image>(args.Positionals()[1]));
  filter->SetBackgroundValue(static_cast<TPixel>(args.GetNumber("background", 0)));
  if (args.Has("label"))
  {
    filter->SetAllLabels(false);
    filter->SetLabel(static_cast<TPixel>(args.GetNumber("label", 1)));
  }
  filter->SetAlignByMoments(!args.Has("no-align"));
  const double target = args.GetNumber("target", 1000);
  if (target < 0 || target != std::floor(target))
  {
    throw std::invalid_argument("--target takes a whole number of spheres");
  }
  filter->SetTargetNumberOfSpheres(static_cast<itk::SizeValueType>(target));
  filter->SetUseSphereResidual(args.Has("sphere-residual"));
  filter->SetCorrespondenceSigma(args.GetNumber("sigma", 0.0));
  WatchProgress(filter, "shapes");

  Stopwatch    total;
  const double renderSeconds = WriteFrames(filter.GetPointer(), pattern, frames, args.Get("montage", ""));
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

int
Shapes(int argc, char ** argv)
{
  Arguments args(argc, argv, 2, { "no-align", "sphere-residual", "json", "help" });
  if (args.Has("help"))
  {
    std::cout << "usage: uos shapes A B OUT_PATTERN --frames N [--label V] [--background B] [--no-align]\n"
                 "                 [--sphere-residual [--target N] [--sigma S]] [--montage FILE.png] [--json]\n"
                 "In-between shapes of two binary or label images (2D or 3D, any grids), written as frames\n"
                 "0..N-1 (t = i / (N - 1)) to OUT_PATTERN, a printf pattern such as out/shape%02d.nii.gz, on\n"
                 "A's grid. A is aligned onto B by moments; the pose, the stretch between the shapes' second\n"
                 "moments and (with --sphere-residual) the moves of their matched unions of spheres carry each\n"
                 "pixel to A and B, where the signed distances are blended. Built once for all frames.\n"
                 "  --label V       only label V (default: every label that is not the background)\n"
                 "  --background B  the background value (default 0)\n"
                 "  --no-align      no alignment by moments: the shapes interpolate where they are\n"
                 "  --sphere-residual  add the matched spheres' moves beyond the stretch (off: on real\n"
                 "                  shapes they were noise that thinned labels and skewed the C)\n"
                 "  --target N      spheres per model for the matching (default 1000, 0 = all)\n"
                 "  --sigma S       how far a matched pair's move spreads, mm (default 0 = automatic)\n"
                 "  --montage FILE.png  all frames side by side (3D: their middle slices), 8 bits\n"
                 "  --json  frames, alignment scale, spheres and sigma (--sphere-residual), model_builds,\n"
                 "          seconds\n";
    return 0;
  }
  args.Expect(3,
              { "frames", "label", "background", "no-align", "sphere-residual", "target", "sigma", "montage", "json" });
  const unsigned int dimension = ImageDimensionOf(args.Positionals()[0]);
  if (ImageDimensionOf(args.Positionals()[1]) != dimension || (dimension != 2 && dimension != 3))
  {
    throw std::invalid_argument("uos shapes takes two 2D or two 3D images");
  }
  Json json;
  json.Add("a_input", args.Positionals()[0]);
  json.Add("b_input", args.Positionals()[1]);
  auto io = itk::ImageIOFactory::CreateImageIO(args.Positionals()[0].c_str(), itk::IOFileModeEnum::ReadMode);
  io->SetFileName(args.Positionals()[0]);
  io->ReadImageInformation();
  const bool bytes = io->GetComponentType() == itk::IOComponentEnum::UCHAR;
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
