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
#include "itkUnionOfSpheresDelaunay.h"
#include "itkUnionOfSpheresImageFrame.h"
#include <algorithm>
#include <chrono>
#include <cmath>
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
void
ImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::GenerateData()
{
  const auto             start = std::chrono::steady_clock::now();
  const InputImageType * input = this->GetInput();
  const MaskImageType *  mask = this->GetMaskImage();
  OutputType *           output = this->GetOutput();
  output->Initialize();

  const UnionOfSpheresImageFrame<2> frame(input, 2);
  const auto                        region = input->GetLargestPossibleRegion();
  if (mask && !mask->GetLargestPossibleRegion().IsInside(region))
  {
    itkExceptionMacro("mask region " << mask->GetLargestPossibleRegion() << " does not cover the image region "
                                     << region);
  }
  const SizeValueType nx = frame.GetSize()[0];
  const SizeValueType ny = frame.GetSize()[1];
  const double        sx = frame.GetSpacing()[0];
  const double        sy = frame.GetSpacing()[1];

  // Intensities (row-major, x fastest), the mask, and the window.
  std::vector<double> intensity(nx * ny);
  std::vector<bool>   inMask(nx * ny, true);
  double              lo = NumericTraits<double>::max();
  double              hi = NumericTraits<double>::NonpositiveMin();
  SizeValueType       maskedPixels = 0;
  for (ImageRegionConstIteratorWithIndex<InputImageType> it(input, region); !it.IsAtEnd(); ++it)
  {
    const auto          index = it.GetIndex();
    const SizeValueType i = (index[0] - frame.GetStart()[0]) + nx * (index[1] - frame.GetStart()[1]);
    const double        value = static_cast<double>(it.Get());
    if (!std::isfinite(value))
    {
      itkExceptionMacro("pixel " << index << " is not finite (" << value << ")");
    }
    intensity[i] = value;
    if (mask && mask->GetPixel(index) == 0)
    {
      inMask[i] = false;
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
  const double wallStep = m_WallSampleSpacing > 0.0 ? m_WallSampleSpacing : frame.GetMinimumSpacing();
  if (m_BottomSampleStride < 1)
  {
    itkExceptionMacro("BottomSampleStride must be at least 1");
  }
  const SizeValueType bottomStride = m_BottomSampleStride;

  std::vector<double> height(nx * ny);
  for (SizeValueType i = 0; i < height.size(); ++i)
  {
    height[i] = IntensityToHeight(intensity[i]);
  }
  intensity = {};

  // Boundary points of the volume under the height field, in the local frame.
  std::vector<double> points;
  points.reserve(nx * ny * 7);
  const auto addPoint = [&points](double x, double y, double z) { points.insert(points.end(), { x, y, z }); };
  // Points strictly between the top points a and b, at most wallStep apart in height.
  const auto addWall = [&](double xa, double ya, double za, double xb, double yb, double zb) {
    const double steps = std::ceil(std::abs(zb - za) / wallStep);
    if (m_MaximumNumberOfBoundaryPoints > 0 &&
        static_cast<double>(points.size() / 3) + steps > static_cast<double>(m_MaximumNumberOfBoundaryPoints))
    {
      itkExceptionMacro("the height field needs more than MaximumNumberOfBoundaryPoints ("
                        << m_MaximumNumberOfBoundaryPoints << ") boundary points: its walls are "
                        << m_EffectiveHeightScale / frame.GetMeanSpacing() << " mean pixel spacings high (HeightScale "
                        << m_EffectiveHeightScale
                        << "); lower HeightScale or raise WallSampleSpacing or MaximumNumberOfBoundaryPoints");
    }
    const auto n = steps > 1.0 ? static_cast<SizeValueType>(steps) - 1 : SizeValueType{ 0 };
    for (SizeValueType k = 1; k <= n; ++k)
    {
      const double f = static_cast<double>(k) / static_cast<double>(n + 1);
      addPoint(xa + f * (xb - xa), ya + f * (yb - ya), za + f * (zb - za));
    }
  };
  for (SizeValueType y = 0; y < ny; ++y)
  {
    for (SizeValueType x = 0; x < nx; ++x)
    {
      const SizeValueType i = x + nx * y;
      if (!inMask[i])
      {
        continue;
      }
      const double px = x * sx;
      const double py = y * sy;
      const bool   onBorder = x == 0 || y == 0 || x + 1 == nx || y + 1 == ny || !inMask[i - 1] || !inMask[i + 1] ||
                            !inMask[i - nx] || !inMask[i + nx];
      addPoint(px, py, height[i]);
      if (onBorder || (x % bottomStride == 0 && y % bottomStride == 0))
      {
        addPoint(px, py, 0.0);
      }
      if (!m_WallSampling)
      {
        continue;
      }
      if (x + 1 < nx && inMask[i + 1])
      {
        addWall(px, py, height[i], px + sx, py, height[i + 1]);
      }
      if (y + 1 < ny && inMask[i + nx])
      {
        addWall(px, py, height[i], px, py + sy, height[i + nx]);
      }
      if (onBorder)
      {
        addWall(px, py, height[i], px, py, 0.0);
      }
    }
  }
  m_NumberOfBoundaryPoints = points.size() / 3;
  m_SamplingSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  this->UpdateProgress(0.1f);

  // A centre is inside the volume when it lies over a pixel quad of the mask and between the image
  // plane and the bilinear height field.
  const auto inside = [&](const double * c) {
    const double u = c[0] / sx;
    const double v = c[1] / sy;
    if (!(u >= 0.0 && v >= 0.0 && u <= nx - 1 && v <= ny - 1 && c[2] >= 0.0))
    {
      return false;
    }
    const SizeValueType x0 = std::min(static_cast<SizeValueType>(u), nx - 2);
    const SizeValueType y0 = std::min(static_cast<SizeValueType>(v), ny - 2);
    const SizeValueType i = x0 + nx * y0;
    if (!(inMask[i] && inMask[i + 1] && inMask[i + nx] && inMask[i + nx + 1]))
    {
      return false;
    }
    const double fu = u - x0;
    const double fv = v - y0;
    const double h = (1 - fv) * ((1 - fu) * height[i] + fu * height[i + 1]) +
                     fv * ((1 - fu) * height[i + nx] + fu * height[i + nx + 1]);
    return c[2] <= h;
  };
  // No kept sphere is larger than this, which lets the points be triangulated in tiles: a centre
  // at height z over a mask quad has a top point above it within the quad's diagonal and at most
  // half the tallest height away in z when z is over half of it, and otherwise a bottom point
  // within `reach` (along a pixel path to the nearest bottom sample or mask border).
  const double   diagonal = std::sqrt(sx * sx + sy * sy);
  const double   reach = diagonal + (bottomStride - 1) * (sx + sy);
  const double   tallest = *std::max_element(height.begin(), height.end());
  DelaunayTiling tiling;
  tiling.LargestRadius = 1.001 * std::sqrt(0.25 * tallest * tallest + reach * reach);
  tiling.Threader = this->GetMultiThreader();
  // One work unit per thread: the pool's threads and the calling one would otherwise run more
  // tiles at once than there are threads.
  tiling.Threader->SetNumberOfWorkUnits(
    std::min(this->GetNumberOfWorkUnits(), tiling.Threader->GetMaximumNumberOfThreads()));
  DelaunaySpheres spheres = ComputeDelaunaySpheres(
    3, points, inside, [this](float f) { this->UpdateProgress(0.1f + 0.85f * f); }, tiling);
  points = {};
  m_TriangulationSeconds = spheres.TriangulationSeconds;
  m_SphereSeconds = spheres.SphereSeconds;

  output->ReserveSpheres(spheres.Spheres.GetNumberOfSpheres());
  for (SizeValueType s = 0; s < spheres.Spheres.GetNumberOfSpheres(); ++s)
  {
    const double *                 c = &spheres.Spheres.Centers[3 * s];
    const auto                     planar = frame.LocalToPhysical(c);
    typename OutputType::PointType center;
    center[0] = planar[0];
    center[1] = planar[1];
    center[2] = c[2];
    output->AddSphere(center, spheres.Spheres.Radii[s]);
  }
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
