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
#ifndef itkBinaryImageToUnionOfSpheresFilter_hxx
#define itkBinaryImageToUnionOfSpheresFilter_hxx

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkUnionOfSpheresDelaunay.h"
#include "itkUnionOfSpheresImageFrame.h"
#include <cmath>
#include <vector>

namespace itk
{

template <typename TInputImage, typename TOutputUnionOfSpheres>
BinaryImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::BinaryImageToUnionOfSpheresFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
BinaryImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::GenerateData()
{
  constexpr unsigned int D = ImageDimension;
  const InputImageType * input = this->GetInput();
  OutputType *           output = this->GetOutput();
  output->Initialize();

  const UnionOfSpheresImageFrame<D> frame(input, 1);
  const auto                        region = input->GetLargestPossibleRegion();
  const auto &                      size = frame.GetSize();
  const auto &                      spacing = frame.GetSpacing();

  // Foreground mask (x fastest). Boundary samples lie on a lattice of nodes that refines the pixel
  // corners so that samples are at most the smallest spacing apart along every axis: with
  // anisotropic voxels, corners alone leave long faces unsampled and spheres bulge through them.
  SizeValueType pixelStride[D];
  SizeValueType nodeStride[D];
  SizeValueType refinement[D];
  SizeValueType numberOfPixels = 1;
  SizeValueType numberOfNodes = 1;
  for (unsigned int d = 0; d < D; ++d)
  {
    refinement[d] = static_cast<SizeValueType>(std::ceil(spacing[d] / frame.GetMinimumSpacing() - 1e-9));
    pixelStride[d] = numberOfPixels;
    nodeStride[d] = numberOfNodes;
    numberOfPixels *= size[d];
    numberOfNodes *= size[d] * refinement[d] + 1;
  }
  std::vector<bool> foreground(numberOfPixels, false);
  SizeValueType     foregroundCount = 0;
  for (ImageRegionConstIteratorWithIndex<InputImageType> it(input, region); !it.IsAtEnd(); ++it)
  {
    if (it.Get() == m_ForegroundValue)
    {
      SizeValueType i = 0;
      for (unsigned int d = 0; d < D; ++d)
      {
        i += (it.GetIndex()[d] - frame.GetStart()[d]) * pixelStride[d];
      }
      foreground[i] = true;
      ++foregroundCount;
    }
  }
  if (foregroundCount == 0)
  {
    m_NumberOfBoundaryPoints = 0;
    return;
  }
  this->UpdateProgress(0.05f);

  // Mark the nodes of every face between a foreground pixel and a background (or outside) one.
  std::vector<bool> boundaryNode(numberOfNodes, false);
  for (SizeValueType i = 0; i < numberOfPixels; ++i)
  {
    if (!foreground[i])
    {
      continue;
    }
    SizeValueType index[D];
    SizeValueType rest = i;
    for (unsigned int d = 0; d < D; ++d)
    {
      index[d] = rest % size[d];
      rest /= size[d];
    }
    for (unsigned int d = 0; d < D; ++d)
    {
      for (SizeValueType side = 0; side < 2; ++side)
      {
        const bool outsideNeighbor = side == 0 ? index[d] == 0 : index[d] + 1 == size[d];
        if (!outsideNeighbor && foreground[side == 0 ? i - pixelStride[d] : i + pixelStride[d]])
        {
          continue;
        }
        // The face normal to axis d: node (index[d] + side) * refinement[d] along d, and the
        // refinement[e] + 1 nodes of the pixel along every other axis e.
        SizeValueType facesNodes = 1;
        for (unsigned int e = 0; e < D; ++e)
        {
          facesNodes *= e == d ? 1 : refinement[e] + 1;
        }
        for (SizeValueType f = 0; f < facesNodes; ++f)
        {
          SizeValueType node = 0;
          SizeValueType restOfFace = f;
          for (unsigned int e = 0; e < D; ++e)
          {
            SizeValueType k = (index[e] + side) * refinement[e];
            if (e != d)
            {
              k = index[e] * refinement[e] + restOfFace % (refinement[e] + 1);
              restOfFace /= refinement[e] + 1;
            }
            node += k * nodeStride[e];
          }
          boundaryNode[node] = true;
        }
      }
    }
  }
  // Node k along axis d lies at (k / refinement - 0.5) * spacing in the local frame.
  std::vector<double> points;
  for (SizeValueType c = 0; c < numberOfNodes; ++c)
  {
    if (!boundaryNode[c])
    {
      continue;
    }
    SizeValueType rest = c;
    for (unsigned int d = 0; d < D; ++d)
    {
      const SizeValueType nodesAlong = size[d] * refinement[d] + 1;
      points.push_back((static_cast<double>(rest % nodesAlong) / refinement[d] - 0.5) * spacing[d]);
      rest /= nodesAlong;
    }
  }
  boundaryNode = {};
  m_NumberOfBoundaryPoints = points.size() / D;
  this->UpdateProgress(0.1f);

  // Inside the object: every pixel whose closed square holds the centre is foreground (on a face,
  // the pixels of both sides must be).
  const auto inside = [&](const double * c) {
    SizeValueType low[D];
    SizeValueType high[D];
    for (unsigned int d = 0; d < D; ++d)
    {
      const double u = c[d] / spacing[d] + 0.5; // pixel k covers [k, k + 1)
      if (!(u > 0.0 && u < static_cast<double>(size[d])))
      {
        return false;
      }
      const double k = std::floor(u);
      const bool   onFace = (u - k) < 1e-9 || (k + 1.0 - u) < 1e-9;
      const auto   nearest = static_cast<SizeValueType>(std::floor(u + 0.5));
      if (onFace && (nearest == 0 || nearest == size[d]))
      {
        return false; // on the image border: the far side is outside
      }
      low[d] = onFace ? nearest - 1 : static_cast<SizeValueType>(k);
      high[d] = onFace ? nearest : static_cast<SizeValueType>(k);
    }
    for (unsigned int mask = 0; mask < (1u << D); ++mask)
    {
      SizeValueType i = 0;
      for (unsigned int d = 0; d < D; ++d)
      {
        i += (((mask >> d) & 1u) ? high[d] : low[d]) * pixelStride[d];
      }
      if (!foreground[i])
      {
        return false;
      }
    }
    return true;
  };
  DelaunaySpheres spheres =
    ComputeDelaunaySpheres(D, points, inside, [this](float f) { this->UpdateProgress(0.1f + 0.85f * f); });
  points = {};

  output->ReserveSpheres(spheres.Spheres.GetNumberOfSpheres());
  for (SizeValueType s = 0; s < spheres.Spheres.GetNumberOfSpheres(); ++s)
  {
    const auto                     p = frame.LocalToPhysical(&spheres.Spheres.Centers[D * s]);
    typename OutputType::PointType center;
    for (unsigned int d = 0; d < D; ++d)
    {
      center[d] = p[d];
    }
    output->AddSphere(center, spheres.Spheres.Radii[s]);
  }
  output->SetNeighbors(std::move(spheres.Neighbors));
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputUnionOfSpheres>
void
BinaryImageToUnionOfSpheresFilter<TInputImage, TOutputUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent
     << "ForegroundValue: " << static_cast<typename NumericTraits<InputPixelType>::PrintType>(m_ForegroundValue)
     << std::endl;
  os << indent << "NumberOfBoundaryPoints: " << m_NumberOfBoundaryPoints << std::endl;
}

} // end namespace itk

#endif
