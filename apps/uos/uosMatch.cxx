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
#include "itkUnionOfSpheresMatcher.h"
#include "uosSpheres.h"

#include <iostream>
#include <sstream>

namespace uos
{
namespace
{

template <typename TSpheres>
void
MatchAndReport(const TSpheres * a, const TSpheres * b, const Arguments & args, Json & json)
{
  using Matcher = itk::UnionOfSpheresMatcher<TSpheres>;
  auto matcher = Matcher::New();
  matcher->SetSpheresA(a);
  matcher->SetSpheresB(b);
  matcher->SetMatchingOptions(ParseMatchingOptions(args));
  if (args.Has("align"))
  {
    matcher->SetAlignment(Matcher::AlignmentMode::Moments);
  }
  Stopwatch watch;
  matcher->Compute();
  const auto &       matching = matcher->GetMatching();
  itk::SizeValueType oneToOne = 0;
  for (const auto & pair : matching.Pairs)
  {
    oneToOne += !pair.Extra;
  }
  json.Add("pairs", static_cast<double>(oneToOne));
  json.Add("extra_spheres", static_cast<double>(matching.Pairs.size() - oneToOne));
  json.Add("total_cost", matching.TotalCost);
  json.Add("mean_displacement", matching.MeanDisplacement);
  json.Add("match_seconds", watch.Seconds());
}

template <unsigned int VDimension>
void
MatchBinary(const Arguments & args, Json & json)
{
  Json       a;
  Json       b;
  const auto spheresA = BuildBinarySpheres<VDimension>(args.Positionals()[0], args, a);
  const auto spheresB = BuildBinarySpheres<VDimension>(args.Positionals()[1], args, b);
  json.AddRaw("a", a.Str());
  json.AddRaw("b", b.Str());
  MatchAndReport(spheresA.GetPointer(), spheresB.GetPointer(), args, json);
}

} // namespace

int
Match(int argc, char ** argv)
{
  Arguments args(argc,
                 argv,
                 2,
                 Join(Join(greyUnionOptions, matchingOptions), { { "binary", true }, { "label" }, { "align", true } }));
  if (args.Has("help"))
  {
    std::cout << "usage: uos match A B [--binary] [--label V] [--sphericity S | --target N]\n"
                 "                 [--weights wp,ws,wf,wz] [--candidates K] [--align] [--json]\n"
                 "Builds the unions of spheres of two images (grey 2D height fields, or with --binary /\n"
                 "--label the objects of 2D or 3D binary images), simplifies both (default sphericity\n"
                 "0.65), and matches them optimally: cost wp*(dx^2 + dy^2 + wz*dz^2) + ws*dr^2 + wf*df, with\n"
                 "lengths in units of the mean radius (defaults 1,1,0.5,1). --candidates K: partners\n"
                 "considered per sphere (default 16; 0: all, dense). --align: align A onto B by central\n"
                 "moments first. --json: pairs, extra_spheres, total_cost, mean_displacement (physical\n"
                 "units), seconds per stage (a and b hold each model's figures).\n";
    return 0;
  }
  args.Expect(2);
  if (!args.Has("target"))
  {
    args.SetDefault("sphericity", "0.65");
  }
  Json json;
  json.Add("a_input", args.Positionals()[0]);
  json.Add("b_input", args.Positionals()[1]);
  const unsigned int dimension = ImageDimensionOf(args.Positionals()[0]);
  if (dimension != ImageDimensionOf(args.Positionals()[1]))
  {
    throw std::invalid_argument("the two images have different dimensions");
  }
  if (args.Has("binary") || args.Has("label"))
  {
    if (dimension == 2)
    {
      MatchBinary<2>(args, json);
    }
    else if (dimension == 3)
    {
      MatchBinary<3>(args, json);
    }
    else
    {
      throw std::invalid_argument("binary images must be 2D or 3D");
    }
  }
  else
  {
    if (dimension != 2)
    {
      throw std::invalid_argument("grey mode takes 2D images (use --binary for 3D shapes)");
    }
    Json       a;
    Json       b;
    const auto spheresA = BuildGreySpheres(ReadImage<GreyImage>(args.Positionals()[0], args), args, a);
    const auto spheresB = BuildGreySpheres(ReadImage<GreyImage>(args.Positionals()[1], args), args, b);
    json.AddRaw("a", a.Str());
    json.AddRaw("b", b.Str());
    MatchAndReport(spheresA.GetPointer(), spheresB.GetPointer(), args, json);
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
