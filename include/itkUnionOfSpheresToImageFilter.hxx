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
#ifndef itkUnionOfSpheresToImageFilter_hxx
#define itkUnionOfSpheresToImageFilter_hxx

#include "itkUnionOfSpheresToImageFilter.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include <algorithm>
#include <cmath>

namespace itk
{

template <typename TInputUnionOfSpheres, typename TOutputImage>
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::UnionOfSpheresToImageFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->DynamicMultiThreadingOn();
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
void
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::SetInput(const InputType * input)
{
  this->ProcessObject::SetNthInput(0, const_cast<InputType *>(input));
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
auto
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::GetInput() const -> const InputType *
{
  return itkDynamicCastInDebugMode<const InputType *>(this->ProcessObject::GetInput(0));
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
void
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::SetOutputParametersFromImage(
  const ImageBase<ImageDimension> * image)
{
  const auto region = image->GetLargestPossibleRegion();
  this->SetSize(region.GetSize());
  this->SetStartIndex(region.GetIndex());
  this->SetOrigin(image->GetOrigin());
  this->SetSpacing(image->GetSpacing());
  this->SetDirection(image->GetDirection());
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
void
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::GenerateOutputInformation()
{
  OutputImageType * output = this->GetOutput();
  output->SetLargestPossibleRegion(OutputRegionType(m_StartIndex, m_Size));
  output->SetOrigin(m_Origin);
  output->SetSpacing(m_Spacing);
  output->SetDirection(m_Direction);
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
bool
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::FootprintInRegion(
  const OutputImageType * output, const PointType & planarCenter, double r, const OutputRegionType & region,
  IndexType & low, IndexType & high) const
{
  // A sphere's projection on any unit axis spans +-r, so with an orthonormal direction its
  // footprint spans +-r / spacing in index space along every axis.
  const auto continuous = output->template TransformPhysicalPointToContinuousIndex<double>(planarCenter);
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    const double extent = r / m_Spacing[d];
    low[d] =
      std::max<IndexValueType>(region.GetIndex()[d], static_cast<IndexValueType>(std::ceil(continuous[d] - extent)));
    high[d] = std::min<IndexValueType>(region.GetIndex()[d] + static_cast<IndexValueType>(region.GetSize()[d]) - 1,
                                       static_cast<IndexValueType>(std::floor(continuous[d] + extent)));
    if (low[d] > high[d])
    {
      return false;
    }
  }
  return true;
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
auto
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::CoveredRunOfRow(const OutputImageType * output,
                                                                                 IndexType               rowIndex,
                                                                                 const PointType &       planarCenter,
                                                                                 double r2, IndexValueType low,
                                                                                 IndexValueType high) const
  -> CoveredRun
{
  // Pixel i of the row lies at start + i step, at squared distance a i^2 + b i + c + r^2 from the
  // centre, so the covered pixels are an interval (its ends settled by that same polynomial). Rows
  // start at index 0, so the test does not depend on how the region is split among threads.
  rowIndex[0] = 0;
  PointType start;
  output->TransformIndexToPhysicalPoint(rowIndex, start);
  CoveredRun run;
  run.C = -r2;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    const double step = output->GetDirection()[d][0] * output->GetSpacing()[0];
    const double offset = start[d] - planarCenter[d];
    run.A += step * step;
    run.B += 2.0 * step * offset;
    run.C += offset * offset;
  }
  const double discriminant = run.B * run.B - 4.0 * run.A * run.C;
  if (discriminant < 0.0)
  {
    return run;
  }
  const auto covered = [&run](IndexValueType i) {
    const double k = static_cast<double>(i);
    return (run.A * k + run.B) * k + run.C <= 0.0;
  };
  const double root = std::sqrt(discriminant);
  run.First = static_cast<IndexValueType>(std::ceil((-run.B - root) / (2.0 * run.A)));
  run.Last = static_cast<IndexValueType>(std::floor((-run.B + root) / (2.0 * run.A)));
  run.First += covered(run.First - 1) ? -1 : (covered(run.First) ? 0 : 1);
  run.Last += covered(run.Last + 1) ? 1 : (covered(run.Last) ? 0 : -1);
  run.First = std::max(run.First, low);
  run.Last = std::min(run.Last, high);
  return run;
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
void
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::DynamicThreadedGenerateData(
  const OutputRegionType & region)
{
  const InputType * input = this->GetInput();
  OutputImageType * output = this->GetOutput();
  for (ImageRegionIterator<OutputImageType> it(output, region); !it.IsAtEnd(); ++it)
  {
    it.Set(m_OutsideValue);
  }
  // Best height per pixel of the region (height mode); unset where no sphere covers.
  std::vector<double> best(HeightMode ? region.GetNumberOfPixels() : 0, NumericTraits<double>::NonpositiveMin());
  const auto          regionIndex = region.GetIndex();
  const auto          regionSize = region.GetSize();

  for (SizeValueType s = 0; s < input->GetNumberOfSpheres(); ++s)
  {
    const auto & center = input->GetCenter(s);
    const double r = input->GetRadius(s);
    PointType    planarCenter;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      planarCenter[d] = center[d];
    }
    IndexType low;
    IndexType high;
    if (!this->FootprintInRegion(output, planarCenter, r, region, low, high))
    {
      continue;
    }
    // Row by row along axis 0: only the covered run of each row is visited.
    const double                        r2 = r * r * (1.0 + 1e-9);
    typename OutputRegionType::SizeType rowsSize;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      rowsSize[d] = d == 0 ? 1 : static_cast<SizeValueType>(high[d] - low[d] + 1);
    }
    for (ImageRegionIteratorWithIndex<OutputImageType> rows(output, OutputRegionType(low, rowsSize)); !rows.IsAtEnd();
         ++rows)
    {
      const CoveredRun run = this->CoveredRunOfRow(output, rows.GetIndex(), planarCenter, r2, low[0], high[0]);
      if (run.First > run.Last)
      {
        continue;
      }
      IndexType index = rows.GetIndex();
      index[0] = run.First;
      OutputPixelType * pixel = output->GetBufferPointer() + output->ComputeOffset(index);
      if constexpr (HeightMode)
      {
        SizeValueType offset = 0;
        SizeValueType stride = 1;
        for (unsigned int d = 0; d < ImageDimension; ++d)
        {
          offset += (index[d] - regionIndex[d]) * stride;
          stride *= regionSize[d];
        }
        for (IndexValueType i = run.First; i <= run.Last; ++i, ++pixel, ++offset)
        {
          const double k = static_cast<double>(i);
          const double d2 = (run.A * k + run.B) * k + run.C + r2;
          const double top = center[ImageDimension] + std::sqrt(std::max(0.0, r * r - d2));
          if (top > best[offset])
          {
            best[offset] = top;
            *pixel = static_cast<OutputPixelType>(top);
          }
        }
      }
      else
      {
        std::fill(pixel, pixel + (run.Last - run.First + 1), m_InsideValue);
      }
    }
  }
}

template <typename TInputUnionOfSpheres, typename TOutputImage>
void
UnionOfSpheresToImageFilter<TInputUnionOfSpheres, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << (HeightMode ? "height" : "inside") << std::endl;
  os << indent << "Size: " << m_Size << std::endl;
  os << indent << "StartIndex: " << m_StartIndex << std::endl;
  os << indent << "Origin: " << m_Origin << std::endl;
  os << indent << "Spacing: " << m_Spacing << std::endl;
  os << indent << "Direction: " << m_Direction << std::endl;
  os << indent << "InsideValue: " << static_cast<typename NumericTraits<OutputPixelType>::PrintType>(m_InsideValue)
     << std::endl;
  os << indent << "OutsideValue: " << static_cast<typename NumericTraits<OutputPixelType>::PrintType>(m_OutsideValue)
     << std::endl;
}

} // end namespace itk

#endif
