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
#ifndef itkUnionOfSpheresImageRegistrationMethod_hxx
#define itkUnionOfSpheresImageRegistrationMethod_hxx

#include "itkUnionOfSpheresImageRegistrationMethod.h"
#include "itkUnionOfSpheresImageStages.h"
#include "itkBinShrinkImageFilter.h"
#include <algorithm>
#include <exception>
#include <utility>

namespace itk
{

template <typename TImage, typename TTransform>
UnionOfSpheresImageRegistrationMethod<TImage, TTransform>::UnionOfSpheresImageRegistrationMethod() = default;

template <typename TImage, typename TTransform>
void
UnionOfSpheresImageRegistrationMethod<TImage, TTransform>::SetShrinkFactorsPerLevel(
  const std::vector<unsigned int> & factors)
{
  if (factors.empty() || std::find(factors.begin(), factors.end(), 0u) != factors.end())
  {
    itkExceptionMacro("ShrinkFactorsPerLevel needs at least one level, and every factor at least 1");
  }
  if (factors != m_ShrinkFactorsPerLevel)
  {
    m_ShrinkFactorsPerLevel = factors;
    this->Modified();
  }
}

template <typename TImage, typename TTransform>
auto
UnionOfSpheresImageRegistrationMethod<TImage, TTransform>::BuildModel(const ImageType * image,
                                                                      unsigned int shrinkFactor, double lo, double hi,
                                                                      double & seconds) const ->
  typename UnionOfSpheresType::Pointer
{
  const auto                       start = std::chrono::steady_clock::now();
  typename ImageType::ConstPointer input = image;
  if (shrinkFactor > 1)
  {
    const auto size = image->GetLargestPossibleRegion().GetSize();
    if (size[0] < 2 * shrinkFactor || size[1] < 2 * shrinkFactor)
    {
      itkExceptionMacro("an image of " << size << " pixels binned by " << shrinkFactor
                                       << " is smaller than the 2x2 pixels a union needs");
    }
    const auto binned = BinShrinkImageFilter<ImageType, ImageType>::New();
    binned->SetInput(image);
    binned->SetShrinkFactors(shrinkFactor);
    // One thread: the other image's union is built beside it.
    binned->SetNumberOfWorkUnits(1);
    binned->Update();
    input = binned->GetOutput();
  }
  double buildSeconds = 0.0;
  double simplifySeconds = 0.0;
  auto   spheres = UnionOfSpheresImageStages::BuildHeightFieldUnion<ImageType>(
    input, lo, hi, m_ModelOptions, 1, buildSeconds, simplifySeconds);
  seconds = UnionOfSpheresImageStages::SecondsSince(start);
  return spheres;
}

template <typename TImage, typename TTransform>
void
UnionOfSpheresImageRegistrationMethod<TImage, TTransform>::GenerateData()
{
  const ImageType * fixed = this->GetFixedImage();
  const ImageType * moving = this->GetMovingImage();
  const auto        fixedRange = UnionOfSpheresImageStages::JointIntensityRange<ImageType>({ fixed });
  const auto        movingRange = UnionOfSpheresImageStages::JointIntensityRange<ImageType>({ moving });
  // A constant image's union is a flat slab, which any rotation maps onto itself: no answer.
  for (const auto & [name, range] : { std::make_pair("fixed", fixedRange), std::make_pair("moving", movingRange) })
  {
    if (range.first == range.second)
    {
      itkExceptionMacro("the " << name << " image is constant (" << range.first << "): nothing to register");
    }
  }
  const double             lo = std::min(fixedRange.first, movingRange.first);
  const double             hi = std::max(fixedRange.second, movingRange.second);
  SphereRegistrationType * sphereRegistration = this->GetModifiableSphereRegistration();
  m_LevelResults.clear();
  typename TransformType::ConstPointer start = m_InitialTransform;
  for (const unsigned int factor : m_ShrinkFactorsPerLevel)
  {
    LevelResult level;
    level.ShrinkFactor = factor;
    // The two unions are independent: built side by side on the filter's threader.
    const ImageType *                    images[2] = { fixed, moving };
    double *                             seconds[2] = { &level.FixedModelSeconds, &level.MovingModelSeconds };
    typename UnionOfSpheresType::Pointer spheres[2];
    UnionOfSpheresImageStages::RunTwoSideBySide(
      this->GetMultiThreader(), this->GetNumberOfWorkUnits(), [&](SizeValueType j) {
        spheres[j] = BuildModel(images[j], factor, lo, hi, *seconds[j]);
      });
    const auto & fixedSpheres = spheres[0];
    const auto & movingSpheres = spheres[1];
    level.NumberOfFixedSpheres = fixedSpheres->GetNumberOfSpheres();
    level.NumberOfMovingSpheres = movingSpheres->GetNumberOfSpheres();

    const auto registrationStart = std::chrono::steady_clock::now();
    sphereRegistration->SetFixedSpheres(fixedSpheres);
    sphereRegistration->SetMovingSpheres(movingSpheres);
    sphereRegistration->SetInitialTransform(start);
    sphereRegistration->Update();
    level.RegistrationSeconds = UnionOfSpheresImageStages::SecondsSince(registrationStart);
    level.NumberOfIterations = sphereRegistration->GetNumberOfIterations();
    level.NumberOfPairsKept = sphereRegistration->GetNumberOfPairsKept();
    level.RMS = sphereRegistration->GetRMS();
    m_LevelResults.push_back(level);

    // Each update of the sphere registration makes a new transform, so this one stays as it is.
    start = sphereRegistration->GetTransform();
    this->UpdateProgress(static_cast<float>(m_LevelResults.size()) /
                         static_cast<float>(m_ShrinkFactorsPerLevel.size()));
  }
  // The levels' unions are not kept: they are large, and the sphere registration is set up anew.
  sphereRegistration->SetFixedSpheres(nullptr);
  sphereRegistration->SetMovingSpheres(nullptr);
  sphereRegistration->SetInitialTransform(nullptr);

  this->GetTransformOutput()->Set(start);
}

template <typename TImage, typename TTransform>
void
UnionOfSpheresImageRegistrationMethod<TImage, TTransform>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "ShrinkFactorsPerLevel:";
  for (const unsigned int factor : m_ShrinkFactorsPerLevel)
  {
    os << " " << factor;
  }
  os << std::endl;
  os << indent << "ModelOptions: " << m_ModelOptions << std::endl;
  os << indent << "InitialTransform: " << m_InitialTransform.GetPointer() << std::endl;
  for (const auto & level : m_LevelResults)
  {
    os << indent << "Level (shrink " << level.ShrinkFactor << "): " << level.NumberOfFixedSpheres << " and "
       << level.NumberOfMovingSpheres << " spheres, " << level.NumberOfIterations << " iterations, "
       << level.NumberOfPairsKept << " pairs kept, RMS " << level.RMS << std::endl;
  }
}

} // end namespace itk

#endif
