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
#ifndef itkUnionOfSpheresColorMorphImageFilter_hxx
#define itkUnionOfSpheresColorMorphImageFilter_hxx

#include "itkUnionOfSpheresColorMorphImageFilter.h"
#include "itkUnionOfSpheresLuminance.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkUnionOfSpheresImageStages.h"
#include <chrono>

namespace itk
{

template <typename TImage>
UnionOfSpheresColorMorphImageFilter<TImage>::UnionOfSpheresColorMorphImageFilter()
  : m_Morph(MorphType::New())
{}

template <typename TImage>
ModifiedTimeType
UnionOfSpheresColorMorphImageFilter<TImage>::GetMTime() const
{
  // Options set on the inner filter are this filter's too.
  return std::max(Superclass::GetMTime(), m_Morph->GetMTime());
}

template <typename TImage>
void
UnionOfSpheresColorMorphImageFilter<TImage>::GenerateData()
{
  if (m_Morph->GetRenderMode() != UnionOfSpheresRenderMode::CorrespondenceField)
  {
    itkExceptionMacro("the inner morph filter renders by pixel tracking, which has no motion to carry the channels "
                      "along; keep its RenderMode CorrespondenceField");
  }
  const ImageType * a = this->GetInput(0);
  const ImageType * b = this->GetInput(1);
  // New luminance images only for new inputs, so that the inner filter keeps its unions.
  if (a != m_SourceA || b != m_SourceB || a->GetMTime() > m_LuminanceTime || b->GetMTime() > m_LuminanceTime)
  {
    m_SourceA = a;
    m_SourceB = b;
    const auto luminance = [](const PixelType & pixel) { return UnionOfSpheresImageStages::LuminanceOf(pixel); };
    m_LuminanceA = UnionOfSpheresImageStages::ScalarImageOf<LuminanceImageType>(a, luminance);
    m_LuminanceB = UnionOfSpheresImageStages::ScalarImageOf<LuminanceImageType>(b, luminance);
    m_Morph->SetInput1(m_LuminanceA);
    m_Morph->SetInput2(m_LuminanceB);
    m_LuminanceTime.Modified();
  }
  m_Morph->SetT(m_T);
  m_Morph->Update();
  this->UpdateProgress(0.5f);

  const auto start = std::chrono::steady_clock::now();
  this->AllocateOutputs();
  ImageType *        output = this->GetOutput();
  const unsigned int channels =
    NumericTraits<PixelType>::GetLength(a->GetPixel(a->GetLargestPossibleRegion().GetIndex()));
  using ComponentType = typename NumericTraits<PixelType>::ValueType;
  const auto & region = output->GetLargestPossibleRegion();
  for (unsigned int c = 0; c < channels; ++c)
  {
    const auto       channel = [c](const PixelType & pixel) { return pixel[c]; };
    const PlaneImage frame =
      RenderAlongMotion(UnionOfSpheresImageStages::PlaneOf(
                          UnionOfSpheresImageStages::ScalarImageOf<LuminanceImageType>(a, channel).GetPointer()),
                        UnionOfSpheresImageStages::PlaneOf(
                          UnionOfSpheresImageStages::ScalarImageOf<LuminanceImageType>(b, channel).GetPointer()),
                        m_Morph->GetMotion(),
                        m_T,
                        m_Morph->GetFieldOptions().CubicSampling);
    const auto first = region.GetIndex();
    for (ImageRegionIteratorWithIndex<ImageType> it(output, output->GetRequestedRegion()); !it.IsAtEnd(); ++it)
    {
      const auto & index = it.GetIndex();
      PixelType    pixel = it.Get();
      pixel[c] = UnionOfSpheresImageStages::ToPixel<ComponentType>(
        frame.Pixels[static_cast<SizeValueType>(index[0] - first[0]) +
                     frame.Width * static_cast<SizeValueType>(index[1] - first[1])]);
      it.Set(pixel);
    }
  }
  m_RenderSeconds = UnionOfSpheresImageStages::SecondsSince(start);
  this->UpdateProgress(1.0f);
}

template <typename TImage>
void
UnionOfSpheresColorMorphImageFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "T: " << m_T << std::endl;
  os << indent << "RenderSeconds: " << m_RenderSeconds << std::endl;
  os << indent << "Morph:" << std::endl;
  m_Morph->Print(os, indent.GetNextIndent());
}

} // end namespace itk

#endif
