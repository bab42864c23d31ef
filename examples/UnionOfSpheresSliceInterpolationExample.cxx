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

// New slices between the slices of a volume: a CT or MR volume upsampled along its last axis.
//   UnionOfSpheresSliceInterpolationExample input.nii.gz output.nii.gz [intermediate-slices]

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"

#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: " << argv[0] << " input output [intermediate-slices (default 1)]" << std::endl;
    return EXIT_FAILURE;
  }
  using VolumeType = itk::Image<float, 3>;
  try
  {
    const auto volume = itk::ReadImage<VolumeType>(argv[1]);
    auto       upsample = itk::UnionOfSpheresSliceInterpolationImageFilter<VolumeType>::New();
    upsample->SetInput(volume);
    upsample->SetNumberOfIntermediateSlices(argc > 3 ? std::atoi(argv[3]) : 1);
    upsample->Update(); // the input slices are copied bit for bit; the new ones lie between them
    itk::WriteImage(upsample->GetOutput(), argv[2]);
    std::cout << "slices " << volume->GetLargestPossibleRegion().GetSize(2) << " -> "
              << upsample->GetOutput()->GetLargestPossibleRegion().GetSize(2) << ", spacing "
              << upsample->GetOutput()->GetSpacing()[2] << std::endl;
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << error.GetDescription() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
