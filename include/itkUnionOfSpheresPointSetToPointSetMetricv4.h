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
#ifndef itkUnionOfSpheresPointSetToPointSetMetricv4_h
#define itkUnionOfSpheresPointSetToPointSetMetricv4_h

#include "itkPointSetToPointSetMetricv4.h"

namespace itk
{

/** \class UnionOfSpheresPointSetToPointSetMetricv4
 * \brief The sphere-matching cost between two unions of spheres as an ITK v4 point-set metric.
 *
 * Each fixed sphere (centre p and radius r, its point data), mapped into the virtual domain, is
 * paired with the moving sphere (centre m, radius s, mapped by the moving transform) of least
 * cost |p - m|^2 + RadiusWeight * (r - s)^2, among its NumberOfNeighbors nearest moving centres;
 * the metric is the mean of those costs, its derivative the one of |p - m|^2 (2 (m - p) per fixed
 * sphere, in the convention of EuclideanDistancePointSetToPointSetMetricv4). These are the position
 * and radius terms of UnionOfSpheresMatcher's cost, with nearest instead of one-to-one partners
 * (as UnionOfSpheresRegistrationMethod uses them), so it works with ITK's v4 optimizers and with
 * ImageRegistrationMethodv4's point-set interface. Point sets without point data count as radius
 * 0 (the metric is then the mean squared distance to the nearest point). Thread-safe: the local
 * value and derivative only read the moving points' locator.
 *
 * ITK 5.2's point-set metrics keep transformed points in the default PointSet type (float
 * coordinates), so the point sets must be of that type: PointSet<double, D>, radii as point data.
 * UnionOfSpheresToMetricPointSet() copies a union of spheres into one.
 *
 * Parameters (defaults): RadiusWeight (1, >= 0), NumberOfNeighbors (8, >= 1; more is exact for
 * larger radius weights, slower).
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998. V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres".
 *
 * \ingroup UnionOfSpheres
 */
template <typename TFixedPointSet, typename TMovingPointSet = TFixedPointSet,
          typename TInternalComputationValueType = double>
class ITK_TEMPLATE_EXPORT UnionOfSpheresPointSetToPointSetMetricv4
  : public PointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet, TInternalComputationValueType>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresPointSetToPointSetMetricv4);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresPointSetToPointSetMetricv4;
  using Superclass = PointSetToPointSetMetricv4<TFixedPointSet, TMovingPointSet, TInternalComputationValueType>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresPointSetToPointSetMetricv4, PointSetToPointSetMetricv4);

  using typename Superclass::MeasureType;
  using typename Superclass::LocalDerivativeType;
  using typename Superclass::PointType;
  using typename Superclass::PixelType;

  /**@{*/
  /** Weight of the radius term (r - s)^2 in the cost, >= 0 (default 1). */
  itkSetMacro(RadiusWeight, double);
  itkGetConstMacro(RadiusWeight, double);
  /**@}*/
  /**@{*/
  /** Nearest moving centres among which each fixed sphere's cheapest partner is sought, >= 1
   * (default 8). */
  itkSetMacro(NumberOfNeighbors, unsigned int);
  itkGetConstMacro(NumberOfNeighbors, unsigned int);
  /**@}*/

  /** The cost of the fixed sphere at `point` (radius in `pixel`) with its cheapest moving partner. */
  MeasureType
  GetLocalNeighborhoodValue(const PointType & point, const PixelType & pixel) const override;

  /** That cost and its derivative with respect to the point, 2 (m - p). */
  void
  GetLocalNeighborhoodValueAndDerivative(const PointType & point, MeasureType & measure,
                                         LocalDerivativeType & localDerivative, const PixelType & pixel) const override;

protected:
  UnionOfSpheresPointSetToPointSetMetricv4();
  ~UnionOfSpheresPointSetToPointSetMetricv4() override = default;
  /** Only the moving points are searched. */
  bool
  RequiresFixedPointsLocator() const override
  {
    return false;
  }
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** The cheapest partner of a mapped fixed sphere: its moving centre and the cost. */
  MeasureType
  FindPartner(const PointType & point, double radius, PointType & partner) const;

  double       m_RadiusWeight{ 1.0 };
  unsigned int m_NumberOfNeighbors{ 8 };
};

/** The centres of a union of spheres as a PointSet<double, D> with the radii as point data: the point
 * set type the v4 point-set metrics of ITK 5.2 take. */
template <typename TUnionOfSpheres>
typename PointSet<double, TUnionOfSpheres::PointDimension>::Pointer
UnionOfSpheresToMetricPointSet(const TUnionOfSpheres * spheres)
{
  using PointSetType = PointSet<double, TUnionOfSpheres::PointDimension>;
  auto points = PointSetType::New();
  for (typename TUnionOfSpheres::PointIdentifier i = 0; i < spheres->GetNumberOfSpheres(); ++i)
  {
    typename PointSetType::PointType point;
    point.CastFrom(spheres->GetCenter(i));
    points->SetPoint(i, point);
    points->SetPointData(i, spheres->GetRadius(i));
  }
  return points;
}

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresPointSetToPointSetMetricv4.hxx"
#endif

#endif
