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
#include "itkUnionOfSpheresColorMorphImageFilter.h"
#include "itkUnionOfSpheresMorphImageFilter.h"
#include "uosCommon.h"

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

namespace uos
{
namespace
{

/** The morph filter with the model, matching and rendering options of the command line. */
template <typename TFilter>
void
ConfigureMorph(const Arguments & args, TFilter * morph)
{
  itk::HeightFieldModelOptions model = morph->GetModelOptions();
  model.HeightScale = args.GetNumberAtLeast("height-scale", model.HeightScale, 0.0);
  model.HeightOffset = args.GetNumberAtLeast("height-offset", model.HeightOffset, 0.0);
  model.InvertIntensity = args.Has("invert");
  model.Sphericity = SphericityOption(args, model.Sphericity);
  model.TargetNumberOfSpheres = static_cast<itk::SizeValueType>(args.GetWholeNumber("target", 0, 0, 1e9));
  morph->SetModelOptions(model);
  // --large-motion: the filter's settings for objects that move farther than their size, unless the
  // command line sets the matching itself.
  const bool           largeMotion = args.Has("large-motion");
  itk::MatchingOptions defaults = morph->GetMatchingOptions();
  if (largeMotion)
  {
    defaults.PositionWeight = 1;
    defaults.RadiusWeight = 16;
    defaults.FeatureWeight = 0;
    defaults.HeightWeight = 16;
    defaults.CandidatesPerSphere = 0;
  }
  itk::MatchingOptions matching = ParseMatchingOptions(args, defaults);
  matching.ExtraSpheresGrow = !args.Has("fade");
  matching.CrossFadeLimit = args.GetNumber("cross-fade-limit", defaults.CrossFadeLimit);
  morph->SetMatchingOptions(matching);
  morph->SetRadiusInterpolation(args.Has("volume") ? itk::UnionOfSpheresRadiusInterpolation::Volume
                                                   : itk::UnionOfSpheresRadiusInterpolation::Linear);
  morph->SetUseFeatureRotations(!args.Has("no-rotations"));
  morph->SetResampleInput2(args.Has("resample"));
  morph->SetRenderMode(args.Has("pixel-tracking") || largeMotion ? itk::UnionOfSpheresRenderMode::PixelTracking
                                                                 : itk::UnionOfSpheresRenderMode::CorrespondenceField);
  if (largeMotion)
  {
    morph->ConsistencyFallbackOff();
    morph->SetOcclusionMargin(1.0);
  }
}

/** Refuses, in the command line's terms, two images the filter would refuse: on different grids. */
void
CheckSameGrid(const itk::ImageIOBase & a, const itk::ImageIOBase & b, const std::string & nameA,
              const std::string & nameB)
{
  const auto describe = [](const itk::ImageIOBase & io) {
    std::ostringstream text;
    text << io.GetDimensions(0) << " x " << io.GetDimensions(1) << " pixels, origin (" << io.GetOrigin(0) << ", "
         << io.GetOrigin(1) << "), spacing (" << io.GetSpacing(0) << ", " << io.GetSpacing(1) << ")";
    return text.str();
  };
  const double tolerance = 1e-6 * a.GetSpacing(0);
  bool         same = true;
  for (unsigned int d = 0; d < 2; ++d)
  {
    same = same && a.GetDimensions(d) == b.GetDimensions(d) && std::abs(a.GetOrigin(d) - b.GetOrigin(d)) <= tolerance &&
           std::abs(a.GetSpacing(d) - b.GetSpacing(d)) <= tolerance;
    for (unsigned int e = 0; e < 2; ++e)
    {
      same = same && std::abs(a.GetDirection(d)[e] - b.GetDirection(d)[e]) <= 1e-6;
    }
  }
  if (!same)
  {
    throw std::invalid_argument(nameA + " (" + describe(a) + ") and " + nameB + " (" + describe(b) +
                                ") lie on different grids (directions compared too): give --resample to "
                                "resample B onto A's grid");
  }
}

/** Writes the frames of `filter` (a morph, or the colour morph around `morph`) and their figures. */
template <typename TFilter, typename TMorph>
void
WriteMorphFrames(const Arguments & args, TFilter * filter, const TMorph * morph, Json & json)
{
  const auto        frames = static_cast<unsigned int>(args.GetWholeNumber("frames", 0, 2, MaximumFrames));
  const std::string pattern = args.Positionals()[2];
  FrameFileName(pattern, 0);
  WatchProgress(filter, "morph");
  Stopwatch    total;
  const double renderSeconds = WriteFrames(filter, args, frames);
  json.Add("frames", frames);
  json.Add("spheres_a", static_cast<double>(morph->GetSpheresA()->GetNumberOfSpheres()));
  json.Add("spheres_b", static_cast<double>(morph->GetSpheresB()->GetNumberOfSpheres()));
  json.Add("model_builds", static_cast<double>(morph->GetNumberOfModelBuilds()));
  json.Add("build_seconds", morph->GetBuildSeconds());
  json.Add("simplify_seconds", morph->GetSimplifySeconds());
  json.Add("match_seconds", morph->GetMatchSeconds());
  json.Add("render_seconds", renderSeconds);
  json.Add("total_seconds", total.Seconds());
}

template <typename TPixel>
void
MorphFrames(const Arguments & args, Json & json)
{
  using Image = itk::Image<TPixel, 2>;
  auto morph = itk::UnionOfSpheresMorphImageFilter<Image>::New();
  morph->SetInput1(ReadImage<Image>(args.Positionals()[0], args));
  morph->SetInput2(ReadImage<Image>(args.Positionals()[1], args));
  ConfigureMorph(args, morph.GetPointer());
  WriteMorphFrames(args, morph.GetPointer(), morph.GetPointer(), json);
}

/** Colour images: the motion from their luminance, every channel carried along it. */
void
MorphColourFrames(const Arguments & args, Json & json)
{
  using Image = itk::Image<itk::RGBPixel<unsigned char>, 2>;
  auto colour = itk::UnionOfSpheresColorMorphImageFilter<Image>::New();
  colour->SetInput1(ReadImage<Image>(args.Positionals()[0], args));
  colour->SetInput2(ReadImage<Image>(args.Positionals()[1], args));
  ConfigureMorph(args, colour->GetModifiableMorph());
  if (colour->GetMorph()->GetRenderMode() != itk::UnionOfSpheresRenderMode::CorrespondenceField)
  {
    throw std::invalid_argument("--pixel-tracking and --large-motion take grey images; colour images are morphed "
                                "along the motion of their luminance");
  }
  WriteMorphFrames(args, colour.GetPointer(), colour->GetMorph(), json);
  json.Add("colour", "rgb");
}

} // namespace


/** What `uos morph --help` prints. */
const char * const morphUsage =
  "usage: uos morph A B OUT_PATTERN --frames N [--montage FILE.png] [--json]\n"
  "                [--height-scale H] [--height-offset O] [--invert] [--sphericity S | --target N]\n"
  "                [--weights wp,ws,wf,wz] [--candidates K] [--fade] [--volume] [--no-rotations]\n"
  "                [--cross-fade-limit L] [--resample] [--pixel-tracking [--large-motion]]\n"
  "Morphs 2D image A into B through matched unions of spheres and writes frames 0..N-1\n"
  "(t = i / (N - 1)) to OUT_PATTERN, a printf pattern such as out/frame%02d.png, in the pixel\n"
  "type of A. The models, their matching and the motion they give (a global affine part and a\n"
  "smooth residual field refined by the images) are made once; each frame carries A and B\n"
  "part-way along the motion and blends them. 8-bit RGB images: the motion from their\n"
  "luminance, every channel carried along it.\n"
  "  --montage FILE.png  all frames side by side, scaled to 8 bits\n"
  "  --height-scale/--height-offset/--invert  the height field (defaults: 16 and 1 spacings)\n"
  "  --sphericity S (default 0.65) | --target N  simplification\n"
  "  --weights, --candidates  matching, as in uos match\n"
  "  --fade  extra spheres fade in place instead of growing out of a partner\n"
  "  --cross-fade-limit L  a pair whose intensities differ by more than L of the window\n"
  "      is re-paired with partners of like intensity (default 0.6; 0: off)\n"
  "  --volume  radii interpolated so that sphere volumes change linearly\n"
  "  --no-rotations  spheres do not turn with their feature rotations\n"
  "  --resample  resample B onto A's grid when the grids differ (else an error)\n"
  "  --pixel-tracking  render by pixel tracking (Tam & Fournier) instead\n"
  "  --large-motion  pixel tracking of objects that move farther than their own size: weights\n"
  "      1,16,0,16 and --candidates 0 (dense; images up to about 100 x 100) unless given,\n"
  "      no consistency fallback, and hidden surface points take the other image's sample\n"
  "  --json  frames, spheres_a, spheres_b, model_builds, seconds per stage\n";

int
Morph(int argc, char ** argv)
{
  Arguments args(argc,
                 argv,
                 2,
                 Join(Join(greyUnionOptions, matchingOptions),
                      { { "frames" },
                        { "montage" },
                        { "fade", true },
                        { "cross-fade-limit" },
                        { "volume", true },
                        { "no-rotations", true },
                        { "resample", true },
                        { "large-motion", true },
                        { "pixel-tracking", true } }));
  if (args.Has("help"))
  {
    std::cout << morphUsage;
    return 0;
  }
  args.Expect(3);
  CheckFrameOutputs(args);
  if (ImageDimensionOf(args.Positionals()[0]) != 2 || ImageDimensionOf(args.Positionals()[1]) != 2)
  {
    throw std::invalid_argument("uos morph takes two 2D images");
  }
  Json json;
  json.Add("a_input", args.Positionals()[0]);
  json.Add("b_input", args.Positionals()[1]);
  const auto io = CheckImageFile(args.Positionals()[0]);
  const auto ioB = CheckImageFile(args.Positionals()[1]);
  if (!args.Has("resample"))
  {
    CheckSameGrid(*io, *ioB, args.Positionals()[0], args.Positionals()[1]);
  }
  if (io->GetNumberOfComponents() == 3 && io->GetComponentType() == itk::IOComponentEnum::UCHAR)
  {
    MorphColourFrames(args, json);
    json.Print(std::cout, args.Has("json"));
    return 0;
  }
  if (io->GetNumberOfComponents() != 1)
  {
    throw std::invalid_argument("uos morph takes grey images or 8-bit RGB images; " + args.Positionals()[0] + " has " +
                                std::to_string(io->GetNumberOfComponents()) + " components");
  }
  // Both images are read with one pixel type: A's, unless B's differs (then float), so that B's
  // values are never cast into a type that cannot hold them.
  const auto component = ioB->GetComponentType() == io->GetComponentType() && ioB->GetNumberOfComponents() == 1
                           ? io->GetComponentType()
                           : itk::IOComponentEnum::FLOAT;
  switch (component)
  {
    case itk::IOComponentEnum::UCHAR:
      MorphFrames<unsigned char>(args, json);
      break;
    case itk::IOComponentEnum::USHORT:
      MorphFrames<unsigned short>(args, json);
      break;
    case itk::IOComponentEnum::SHORT:
      MorphFrames<short>(args, json);
      break;
    default:
      MorphFrames<float>(args, json);
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
