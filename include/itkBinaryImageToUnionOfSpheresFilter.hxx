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
#ifndef itkBinaryImageToUnionOfSpheresFilter_hxx
#define itkBinaryImageToUnionOfSpheresFilter_hxx

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkUnionOfSpheresBinaryMask.h"
#include "itkUnionOfSpheresImageFrame.h"

namespace itk
{

template <typename TInputImage, typename TOutputUnionOfSpheres>
BinaryImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::BinaryImageToUnionOfSpheresFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
BinaryImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::GenerateData()
{
  const InputImageType * input = this->GetInput();
  OutputType *           output = this->GetOutput();
  output->Initialize();

  // The object's pixels in the image's own frame (x fastest); the compiled core does the rest.
  const UnionOfSpheresImageFrame<ImageDimension> frame(input, 1);
  BinaryMaskArrays                               mask;
  mask.Dimension = ImageDimension;
  SizeValueType pixelStride[ImageDimension];
  SizeValueType numberOfPixels = 1;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    mask.Size[d] = frame.GetSize()[d];
    mask.Spacing[d] = frame.GetSpacing()[d];
    pixelStride[d] = numberOfPixels;
    numberOfPixels *= mask.Size[d];
  }
  mask.Foreground.assign(numberOfPixels, false);
  for (ImageRegionConstIteratorWithIndex<InputImageType> it(input, input->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    if (it.Get() == m_ForegroundValue)
    {
      SizeValueType i = 0;
      for (unsigned int d = 0; d < ImageDimension; ++d)
      {
        i += (it.GetIndex()[d] - frame.GetStart()[d]) * pixelStride[d];
      }
      mask.Foreground[i] = true;
    }
  }
  this->UpdateProgress(0.05f);

  BinaryMaskSpheres spheres;
  try
  {
    spheres = ComputeBinaryMaskSpheres(mask, [this](float f) { this->UpdateProgress(0.05f + 0.9f * f); });
  }
  catch (const std::logic_error & error) // the core's refusals
  {
    itkExceptionMacro(<< error.what());
  }
  m_NumberOfBoundaryPoints = spheres.NumberOfBoundaryPoints;
  frame.PlaceCenters(spheres.Delaunay.Spheres);
  output->AddSpheres(spheres.Delaunay.Spheres);
  output->SetNeighbors(std::move(spheres.Delaunay.Neighbors));
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
BinaryImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent
     << "ForegroundValue: " << static_cast<typename NumericTraits<InputPixelType>::PrintType>(m_ForegroundValue)
     << std::endl;
  os << indent << "NumberOfBoundaryPoints: " << m_NumberOfBoundaryPoints << std::endl;
}

} // end namespace itk

#endif
