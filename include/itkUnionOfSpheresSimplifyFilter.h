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
#ifndef itkUnionOfSpheresSimplifyFilter_h
#define itkUnionOfSpheresSimplifyFilter_h

#include "itkMeshSource.h"
#include "itkUnionOfSpheres.h"

namespace itk
{

/** \class UnionOfSpheresSimplifyFilter
 * \brief Simplifies a union of spheres by clustering spheres into enclosing spheres.
 *
 * Spheres are taken in order of decreasing radius; the largest unclustered sphere gathers as many
 * unclustered spheres near it as it can while the cluster's sphericity (its largest member's
 * radius / the radius of the smallest sphere enclosing all members) stays >= Sphericity; the
 * cluster is replaced by that enclosing sphere. Every input sphere thus lies inside the sphere of
 * its cluster, detail is kept where the input has small spheres, and the distance of the
 * simplified surface from the original is bounded through the sphericity. The enclosing spheres
 * come from CGAL's Min_sphere_of_spheres_d (in the compiled core), each checked to contain its
 * members and enlarged where rounding made it miss one.
 *
 * The output records, per sphere, the input spheres it replaced (GetProvenance(), the seed first)
 * and its neighbours: the output spheres it overlaps, largest first.
 *
 * Parameters:
 * - Sphericity: the threshold, in (0, 1]. Default 0.65 (Tam & Fournier's value: about a tenth of
 *   the spheres remain). Lower values give fewer, larger spheres; 1 merges only spheres that lie
 *   inside a larger one.
 * - TargetNumberOfSpheres: if non-zero, the filter searches the sphericity (bisection over
 *   (0, 1], at most MaximumNumberOfSearchSteps clusterings) whose result is nearest this count,
 *   stopping once within 1%; Sphericity is then ignored. Range 1 .. number of input spheres.
 *   Default 0 (off).
 * - MaximumNumberOfSearchSteps: default 20, range >= 1.
 *
 * An empty input gives an empty output. Deterministic (single-threaded). Reports progress.
 * GetEffectiveSphericity() gives the threshold the last update used.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998 (simplification by clustering). V. Ranjan and A. Fournier, "Shape interpolations with
 * unions of spheres" (both models simplified to a similar count before matching).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputUnionOfSpheres, typename TOutputUnionOfSpheres = TInputUnionOfSpheres>
class ITK_TEMPLATE_EXPORT UnionOfSpheresSimplifyFilter : public MeshSource<TOutputUnionOfSpheres>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresSimplifyFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresSimplifyFilter;
  using Superclass = MeshSource<TOutputUnionOfSpheres>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresSimplifyFilter, MeshSource);

  /**@{*/
  /** The input and output unions' types. */
  using InputType = TInputUnionOfSpheres;
  using OutputType = TOutputUnionOfSpheres;
  /**@}*/
  /** Dimension of the spheres, 2 or 3. */
  static constexpr unsigned int Dimension = InputType::PointDimension;
  static_assert(OutputType::PointDimension == Dimension, "input and output must have one dimension");

  using Superclass::SetInput;
  /** The union to simplify. */
  void
  SetInput(const InputType * input)
  {
    this->ProcessObject::SetNthInput(0, const_cast<InputType *>(input));
  }
  /** The union to simplify. */
  const InputType *
  GetInput() const
  {
    return itkDynamicCastInDebugMode<const InputType *>(this->ProcessObject::GetInput(0));
  }

  /**@{*/
  /** The clustering threshold, (0, 1] (default 0.65); lower gives fewer, larger spheres. */
  itkSetMacro(Sphericity, double);
  itkGetConstMacro(Sphericity, double);
  /**@}*/
  /**@{*/
  /** If not 0, the sphericity is searched whose result is nearest this many spheres, 1 .. the
   * input's count (default 0: off). */
  itkSetMacro(TargetNumberOfSpheres, SizeValueType);
  itkGetConstMacro(TargetNumberOfSpheres, SizeValueType);
  /**@}*/
  /**@{*/
  /** Clusterings the TargetNumberOfSpheres search may try, >= 1 (default 20). */
  itkSetMacro(MaximumNumberOfSearchSteps, unsigned int);
  itkGetConstMacro(MaximumNumberOfSearchSteps, unsigned int);
  /**@}*/

  /** The sphericity the last update used (Sphericity, or the one the target search found). */
  itkGetConstMacro(EffectiveSphericity, double);
  /** Enclosing balls that had to be enlarged to contain their members (last update). */
  itkGetConstMacro(NumberOfEnlargedBalls, SizeValueType);

protected:
  UnionOfSpheresSimplifyFilter() { this->SetNumberOfRequiredInputs(1); }
  ~UnionOfSpheresSimplifyFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  double        m_Sphericity{ 0.65 };
  SizeValueType m_TargetNumberOfSpheres{ 0 };
  unsigned int  m_MaximumNumberOfSearchSteps{ 20 };
  double        m_EffectiveSphericity{ 0.0 };
  SizeValueType m_NumberOfEnlargedBalls{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresSimplifyFilter.hxx"
#endif

#endif
