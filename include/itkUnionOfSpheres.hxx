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
#ifndef itkUnionOfSpheres_hxx
#define itkUnionOfSpheres_hxx

#include "itkUnionOfSpheres.h"

namespace itk
{

template <typename TCoordinate, unsigned int VDimension>
UnionOfSpheres<TCoordinate, VDimension>::UnionOfSpheres()
{
  this->SetPoints(Superclass::PointsContainer::New());
  this->SetPointData(Superclass::PointDataContainer::New());
}

template <typename TCoordinate, unsigned int VDimension>
auto
UnionOfSpheres<TCoordinate, VDimension>::AddSphere(const PointType & center, CoordinateType radius) -> PointIdentifier
{
  const PointIdentifier id = this->GetNumberOfPoints();
  this->GetPoints()->push_back(center);
  this->GetPointData()->push_back(radius);
  return id;
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::AddSpheres(const SphereArrays & spheres)
{
  if (spheres.Dimension != VDimension || spheres.Centers.size() != spheres.Radii.size() * VDimension)
  {
    itkExceptionMacro("AddSpheres: " << spheres.Radii.size() << " spheres with " << spheres.Centers.size()
                                     << " coordinates in dimension " << spheres.Dimension
                                     << ", for a union of dimension " << VDimension);
  }
  this->ReserveSpheres(this->GetNumberOfSpheres() + spheres.Radii.size());
  for (SizeValueType s = 0; s < spheres.Radii.size(); ++s)
  {
    PointType center;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      center[d] = spheres.Centers[s * VDimension + d];
    }
    this->AddSphere(center, spheres.Radii[s]);
  }
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::ReserveSpheres(PointIdentifier n)
{
  this->GetPoints()->reserve(n);
  this->GetPointData()->reserve(n);
}

template <typename TCoordinate, unsigned int VDimension>
SphereArrays
UnionOfSpheres<TCoordinate, VDimension>::GetSphereArrays() const
{
  SphereArrays arrays;
  arrays.Dimension = VDimension;
  arrays.Centers.reserve(this->GetNumberOfSpheres() * VDimension);
  arrays.Radii.reserve(this->GetNumberOfSpheres());
  for (PointIdentifier s = 0; s < this->GetNumberOfSpheres(); ++s)
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      arrays.Centers.push_back(this->GetCenter(s)[d]);
    }
    arrays.Radii.push_back(this->GetRadius(s));
  }
  return arrays;
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::SetNeighbors(UnionOfSpheresIndexLists neighbors)
{
  if (neighbors.GetNumberOfLists() != 0 && neighbors.GetNumberOfLists() != this->GetNumberOfSpheres())
  {
    itkExceptionMacro("SetNeighbors: " << neighbors.GetNumberOfLists() << " lists for " << this->GetNumberOfSpheres()
                                       << " spheres");
  }
  m_Neighbors = std::move(neighbors);
  this->Modified();
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::SetProvenance(UnionOfSpheresIndexLists provenance)
{
  if (provenance.GetNumberOfLists() != 0 && provenance.GetNumberOfLists() != this->GetNumberOfSpheres())
  {
    itkExceptionMacro("SetProvenance: " << provenance.GetNumberOfLists() << " lists for " << this->GetNumberOfSpheres()
                                        << " spheres");
  }
  m_Provenance = std::move(provenance);
  this->Modified();
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::Initialize()
{
  Superclass::Initialize();
  this->SetPoints(Superclass::PointsContainer::New());
  this->SetPointData(Superclass::PointDataContainer::New());
  m_Neighbors.Clear();
  m_Provenance.Clear();
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::Graft(const DataObject * data)
{
  Superclass::Graft(data);
  if (const auto * other = dynamic_cast<const Self *>(data))
  {
    m_Neighbors = other->m_Neighbors;
    m_Provenance = other->m_Provenance;
  }
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::DataHasBeenGenerated()
{
  this->m_NumberOfRegions = this->m_RequestedNumberOfRegions;
  this->m_BufferedRegion = this->m_RequestedRegion;
  Superclass::DataHasBeenGenerated();
}

template <typename TCoordinate, unsigned int VDimension>
void
UnionOfSpheres<TCoordinate, VDimension>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfSpheres: " << this->GetNumberOfSpheres() << std::endl;
  os << indent << "NeighborLists: " << m_Neighbors.GetNumberOfLists() << " (" << m_Neighbors.Items.size() << " entries)"
     << std::endl;
  os << indent << "ProvenanceLists: " << m_Provenance.GetNumberOfLists() << " (" << m_Provenance.Items.size()
     << " entries)" << std::endl;
}

} // end namespace itk

#endif
