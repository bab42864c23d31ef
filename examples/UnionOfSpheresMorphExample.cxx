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

// Frames of a morph of image A into image B (2D, same grid): the unions are built and matched
// once, and each new t only renders again.
//   UnionOfSpheresMorphExample a.png b.png frame%d.png [frames (default 5)]

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkNumericSeriesFileNames.h"
#include "itkUnionOfSpheresMorphImageFilter.h"

#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc < 4)
  {
    std::cerr << "usage: " << argv[0] << " a b frame%d.png [frames (default 5)]" << std::endl;
    return EXIT_FAILURE;
  }
  using ImageType = itk::Image<unsigned char, 2>;
  const int frames = argc > 4 ? std::atoi(argv[4]) : 5;
  if (frames < 2)
  {
    std::cerr << "frames: at least 2 (t = 0 and t = 1)" << std::endl;
    return EXIT_FAILURE;
  }
  try
  {
    auto morph = itk::UnionOfSpheresMorphImageFilter<ImageType>::New();
    morph->SetInput1(itk::ReadImage<ImageType>(argv[1])); // t = 0
    morph->SetInput2(itk::ReadImage<ImageType>(argv[2])); // t = 1
    auto names = itk::NumericSeriesFileNames::New();
    names->SetSeriesFormat(argv[3]);
    names->SetStartIndex(0);
    names->SetEndIndex(frames - 1);
    for (int frame = 0; frame < frames; ++frame)
    {
      morph->SetT(static_cast<double>(frame) / (frames - 1));
      morph->Update();
      itk::WriteImage(morph->GetOutput(), names->GetFileNames()[frame]);
    }
    std::cout << frames << " frames written" << std::endl;
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << error.GetDescription() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
