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
#ifndef itkUnionOfSpheresInterpolator_h
#define itkUnionOfSpheresInterpolator_h

#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresInterpolation.h"

namespace itk
{

/** \class UnionOfSpheresInterpolator
 * \brief The union of spheres at t in [0, 1] between two matched unions A (t = 0) and B (t = 1).
 *
 * Every pair of the matching (UnionOfSpheresMatcher) gives one sphere: its centre moves linearly
 * from A's sphere to B's; its radius changes linearly, or so that its volume (area in 2D) does
 * (RadiusInterpolation); it turns from the identity to the pair's feature rotation by slerp
 * (UseFeatureRotations), which the rendering by pixel tracking uses to carry surface points. A
 * sphere whose partner is missing (ExtraSpheresGrow off in matching) shrinks to nothing in place
 * (A side) or grows from a point (B side). The centres are interpolated in the unions' own space:
 * the matching's alignment serves only to find the pairs.
 *
 * Parameters (defaults): RadiusInterpolation (Linear; or Volume), UseFeatureRotations (on).
 * Inputs: SpheresA, SpheresB and the matching of the two (SetMatching()), which must belong to
 * them.
 *
 * Evaluate(t) gives the spheres at t with the pair each comes from and its rotation (the form the
 * renderers take); EvaluateUnionOfSpheres(t) the same as a union of spheres (no neighbour lists),
 * for viewing or rasterising. Throws itk::ExceptionObject for a missing input, t outside [0, 1] or
 * a matching of other unions.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998. V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres".
 *
 * \ingroup UnionOfSpheres
 */
template <typename TUnionOfSpheres>
class ITK_TEMPLATE_EXPORT UnionOfSpheresInterpolator : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresInterpolator);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresInterpolator;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresInterpolator, Object);

  /** The type of both unions. */
  using UnionOfSpheresType = TUnionOfSpheres;
  /** Dimension of the spheres, 2 or 3. */
  static constexpr unsigned int Dimension = TUnionOfSpheres::PointDimension;

  /**@{*/
  /** Model A (t = 0). */
  itkSetConstObjectMacro(SpheresA, UnionOfSpheresType);
  itkGetConstObjectMacro(SpheresA, UnionOfSpheresType);
  /**@}*/
  /**@{*/
  /** Model B (t = 1). */
  itkSetConstObjectMacro(SpheresB, UnionOfSpheresType);
  itkGetConstObjectMacro(SpheresB, UnionOfSpheresType);
  /**@}*/
  /**@{*/
  /** How radii go from A to B: Linear (default) or Volume. */
  itkSetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  itkGetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  /**@}*/
  /**@{*/
  /** Turn each sphere from the identity to its pair's feature rotation by slerp (default on). */
  itkSetMacro(UseFeatureRotations, bool);
  itkGetConstMacro(UseFeatureRotations, bool);
  itkBooleanMacro(UseFeatureRotations);
  /**@}*/

  /**@{*/
  /** The matching of SpheresA onto SpheresB (UnionOfSpheresMatcher::GetMatching()). */
  void
  SetMatching(const SphereMatching & matching);
  const SphereMatching &
  GetMatching() const
  {
    return m_Matching;
  }
  /**@}*/

  /** The spheres at t, with their pairs and rotations. */
  InterpolatedSpheres
  Evaluate(double t) const;

  /** The spheres at t as a union of spheres. */
  typename UnionOfSpheresType::Pointer
  EvaluateUnionOfSpheres(double t) const;

protected:
  UnionOfSpheresInterpolator() = default;
  ~UnionOfSpheresInterpolator() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  typename UnionOfSpheresType::ConstPointer m_SpheresA{};
  typename UnionOfSpheresType::ConstPointer m_SpheresB{};
  UnionOfSpheresRadiusInterpolation         m_RadiusInterpolation{ UnionOfSpheresRadiusInterpolation::Linear };
  bool                                      m_UseFeatureRotations{ true };
  SphereMatching                            m_Matching{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresInterpolator.hxx"
#endif

#endif
