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

// Rigid registration of two 2D grey images by their unions of spheres, and the moving image
// resampled onto the fixed one.
//   UnionOfSpheresImageRegistrationExample fixed.png moving.png resampled.png

#include "itkEuler2DTransform.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkResampleImageFilter.h"
#include "itkUnionOfSpheresImageRegistrationMethod.h"

#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc < 4)
  {
    std::cerr << "usage: " << argv[0] << " fixed moving resampled" << std::endl;
    return EXIT_FAILURE;
  }
  using ImageType = itk::Image<float, 2>;
  using TransformType = itk::Euler2DTransform<double>;
  try
  {
    const auto fixed = itk::ReadImage<ImageType>(argv[1]);
    const auto moving = itk::ReadImage<ImageType>(argv[2]);
    auto       registration = itk::UnionOfSpheresImageRegistrationMethod<ImageType, TransformType>::New();
    registration->SetFixedImage(fixed);
    registration->SetMovingImage(moving);
    registration->Update();
    // Fixed -> moving, as ResampleImageFilter takes it.
    const TransformType * transform = registration->GetTransform();
    std::cout << "angle " << transform->GetAngle() * 180.0 / itk::Math::pi << " degrees, translation "
              << transform->GetTranslation() << " mm" << std::endl;

    auto resample = itk::ResampleImageFilter<ImageType, itk::Image<unsigned char, 2>>::New();
    resample->SetInput(moving);
    resample->SetTransform(transform);
    resample->SetReferenceImage(fixed);
    resample->UseReferenceImageOn();
    itk::WriteImage(resample->GetOutput(), argv[3]);
  }
  catch (const itk::ExceptionObject & error)
  {
    std::cerr << error.GetDescription() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
