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
#ifndef itkUnionOfSpheresMorphImageFilter_hxx
#define itkUnionOfSpheresMorphImageFilter_hxx

#include "itkUnionOfSpheresMorphImageFilter.h"
#include "itkUnionOfSpheresPixelTracking.h"
#include "itkAffineTransform.h"
#include "itkUnionOfSpheresImageRegistrationMethod.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkUnionOfSpheresImageStages.h"
#include "itkUnionOfSpheresMatcher.h"
#include "itkUnionOfSpheresModelCache.h"
#include <algorithm>
#include <chrono>

namespace itk
{

template <typename TImage>
UnionOfSpheresMorphImageFilter<TImage>::UnionOfSpheresMorphImageFilter()
  : m_Interpolator(LinearInterpolateImageFunction<ImageType, double>::New())
  , m_SphereInterpolator(UnionOfSpheresInterpolator<UnionOfSpheresType>::New())
{}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::VerifyInputInformation() ITKv5_CONST
{
  const ImageType * a = this->GetInput(0);
  const ImageType * b = this->GetInput(1);
  if (m_ResampleInput2)
  {
    return;
  }
  const double tolerance = 1e-6 * a->GetSpacing()[0];
  bool         same = a->GetLargestPossibleRegion() == b->GetLargestPossibleRegion();
  for (unsigned int d = 0; d < ImageType::ImageDimension; ++d)
  {
    same = same && std::abs(a->GetOrigin()[d] - b->GetOrigin()[d]) <= tolerance &&
           std::abs(a->GetSpacing()[d] - b->GetSpacing()[d]) <= tolerance;
    for (unsigned int e = 0; e < ImageType::ImageDimension; ++e)
    {
      same = same && std::abs(a->GetDirection()[d][e] - b->GetDirection()[d][e]) <= 1e-6;
    }
  }
  if (!same)
  {
    itkExceptionMacro("inputs 1 and 2 lie on different grids (input 1: region "
                      << a->GetLargestPossibleRegion() << " origin " << a->GetOrigin() << " spacing " << a->GetSpacing()
                      << "; input 2: region " << b->GetLargestPossibleRegion() << " origin " << b->GetOrigin()
                      << " spacing " << b->GetSpacing()
                      << "; directions compared too): resample input 2 onto input 1's grid, or turn "
                         "ResampleInput2 on");
  }
}

template <typename TImage>
MatchingOptions
UnionOfSpheresMorphImageFilter<TImage>::DefaultMatchingOptions()
{
  MatchingOptions options;
  options.CrossFadeLimit = 0.6;
  return options;
}

template <typename TImage>
auto
UnionOfSpheresMorphImageFilter<TImage>::BuildModel(const ImageType * image, double lo, double hi) ->
  typename UnionOfSpheresType::Pointer
{
  return UnionOfSpheresImageStages::BuildHeightFieldUnion(
    image, lo, hi, m_ModelOptions, this->GetNumberOfWorkUnits(), m_BuildSeconds, m_SimplifySeconds);
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::BuildModels(const ImageType * a, const ImageType * b)
{
  m_BuildSeconds = 0.0;
  m_SimplifySeconds = 0.0;
  m_ImageB = b;
  if (m_ResampleInput2)
  {
    const auto resampler = ResampleImageFilter<ImageType, ImageType>::New();
    resampler->SetInput(b);
    resampler->SetOutputParametersFromImage(a);
    resampler->Update();
    m_ImageB = resampler->GetOutput();
  }

  // One window for both: equal intensities must give equal heights.
  const auto [lo, hi] = UnionOfSpheresImageStages::JointIntensityRange<ImageType>({ a, m_ImageB.GetPointer() });
  m_SpheresA = this->BuildModel(a, lo, hi);
  this->UpdateProgress(0.4f);
  m_SpheresB = this->BuildModel(m_ImageB, lo, hi);
  m_ArraysA = m_SpheresA->GetSphereArrays();
  m_ArraysB = m_SpheresB->GetSphereArrays();
  m_BuiltWith = this->CurrentBuildKey();
  m_BuildTime.Modified();
  ++m_NumberOfModelBuilds;
  this->UpdateProgress(0.8f);
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::MatchModels(const ImageType * a)
{
  const auto start = std::chrono::steady_clock::now();
  const auto matcher = UnionOfSpheresMatcher<UnionOfSpheresType>::New();
  matcher->SetSpheresA(m_SpheresA);
  matcher->SetSpheresB(m_SpheresB);
  SphereAlignment alignment;
  if (m_RenderMode == UnionOfSpheresRenderMode::CorrespondenceField)
  {
    // The field needs pairs across any motion: match in A's frame aligned onto B by the spheres'
    // own affine registration (on the images binned 2 x 2), so a turn or a shift farther than the
    // objects' size still pairs like with like; the motion keeps the alignment as its global part.
    m_PlaneA = UnionOfSpheresImageStages::PlaneOf(a);
    m_PlaneB = UnionOfSpheresImageStages::PlaneOf(m_ImageB.GetPointer());
    alignment = this->SimplestGlobalMotion(a, this->AffineAlignment(a, m_ImageB));
    matcher->SetGivenAlignment(alignment);
  }
  matcher->SetMatchingOptions(m_MatchingOptions);
  matcher->Compute();

  m_SphereInterpolator->SetSpheresA(m_SpheresA);
  m_SphereInterpolator->SetSpheresB(m_SpheresB);
  m_SphereInterpolator->SetMatching(matcher->GetMatching());
  if (m_RenderMode == UnionOfSpheresRenderMode::CorrespondenceField)
  {
    this->ComputeField(a, InBufferPixels(a, alignment));
  }
  m_MatchSeconds = UnionOfSpheresImageStages::SecondsSince(start);
  m_MatchedWith = this->CurrentMatchKey();
  ++m_NumberOfMatchings;
}

template <typename TImage>
SphereAlignment
UnionOfSpheresMorphImageFilter<TImage>::AffineAlignment(const ImageType * a, const ImageType * b) const
{
  using TransformType = AffineTransform<double, 2>;
  const auto registration = UnionOfSpheresImageRegistrationMethod<ImageType, TransformType>::New();
  registration->SetFixedImage(a);
  registration->SetMovingImage(b);
  registration->SetShrinkFactorsPerLevel({ 2 });
  SphereAlignment alignment;
  try
  {
    registration->Update();
  }
  catch (const ExceptionObject &)
  {
    // Images the registration cannot take (a constant one, one too small to bin) are matched
    // where they lie.
    alignment.Dimension = 3;
    return alignment;
  }
  const TransformType * transform = registration->GetTransform();
  alignment.Dimension = 3;
  alignment.Matrix = { { transform->GetMatrix()[0][0],
                         transform->GetMatrix()[0][1],
                         0.0,
                         transform->GetMatrix()[1][0],
                         transform->GetMatrix()[1][1],
                         0.0,
                         0.0,
                         0.0,
                         1.0 } };
  alignment.Offset = { { transform->GetOffset()[0], transform->GetOffset()[1], 0.0 } };
  return alignment;
}

template <typename TImage>
SphereAlignment
UnionOfSpheresMorphImageFilter<TImage>::SimplestGlobalMotion(const ImageType *       a,
                                                             const SphereAlignment & registered) const
{
  // A symmetric object (a disc) fits a turn as well as a shift; no move, or the shift of the
  // intensity centroids, is taken wherever it explains B about as well.
  const PlaneAffine shift = CentroidShift(m_PlaneA, m_PlaneB);
  SphereAlignment   shifted;
  shifted.Dimension = 3;
  ContinuousIndex<double, 2> from;
  ContinuousIndex<double, 2> to;
  from.Fill(0.0);
  to[0] = shift.Offset[0];
  to[1] = shift.Offset[1];
  typename ImageType::PointType start;
  typename ImageType::PointType end;
  a->TransformContinuousIndexToPhysicalPoint(from, start);
  a->TransformContinuousIndexToPhysicalPoint(to, end);
  shifted.Offset = { { end[0] - start[0], end[1] - start[1], 0.0 } };
  SphereAlignment still;
  still.Dimension = 3;
  const double registeredDifference = MeanSquaredDifferenceAligned(m_PlaneA, m_PlaneB, InBufferPixels(a, registered));
  for (const SphereAlignment & simpler : { still, shifted })
  {
    if (MeanSquaredDifferenceAligned(m_PlaneA, m_PlaneB, InBufferPixels(a, simpler)) <= 1.1 * registeredDifference)
    {
      return simpler;
    }
  }
  return registered;
}

template <typename TImage>
PlaneAffine
UnionOfSpheresMorphImageFilter<TImage>::InBufferPixels(const ImageType * image, const SphereAlignment & alignment)
{
  // The map of buffer positions: buffer -> physical -> aligned physical -> buffer, read off at
  // three points.
  const auto first = image->GetLargestPossibleRegion().GetIndex();
  const auto carry = [&](double x, double y, double * out) {
    ContinuousIndex<double, 2> index;
    index[0] = x + static_cast<double>(first[0]);
    index[1] = y + static_cast<double>(first[1]);
    typename ImageType::PointType point;
    image->TransformContinuousIndexToPhysicalPoint(index, point);
    typename ImageType::PointType mapped;
    for (unsigned int d = 0; d < 2; ++d)
    {
      mapped[d] = alignment.Matrix[3 * d] * point[0] + alignment.Matrix[3 * d + 1] * point[1] + alignment.Offset[d];
    }
    const auto back = image->template TransformPhysicalPointToContinuousIndex<double>(mapped);
    out[0] = back[0] - static_cast<double>(first[0]);
    out[1] = back[1] - static_cast<double>(first[1]);
  };
  double origin[2];
  double alongX[2];
  double alongY[2];
  carry(0.0, 0.0, origin);
  carry(1.0, 0.0, alongX);
  carry(0.0, 1.0, alongY);
  PlaneAffine map;
  map.Matrix[0] = alongX[0] - origin[0];
  map.Matrix[1] = alongY[0] - origin[0];
  map.Matrix[2] = alongX[1] - origin[1];
  map.Matrix[3] = alongY[1] - origin[1];
  map.Offset[0] = origin[0];
  map.Offset[1] = origin[1];
  return map;
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::ComputeField(const ImageType * a, const PlaneAffine & global)
{
  const auto &                   region = a->GetLargestPossibleRegion();
  const auto                     first = region.GetIndex();
  const std::vector<FieldSample> samples = UnionOfSpheresImageStages::FieldSamplesOf(
    m_ArraysA, m_ArraysB, m_SphereInterpolator->GetMatching(), [&](const double * center, double * buffer) {
      const typename ImageType::PointType point{ { center[0], center[1] } };
      const auto                          index = a->template TransformPhysicalPointToContinuousIndex<double>(point);
      for (unsigned int d = 0; d < 2; ++d)
      {
        buffer[d] = index[d] - static_cast<double>(first[d]);
      }
    });
  m_Motion = ComputeCorrespondenceMotion(m_PlaneA, m_PlaneB, samples, global, m_FieldOptions);
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::RenderAlongCorrespondenceField()
{
  ImageType *      output = this->GetOutput();
  const PlaneImage frame = RenderAlongMotion(m_PlaneA, m_PlaneB, m_Motion, m_T, m_FieldOptions.CubicSampling);
  const auto       first = output->GetLargestPossibleRegion().GetIndex();
  for (ImageRegionIteratorWithIndex<ImageType> it(output, output->GetRequestedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    it.Set(UnionOfSpheresImageStages::ToPixel<PixelType>(
      frame.Pixels[static_cast<SizeValueType>(index[0] - first[0]) +
                   frame.Width * static_cast<SizeValueType>(index[1] - first[1])]));
  }
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::GenerateData()
{
  if (!m_Interpolator)
  {
    itkExceptionMacro("no Interpolator set");
  }
  if (!(m_OcclusionMargin >= 0.0))
  {
    itkExceptionMacro("OcclusionMargin must be >= 0 (infinity: off), not " << m_OcclusionMargin);
  }
  this->UpdateProgress(0.0f);
  const SizeValueType builds = m_NumberOfModelBuilds;
  if (ModelsAreOutOfDate({ this->GetInput(0), this->GetInput(1) },
                         m_NumberOfModelBuilds,
                         m_BuiltWith,
                         this->CurrentBuildKey(),
                         m_BuildTime))
  {
    this->BuildModels(this->GetInput(0), this->GetInput(1));
  }
  if (m_NumberOfModelBuilds != builds || m_MatchedWith != this->CurrentMatchKey())
  {
    this->MatchModels(this->GetInput(0));
  }
  const auto start = std::chrono::steady_clock::now();
  this->AllocateOutputs();
  if (m_RenderMode == UnionOfSpheresRenderMode::CorrespondenceField)
  {
    this->RenderAlongCorrespondenceField();
  }
  else
  {
    this->RenderByPixelTracking();
  }
  m_RenderSeconds = UnionOfSpheresImageStages::SecondsSince(start);
  this->UpdateProgress(1.0f);
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::RenderByPixelTracking()
{
  const ImageType * a = this->GetInput(0);
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  ImageType *       output = this->GetOutput();
  const ImageType * b = m_ImageB;

  m_SphereInterpolator->SetRadiusInterpolation(m_RadiusInterpolation);
  m_SphereInterpolator->SetUseFeatureRotations(m_UseFeatureRotations);
  const InterpolatedSpheres  at = m_SphereInterpolator->Evaluate(m_T);
  const SurfaceTracker       tracker(m_ArraysA, m_ArraysB, m_SphereInterpolator->GetMatching(), at, m_OcclusionMargin);
  InterpolatorType * const   interpolatorA = m_Interpolator;
  const LightObject::Pointer anotherInterpolator = m_Interpolator->CreateAnother();
  auto * const               interpolatorB = dynamic_cast<InterpolatorType *>(anotherInterpolator.GetPointer());
  interpolatorA->SetInputImage(a);
  interpolatorB->SetInputImage(b);

  using RegionType = typename ImageType::RegionType;
  const RegionType & requested = output->GetRequestedRegion();
  IndexValueType     index[2];
  SizeValueType      size[2];
  UnionOfSpheresImageStages::RegionBounds(requested, index, size);
  const std::vector<double> moves = TrackDisplacements(tracker,
                                                       UnionOfSpheresImageStages::TrackingGridOf(output),
                                                       index,
                                                       size,
                                                       m_DisplacementMedianRadius,
                                                       this->GetMultiThreader());
  this->GetMultiThreader()->template ParallelizeImageRegion<ImageType::ImageDimension>(
    requested,
    [&](const RegionType & region) {
      UnionOfSpheresImageStages::BlendTracked(
        a, b, *interpolatorA, *interpolatorB, moves, requested, region, m_T, m_ConsistencyFallback, output);
    },
    this);
}

template <typename TImage>
void
UnionOfSpheresMorphImageFilter<TImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "T: " << m_T << std::endl;
  os << indent << "ModelOptions: " << m_ModelOptions << std::endl;
  os << indent << "MatchingOptions: " << m_MatchingOptions << std::endl;
  os << indent << "RenderMode: " << m_RenderMode << std::endl;
  os << indent << "FieldOptions: " << m_FieldOptions << std::endl;
  os << indent << "RadiusInterpolation: "
     << (m_RadiusInterpolation == UnionOfSpheresRadiusInterpolation::Linear ? "Linear" : "Volume") << std::endl;
  os << indent << "UseFeatureRotations: " << m_UseFeatureRotations << std::endl;
  os << indent << "DisplacementMedianRadius: " << m_DisplacementMedianRadius << std::endl;
  os << indent << "ConsistencyFallback: " << m_ConsistencyFallback << std::endl;
  os << indent << "OcclusionMargin: " << m_OcclusionMargin << std::endl;
  os << indent << "ResampleInput2: " << m_ResampleInput2 << std::endl;
  os << indent << "Interpolator: " << m_Interpolator.GetPointer() << std::endl;
  os << indent << "NumberOfModelBuilds: " << m_NumberOfModelBuilds << ", NumberOfMatchings: " << m_NumberOfMatchings
     << std::endl;
}

} // end namespace itk

#endif
