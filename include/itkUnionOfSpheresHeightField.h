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
#ifndef itkUnionOfSpheresHeightField_h
#define itkUnionOfSpheresHeightField_h

#include "itkUnionOfSpheresDelaunay.h"

namespace itk
{

/** \brief A height field on a regular 2D grid, as plain arrays: what ImageToUnionOfSpheresFilter
 * makes of a grey image before it becomes spheres (see ComputeHeightFieldSpheres()).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT HeightFieldArrays
{
  /** Pixels along x, at least 2. */
  SizeValueType Columns{ 0 };
  /** Pixels along y, at least 2. */
  SizeValueType Rows{ 0 };
  /** Pixel spacing along x, > 0. */
  double ColumnSpacing{ 1.0 };
  /** Pixel spacing along y, > 0. */
  double RowSpacing{ 1.0 };
  /** Columns x Rows heights (x fastest), each >= 0: the height of the field over the pixel (at 0
   * its top and bottom samples coincide). */
  std::vector<double> Heights{};
  /** Columns x Rows flags: the pixels that belong to the field (the others are left out). */
  std::vector<bool> InMask{};
};

/** \brief How ComputeHeightFieldSpheres() samples the boundary of the volume under a height field.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT HeightFieldSampling
{
  /** Largest height step between wall samples, > 0. */
  double WallStep{ 1.0 };
  /** Bottom samples under every n-th pixel along x and y (>= 1), and under every border pixel. */
  SizeValueType BottomStride{ 2 };
  /** Whether the walls between neighbouring pixels (and at the border) are sampled. */
  bool WallSampling{ true };
  /** More boundary points than this throw std::length_error before they are made; 0: no limit. */
  SizeValueType MaximumNumberOfBoundaryPoints{ 0 };
};

/** \brief What ComputeHeightFieldSpheres() found.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT HeightFieldSpheres
{
  /** The kept spheres, their neighbours and the triangulation's figures. */
  DelaunaySpheres Delaunay{};
  /** Boundary samples triangulated. */
  SizeValueType NumberOfBoundaryPoints{ 0 };
  /** Seconds spent sampling the boundary. */
  double SamplingSeconds{ 0.0 };
};

/** \brief The spheres of the volume under a height field (Tam and Fournier's height-field unions).
 *
 * The boundary of the volume between the image plane and the field is sampled (a top point over
 * every pixel, bottom points under every BottomStride-th pixel and under the border, walls between
 * neighbouring tops and down the border at most WallStep apart in height) in the field's own frame
 * (pixel (0, 0) at the origin, x and y along the grid). The samples are triangulated
 * (ComputeDelaunaySpheres(), in tiles on `threader` when given) and the spheres whose centres lie
 * over a pixel quad of the mask and under the bilinear field are kept. Deterministic for any number
 * of work units. `progress`, if set, is called with a fraction in [0, 1]. Throws std::length_error
 * when the samples would exceed MaximumNumberOfBoundaryPoints.
 */
UnionOfSpheres_EXPORT HeightFieldSpheres
ComputeHeightFieldSpheres(const HeightFieldArrays & field, const HeightFieldSampling & sampling,
                          MultiThreaderBase * threader, const std::function<void(float)> & progress = {});

} // end namespace itk

#endif
