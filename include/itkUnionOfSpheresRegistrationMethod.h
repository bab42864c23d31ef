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
#ifndef itkUnionOfSpheresRegistrationMethod_h
#define itkUnionOfSpheresRegistrationMethod_h

#include "itkDataObjectDecorator.h"
#include "itkProcessObject.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresRegistration.h"
#include "itkUnionOfSpheresTransformTraits.h"

namespace itk
{

/** \class UnionOfSpheresRegistrationMethod
 * \brief Finds the transform between two unions of spheres by matching them: rigid, similarity or
 * affine, in 2D or 3D, with no starting guess.
 *
 * Starts from the alignment of the central moments (centres of mass, principal axes; for
 * similarity and affine transforms also the spread) and from the other orientations: in 3D the
 * principal axes' other three sign flips that keep the frame right-handed; in 2D the (up to) four
 * lowest local minima of the mean matching cost over rotations every 10 degrees, each placed by
 * the translation it needs, found by vote: the 400 fixed spheres of most relief (or volume), each
 * against its 16 nearest moving spheres by height and radius, vote for the translation that would
 * bring one onto the other, and the densest votes win (a generalised Hough transform). Principal
 * axes say little about a nearly round slice, and content that one image shows and the other does
 * not moves them and the centres of mass; the votes of the content both show still agree. Then it
 * repeats:
 * match the spheres (each fixed sphere, mapped by the current transform, with the moving sphere of
 * least matching cost by position, radius and height), fit the transform to the matched centres by
 * weighted least squares (weights: the sphere volumes, for height fields times their relief; closed
 * form: Umeyama's SVD solution for rigid and similarity, the normal equations for affine), and
 * leave out the worst matches, until no corner of the fixed model's bounding box moves by more than
 * Tolerance of its diagonal. The start whose kept matches have the lowest mean cost wins, so
 * rotations of any size are found. For unions of the transform's dimension (binary shapes), the
 * winner is then refined by iterative closest points between samples of the two unions' boundaries
 * (RefineBySurfaces), with the same kind of fit.
 *
 * The transform type chooses the fit (UnionOfSpheresTransformTraits lists the supported types):
 * the Euler, Rigid, VersorRigid3D and QuaternionRigid transforms fit rigid maps, the Similarity
 * ones similarity maps, AffineTransform affine ones; any other type is a compile error. A 2D transform with 3D unions
 * (the height fields of 2D grey images, ImageToUnionOfSpheresFilter) fits in the image plane; the heights guide only
 * the matching. The output transform follows ITK's convention: it maps points of the fixed space to the moving space
 * (x_moving = matrix * x_fixed + offset), as ResampleImageFilter takes it to resample the moving image onto the fixed
 * grid; its centre is the origin.
 *
 * Inputs: FixedSpheres (input 0) and MovingSpheres (input 1). Height fields: simplify them first,
 * a few thousand spheres each is plenty. Binary shapes: the surface refinement is as exact as the
 * unions' boundaries, so simplify little or not at all.
 * Parameters: InitialTransform, and Options, a RegistrationOptions whose fields are (defaults,
 * ranges):
 * - MaximumNumberOfIterations (30, >= 1) per start.
 * - Tolerance (1e-5, > 0): the convergence threshold, a fraction of the bounding box's diagonal.
 * - TrimFraction (0.2, [0, 0.9]): share of the matches with the largest residuals left out of each
 *   fit.
 * - OutlierFactor (2, >= 1, or 0: off): matches whose residual is more than this many times the
 *   median residual are left out too, down to half of the matches: content that only one image
 *   shows has no true partner, and its share varies with the pose (part of an image that leaves
 *   the frame, say).
 * - TryAxisAmbiguities (on): the other orientations above; off, only the principal axes as
 *   computed.
 * - InitialTransform (none; set by SetInitialTransform): if set, the only start; refine a registration of coarse unions
 * (binned images) on finer ones this way: the coarse one finds the rotation, the fine one the last tenth of a degree
 * (UnionOfSpheresImageRegistrationMethod does this for two grey images).
 * - PositionWeight (1), RadiusWeight (1), HeightWeight (1): the matching cost's terms, as in
 *   UnionOfSpheresMatcher, by which each mapped fixed sphere finds its partner.
 * - RefineBySurfaces (on): the closest-point refinement on the unions' boundaries (at most
 *   NumberOfSurfaceSamples, 20000, >= 1, samples each; 50 iterations, TrimFraction left out). A
 *   solid's medial spheres fix its pose to a few degrees, its surface to a fraction of one. Not
 *   done for 2D transforms of height fields.
 * Results: GetTransform() (the output), GetNumberOfIterations(), GetNumberOfPairsKept(), GetRMS()
 * (root mean square distance of the kept matched centres after the fit, physical units) and
 * GetMeanCost().
 *
 * Throws itk::ExceptionObject for missing or empty inputs, too few spheres or matches for the
 * transform's degrees of freedom, and degenerate (collinear) matches. Deterministic.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998. V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres" (alignment by
 * moments, optimal matching).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
class ITK_TEMPLATE_EXPORT UnionOfSpheresRegistrationMethod : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresRegistrationMethod);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresRegistrationMethod;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresRegistrationMethod, ProcessObject);

  /**@{*/
  /** The unions', the transform's and the output's types. */
  using FixedSpheresType = TFixedSpheres;
  using MovingSpheresType = TMovingSpheres;
  using TransformType = TTransform;
  using DecoratedTransformType = DataObjectDecorator<TransformType>;
  /**@}*/

  /** Dimension of the unions. */
  static constexpr unsigned int SpheresDimension = TFixedSpheres::PointDimension;
  /** Dimension of the transform: the unions', or 2 for the height fields of 2D grey images. */
  static constexpr unsigned int TransformDimension = TTransform::InputSpaceDimension;
  static_assert(TMovingSpheres::PointDimension == SpheresDimension, "the unions must have the same dimension");
  static_assert(TransformDimension == SpheresDimension || (TransformDimension == 2 && SpheresDimension == 3),
                "the transform must have the unions' dimension, or be 2D for the 3D unions of 2D grey images");
  static_assert(UnionOfSpheresTransformTraits<TTransform>::IsSupported,
                "the transform must be one of the rigid, similarity or affine transforms of "
                "UnionOfSpheresTransformTraits");
  /** The fit the transform type stands for. */
  static constexpr UnionOfSpheresTransformKind Kind = UnionOfSpheresTransformTraits<TTransform>::Kind;

  /**@{*/
  /** The fixed union (input 0). */
  void
  SetFixedSpheres(const FixedSpheresType * spheres);
  const FixedSpheresType *
  GetFixedSpheres() const;
  /**@}*/
  /**@{*/
  /** The moving union (input 1). */
  void
  SetMovingSpheres(const MovingSpheresType * spheres);
  const MovingSpheresType *
  GetMovingSpheres() const;
  /**@}*/

  /**@{*/
  /** Optional: start only from this transform (for example the result of a registration of coarser
   * unions), instead of from the moments and their ambiguities (default none). */
  itkSetConstObjectMacro(InitialTransform, TransformType);
  itkGetConstObjectMacro(InitialTransform, TransformType);
  /**@}*/
  /**@{*/
  /** The registration's options (RegistrationOptions: iterations, tolerance, trimming, starts,
   * matching weights, surface refinement, with their defaults and ranges). Kind and FitDimension
   * follow TransformType and the initial transform follows SetInitialTransform: those fields of
   * the struct are not used. */
  itkSetMacro(Options, RegistrationOptions);
  itkGetConstReferenceMacro(Options, RegistrationOptions);
  /**@}*/

  /**@{*/
  /** The transform found (fixed to moving), after Update(). */
  const TransformType *
  GetTransform() const;
  DecoratedTransformType *
  GetTransformOutput();
  /**@}*/

  /**@{*/
  /** A transform of TransformType as the plain map the compiled core takes, and back. */
  static SphereAlignment
  ToAlignment(const TransformType * transform);
  static typename TransformType::Pointer
  FromAlignment(const SphereAlignment & alignment);
  /**@}*/

  /** Iterations of the winning start in the last update. */
  itkGetConstMacro(NumberOfIterations, unsigned int);
  /** Matched pairs used in the last fit (after trimming). */
  itkGetConstMacro(NumberOfPairsKept, SizeValueType);
  /** Root mean square distance between the mapped fixed and the moving centres of the kept pairs,
   * under the final transform, physical units. */
  itkGetConstMacro(RMS, double);
  /** Mean matching cost of the winning start's kept pairs, by which the starts were ranked. */
  itkGetConstMacro(MeanCost, double);

  /** Index type of the outputs. */
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  /** Makes the output of this index. */
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;

protected:
  UnionOfSpheresRegistrationMethod();
  ~UnionOfSpheresRegistrationMethod() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  typename TransformType::ConstPointer m_InitialTransform{};
  RegistrationOptions                  m_Options{};
  unsigned int                         m_NumberOfIterations{ 0 };
  SizeValueType                        m_NumberOfPairsKept{ 0 };
  double                               m_RMS{ 0.0 };
  double                               m_MeanCost{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresRegistrationMethod.hxx"
#endif

#endif
