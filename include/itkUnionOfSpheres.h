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
#ifndef itkUnionOfSpheres_h
#define itkUnionOfSpheres_h

#include "itkPointSet.h"
#include "itkDefaultStaticMeshTraits.h"
#include "itkUnionOfSpheresIndexLists.h"
#include "itkUnionOfSpheresSphereArrays.h"

namespace itk
{

/** \class UnionOfSpheres
 * \brief A union of spheres: a PointSet of sphere centres whose point data are the radii.
 *
 * Centres are in physical space, so ITK's point-set tools (transforms, metrics, MeshFileWriter)
 * work on a union of spheres directly. Besides the points and radii it holds, in compact form:
 * - the neighbours of each sphere (Delaunay face neighbours after construction, overlapping
 *   spheres after simplification);
 * - an optional provenance list per sphere (for example the input spheres a simplified sphere
 *   replaced). Both are empty until a filter sets them.
 *
 * A grey image becomes a union of spheres one dimension higher (x, y, height); a binary image or
 * shape one of its own dimension.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998. V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres".
 *
 * \ingroup UnionOfSpheres
 */
template <typename TCoordinate = double, unsigned int VDimension = 3>
class ITK_TEMPLATE_EXPORT UnionOfSpheres
  : public PointSet<TCoordinate, VDimension,
                    DefaultStaticMeshTraits<TCoordinate, VDimension, VDimension, TCoordinate, TCoordinate, TCoordinate>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheres);

  /**@{*/
  /** Standard class type aliases. */
  using Self = UnionOfSpheres;
  using Superclass =
    PointSet<TCoordinate, VDimension,
             DefaultStaticMeshTraits<TCoordinate, VDimension, VDimension, TCoordinate, TCoordinate, TCoordinate>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheres, PointSet);

  /** Dimension of the space of the spheres (2 or 3). */
  static constexpr unsigned int Dimension = VDimension;
  /** Type of the centres' coordinates and of the radii. */
  using CoordinateType = TCoordinate;
  using typename Superclass::PointType;
  using typename Superclass::PointIdentifier;

  /** Number of spheres (the number of points). */
  PointIdentifier
  GetNumberOfSpheres() const
  {
    return this->GetNumberOfPoints();
  }

  /** Append a sphere and return its identifier. */
  PointIdentifier
  AddSphere(const PointType & center, CoordinateType radius);

  /** Append the spheres of plain arrays of this dimension (centres in physical space); throws if
   * their dimension or counts do not fit. */
  void
  AddSpheres(const SphereArrays & spheres);

  /** Reserve room for n spheres. */
  void
  ReserveSpheres(PointIdentifier n);

  /** Centre of sphere id (physical space). */
  const PointType &
  GetCenter(PointIdentifier id) const
  {
    return this->GetPoints()->ElementAt(id);
  }

  /** Radius of sphere id (physical units). */
  CoordinateType
  GetRadius(PointIdentifier id) const
  {
    return this->GetPointData()->ElementAt(id);
  }

  /**@{*/
  /** Neighbours of each sphere. */
  const UnionOfSpheresIndexLists &
  GetNeighbors() const
  {
    return m_Neighbors;
  }
  void
  SetNeighbors(UnionOfSpheresIndexLists neighbors);
  /**@}*/

  /**@{*/
  /** Provenance of each sphere (for example the input spheres it replaced); may be empty. */
  const UnionOfSpheresIndexLists &
  GetProvenance() const
  {
    return m_Provenance;
  }
  void
  SetProvenance(UnionOfSpheresIndexLists provenance);
  /**@}*/

  /** The centres and radii as plain arrays, the form the compiled core takes. */
  SphereArrays
  GetSphereArrays() const;

  /** Remove all spheres, neighbours and provenance. */
  void
  Initialize() override;

  /** Graft the spheres, neighbours and provenance of another union of spheres. */
  void
  Graft(const DataObject * data) override;

  /** Marks what was requested as generated. A union is always generated whole, but PointSet
   * leaves its buffered region unset, so without this every filter downstream would run the
   * source again, however up to date it is. */
  void
  DataHasBeenGenerated() override;

protected:
  UnionOfSpheres();
  ~UnionOfSpheres() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  UnionOfSpheresIndexLists m_Neighbors{};
  UnionOfSpheresIndexLists m_Provenance{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheres.hxx"
#endif

#endif
