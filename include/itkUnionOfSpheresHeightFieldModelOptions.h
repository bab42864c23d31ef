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
#ifndef itkUnionOfSpheresHeightFieldModelOptions_h
#define itkUnionOfSpheresHeightFieldModelOptions_h

#include "itkIntTypes.h"
#include <ostream>
#include <tuple>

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
} // end namespace itk

#endif
