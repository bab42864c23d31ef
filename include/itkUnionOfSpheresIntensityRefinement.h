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
#ifndef itkUnionOfSpheresIntensityRefinement_h
#define itkUnionOfSpheresIntensityRefinement_h

#include "itkImageRegistrationMethodv4.h"
#include "itkMeanSquaresImageToImageMetricv4.h"
#include "itkRegistrationParameterScalesFromPhysicalShift.h"
#include "itkRegularStepGradientDescentOptimizerv4.h"

namespace itk
{

/** \brief Refines a transform (for example UnionOfSpheresRegistrationMethod's, which needs no
 * starting guess) by ITK's v4 intensity registration: ImageRegistrationMethodv4 with the mean
 * squares metric, a regular-step gradient descent (scales from physical shifts, at most
 * `maximumIterations` steps, 1 to 1e-4 physical units) on the full images, one level. The
 * transform is re-centred on the fixed image's centre first (the same map), which conditions the
 * rotation against the translation. Returns the refined copy; `initial` is left as it is. Throws
 * what ITK's registration throws.
 *
 * This is the usual division of labour: the spheres find the transform from any start, with
 * rotations of any size; the intensity metric adds the last hundredths of a degree.
 * \ingroup UnionOfSpheres
 */
template <typename TImage, typename TTransform>
typename TTransform::Pointer
RefineTransformByIntensity(const TImage * fixed, const TImage * moving, const TTransform * initial,
                           unsigned int maximumIterations = 200)
{
  using RegistrationType = ImageRegistrationMethodv4<TImage, TImage, TTransform>;
  auto transform = TTransform::New();
  {
    typename TImage::IndexType                      first = fixed->GetLargestPossibleRegion().GetIndex();
    ContinuousIndex<double, TImage::ImageDimension> middle;
    for (unsigned int d = 0; d < TImage::ImageDimension; ++d)
    {
      middle[d] = first[d] + 0.5 * (static_cast<double>(fixed->GetLargestPossibleRegion().GetSize(d)) - 1.0);
    }
    typename TTransform::InputPointType center;
    fixed->TransformContinuousIndexToPhysicalPoint(middle, center);
    transform->SetCenter(center);
    transform->SetMatrix(initial->GetMatrix());
    transform->SetOffset(initial->GetOffset());
  }
  auto metric = MeanSquaresImageToImageMetricv4<TImage, TImage>::New();
  auto scales = RegistrationParameterScalesFromPhysicalShift<MeanSquaresImageToImageMetricv4<TImage, TImage>>::New();
  scales->SetMetric(metric);
  auto optimizer = RegularStepGradientDescentOptimizerv4<double>::New();
  optimizer->SetLearningRate(0.5);
  optimizer->SetMinimumStepLength(1e-4);
  optimizer->SetRelaxationFactor(0.5);
  optimizer->SetNumberOfIterations(maximumIterations);
  optimizer->SetScalesEstimator(scales);
  auto registration = RegistrationType::New();
  registration->SetFixedImage(fixed);
  registration->SetMovingImage(moving);
  registration->SetMetric(metric);
  registration->SetOptimizer(optimizer);
  registration->SetInitialTransform(transform);
  registration->InPlaceOn();
  registration->SetNumberOfLevels(1);
  registration->SetSmoothingSigmasPerLevel(typename RegistrationType::SmoothingSigmasArrayType(1, 0.0));
  typename RegistrationType::ShrinkFactorsArrayType shrink(1);
  shrink[0] = 1;
  registration->SetShrinkFactorsPerLevel(shrink);
  registration->Update();
  return transform;
}

} // end namespace itk

#endif
