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
// uos: the UnionOfSpheres command line, one subcommand per job.

#include "uosCommon.h"
#include "itkMacro.h"
#include "itkVersion.h"

#include <cstring>
#include <iostream>
#include <regex>

namespace
{
struct Subcommand
{
  const char * name;
  int (*run)(int, char **);
  const char * summary;
};

const Subcommand subcommands[] = {
  { "spheres", uos::Spheres, "build the union of spheres of an image and write it as VTK" },
  { "match", uos::Match, "match the spheres of two images optimally (pairs, cost, displacement)" },
  { "morph", uos::Morph, "morph one 2D image into another: frames, montage" },
  { "slices", uos::Slices, "new slices between the slices of a volume or DICOM series (grey or labels)" },
  { "evaluate", uos::Evaluate, "leave-out test of slice interpolation: UoS against linear, PSNR/SSIM/MAE or Dice" },
  { "register", uos::Register, "register two images by matching their spheres: rigid, similarity, affine" },
  { "shapes", uos::Shapes, "in-between shapes of two binary or label images, 2D or 3D: frames, montage" },
  { "mirror", uos::Mirror, "the mirror symmetry line or plane of an image or volume, or two objects' difference" },
  { "bench", uos::Bench, "benchmarks: bench spheres, bench register, bench assign (exact assignment)" },
};

/** A message without the "ITK ERROR: Class(0x55d6146e6020): " (or "itk::ERROR: ...") that ITK's
 * exceptions begin with: the class stays, the object's address means nothing to a user. */
std::string
WithoutObjectAddresses(const std::string & message)
{
  static const std::regex prefix("(ITK ERROR|itk::ERROR): ([A-Za-z0-9_]+)\\(0x[0-9a-fA-F]+\\): ");
  return std::regex_replace(message, prefix, "$2: ");
}

void
PrintUsage(std::ostream & os)
{
  os << "usage: uos SUBCOMMAND [ARGS] [--json] [--help]\n       uos --version\n\nsubcommands:\n";
  for (const auto & s : subcommands)
  {
    os << "  " << s.name << std::string(10 - std::strlen(s.name), ' ') << s.summary << "\n";
  }
  os << "\n'uos SUBCOMMAND --help' describes one. Images: any format ITK reads (PNG, NRRD, NIfTI, MetaImage).\n"
        "Every subcommand takes --max-memory GB: work estimated to need more is refused before it starts\n"
        "(default: three quarters of the machine's memory).\n";
}
} // namespace

int
main(int argc, char ** argv)
{
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)
  {
    PrintUsage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "--version") == 0)
  {
    std::cout << "uos (UnionOfSpheres) " << UnionOfSpheres_VERSION_STRING << ", ITK " << itk::Version::GetITKVersion()
              << std::endl;
    return 0;
  }
  for (const auto & s : subcommands)
  {
    if (std::strcmp(argv[1], s.name) == 0)
    {
      try
      {
        return s.run(argc, argv);
      }
      catch (const itk::ExceptionObject & e)
      {
        std::cerr << "uos " << s.name << ": " << WithoutObjectAddresses(e.GetDescription()) << std::endl;
        return 1;
      }
      catch (const std::exception & e)
      {
        std::cerr << "uos " << s.name << ": " << WithoutObjectAddresses(e.what()) << std::endl;
        return 1;
      }
    }
  }
  std::cerr << "uos: unknown subcommand '" << argv[1] << "'\n\n";
  PrintUsage(std::cerr);
  return 2;
}
