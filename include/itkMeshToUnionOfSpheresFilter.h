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
#ifndef itkMeshToUnionOfSpheresFilter_h
#define itkMeshToUnionOfSpheresFilter_h

#include "itkMeshSource.h"
#include "itkUnionOfSpheres.h"

namespace itk
{

/** \class MeshToUnionOfSpheresFilter
 * \brief Turns the solid inside a closed triangle mesh into a union of spheres.
 *
 * The mesh's surface is sampled at most SamplingSpacing apart (its vertices, points along its
 * edges and a lattice inside each triangle), the samples are triangulated (Delaunay, exact
 * predicates) and the circumsphere of every tetrahedron whose centre lies inside the mesh is kept
 * (ComputeMeshSpheres(): ray parity against the triangles, so their orientation does not matter).
 * These are the maximal empty spheres of the surface samples: their union approximates the solid,
 * their centres trace its medial axis, and spheres of tetrahedra that share a face are neighbours.
 * The output is in the mesh's own coordinates (physical space), ready for matching, registration
 * or UnionOfSpheresToImageFilter.
 *
 * Input: a 3D itk::Mesh or itk::QuadEdgeMesh whose 2D cells are triangles (cells of lower
 * dimension, such as a QuadEdgeMesh's edges, are skipped). Points that no triangle uses are
 * ignored.
 *
 * Parameters:
 * - SamplingSpacing (0 = automatic, the bounding box's diagonal / 100; > 0 in the mesh's units):
 *   the greatest distance between neighbouring surface samples. Smaller follows sharp edges and
 *   thin parts more closely, at about (area / spacing^2) samples.
 * - MaximumNumberOfSamples (20 000 000): a spacing that needs more samples is refused, before any
 *   memory is spent on them.
 *
 * Throws itk::ExceptionObject for a missing input, fewer than four triangles, cells of more than
 * three points, a triangle that repeats a point, non-finite coordinates, an open or non-manifold
 * mesh (an edge not shared by exactly two triangles; the message names it), a negative
 * SamplingSpacing, or too many samples. Progress is reported. Deterministic.
 *
 * \par References
 * V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres" (boundary samples,
 * Delaunay, inside spheres).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputMesh, typename TOutputUnionOfSpheres = UnionOfSpheres<double, 3>>
class ITK_TEMPLATE_EXPORT MeshToUnionOfSpheresFilter : public MeshSource<TOutputUnionOfSpheres>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(MeshToUnionOfSpheresFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = MeshToUnionOfSpheresFilter;
  using Superclass = MeshSource<TOutputUnionOfSpheres>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(MeshToUnionOfSpheresFilter, MeshSource);

  /**@{*/
  /** The mesh and output types. */
  using InputMeshType = TInputMesh;
  using OutputType = TOutputUnionOfSpheres;
  /**@}*/

  static_assert(TInputMesh::PointDimension == 3, "a closed triangle mesh bounds a 3D solid");
  static_assert(TOutputUnionOfSpheres::PointDimension == 3, "a mesh gives a union of 3D spheres");

  /**@{*/
  /** The closed triangle mesh. */
  void
  SetInput(const InputMeshType * mesh)
  {
    this->ProcessObject::SetNthInput(0, const_cast<InputMeshType *>(mesh));
  }
  const InputMeshType *
  GetInput() const
  {
    return itkDynamicCastInDebugMode<const InputMeshType *>(this->ProcessObject::GetInput(0));
  }
  /**@}*/

  /**@{*/
  /** Greatest distance between neighbouring surface samples, in the mesh's units, > 0 (default 0:
   * the bounding box's diagonal / 100). */
  itkSetMacro(SamplingSpacing, double);
  itkGetConstMacro(SamplingSpacing, double);
  /**@}*/
  /**@{*/
  /** A spacing that needs more surface samples than this is refused (default 20 000 000). */
  itkSetMacro(MaximumNumberOfSamples, SizeValueType);
  itkGetConstMacro(MaximumNumberOfSamples, SizeValueType);
  /**@}*/

  /**@{*/
  /** The spacing and the number of surface samples the last update used. */
  itkGetConstMacro(EffectiveSamplingSpacing, double);
  itkGetConstMacro(NumberOfSurfaceSamples, SizeValueType);
  /**@}*/

protected:
  /** ProcessObject's SetInput(name, object), not hidden by the typed SetInput() above. */
  using Superclass::SetInput;
  MeshToUnionOfSpheresFilter() { this->SetNumberOfRequiredInputs(1); }
  ~MeshToUnionOfSpheresFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** The default would copy the mesh's information onto the union, whose point set type differs. */
  void
  GenerateOutputInformation() override
  {}
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  double        m_SamplingSpacing{ 0.0 };
  SizeValueType m_MaximumNumberOfSamples{ 20000000 };
  double        m_EffectiveSamplingSpacing{ 0.0 };
  SizeValueType m_NumberOfSurfaceSamples{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkMeshToUnionOfSpheresFilter.hxx"
#endif

#endif
