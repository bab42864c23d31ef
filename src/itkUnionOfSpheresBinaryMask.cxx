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
#include "itkUnionOfSpheresBinaryMask.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace itk
{
namespace
{

/** The mask's grid: pixel and boundary-node strides (x fastest), and the refinement of the pixel
 * corners into nodes along each axis. */
template <unsigned int VDimension>
struct MaskLattice
{
  explicit MaskLattice(const BinaryMaskArrays & mask)
  {
    const double minimumSpacing = *std::min_element(mask.Spacing, mask.Spacing + VDimension);
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      Size[d] = mask.Size[d];
      Spacing[d] = mask.Spacing[d];
      Refinement[d] = static_cast<SizeValueType>(std::ceil(Spacing[d] / minimumSpacing - 1e-9));
      PixelStride[d] = NumberOfPixels;
      NodeStride[d] = NumberOfNodes;
      NumberOfPixels *= Size[d];
      NumberOfNodes *= Size[d] * Refinement[d] + 1;
    }
  }

  SizeValueType Size[VDimension];
  double        Spacing[VDimension];
  SizeValueType Refinement[VDimension];
  SizeValueType PixelStride[VDimension];
  SizeValueType NodeStride[VDimension];
  SizeValueType NumberOfPixels{ 1 };
  SizeValueType NumberOfNodes{ 1 };
};

/** Marks the nodes of the face normal to axis d on side `side` (0: low, 1: high) of the pixel at
 * `index`: node (index[d] + side) * refinement along d, and the refinement + 1 nodes of the pixel
 * along every other axis. */
template <unsigned int VDimension>
void
MarkFace(const MaskLattice<VDimension> & lattice, const SizeValueType * index, unsigned int d, SizeValueType side,
         std::vector<bool> & boundaryNode)
{
  SizeValueType nodesOfFace = 1;
  for (unsigned int e = 0; e < VDimension; ++e)
  {
    nodesOfFace *= e == d ? 1 : lattice.Refinement[e] + 1;
  }
  for (SizeValueType f = 0; f < nodesOfFace; ++f)
  {
    SizeValueType node = 0;
    SizeValueType restOfFace = f;
    for (unsigned int e = 0; e < VDimension; ++e)
    {
      SizeValueType k = (index[e] + side) * lattice.Refinement[e];
      if (e != d)
      {
        k = index[e] * lattice.Refinement[e] + restOfFace % (lattice.Refinement[e] + 1);
        restOfFace /= lattice.Refinement[e] + 1;
      }
      node += k * lattice.NodeStride[e];
    }
    boundaryNode[node] = true;
  }
}

/** The boundary samples: the nodes of every face between a foreground pixel and a background (or
 * outside) one. Node k along axis d lies at (k / refinement - 0.5) * spacing. */
template <unsigned int VDimension>
std::vector<double>
SampleBoundary(const MaskLattice<VDimension> & lattice, const std::vector<bool> & foreground)
{
  std::vector<bool> boundaryNode(lattice.NumberOfNodes, false);
  for (SizeValueType i = 0; i < lattice.NumberOfPixels; ++i)
  {
    if (!foreground[i])
    {
      continue;
    }
    SizeValueType index[VDimension];
    SizeValueType rest = i;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      index[d] = rest % lattice.Size[d];
      rest /= lattice.Size[d];
    }
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      for (SizeValueType side = 0; side < 2; ++side)
      {
        const bool          outsideNeighbor = side == 0 ? index[d] == 0 : index[d] + 1 == lattice.Size[d];
        const SizeValueType neighbor = side == 0 ? i - lattice.PixelStride[d] : i + lattice.PixelStride[d];
        if (outsideNeighbor || !foreground[neighbor])
        {
          MarkFace(lattice, index, d, side, boundaryNode);
        }
      }
    }
  }
  std::vector<double> points;
  for (SizeValueType c = 0; c < lattice.NumberOfNodes; ++c)
  {
    if (!boundaryNode[c])
    {
      continue;
    }
    SizeValueType rest = c;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      const SizeValueType nodesAlong = lattice.Size[d] * lattice.Refinement[d] + 1;
      points.push_back((static_cast<double>(rest % nodesAlong) / lattice.Refinement[d] - 0.5) * lattice.Spacing[d]);
      rest /= nodesAlong;
    }
  }
  return points;
}

/** Whether a centre lies inside the object: every pixel whose closed square holds it is
 * foreground (on a face, the pixels of both sides must be). */
template <unsigned int VDimension>
bool
IsInside(const MaskLattice<VDimension> & lattice, const std::vector<bool> & foreground, const double * c)
{
  SizeValueType low[VDimension];
  SizeValueType high[VDimension];
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    const double u = c[d] / lattice.Spacing[d] + 0.5; // pixel k covers [k, k + 1)
    if (!(u > 0.0 && u < static_cast<double>(lattice.Size[d])))
    {
      return false;
    }
    const double k = std::floor(u);
    const bool   onFace = (u - k) < 1e-9 || (k + 1.0 - u) < 1e-9;
    const auto   nearest = static_cast<SizeValueType>(std::floor(u + 0.5));
    if (onFace && (nearest == 0 || nearest == lattice.Size[d]))
    {
      return false; // on the grid's border: the far side is outside
    }
    low[d] = onFace ? nearest - 1 : static_cast<SizeValueType>(k);
    high[d] = onFace ? nearest : static_cast<SizeValueType>(k);
  }
  for (unsigned int corner = 0; corner < (1u << VDimension); ++corner)
  {
    SizeValueType i = 0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      i += (((corner >> d) & 1u) ? high[d] : low[d]) * lattice.PixelStride[d];
    }
    if (!foreground[i])
    {
      return false;
    }
  }
  return true;
}

template <unsigned int VDimension>
BinaryMaskSpheres
ComputeMaskSpheres(const BinaryMaskArrays & mask, const std::function<void(float)> & progress)
{
  BinaryMaskSpheres result;
  result.Delaunay.Spheres.Dimension = VDimension;
  if (std::find(mask.Foreground.begin(), mask.Foreground.end(), true) == mask.Foreground.end())
  {
    return result;
  }
  const MaskLattice<VDimension> lattice(mask);
  std::vector<double>           points = SampleBoundary(lattice, mask.Foreground);
  result.NumberOfBoundaryPoints = points.size() / VDimension;
  if (progress)
  {
    progress(0.05f);
  }
  result.Delaunay = ComputeDelaunaySpheres(
    VDimension,
    points,
    [&](const double * c) { return IsInside(lattice, mask.Foreground, c); },
    [&progress](float f) {
      if (progress)
      {
        progress(0.05f + 0.95f * f);
      }
    });
  return result;
}

} // namespace

BinaryMaskSpheres
ComputeBinaryMaskSpheres(const BinaryMaskArrays & mask, const std::function<void(float)> & progress)
{
  if (mask.Dimension != 2 && mask.Dimension != 3)
  {
    throw std::invalid_argument("ComputeBinaryMaskSpheres: dimension must be 2 or 3");
  }
  SizeValueType numberOfPixels = 1;
  for (unsigned int d = 0; d < mask.Dimension; ++d)
  {
    if (mask.Size[d] == 0 || !(mask.Spacing[d] > 0.0 && std::isfinite(mask.Spacing[d])))
    {
      throw std::invalid_argument("ComputeBinaryMaskSpheres: every size must be at least 1 and every spacing positive");
    }
    numberOfPixels *= mask.Size[d];
  }
  if (mask.Foreground.size() != numberOfPixels)
  {
    throw std::invalid_argument("ComputeBinaryMaskSpheres: the flag count is not the grid's number of pixels");
  }
  return mask.Dimension == 2 ? ComputeMaskSpheres<2>(mask, progress) : ComputeMaskSpheres<3>(mask, progress);
}

} // end namespace itk
