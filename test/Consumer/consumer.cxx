// Reads an image (through the IO factories a consumer registers) and prints its union's size.
#include "itkImageFileReader.h"
#include "itkImageToUnionOfSpheresFilter.h"

#include <iostream>

int
main(int argc, char ** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: consumer IMAGE" << std::endl;
    return 2;
  }
  using ImageType = itk::Image<float, 2>;
  using SpheresType = itk::UnionOfSpheres<double, 3>;
  try
  {
    const auto reader = itk::ImageFileReader<ImageType>::New();
    reader->SetFileName(argv[1]);
    const auto builder = itk::ImageToUnionOfSpheresFilter<ImageType, SpheresType>::New();
    builder->SetInput(reader->GetOutput());
    builder->Update();
    std::cout << "spheres: " << builder->GetOutput()->GetNumberOfSpheres() << std::endl;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << e.GetDescription() << std::endl;
    return 1;
  }
  return 0;
}
