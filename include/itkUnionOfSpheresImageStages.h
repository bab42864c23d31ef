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
#include "itkDataObject.h"
#include "itkInterpolateImageFunction.h"
#include "itkUnionOfSpheresCorrespondenceField.h"
#include "itkUnionOfSpheresHeightFieldModelOptions.h"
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

/** The stages that take grey images to height-field unions and planes and back (intensity
 * windows, the unions, the planes and samples of the correspondence field), shared by the morph,
 * colour, slice and image registration filters; pixel tracking's are in
 * itkUnionOfSpheresPixelTracking.h, the colour filters' in itkUnionOfSpheresLuminance.h. */
namespace UnionOfSpheresImageStages
{

/** Seconds elapsed since `start`. */
inline double
SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/** Creates, on the calling thread, the ITK globals that the pipelines a job builds and updates read
 * on their first use (DataObject's GlobalReleaseDataFlag, Object's GlobalWarningDisplay). ITK 5.2
 * creates a global at its first read without a lock (itkSingleton.h), so two worker threads that
 * read one first at the same moment leak a copy (LeakSanitizer saw it, once in some hundred runs). */
inline void
CreateGlobalsBeforeThreads()
{
  static_cast<void>(DataObject::GetGlobalReleaseDataFlag());
  static_cast<void>(Object::GetGlobalWarningDisplay());
}

/** Runs job(0) and job(1) side by side on `threader` (two work units at most, `workUnits` if fewer;
 * two independent unions gain more this way than from splitting each one's triangulation into
 * tiles, which costs overlap) and rethrows the first error as it was thrown. */
template <typename TJob>
void
RunTwoSideBySide(MultiThreaderBase * threader, unsigned int workUnits, const TJob & job)
{
  CreateGlobalsBeforeThreads();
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

} // namespace UnionOfSpheresImageStages
} // end namespace itk

#endif
