/*=========================================================================
 *
 *  Copyright NumFOCUS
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
#ifndef itkUnionOfSpheresMirrorSymmetry_h
#define itkUnionOfSpheresMirrorSymmetry_h

#include "itkAffineTransform.h"
#include "itkEuler2DTransform.h"
#include "itkUnionOfSpheresBinaryImageRegistrationMethod.h"
#include "itkUnionOfSpheresImageRegistrationMethod.h"
#include "itkVersorRigid3DTransform.h"
#include <type_traits>
#include <utility>

namespace itk
{

/** \class UnionOfSpheresMirrorSymmetry
 * \brief The mirror symmetry of an image: its plane (in 2D its line), found by registering the
 * image rigidly to its own reflection through their unions of spheres.
 *
 * The image is reflected about the plane through the centre of its grid whose normal is the
 * direction of image axis MirrorAxis (ResampleImageFilter: linear in 2D, nearest neighbour in 3D,
 * where the reflection maps voxel centres onto voxel centres), and registered rigidly to the
 * reflection, with no starting guess: a 2D grey image by UnionOfSpheresImageRegistrationMethod
 * (height fields), a 3D binary or label volume (the pixels of the registration's ForegroundValue)
 * by UnionOfSpheresBinaryImageRegistrationMethod. If T maps the image onto the reflection F, the
 * symmetry is F o T (SymmetryFromMirrorRegistration()): a skull's or a pelvis's plane of symmetry,
 * or, for two legs, the plane that best maps one onto the other.
 *
 * Parameters (defaults, ranges):
 * - MirrorAxis (0: the image's first axis, left-right in a DICOM volume; < ImageDimension): the
 *   axis across which the image is reflected.
 * - SplitObjects (off; 3D only): two separate objects (two legs): the two largest connected parts
 *   of the object (face-connected), the one on the low side of the mirror axis registered to the
 *   reflection of the other. The transform is then the rigid difference of the one against the
 *   mirror image of the other, and the plane the one that best maps one onto the other.
 * - Registration (GetModifiableRegistration()): the rigid registration, whose parameters (3D: the
 *   ForegroundValue, binning, spheres and surface samples; 2D: the levels and height fields) are
 *   set on it; its inputs are this method's to set.
 *
 * Results, after Update(): GetSymmetryPlane() (a point and the unit normal, physical),
 * GetTransform() (the rigid map of the image onto its reflection, fixed to moving, ITK's
 * convention), GetReflection() (the reflection about the grid's mid-plane) and GetReflectedImage().
 * Deterministic. Throws itk::ExceptionObject for a missing input, a MirrorAxis out of range,
 * SplitObjects on a 2D image or an object in one part, and whatever the registration refuses (a
 * constant 2D image, a volume without the object).
 *
 * \par References
 * V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres" (alignment by moments,
 * matching); S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual
 * Computer, 1998 (height-field unions).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresMirrorSymmetry : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresMirrorSymmetry);

  /**@{*/
  /** Standard class type aliases. */
  using Self = UnionOfSpheresMirrorSymmetry;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresMirrorSymmetry, ProcessObject);

  /** Dimension of the image. */
  static constexpr unsigned int ImageDimension = TImage::ImageDimension;
  static_assert(ImageDimension == 2 || ImageDimension == 3, "the image must be 2D (grey) or 3D (binary or label)");

  /**@{*/
  /** The image's, the transforms' and the registration's types. */
  using ImageType = TImage;
  using TransformType =
    std::conditional_t<ImageDimension == 2, Euler2DTransform<double>, VersorRigid3DTransform<double>>;
  using DecoratedTransformType = DataObjectDecorator<TransformType>;
  using ReflectionType = AffineTransform<double, ImageDimension>;
  using RegistrationType =
    std::conditional_t<ImageDimension == 2, UnionOfSpheresImageRegistrationMethod<TImage, TransformType>,
                       UnionOfSpheresBinaryImageRegistrationMethod<TImage, TransformType>>;
  /**@}*/

  /**@{*/
  /** The image (input 0). */
  void
  SetInput(const ImageType * image);
  const ImageType *
  GetInput() const;
  /**@}*/
  /**@{*/
  /** The image axis across which it is reflected, < ImageDimension (default 0). */
  itkSetMacro(MirrorAxis, unsigned int);
  itkGetConstMacro(MirrorAxis, unsigned int);
  /**@}*/
  /**@{*/
  /** Register the lower of two separate objects to the reflection of the other (default off). */
  itkSetMacro(SplitObjects, bool);
  itkGetConstMacro(SplitObjects, bool);
  itkBooleanMacro(SplitObjects);
  /**@}*/
  /**@{*/
  /** The rigid registration of the image to its reflection, to set its parameters on. */
  itkGetModifiableObjectMacro(Registration, RegistrationType);
  /**@}*/
  /** The later of this method's and the registration's modification times. */
  ModifiedTimeType
  GetMTime() const override;

  /** The symmetry found, after Update(). */
  const SymmetryPlane &
  GetSymmetryPlane() const
  {
    return m_SymmetryPlane;
  }
  /**@{*/
  /** The rigid map of the image onto its reflection (fixed to moving): the output. */
  const TransformType *
  GetTransform() const;
  DecoratedTransformType *
  GetTransformOutput();
  /**@}*/
  /** The reflection about the grid's mid-plane across MirrorAxis (its own inverse). */
  itkGetConstObjectMacro(Reflection, ReflectionType);
  /** The image reflected by GetReflection(), on the image's grid. */
  itkGetConstObjectMacro(ReflectedImage, ImageType);

  /** Index type of the outputs. */
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  /** Makes the output of this index. */
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;

protected:
  /** ProcessObject's SetInput(name, object), not hidden by the typed SetInput() above. */
  using Superclass::SetInput;
  UnionOfSpheresMirrorSymmetry();
  ~UnionOfSpheresMirrorSymmetry() override = default;
  /** Prints every parameter (and the plane of the last update). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  /** `image` reflected by `reflection` onto its own grid. */
  typename ImageType::Pointer
  Reflected(const ImageType * image, const ReflectionType * reflection) const;
  /** The two largest connected parts of `image`'s object as images of their own (the object's
   * value inside, 0 outside), the one whose centre lies lower along `normal` first. */
  std::pair<typename ImageType::Pointer, typename ImageType::Pointer>
  TwoLargestObjects(const ImageType * image, const std::array<double, 3> & normal) const;

  unsigned int                          m_MirrorAxis{ 0 };
  bool                                  m_SplitObjects{ false };
  typename RegistrationType::Pointer    m_Registration{};
  SymmetryPlane                         m_SymmetryPlane{};
  typename ReflectionType::ConstPointer m_Reflection{};
  typename ImageType::ConstPointer      m_ReflectedImage{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresMirrorSymmetry.hxx"
#endif

#endif
