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
#ifndef itkUnionOfSpheresMirrorSymmetry_hxx
#define itkUnionOfSpheresMirrorSymmetry_hxx

#include "itkUnionOfSpheresMirrorSymmetry.h"
#include "itkBinaryThresholdImageFilter.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkRelabelComponentImageFilter.h"
#include "itkResampleImageFilter.h"
#include <algorithm>

namespace itk
{

template <typename TImage>
UnionOfSpheresMirrorSymmetry<TImage>::UnionOfSpheresMirrorSymmetry()
  : m_Registration(RegistrationType::New())
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TImage>
DataObject::Pointer
UnionOfSpheresMirrorSymmetry<TImage>::MakeOutput(DataObjectPointerArraySizeType)
{
  auto output = DecoratedTransformType::New();
  output->Set(TransformType::New());
  return output.GetPointer();
}

template <typename TImage>
auto
UnionOfSpheresMirrorSymmetry<TImage>::GetTransformOutput() -> DecoratedTransformType *
{
  return static_cast<DecoratedTransformType *>(this->GetOutput(0));
}

template <typename TImage>
auto
UnionOfSpheresMirrorSymmetry<TImage>::GetTransform() const -> const TransformType *
{
  return static_cast<const DecoratedTransformType *>(this->GetOutput(0))->Get();
}

template <typename TImage>
void
UnionOfSpheresMirrorSymmetry<TImage>::SetInput(const ImageType * image)
{
  this->SetNthInput(0, const_cast<ImageType *>(image));
}

template <typename TImage>
auto
UnionOfSpheresMirrorSymmetry<TImage>::GetInput() const -> const ImageType *
{
  return itkDynamicCastInDebugMode<const ImageType *>(this->ProcessObject::GetInput(0));
}

template <typename TImage>
ModifiedTimeType
UnionOfSpheresMirrorSymmetry<TImage>::GetMTime() const
{
  // A parameter set on the registration is a change of this method.
  return std::max(Superclass::GetMTime(), m_Registration->GetMTime());
}

template <typename TImage>
auto
UnionOfSpheresMirrorSymmetry<TImage>::Reflected(const ImageType * image, const ReflectionType * reflection) const ->
  typename ImageType::Pointer
{
  const auto reflector = ResampleImageFilter<ImageType, ImageType>::New();
  reflector->SetInput(image);
  reflector->SetTransform(reflection);
  reflector->SetOutputParametersFromImage(image);
  if constexpr (ImageDimension == 3)
  {
    reflector->SetInterpolator(NearestNeighborInterpolateImageFunction<ImageType, double>::New());
  }
  else
  {
    reflector->SetInterpolator(LinearInterpolateImageFunction<ImageType, double>::New());
  }
  reflector->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  reflector->Update();
  return reflector->GetOutput();
}

template <typename TImage>
auto
UnionOfSpheresMirrorSymmetry<TImage>::TwoLargestObjects(const ImageType *             image,
                                                        const std::array<double, 3> & normal) const
  -> std::pair<typename ImageType::Pointer, typename ImageType::Pointer>
{
  // Only a 3D registration has a ForegroundValue; GenerateData refuses a 2D split before this.
  if constexpr (ImageDimension == 3)
  {
    using LabelImage = Image<SizeValueType, ImageDimension>;
    const auto foreground = m_Registration->GetForegroundValue();
    const auto object = BinaryThresholdImageFilter<ImageType, LabelImage>::New();
    object->SetInput(image);
    object->SetLowerThreshold(foreground);
    object->SetUpperThreshold(foreground);
    object->SetInsideValue(1);
    object->SetOutsideValue(0);
    const auto components = ConnectedComponentImageFilter<LabelImage, LabelImage>::New();
    components->SetInput(object->GetOutput());
    const auto bySize = RelabelComponentImageFilter<LabelImage, LabelImage>::New();
    bySize->SetInput(components->GetOutput());
    bySize->Update();
    if (bySize->GetNumberOfObjects() < 2)
    {
      itkExceptionMacro("SplitObjects needs two separate objects; the object of ForegroundValue "
                        << static_cast<typename NumericTraits<typename ImageType::PixelType>::PrintType>(foreground)
                        << " has " << bySize->GetNumberOfObjects() << " connected part(s)");
    }
    // Labels 1 and 2 are the two largest parts; each as an image of its own, with its centre's
    // height along the normal.
    typename ImageType::Pointer parts[2];
    double                      heights[2] = { 0.0, 0.0 };
    SizeValueType               counts[2] = { 0, 0 };
    for (unsigned int k = 0; k < 2; ++k)
    {
      parts[k] = ImageType::New();
      parts[k]->CopyInformation(image);
      parts[k]->SetRegions(image->GetLargestPossibleRegion());
      parts[k]->Allocate(true);
    }
    const LabelImage * labels = bySize->GetOutput();
    for (ImageRegionConstIteratorWithIndex<LabelImage> it(labels, labels->GetLargestPossibleRegion()); !it.IsAtEnd();
         ++it)
    {
      const SizeValueType label = it.Get();
      if (label == 1 || label == 2)
      {
        parts[label - 1]->SetPixel(it.GetIndex(), foreground);
        typename ImageType::PointType point;
        image->TransformIndexToPhysicalPoint(it.GetIndex(), point);
        for (unsigned int d = 0; d < ImageDimension; ++d)
        {
          heights[label - 1] += normal[d] * point[d];
        }
        ++counts[label - 1];
      }
    }
    const bool firstIsLower = heights[0] / counts[0] <= heights[1] / counts[1];
    return firstIsLower ? std::make_pair(parts[0], parts[1]) : std::make_pair(parts[1], parts[0]);
  }
  else
  {
    return {};
  }
}

template <typename TImage>
void
UnionOfSpheresMirrorSymmetry<TImage>::GenerateData()
{
  const ImageType * image = this->GetInput();
  if (m_MirrorAxis >= ImageDimension)
  {
    itkExceptionMacro("MirrorAxis must be below the image's dimension " << ImageDimension << "; it is "
                                                                        << m_MirrorAxis);
  }
  // The reflection about the plane through the grid's centre across the mirror axis.
  const auto &                            region = image->GetLargestPossibleRegion();
  ContinuousIndex<double, ImageDimension> middle;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    middle[d] = region.GetIndex(d) + 0.5 * (static_cast<double>(region.GetSize(d)) - 1.0);
  }
  typename ImageType::PointType center;
  image->TransformContinuousIndexToPhysicalPoint(middle, center);
  std::array<double, 3> normal{ { 0, 0, 0 } };
  std::array<double, 3> centre{ { 0, 0, 0 } };
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    normal[d] = image->GetDirection()[d][m_MirrorAxis];
    centre[d] = center[d];
  }
  typename ReflectionType::MatrixType householder;
  for (unsigned int r = 0; r < ImageDimension; ++r)
  {
    for (unsigned int c = 0; c < ImageDimension; ++c)
    {
      householder[r][c] = (r == c ? 1.0 : 0.0) - 2.0 * normal[r] * normal[c];
    }
  }
  auto reflection = ReflectionType::New();
  reflection->SetCenter(center);
  reflection->SetMatrix(householder);
  m_Reflection = reflection;

  m_ReflectedImage = Reflected(image, reflection);
  this->UpdateProgress(0.1f);

  if (m_SplitObjects)
  {
    if constexpr (ImageDimension == 3)
    {
      const auto objects = TwoLargestObjects(image, normal);
      m_Registration->SetFixedImage(objects.first);
      m_Registration->SetMovingImage(Reflected(objects.second, reflection));
    }
    else
    {
      itkExceptionMacro("SplitObjects takes a 3D image's objects; this image is 2D");
    }
  }
  else
  {
    m_Registration->SetFixedImage(image);
    m_Registration->SetMovingImage(m_ReflectedImage);
  }
  m_Registration->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  m_Registration->Update();
  const typename TransformType::ConstPointer transform = m_Registration->GetTransform();
  m_Registration->SetFixedImage(nullptr);
  m_Registration->SetMovingImage(nullptr);
  using SphereRegistration = typename RegistrationType::SphereRegistrationType;
  m_SymmetryPlane = SymmetryFromMirrorRegistration(SphereRegistration::ToAlignment(transform), centre, normal);
  this->GetTransformOutput()->Set(transform);
  this->UpdateProgress(1.0f);
}

template <typename TImage>
void
UnionOfSpheresMirrorSymmetry<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MirrorAxis: " << m_MirrorAxis << std::endl;
  os << indent << "SplitObjects: " << m_SplitObjects << std::endl;
  os << indent << "Registration:" << std::endl;
  m_Registration->Print(os, indent.GetNextIndent());
  os << indent << "SymmetryPlane: point (";
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    os << (d ? ", " : "") << m_SymmetryPlane.Point[d];
  }
  os << "), normal (";
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    os << (d ? ", " : "") << m_SymmetryPlane.Normal[d];
  }
  os << ")" << std::endl;
}

} // end namespace itk

#endif
