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
#ifndef itkUnionOfSpheresPointSetToPointSetMetricv4_hxx
#define itkUnionOfSpheresPointSetToPointSetMetricv4_hxx

#include "itkUnionOfSpheresPointSetToPointSetMetricv4.h"
#include <limits>

namespace itk
{

template <typename TFixedPointSet, typename TMovingPointSet, typename TInternalComputationValueType>
UnionOfSpheresPointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet,
                                         TInternalComputationValueType>::UnionOfSpheresPointSetToPointSetMetricv4()
{
  // The fixed radii arrive as the point data of each fixed point.
  this->m_UsePointSetData = true;
}

template <typename TFixedPointSet, typename TMovingPointSet, typename TInternalComputationValueType>
auto
UnionOfSpheresPointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet, TInternalComputationValueType>::FindPartner(
  const PointType & point, double radius, PointType & partner) const -> MeasureType
{
  typename Superclass::NeighborsIdentifierType neighbors;
  this->m_MovingTransformedPointsLocator->FindClosestNPoints(point, m_NumberOfNeighbors, neighbors);
  const auto * radii = this->m_MovingPointSet->GetPointData();
  MeasureType  best = std::numeric_limits<MeasureType>::max();
  for (const auto id : neighbors)
  {
    const PointType candidate = this->m_MovingTransformedPointSet->GetPoint(id);
    const double    movingRadius = radii && radii->IndexExists(id) ? static_cast<double>(radii->ElementAt(id)) : 0.0;
    const double    cost =
      point.SquaredEuclideanDistanceTo(candidate) + m_RadiusWeight * (radius - movingRadius) * (radius - movingRadius);
    if (cost < best)
    {
      best = cost;
      partner = candidate;
    }
  }
  return best;
}

template <typename TFixedPointSet, typename TMovingPointSet, typename TInternalComputationValueType>
auto
UnionOfSpheresPointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet, TInternalComputationValueType>::
  GetLocalNeighborhoodValue(const PointType & point, const PixelType & pixel) const -> MeasureType
{
  PointType partner;
  return this->FindPartner(point, static_cast<double>(pixel), partner);
}

template <typename TFixedPointSet, typename TMovingPointSet, typename TInternalComputationValueType>
void
UnionOfSpheresPointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet, TInternalComputationValueType>::
  GetLocalNeighborhoodValueAndDerivative(const PointType & point, MeasureType & measure,
                                         LocalDerivativeType & localDerivative, const PixelType & pixel) const
{
  PointType partner;
  measure = this->FindPartner(point, static_cast<double>(pixel), partner);
  for (unsigned int d = 0; d < Superclass::PointDimension; ++d)
  {
    localDerivative[d] = 2.0 * (partner[d] - point[d]);
  }
}

template <typename TFixedPointSet, typename TMovingPointSet, typename TInternalComputationValueType>
void
UnionOfSpheresPointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet, TInternalComputationValueType>::PrintSelf(
  std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "RadiusWeight: " << m_RadiusWeight << std::endl;
  os << indent << "NumberOfNeighbors: " << m_NumberOfNeighbors << std::endl;
}

} // end namespace itk

#endif
