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
#ifndef itkImageToUnionOfSpheresFilter_hxx
#define itkImageToUnionOfSpheresFilter_hxx

#include "itkImageToUnionOfSpheresFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace itk
{

template <typename TInputImage, typename TOutputUnionOfSpheres>
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::ImageToUnionOfSpheresFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::SetIntensityWindow(double lo, double hi)
{
  if (!(lo <= hi))
  {
    itkExceptionMacro("intensity window [" << lo << ", " << hi << "] is empty or not finite");
  }
  m_IntensityWindowMinimum = lo;
  m_IntensityWindowMaximum = hi;
  m_AutomaticIntensityWindow = false;
  this->Modified();
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::SetMaskImage(const MaskImageType * mask)
{
  this->ProcessObject::SetNthInput(1, const_cast<MaskImageType *>(mask));
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
auto
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::GetMaskImage() const -> const MaskImageType *
{
  return itkDynamicCastInDebugMode<const MaskImageType *>(this->ProcessObject::GetInput(1));
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
double
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::IntensityToHeight(double value) const
{
  const double width = m_IntensityWindowMaximum - m_IntensityWindowMinimum;
  double       m = width > 0.0 ? (value - m_IntensityWindowMinimum) / width : 0.0;
  m = std::min(1.0, std::max(0.0, m));
  if (m_InvertIntensity && width > 0.0)
  {
    m = 1.0 - m;
  }
  return m_EffectiveHeightOffset + m_EffectiveHeightScale * m;
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
double
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::HeightToIntensity(double height) const
{
  double m = (height - m_EffectiveHeightOffset) / m_EffectiveHeightScale;
  if (m_InvertIntensity)
  {
    m = 1.0 - m;
  }
  return m_IntensityWindowMinimum + m * (m_IntensityWindowMaximum - m_IntensityWindowMinimum);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
HeightFieldArrays
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::MakeHeightField(
  const UnionOfSpheresImageFrame<2> & frame)
{
  const InputImageType * input = this->GetInput();
  const MaskImageType *  mask = this->GetMaskImage();
  const auto             region = input->GetLargestPossibleRegion();
  if (mask && !mask->GetLargestPossibleRegion().IsInside(region))
  {
    itkExceptionMacro("mask region " << mask->GetLargestPossibleRegion() << " does not cover the image region "
                                     << region);
  }
  HeightFieldArrays field;
  field.Columns = frame.GetSize()[0];
  field.Rows = frame.GetSize()[1];
  field.ColumnSpacing = frame.GetSpacing()[0];
  field.RowSpacing = frame.GetSpacing()[1];
  field.InMask.assign(field.Columns * field.Rows, true);
  // Intensities first (row-major, x fastest), and the window over the mask.
  std::vector<double> & intensity = field.Heights;
  intensity.resize(field.Columns * field.Rows);
  double        lo = NumericTraits<double>::max();
  double        hi = NumericTraits<double>::NonpositiveMin();
  SizeValueType maskedPixels = 0;
  for (ImageRegionConstIteratorWithIndex<InputImageType> it(input, region); !it.IsAtEnd(); ++it)
  {
    const auto          index = it.GetIndex();
    const SizeValueType i = (index[0] - frame.GetStart()[0]) + field.Columns * (index[1] - frame.GetStart()[1]);
    const double        value = static_cast<double>(it.Get());
    if (!std::isfinite(value))
    {
      itkExceptionMacro("pixel " << index << " is not finite (" << value << ")");
    }
    intensity[i] = value;
    if (mask && mask->GetPixel(index) == 0)
    {
      field.InMask[i] = false;
      continue;
    }
    ++maskedPixels;
    lo = std::min(lo, value);
    hi = std::max(hi, value);
  }
  if (maskedPixels == 0)
  {
    itkExceptionMacro("the mask leaves no pixel of the image");
  }
  if (m_AutomaticIntensityWindow)
  {
    m_IntensityWindowMinimum = lo;
    m_IntensityWindowMaximum = hi;
  }
  if (m_HeightScale < 0.0 || !std::isfinite(m_HeightScale))
  {
    itkExceptionMacro("HeightScale must be positive, or 0 for automatic; it is " << m_HeightScale);
  }
  m_EffectiveHeightScale =
    m_HeightScale > 0.0 ? m_HeightScale : AutomaticHeightScaleInSpacings * frame.GetMeanSpacing();
  m_EffectiveHeightOffset = m_HeightOffset >= 0.0 ? m_HeightOffset : frame.GetMeanSpacing();
  for (double & value : field.Heights)
  {
    value = IntensityToHeight(value);
  }
  return field;
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::GenerateData()
{
  const auto   start = std::chrono::steady_clock::now();
  OutputType * output = this->GetOutput();
  output->Initialize();
  if (m_BottomSampleStride < 1)
  {
    itkExceptionMacro("BottomSampleStride must be at least 1");
  }
  const UnionOfSpheresImageFrame<2> frame(this->GetInput(), 2);
  const HeightFieldArrays           field = this->MakeHeightField(frame);
  HeightFieldSampling               sampling;
  sampling.WallStep = m_WallSampleSpacing > 0.0 ? m_WallSampleSpacing : frame.GetMinimumSpacing();
  sampling.BottomStride = m_BottomSampleStride;
  sampling.WallSampling = m_WallSampling;
  sampling.MaximumNumberOfBoundaryPoints = m_MaximumNumberOfBoundaryPoints;
  // One work unit per thread: the pool's threads and the calling one would otherwise run more
  // tiles at once than there are threads.
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(std::min(this->GetNumberOfWorkUnits(), threader->GetMaximumNumberOfThreads()));
  const double preparationSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  HeightFieldSpheres result;
  try
  {
    result = ComputeHeightFieldSpheres(field, sampling, threader, [this](float f) { this->UpdateProgress(0.95f * f); });
  }
  catch (const std::length_error &)
  {
    itkExceptionMacro("the height field needs more than MaximumNumberOfBoundaryPoints ("
                      << m_MaximumNumberOfBoundaryPoints << ") boundary points: its walls are "
                      << m_EffectiveHeightScale / frame.GetMeanSpacing() << " mean pixel spacings high (HeightScale "
                      << m_EffectiveHeightScale
                      << "); lower HeightScale or raise WallSampleSpacing or MaximumNumberOfBoundaryPoints");
  }
  m_NumberOfBoundaryPoints = result.NumberOfBoundaryPoints;
  m_SamplingSeconds = preparationSeconds + result.SamplingSeconds;
  m_TriangulationSeconds = result.Delaunay.TriangulationSeconds;
  m_SphereSeconds = result.Delaunay.SphereSeconds;
  DelaunaySpheres & spheres = result.Delaunay;

  frame.PlaceCenters(spheres.Spheres);
  output->AddSpheres(spheres.Spheres);
  output->SetNeighbors(std::move(spheres.Neighbors));
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "HeightScale: " << m_HeightScale << " (0 = automatic)" << std::endl;
  os << indent << "HeightOffset: " << m_HeightOffset << " (negative = automatic)" << std::endl;
  os << indent << "IntensityWindow: [" << m_IntensityWindowMinimum << ", " << m_IntensityWindowMaximum << "]"
     << std::endl;
  os << indent << "AutomaticIntensityWindow: " << m_AutomaticIntensityWindow << std::endl;
  os << indent << "InvertIntensity: " << m_InvertIntensity << std::endl;
  os << indent << "BottomSampleStride: " << m_BottomSampleStride << std::endl;
  os << indent << "WallSampling: " << m_WallSampling << std::endl;
  os << indent << "WallSampleSpacing: " << m_WallSampleSpacing << " (0 = smallest pixel spacing)" << std::endl;
  os << indent << "MaximumNumberOfBoundaryPoints: " << m_MaximumNumberOfBoundaryPoints << " (0 = no limit)"
     << std::endl;
  os << indent << "EffectiveHeightScale: " << m_EffectiveHeightScale << std::endl;
  os << indent << "EffectiveHeightOffset: " << m_EffectiveHeightOffset << std::endl;
  os << indent << "NumberOfBoundaryPoints: " << m_NumberOfBoundaryPoints << std::endl;
  os << indent << "SamplingSeconds: " << m_SamplingSeconds << std::endl;
  os << indent << "TriangulationSeconds: " << m_TriangulationSeconds << std::endl;
  os << indent << "SphereSeconds: " << m_SphereSeconds << std::endl;
}

} // end namespace itk

#endif
