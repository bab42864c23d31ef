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
#ifndef itkUnionOfSpheresRegistrationMethod_hxx
#define itkUnionOfSpheresRegistrationMethod_hxx

#include "itkUnionOfSpheresRegistrationMethod.h"
#include "vnl/algo/vnl_determinant.h"
#include <cmath>
#include <stdexcept>

namespace itk
{

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::UnionOfSpheresRegistrationMethod()
{
  this->SetNumberOfRequiredInputs(2);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
DataObject::Pointer
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::MakeOutput(DataObjectPointerArraySizeType)
{
  auto output = DecoratedTransformType::New();
  output->Set(TransformType::New());
  return output.GetPointer();
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
void
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::SetFixedSpheres(
  const FixedSpheresType * spheres)
{
  this->SetNthInput(0, const_cast<FixedSpheresType *>(spheres));
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
auto
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::GetFixedSpheres() const
  -> const FixedSpheresType *
{
  return itkDynamicCastInDebugMode<const FixedSpheresType *>(this->GetInput(0));
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
void
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::SetMovingSpheres(
  const MovingSpheresType * spheres)
{
  this->SetNthInput(1, const_cast<MovingSpheresType *>(spheres));
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
auto
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::GetMovingSpheres() const
  -> const MovingSpheresType *
{
  return itkDynamicCastInDebugMode<const MovingSpheresType *>(this->GetInput(1));
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
auto
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::GetTransformOutput()
  -> DecoratedTransformType *
{
  return static_cast<DecoratedTransformType *>(this->GetOutput(0));
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
auto
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::GetTransform() const
  -> const TransformType *
{
  return static_cast<const DecoratedTransformType *>(this->GetOutput(0))->Get();
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
SphereAlignment
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::ToAlignment(
  const TransformType * transform)
{
  SphereAlignment alignment;
  alignment.Dimension = TransformDimension;
  const auto matrix = transform->GetMatrix();
  const auto offset = transform->GetOffset();
  for (unsigned int r = 0; r < TransformDimension; ++r)
  {
    for (unsigned int c = 0; c < TransformDimension; ++c)
    {
      alignment.Matrix[r * TransformDimension + c] = matrix[r][c];
    }
    alignment.Offset[r] = offset[r];
  }
  alignment.Scale = std::pow(std::abs(vnl_determinant(matrix.GetVnlMatrix())), 1.0 / TransformDimension);
  return alignment;
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
auto
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::FromAlignment(
  const SphereAlignment & alignment) -> typename TransformType::Pointer
{
  typename TransformType::MatrixType       matrix;
  typename TransformType::OutputVectorType offset;
  for (unsigned int r = 0; r < TransformDimension; ++r)
  {
    for (unsigned int c = 0; c < TransformDimension; ++c)
    {
      matrix[r][c] = alignment.Matrix[r * TransformDimension + c];
    }
    offset[r] = alignment.Offset[r];
  }
  auto transform = TransformType::New();
  transform->SetMatrix(matrix);
  transform->SetOffset(offset);
  return transform;
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
void
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::GenerateData()
{
  const FixedSpheresType *  fixed = this->GetFixedSpheres();
  const MovingSpheresType * moving = this->GetMovingSpheres();
  if (fixed->GetNumberOfSpheres() == 0 || moving->GetNumberOfSpheres() == 0)
  {
    itkExceptionMacro("the fixed and the moving unions of spheres must not be empty");
  }
  RegistrationOptions options = m_Options;
  options.Kind = Kind;
  options.FitDimension = TransformDimension;
  options.UseInitialTransform = m_InitialTransform != nullptr;
  if (options.UseInitialTransform)
  {
    options.InitialTransform = ToAlignment(m_InitialTransform);
  }
  RegistrationResult result;
  try
  {
    result = RegisterSpheres(fixed->GetSphereArrays(), moving->GetSphereArrays(), options);
  }
  catch (const std::exception & e)
  {
    itkExceptionMacro(<< e.what());
  }
  this->GetTransformOutput()->Set(FromAlignment(result.Transform));
  m_NumberOfIterations = result.Iterations;
  m_NumberOfPairsKept = result.PairsKept;
  m_RMS = result.RMS;
  m_MeanCost = result.MeanCost;
}

template <typename TFixedSpheres, typename TMovingSpheres, typename TTransform>
void
UnionOfSpheresRegistrationMethod<TFixedSpheres, TMovingSpheres, TTransform>::PrintSelf(std::ostream & os,
                                                                                       Indent         indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Kind: "
     << (Kind == UnionOfSpheresTransformKind::Rigid        ? "Rigid"
         : Kind == UnionOfSpheresTransformKind::Similarity ? "Similarity"
                                                           : "Affine")
     << std::endl;
  os << indent << "InitialTransform: " << m_InitialTransform.GetPointer() << std::endl;
  os << indent << "Options: " << m_Options << std::endl;
  os << indent << "NumberOfIterations: " << m_NumberOfIterations << ", NumberOfPairsKept: " << m_NumberOfPairsKept
     << ", RMS: " << m_RMS << ", MeanCost: " << m_MeanCost << std::endl;
}

} // end namespace itk

#endif
