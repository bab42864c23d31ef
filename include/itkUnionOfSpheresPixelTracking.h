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
#ifndef itkUnionOfSpheresPixelTracking_h
#define itkUnionOfSpheresPixelTracking_h

#include "itkImageRegionIteratorWithIndex.h"
#include "itkInterpolateImageFunction.h"
#include "itkUnionOfSpheresImageStages.h"
#include "itkUnionOfSpheresInterpolation.h"
#include <cmath>
#include <vector>

namespace itk
{

/** Pixel tracking (Tam & Fournier): the image grid and regions as TrackDisplacements() takes them,
 * and the blend of the two images at the tracked points. */
namespace UnionOfSpheresImageStages
{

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

} // namespace UnionOfSpheresImageStages
} // end namespace itk

#endif
