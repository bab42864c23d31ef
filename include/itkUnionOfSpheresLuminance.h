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
#ifndef itkUnionOfSpheresLuminance_h
#define itkUnionOfSpheresLuminance_h

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkNumericTraits.h"

namespace itk
{

/** The colour filters' scalar images: a colour image's luminance, or one of its channels. */
namespace UnionOfSpheresImageStages
{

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
