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
#ifndef itkUnionOfSpheresImageRegistrationBase_h
#define itkUnionOfSpheresImageRegistrationBase_h

#include "itkUnionOfSpheresRegistrationMethod.h"

namespace itk
{

/** \class UnionOfSpheresImageRegistrationBase
 * \brief The base of the methods that register two images through their unions of spheres: the
 * fixed image (input 0), the moving image (input 1), the transform found (output 0) and the sphere
 * registration (a UnionOfSpheresRegistrationMethod of TSpheres) that the derived method runs on the
 * images' unions.
 *
 * No parameters of its own; the sphere registration's are set on GetModifiableSphereRegistration(),
 * and a change there is a change of the method (GetMTime()). Derived:
 * UnionOfSpheresImageRegistrationMethod (grey 2D images), UnionOfSpheresBinaryImageRegistrationMethod
 * (binary and label images, 2D and 3D).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage, typename TTransform, typename TSpheres>
class ITK_TEMPLATE_EXPORT UnionOfSpheresImageRegistrationBase : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresImageRegistrationBase);

  /** This class. */
  using Self = UnionOfSpheresImageRegistrationBase;
  /** Its base. */
  using Superclass = ProcessObject;
  /** A smart pointer to it. */
  using Pointer = SmartPointer<Self>;
  /** A smart pointer to it, const. */
  using ConstPointer = SmartPointer<const Self>;

  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresImageRegistrationBase, ProcessObject);

  /** The images' type. */
  using ImageType = TImage;
  /** The unions' type. */
  using UnionOfSpheresType = TSpheres;
  /** The transform's type. */
  using TransformType = TTransform;
  /** The output: the transform as a data object. */
  using DecoratedTransformType = DataObjectDecorator<TransformType>;
  /** The sphere registration's type. */
  using SphereRegistrationType = UnionOfSpheresRegistrationMethod<TSpheres, TSpheres, TTransform>;

  /** Sets the fixed image (input 0). */
  void
  SetFixedImage(const ImageType * image);
  /** The fixed image (input 0). */
  const ImageType *
  GetFixedImage() const;
  /** Sets the moving image (input 1). */
  void
  SetMovingImage(const ImageType * image);
  /** The moving image (input 1). */
  const ImageType *
  GetMovingImage() const;

  /** The sphere registration the method runs, to set its options on (its inputs and initial
   * transform are the method's to set). */
  SphereRegistrationType *
  GetModifiableSphereRegistration()
  {
    return m_SphereRegistration.GetPointer();
  }
  /** The sphere registration the method runs. */
  const SphereRegistrationType *
  GetSphereRegistration() const
  {
    return m_SphereRegistration.GetPointer();
  }
  /** The later of this method's and the sphere registration's modification times. */
  ModifiedTimeType
  GetMTime() const override;

  /** The transform found (fixed to moving, ITK's convention, as ResampleImageFilter takes it),
   * after Update(). */
  const TransformType *
  GetTransform() const;
  /** The output: the transform found, as a data object. */
  DecoratedTransformType *
  GetTransformOutput();

  /** Index type of the outputs. */
  using DataObjectPointerArraySizeType = ProcessObject::DataObjectPointerArraySizeType;
  using Superclass::MakeOutput;
  /** Makes the output of this index. */
  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;

protected:
  UnionOfSpheresImageRegistrationBase();
  ~UnionOfSpheresImageRegistrationBase() override = default;
  /** Prints the sphere registration. */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  typename SphereRegistrationType::Pointer m_SphereRegistration{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresImageRegistrationBase.hxx"
#endif

#endif
