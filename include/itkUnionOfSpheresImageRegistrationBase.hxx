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
#ifndef itkUnionOfSpheresImageRegistrationBase_hxx
#define itkUnionOfSpheresImageRegistrationBase_hxx

#include "itkUnionOfSpheresImageRegistrationBase.h"
#include <algorithm>

namespace itk
{

template <typename TImage, typename TTransform, typename TSpheres>
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::UnionOfSpheresImageRegistrationBase()
  : m_SphereRegistration(SphereRegistrationType::New())
{
  this->SetNumberOfRequiredInputs(2);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TImage, typename TTransform, typename TSpheres>
DataObject::Pointer
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::MakeOutput(DataObjectPointerArraySizeType)
{
  auto output = DecoratedTransformType::New();
  output->Set(TransformType::New());
  return output.GetPointer();
}

template <typename TImage, typename TTransform, typename TSpheres>
void
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::SetFixedImage(const ImageType * image)
{
  this->SetNthInput(0, const_cast<ImageType *>(image));
}

template <typename TImage, typename TTransform, typename TSpheres>
auto
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::GetFixedImage() const -> const ImageType *
{
  return itkDynamicCastInDebugMode<const ImageType *>(this->GetInput(0));
}

template <typename TImage, typename TTransform, typename TSpheres>
void
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::SetMovingImage(const ImageType * image)
{
  this->SetNthInput(1, const_cast<ImageType *>(image));
}

template <typename TImage, typename TTransform, typename TSpheres>
auto
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::GetMovingImage() const -> const ImageType *
{
  return itkDynamicCastInDebugMode<const ImageType *>(this->GetInput(1));
}

template <typename TImage, typename TTransform, typename TSpheres>
ModifiedTimeType
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::GetMTime() const
{
  // A parameter set on the sphere registration is a change of this method. (The inputs the method
  // gives it are set during the update, before the output's update time.)
  return std::max(Superclass::GetMTime(), m_SphereRegistration->GetMTime());
}

template <typename TImage, typename TTransform, typename TSpheres>
auto
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::GetTransformOutput() -> DecoratedTransformType *
{
  return static_cast<DecoratedTransformType *>(this->GetOutput(0));
}

template <typename TImage, typename TTransform, typename TSpheres>
auto
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::GetTransform() const -> const TransformType *
{
  return static_cast<const DecoratedTransformType *>(this->GetOutput(0))->Get();
}

template <typename TImage, typename TTransform, typename TSpheres>
void
UnionOfSpheresImageRegistrationBase<TImage, TTransform, TSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SphereRegistration:" << std::endl;
  m_SphereRegistration->Print(os, indent.GetNextIndent());
}

} // end namespace itk

#endif
