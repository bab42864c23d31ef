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
#ifndef itkUnionOfSpheresBinaryMask_h
#define itkUnionOfSpheresBinaryMask_h

#include "itkUnionOfSpheresDelaunay.h"

namespace itk
{

/** \brief A binary mask on a regular 2D or 3D grid, as plain arrays: what
 * BinaryImageToUnionOfSpheresFilter makes of its image before it becomes spheres (see
 * ComputeBinaryMaskSpheres()).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT BinaryMaskArrays
{
  /** 2 or 3. */
  unsigned int Dimension{ 2 };
  /** Pixels along each axis (the first Dimension entries), each at least 1. */
  SizeValueType Size[3]{ 0, 0, 0 };
  /** Pixel spacing along each axis (the first Dimension entries), each > 0. */
  double Spacing[3]{ 1.0, 1.0, 1.0 };
  /** One flag per pixel, x fastest: the pixels of the object. */
  std::vector<bool> Foreground{};
};

/** \brief What ComputeBinaryMaskSpheres() found.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT BinaryMaskSpheres
{
  /** The kept spheres (centres in the mask's own frame) and their neighbours. */
  DelaunaySpheres Delaunay{};
  /** Boundary samples triangulated. */
  SizeValueType NumberOfBoundaryPoints{ 0 };
};

/** \brief The spheres of the object of a binary mask (Ranjan and Fournier's binary unions).
 *
 * The object is the union of its pixel squares (voxel boxes), in the mask's own frame: pixel
 * (0, 0[, 0]) centred at the origin, axes along the grid. Its boundary is sampled on the faces
 * between the object and the rest (the grid's border counts as outside), on a lattice of nodes that
 * refines the pixel corners so that samples are at most the smallest spacing apart along every
 * axis: with anisotropic pixels, corners alone leave long faces unsampled and spheres bulge through
 * them. The samples are triangulated (ComputeDelaunaySpheres()) and the spheres whose centres lie
 * inside the object are kept; a centre on a pixel face is inside only if the pixels of both sides
 * are. A mask without foreground gives no spheres. `progress`, if set, is called with a fraction in
 * [0, 1]. Throws std::invalid_argument for a dimension other than 2 or 3, an empty grid, a
 * spacing that is not positive or a flag count that is not the grid's.
 */
UnionOfSpheres_EXPORT BinaryMaskSpheres
ComputeBinaryMaskSpheres(const BinaryMaskArrays & mask, const std::function<void(float)> & progress = {});

} // end namespace itk

#endif
