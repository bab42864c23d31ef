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
#ifndef itkUnionOfSpheresImageFrame_h
#define itkUnionOfSpheresImageFrame_h

#include "itkImageBase.h"
#include "itkMacro.h"
#include "itkUnionOfSpheresSphereArrays.h"
#include <algorithm>
#include <cmath>

namespace itk
{

/** \class UnionOfSpheresImageFrame
 * \brief The image's own frame: position = (index - StartIndex) * spacing, no origin or direction.
 *
 * Spheres are built in this frame and then placed by the rigid motion x = origin + D * (local +
 * StartIndex * spacing), which keeps spheres spheres. Requires an orthonormal direction matrix.
 *
 * \ingroup UnionOfSpheres
 */
template <unsigned int VDimension>
class UnionOfSpheresImageFrame
{
public:
  /**@{*/
  /** The image types the frame is taken from. */
  using ImageType = ImageBase<VDimension>;
  using IndexType = typename ImageType::IndexType;
  using SizeType = typename ImageType::SizeType;
  using SpacingType = typename ImageType::SpacingType;
  using PointType = typename ImageType::PointType;
  using DirectionType = typename ImageType::DirectionType;
  /**@}*/

  /** Frame of `image`'s largest possible region; throws if it is empty, smaller than
   * `minimumSize` pixels along some axis, or its direction is not orthonormal. */
  UnionOfSpheresImageFrame(const ImageType * image, SizeValueType minimumSize)
  {
    const auto region = image->GetLargestPossibleRegion();
    m_Start = region.GetIndex();
    m_Size = region.GetSize();
    m_Spacing = image->GetSpacing();
    m_Direction = image->GetDirection();
    // The physical position of the local frame's zero: the first pixel's centre.
    image->TransformIndexToPhysicalPoint(m_Start, m_Origin);
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      if (m_Size[d] < minimumSize)
      {
        itkGenericExceptionMacro("image of size " << m_Size << " is too small: at least " << minimumSize
                                                  << " pixels per axis are needed");
      }
      if (!(m_Spacing[d] > 0.0) || !std::isfinite(m_Spacing[d]))
      {
        itkGenericExceptionMacro("image spacing " << m_Spacing << " must be positive and finite");
      }
    }
    const auto product = m_Direction.GetVnlMatrix().transpose() * m_Direction.GetVnlMatrix();
    for (unsigned int i = 0; i < VDimension; ++i)
    {
      for (unsigned int j = 0; j < VDimension; ++j)
      {
        if (std::abs(product(i, j) - (i == j ? 1.0 : 0.0)) > 1e-6)
        {
          itkGenericExceptionMacro("image direction matrix is not orthonormal:\n" << m_Direction);
        }
      }
    }
  }

  /** Size of the region, in pixels. */
  const SizeType &
  GetSize() const
  {
    return m_Size;
  }
  /** Index of the region's first pixel. */
  const IndexType &
  GetStart() const
  {
    return m_Start;
  }
  /** The image's spacing. */
  const SpacingType &
  GetSpacing() const
  {
    return m_Spacing;
  }

  /** Mean of the spacings over the axes. */
  double
  GetMeanSpacing() const
  {
    double sum = 0.0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      sum += m_Spacing[d];
    }
    return sum / VDimension;
  }

  /** Smallest spacing over the axes. */
  double
  GetMinimumSpacing() const
  {
    double m = m_Spacing[0];
    for (unsigned int d = 1; d < VDimension; ++d)
    {
      m = std::min(m, m_Spacing[d]);
    }
    return m;
  }

  /** Physical position of a point given in the local frame (first VDimension coordinates). */
  PointType
  LocalToPhysical(const double * local) const
  {
    PointType p = m_Origin;
    for (unsigned int i = 0; i < VDimension; ++i)
    {
      for (unsigned int j = 0; j < VDimension; ++j)
      {
        p[i] += m_Direction(i, j) * local[j];
      }
    }
    return p;
  }

  /** Moves the centres of `spheres` from the local frame to physical space: the first VDimension
   * coordinates of each (a height field's height, the third of a 2D image's spheres, stays).
   * Throws if the spheres have fewer coordinates than the frame. */
  void
  PlaceCenters(SphereArrays & spheres) const
  {
    if (spheres.Dimension < VDimension || spheres.Centers.size() != spheres.Radii.size() * spheres.Dimension)
    {
      itkGenericExceptionMacro("PlaceCenters: " << spheres.Radii.size() << " spheres with " << spheres.Centers.size()
                                                << " coordinates in dimension " << spheres.Dimension
                                                << ", for a frame of dimension " << VDimension);
    }
    for (SizeValueType s = 0; s < spheres.GetNumberOfSpheres(); ++s)
    {
      double *        center = &spheres.Centers[s * spheres.Dimension];
      const PointType p = this->LocalToPhysical(center);
      std::copy(p.Begin(), p.End(), center);
    }
  }

private:
  IndexType     m_Start{};
  SizeType      m_Size{};
  SpacingType   m_Spacing{};
  PointType     m_Origin{};
  DirectionType m_Direction{};
};

} // end namespace itk

#endif
