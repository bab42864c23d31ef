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
#ifndef itkUnionOfSpheresMatcher_h
#define itkUnionOfSpheresMatcher_h

#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresMatching.h"

namespace itk
{

/** \class UnionOfSpheresMatcher
 * \brief Optimal correspondence between the spheres of two unions of spheres A and B.
 *
 * Optionally aligns A onto B first (Ranjan & Fournier, Step I: central moments, or a map given by
 * the user), then assigns every sphere of the smaller model to a distinct sphere of the larger one
 * at minimum total cost, exactly:
 *
 *   d(a, b) = wp * (|dx|^2 + wz * dz^2) + ws * (ra - rb)^2 + wf * df(a, b),
 *
 * where dz is the last coordinate of a 3D union (the height of a grey image), df the feature
 * distance (the branches to the four largest neighbours, compared after the best rotation, which is
 * kept per pair for interpolation). With NormalizeLengths (default) lengths are in units of the
 * mean radius of both models, so the weights mean the same on any image. The larger model's extra
 * spheres go to the partner of their nearest matched neighbour (they grow out of it) or, with
 * ExtraSpheresGrow off, get no partner (they fade). For height fields, CrossFadeLimit re-pairs the
 * spheres of a bright-to-dark pair with partners of like intensity (see MatchingOptions).
 *
 * Parameters (defaults): MatchingOptions, whose fields are PositionWeight wp (1), RadiusWeight ws
 * (1), FeatureWeight wf (0.5), HeightWeight wz (1), all >= 0 and not all 0; NormalizeLengths (on);
 * CandidatesPerSphere (16; 0 solves dense, for up to a few thousand spheres); ExtraSpheresGrow (on);
 * CrossFadeLimit (0: off; a share in [0, 1] of the range of the spheres' tops, for height fields).
 * Alignment: None (default), Moments or Given (SetGivenAlignment()). The neighbour lists of both unions are
 * needed (any builder or the simplify filter sets them).
 *
 * Call Compute(); GetMatching() then holds the pairs, their costs and rotations, the total cost,
 * the mean displacement and the alignment. Throws itk::ExceptionObject for empty unions, missing
 * neighbour lists, bad weights or non-finite spheres. Deterministic.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998. V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres".
 *
 * \ingroup UnionOfSpheres
 */
template <typename TUnionOfSpheres>
class ITK_TEMPLATE_EXPORT UnionOfSpheresMatcher : public Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresMatcher);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresMatcher;
  using Superclass = Object;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresMatcher, Object);

  /** The type of both unions. */
  using UnionOfSpheresType = TUnionOfSpheres;
  /** Dimension of the spheres, 2 or 3. */
  static constexpr unsigned int Dimension = TUnionOfSpheres::PointDimension;

  /** How A is brought onto B before the costs: not at all, by central moments, or by a given map. */
  enum class AlignmentMode
  {
    None,
    Moments,
    Given
  };

  /**@{*/
  /** Model A, the union matched onto B (with its neighbour lists). */
  itkSetConstObjectMacro(SpheresA, UnionOfSpheresType);
  itkGetConstObjectMacro(SpheresA, UnionOfSpheresType);
  /**@}*/
  /**@{*/
  /** Model B (with its neighbour lists). */
  itkSetConstObjectMacro(SpheresB, UnionOfSpheresType);
  itkGetConstObjectMacro(SpheresB, UnionOfSpheresType);
  /**@}*/
  /**@{*/
  /** The cost's weights, the candidates, the normalisation of lengths, the fate of extra spheres and
   * the cross-fade limit (MatchingOptions; its defaults). */
  itkSetMacro(MatchingOptions, MatchingOptions);
  itkGetConstReferenceMacro(MatchingOptions, MatchingOptions);
  /**@}*/
  /**@{*/
  /** How A is brought onto B before the costs: None (default), Moments or Given
   * (SetGivenAlignment()). */
  itkSetEnumMacro(Alignment, AlignmentMode);
  itkGetEnumMacro(Alignment, AlignmentMode);
  /**@}*/

  /** The map x -> M x + o applied to A's centres (radii times `scale`); sets Alignment to Given. */
  void
  SetGivenAlignment(const SphereAlignment & alignment);

  /** Align (if asked), match, and keep the result. */
  void
  Compute();

  /** The result of the last Compute(): pairs, costs, rotations, total cost, mean displacement and
   * alignment. */
  const SphereMatching &
  GetMatching() const
  {
    return m_Matching;
  }

protected:
  UnionOfSpheresMatcher() = default;
  ~UnionOfSpheresMatcher() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  typename UnionOfSpheresType::ConstPointer m_SpheresA{};
  typename UnionOfSpheresType::ConstPointer m_SpheresB{};
  MatchingOptions                           m_MatchingOptions{};
  AlignmentMode                             m_Alignment{ AlignmentMode::None };
  SphereAlignment                           m_GivenAlignment{};
  SphereMatching                            m_Matching{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresMatcher.hxx"
#endif

#endif
