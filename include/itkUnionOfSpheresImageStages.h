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
#ifndef itkUnionOfSpheresImageStages_h
#define itkUnionOfSpheresImageStages_h

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkInterpolateImageFunction.h"
#include "itkUnionOfSpheresCorrespondenceField.h"
#include "itkMinimumMaximumImageCalculator.h"
#include "itkMultiThreaderBase.h"
#include "itkUnionOfSpheresInterpolation.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <ostream>
#include <tuple>
#include <type_traits>
#include <utility>

namespace itk
{

/** \brief How a grey 2D image becomes the union of spheres that is matched and interpolated:
 * the parameters of ImageToUnionOfSpheresFilter and UnionOfSpheresSimplifyFilter that morphing
 * uses (see those classes for their meaning and ranges).
 * \ingroup UnionOfSpheres
 */
struct HeightFieldModelOptions
{
  /** Height of the full intensity window, physical units, > 0; 0: automatic,
   * AutomaticHeightScaleInSpacings mean pixel spacings. */
  double HeightScale{ 0.0 };
  /** The automatic height scale in mean pixel spacings (default 16, as ImageToUnionOfSpheresFilter's;
   * UnionOfSpheresSliceInterpolationImageFilter's default 8: neighbouring slices match better with
   * flatter spheres). */
  double AutomaticHeightScaleInSpacings{ 16.0 };
  /** Height of the window's minimum; -1: one mean spacing. */
  double HeightOffset{ -1.0 };
  /** Dark is high instead of bright. */
  bool InvertIntensity{ false };
  /** Simplification: minimum sphericity in (0, 1]. */
  double Sphericity{ 0.65 };
  /** Simplification: the number of spheres to aim for, 0 off. */
  SizeValueType TargetNumberOfSpheres{ 0 };
  /** Bottom samples under every n-th pixel (>= 1): larger is faster and coarser. */
  unsigned int BottomSampleStride{ 2 };

  /** Every option, in order: what comparison goes through. */
  auto
  Tied() const
  {
    return std::tie(HeightScale,
                    AutomaticHeightScaleInSpacings,
                    HeightOffset,
                    InvertIntensity,
                    Sphericity,
                    TargetNumberOfSpheres,
                    BottomSampleStride);
  }
  /**@{*/
  /** Equal when every option is. */
  bool
  operator==(const HeightFieldModelOptions & other) const
  {
    return Tied() == other.Tied();
  }
  bool
  operator!=(const HeightFieldModelOptions & other) const
  {
    return !(*this == other);
  }
  /**@}*/
};

/** Prints the options as `HeightScale 0, HeightOffset -1, ...` (for PrintSelf). */
inline std::ostream &
operator<<(std::ostream & os, const HeightFieldModelOptions & options)
{
  return os << "HeightScale " << options.HeightScale << " (0 = automatic), AutomaticHeightScaleInSpacings "
            << options.AutomaticHeightScaleInSpacings << ", HeightOffset " << options.HeightOffset
            << ", InvertIntensity " << options.InvertIntensity << ", Sphericity " << options.Sphericity
            << ", TargetNumberOfSpheres " << options.TargetNumberOfSpheres << " (0 = off), BottomSampleStride "
            << options.BottomSampleStride;
}

/** The stages that take grey and colour images to height-field unions and back (intensity
 * windows, the unions, planes, tracking, luminance and channels), shared by the morph, colour,
 * slice and image registration filters. */
namespace UnionOfSpheresImageStages
{

/** Seconds elapsed since `start`. */
inline double
SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/** Runs job(0) and job(1) side by side on `threader` (two work units at most, `workUnits` if fewer;
 * two independent unions gain more this way than from splitting each one's triangulation into
 * tiles, which costs overlap) and rethrows the first error as it was thrown. */
template <typename TJob>
void
RunTwoSideBySide(MultiThreaderBase * threader, unsigned int workUnits, const TJob & job)
{
  std::exception_ptr errors[2];
  threader->SetNumberOfWorkUnits(std::min(2u, workUnits));
  threader->ParallelizeArray(
    0,
    2,
    [&](SizeValueType j) {
      try
      {
        job(j);
      }
      catch (...)
      {
        errors[j] = std::current_exception();
      }
    },
    nullptr);
  for (const auto & error : errors)
  {
    if (error)
    {
      std::rethrow_exception(error);
    }
  }
}

/** A blended value as a pixel: integer types rounded and clamped to their range. */
template <typename TPixel>
TPixel
ToPixel(double value)
{
  if constexpr (std::is_integral<TPixel>::value)
  {
    const double lo = static_cast<double>(NumericTraits<TPixel>::NonpositiveMin());
    const double hi = static_cast<double>(NumericTraits<TPixel>::max());
    return static_cast<TPixel>(std::min(hi, std::max(lo, std::round(value))));
  }
  else
  {
    return static_cast<TPixel>(value);
  }
}

/** The joint intensity range (minimum, maximum) of images: one window for all of them, so equal
 * intensities give equal heights. */
template <typename TImage>
std::pair<double, double>
JointIntensityRange(std::initializer_list<const TImage *> images)
{
  double lo = NumericTraits<double>::max();
  double hi = NumericTraits<double>::NonpositiveMin();
  for (const TImage * image : images)
  {
    const auto range = MinimumMaximumImageCalculator<TImage>::New();
    range->SetImage(image);
    range->Compute();
    lo = std::min(lo, static_cast<double>(range->GetMinimum()));
    hi = std::max(hi, static_cast<double>(range->GetMaximum()));
  }
  return { lo, hi };
}

/** The simplified height-field union of a 2D grey image with the intensity window [lo, hi], built
 * on `workUnits` work units (1 inside another threader's job); the seconds of building and of
 * simplifying are added to the two counters. */
template <typename TImage>
typename UnionOfSpheres<double, 3>::Pointer
BuildHeightFieldUnion(const TImage * image, double lo, double hi, const HeightFieldModelOptions & options,
                      unsigned int workUnits, double & buildSeconds, double & simplifySeconds)
{
  using UnionOfSpheresType = UnionOfSpheres<double, 3>;
  auto       start = std::chrono::steady_clock::now();
  const auto builder = ImageToUnionOfSpheresFilter<TImage, UnionOfSpheresType>::New();
  builder->SetInput(image);
  double meanSpacing = 0.0;
  for (unsigned int d = 0; d < TImage::ImageDimension; ++d)
  {
    meanSpacing += image->GetSpacing()[d];
  }
  meanSpacing /= TImage::ImageDimension;
  // 0 is automatic; anything else goes to the builder, which refuses a negative scale.
  builder->SetHeightScale(options.HeightScale != 0.0 ? options.HeightScale
                                                     : options.AutomaticHeightScaleInSpacings * meanSpacing);
  builder->SetHeightOffset(options.HeightOffset);
  builder->SetInvertIntensity(options.InvertIntensity);
  builder->SetIntensityWindow(lo, hi);
  builder->SetBottomSampleStride(options.BottomSampleStride);
  builder->SetNumberOfWorkUnits(workUnits);
  builder->Update();
  buildSeconds += SecondsSince(start);

  start = std::chrono::steady_clock::now();
  const auto simplifier = UnionOfSpheresSimplifyFilter<UnionOfSpheresType>::New();
  simplifier->SetInput(builder->GetOutput());
  simplifier->SetSphericity(options.Sphericity);
  simplifier->SetTargetNumberOfSpheres(options.TargetNumberOfSpheres);
  simplifier->Update();
  simplifySeconds += SecondsSince(start);
  typename UnionOfSpheresType::Pointer spheres = simplifier->GetOutput();
  spheres->DisconnectPipeline();
  return spheres;
}

/** The physical grid of a 2D image, as TrackDisplacements() takes it. */
template <typename TImage>
TrackingGrid
TrackingGridOf(const TImage * image)
{
  static_assert(TImage::ImageDimension == 2, "pixel tracking renders 2D images");
  TrackingGrid grid;
  const auto & region = image->GetLargestPossibleRegion();
  for (unsigned int d = 0; d < 2; ++d)
  {
    grid.Origin[d] = image->GetOrigin()[d];
    grid.Spacing[d] = image->GetSpacing()[d];
    grid.BufferIndex[d] = region.GetIndex(d);
    grid.BufferSize[d] = region.GetSize(d);
    for (unsigned int e = 0; e < 2; ++e)
    {
      grid.Direction[2 * d + e] = image->GetDirection()[d][e];
    }
  }
  return grid;
}

/** The rendered pixels of `region` (inside `movesRegion`, the region `moves` was tracked over):
 * (1 - t) A(pA) + t B(pB) at the tracked points (a side where the point is hidden, NaN in `moves`,
 * takes the other side's sample), or the plain blend (1 - t) A(p) + t B(p) where no sphere covers
 * the pixel, the point is hidden on both sides, a tracked point falls outside an image, or, with
 * `consistencyFallback`, the tracked samples disagree more than the plain ones. A, B and the output
 * share one grid. */
template <typename TImage>
void
BlendTracked(const TImage * a, const TImage * b, const InterpolateImageFunction<TImage, double> & interpolatorA,
             const InterpolateImageFunction<TImage, double> & interpolatorB, const std::vector<double> & moves,
             const typename TImage::RegionType & movesRegion, const typename TImage::RegionType & region, double t,
             bool consistencyFallback, TImage * output)
{
  using PointType = typename InterpolateImageFunction<TImage, double>::PointType;
  for (ImageRegionIteratorWithIndex<TImage> it(output, region); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    double       valueA = static_cast<double>(a->GetPixel(index));
    double       valueB = static_cast<double>(b->GetPixel(index));
    const auto   offset = static_cast<SizeValueType>(index[0] - movesRegion.GetIndex(0)) +
                        movesRegion.GetSize(0) * static_cast<SizeValueType>(index[1] - movesRegion.GetIndex(1));
    const double * move = &moves[4 * offset];
    const bool     seenInA = !std::isnan(move[0]);
    const bool     seenInB = !std::isnan(move[2]);
    if (seenInA || seenInB)
    {
      PointType p;
      output->TransformIndexToPhysicalPoint(index, p);
      // The tracked sample of one side, or nothing when its point is hidden or off the image.
      const auto sample =
        [&p](const InterpolateImageFunction<TImage, double> & interpolator, const double * shift, double & value) {
          PointType q = p;
          q[0] += shift[0];
          q[1] += shift[1];
          if (std::isnan(shift[0]) || !interpolator.IsInsideBuffer(q))
          {
            return false;
          }
          value = interpolator.Evaluate(q);
          return true;
        };
      double     trackedA = 0.0;
      double     trackedB = 0.0;
      const bool inA = sample(interpolatorA, move, trackedA);
      const bool inB = sample(interpolatorB, move + 2, trackedB);
      // A side whose point is hidden takes the other side's sample; a seen point off its image
      // leaves the plain blend.
      if ((inA || !seenInA) && (inB || !seenInB))
      {
        trackedA = inA ? trackedA : trackedB;
        trackedB = inB ? trackedB : trackedA;
        if (!consistencyFallback || std::abs(trackedA - trackedB) <= std::abs(valueA - valueB))
        {
          valueA = trackedA;
          valueB = trackedB;
        }
      }
    }
    it.Set(ToPixel<typename TImage::PixelType>((1.0 - t) * valueA + t * valueB));
  }
}

/** A 2D image's pixels (its largest region) as floats, for the correspondence field. */
template <typename TImage>
PlaneImage
PlaneOf(const TImage * image)
{
  static_assert(TImage::ImageDimension == 2, "a plane is a 2D image");
  const auto & region = image->GetLargestPossibleRegion();
  PlaneImage   plane;
  plane.Width = region.GetSize(0);
  plane.Height = region.GetSize(1);
  plane.Pixels.reserve(region.GetNumberOfPixels());
  for (ImageRegionConstIterator<TImage> it(image, region); !it.IsAtEnd(); ++it)
  {
    plane.Pixels.push_back(static_cast<float>(it.Get()));
  }
  return plane;
}

/** The matched pairs of two height-field unions as samples of the midpoint field between their
 * images: at the midpoint of the two centres, the in-plane move from A's centre to B's, both in
 * buffer pixels (`toBuffer(physical centre, buffer position)`, the first two coordinates), weighted
 * 1 / (1 + cost / median cost) so that poor matches pull less. Pairs with a missing side give none. */
template <typename TToBuffer>
std::vector<FieldSample>
FieldSamplesOf(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching,
               const TToBuffer & toBuffer)
{
  std::vector<double> costs;
  for (const SpherePair & pair : matching.Pairs)
  {
    if (pair.A != SpherePair::None && pair.B != SpherePair::None)
    {
      costs.push_back(pair.Cost);
    }
  }
  std::vector<FieldSample> samples;
  if (costs.empty())
  {
    return samples;
  }
  const auto middle = costs.begin() + static_cast<std::ptrdiff_t>(costs.size() / 2);
  std::nth_element(costs.begin(), middle, costs.end());
  const double typicalCost = std::max(*middle, 1e-12);
  samples.reserve(costs.size());
  for (const SpherePair & pair : matching.Pairs)
  {
    if (pair.A == SpherePair::None || pair.B == SpherePair::None)
    {
      continue;
    }
    double inA[2];
    double inB[2];
    toBuffer(&a.Centers[a.Dimension * pair.A], inA);
    toBuffer(&b.Centers[b.Dimension * pair.B], inB);
    FieldSample sample;
    for (unsigned int d = 0; d < 2; ++d)
    {
      sample.Position[d] = 0.5 * (inA[d] + inB[d]);
      sample.Displacement[d] = inB[d] - inA[d];
    }
    sample.Weight = 1.0 / (1.0 + pair.Cost / typicalCost);
    samples.push_back(sample);
  }
  return samples;
}

/** The region of a 2D image as TrackDisplacements() takes it. */
template <typename TRegion>
void
RegionBounds(const TRegion & region, IndexValueType index[2], SizeValueType size[2])
{
  for (unsigned int d = 0; d < 2; ++d)
  {
    index[d] = region.GetIndex(d);
    size[d] = region.GetSize(d);
  }
}

/** The luminance of a colour pixel: 0.299 R + 0.587 G + 0.114 B (ITU-R BT.601) for three channels,
 * the channels' mean otherwise. */
template <typename TPixel>
double
LuminanceOf(const TPixel & pixel)
{
  const unsigned int channels = NumericTraits<TPixel>::GetLength(pixel);
  if (channels == 3)
  {
    return 0.299 * static_cast<double>(pixel[0]) + 0.587 * static_cast<double>(pixel[1]) +
           0.114 * static_cast<double>(pixel[2]);
  }
  double sum = 0.0;
  for (unsigned int c = 0; c < channels; ++c)
  {
    sum += static_cast<double>(pixel[c]);
  }
  return sum / channels;
}

/** A scalar image on the grid of `image` (its largest region) holding value(pixel) for each of its
 * pixels: a colour image's luminance or one channel. */
template <typename TScalarImage, typename TImage, typename TValue>
typename TScalarImage::Pointer
ScalarImageOf(const TImage * image, const TValue & value)
{
  auto scalar = TScalarImage::New();
  scalar->CopyInformation(image);
  scalar->SetRegions(image->GetLargestPossibleRegion());
  scalar->Allocate();
  ImageRegionIterator<TScalarImage> out(scalar, scalar->GetLargestPossibleRegion());
  for (ImageRegionConstIterator<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it, ++out)
  {
    out.Set(static_cast<typename TScalarImage::PixelType>(value(it.Get())));
  }
  return scalar;
}

} // namespace UnionOfSpheresImageStages
} // end namespace itk

#endif
