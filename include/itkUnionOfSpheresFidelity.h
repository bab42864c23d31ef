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
#ifndef itkUnionOfSpheresFidelity_h
#define itkUnionOfSpheresFidelity_h

#include "itkImageRegionConstIterator.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresToImageFilter.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace itk
{

/** \brief How well a union of spheres reproduces the image it was built from.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheresFidelity
{
  /** Grey: fraction of pixels under the union. Binary: fraction of object pixels inside it. */
  double Coverage{ 0.0 };
  /** Grey: RMSE of the union's height, mapped back to intensity, against the windowed image,
   * over the covered pixels (intensity units). */
  double HeightRMSE{ 0.0 };
  /** Binary: pixels inside the union / object pixels. */
  double AreaRatio{ 0.0 };
};

/** Rasterises the union of a height field onto the image's grid and compares it with the image,
 * using the intensity mapping of the filter that built it (after its update). */
template <typename TImage, typename TUnionOfSpheres>
UnionOfSpheresFidelity
MeasureHeightFieldFidelity(const TImage * image, const ImageToUnionOfSpheresFilter<TImage, TUnionOfSpheres> * builder,
                           const TUnionOfSpheres * spheres)
{
  using HeightImageType = Image<double, TImage::ImageDimension>;
  auto rasteriser = UnionOfSpheresToImageFilter<TUnionOfSpheres, HeightImageType>::New();
  rasteriser->SetInput(spheres);
  rasteriser->SetOutputParametersFromImage(image);
  rasteriser->SetOutsideValue(std::numeric_limits<double>::quiet_NaN());
  rasteriser->Update();

  const double                              lo = builder->GetIntensityWindowMinimum();
  const double                              hi = builder->GetIntensityWindowMaximum();
  const auto *                              mask = builder->GetMaskImage();
  SizeValueType                             pixels = 0;
  SizeValueType                             covered = 0;
  double                                    sum2 = 0.0;
  const auto                                region = image->GetLargestPossibleRegion();
  ImageRegionConstIteratorWithIndex<TImage> it(image, region);
  ImageRegionConstIterator<HeightImageType> ht(rasteriser->GetOutput(), region);
  for (; !it.IsAtEnd(); ++it, ++ht)
  {
    if (mask && mask->GetPixel(it.GetIndex()) == 0)
    {
      continue;
    }
    ++pixels;
    if (std::isnan(ht.Get()))
    {
      continue;
    }
    ++covered;
    const double truth = std::min(hi, std::max(lo, static_cast<double>(it.Get())));
    const double error = builder->HeightToIntensity(ht.Get()) - truth;
    sum2 += error * error;
  }
  UnionOfSpheresFidelity result;
  result.Coverage = pixels ? static_cast<double>(covered) / pixels : 0.0;
  result.HeightRMSE = covered ? std::sqrt(sum2 / covered) : 0.0;
  return result;
}

/** Rasterises the union of a binary object onto the image's grid and compares it with the pixels
 * equal to `foreground`. */
template <typename TImage, typename TUnionOfSpheres>
UnionOfSpheresFidelity
MeasureBinaryFidelity(const TImage * image, typename TImage::PixelType foreground, const TUnionOfSpheres * spheres)
{
  using InsideImageType = Image<unsigned char, TImage::ImageDimension>;
  auto rasteriser = UnionOfSpheresToImageFilter<TUnionOfSpheres, InsideImageType>::New();
  rasteriser->SetInput(spheres);
  rasteriser->SetOutputParametersFromImage(image);
  rasteriser->Update();

  SizeValueType                             objectPixels = 0;
  SizeValueType                             insideUnion = 0;
  SizeValueType                             objectInside = 0;
  const auto                                region = image->GetLargestPossibleRegion();
  ImageRegionConstIterator<TImage>          it(image, region);
  ImageRegionConstIterator<InsideImageType> rt(rasteriser->GetOutput(), region);
  for (; !it.IsAtEnd(); ++it, ++rt)
  {
    const bool object = it.Get() == foreground;
    const bool inside = rt.Get() != 0;
    objectPixels += object;
    insideUnion += inside;
    objectInside += object && inside;
  }
  UnionOfSpheresFidelity result;
  result.Coverage = objectPixels ? static_cast<double>(objectInside) / objectPixels : 0.0;
  result.AreaRatio = objectPixels ? static_cast<double>(insideUnion) / objectPixels : 0.0;
  return result;
}

} // end namespace itk

#endif
