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
#ifndef itkUnionOfSpheresColorSliceInterpolationImageFilter_hxx
#define itkUnionOfSpheresColorSliceInterpolationImageFilter_hxx

#include "itkUnionOfSpheresColorSliceInterpolationImageFilter.h"
#include "itkUnionOfSpheresLuminance.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkUnionOfSpheresImageStages.h"

namespace itk
{

template <typename TImage>
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::UnionOfSpheresColorSliceInterpolationImageFilter()
  : m_SliceInterpolator(SliceInterpolatorType::New())
  , m_Luminance(LuminanceImageType::New())
{
  m_SliceInterpolator->KeepCorrespondenceFieldsOn();
}

template <typename TImage>
ModifiedTimeType
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::GetMTime() const
{
  // Options set on the inner filter are this filter's too.
  return std::max(Superclass::GetMTime(), m_SliceInterpolator->GetMTime());
}

template <typename TImage>
void
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::GenerateOutputInformation()
{
  Superclass::GenerateOutputInformation();
  // The inner filter lays out the output from the luminance's grid alone; its pixels come later.
  const ImageType * input = this->GetInput();
  m_Luminance->CopyInformation(input);
  m_Luminance->SetRegions(input->GetLargestPossibleRegion());
  m_SliceInterpolator->SetInput(m_Luminance);
  m_SliceInterpolator->UpdateOutputInformation();
  this->GetOutput()->CopyInformation(m_SliceInterpolator->GetOutput());
}

template <typename TImage>
void
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (auto * input = const_cast<ImageType *>(this->GetInput()))
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TImage>
void
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::EnlargeOutputRequestedRegion(DataObject *)
{
  // The requested region is rendered as it is; nothing to enlarge.
}

template <typename TImage>
void
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::GenerateData()
{
  if (m_SliceInterpolator->GetLabelMode() ||
      m_SliceInterpolator->GetRenderMode() != UnionOfSpheresRenderMode::CorrespondenceField)
  {
    itkExceptionMacro("the inner slice filter is in label mode or renders by pixel tracking, which have no "
                      "correspondence field to carry the channels along; keep it in grey mode with RenderMode "
                      "CorrespondenceField");
  }
  const ImageType * input = this->GetInput();
  const auto        luminance = UnionOfSpheresImageStages::ScalarImageOf<LuminanceImageType>(
    input, [](const PixelType & pixel) { return UnionOfSpheresImageStages::LuminanceOf(pixel); });
  m_Luminance->SetPixelContainer(luminance->GetPixelContainer());
  m_Luminance->Modified();
  ImageType * output = this->GetOutput();
  m_SliceInterpolator->GetOutput()->SetRequestedRegion(output->GetRequestedRegion());
  m_SliceInterpolator->Update();
  this->UpdateProgress(0.5f);

  this->AllocateOutputs();
  using ComponentType = typename NumericTraits<PixelType>::ValueType;
  const unsigned int channels =
    NumericTraits<PixelType>::GetLength(input->GetPixel(input->GetLargestPossibleRegion().GetIndex()));
  for (unsigned int c = 0; c < channels; ++c)
  {
    const auto channel = UnionOfSpheresImageStages::ScalarImageOf<LuminanceImageType>(
      input, [c](const PixelType & pixel) { return pixel[c]; });
    const auto rendered = m_SliceInterpolator->RenderAlongCorrespondenceFields(channel);
    ImageRegionConstIterator<LuminanceImageType> in(rendered, output->GetRequestedRegion());
    for (ImageRegionIterator<ImageType> it(output, output->GetRequestedRegion()); !it.IsAtEnd(); ++it, ++in)
    {
      PixelType pixel = it.Get();
      pixel[c] = UnionOfSpheresImageStages::ToPixel<ComponentType>(static_cast<double>(in.Get()));
      it.Set(pixel);
    }
    this->UpdateProgress(0.5f + 0.5f * static_cast<float>(c + 1) / static_cast<float>(channels));
  }
}

template <typename TImage>
void
UnionOfSpheresColorSliceInterpolationImageFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SliceInterpolator:" << std::endl;
  m_SliceInterpolator->Print(os, indent.GetNextIndent());
}

} // end namespace itk

#endif
