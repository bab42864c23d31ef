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
#ifndef itkUnionOfSpheresBinaryImageRegistrationMethod_hxx
#define itkUnionOfSpheresBinaryImageRegistrationMethod_hxx

#include "itkUnionOfSpheresBinaryImageRegistrationMethod.h"
#include "itkUnionOfSpheresBinaryObjectUnion.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkUnionOfSpheresImageStages.h"
#include <algorithm>
#include <chrono>
#include <cmath>

namespace itk
{

namespace UnionOfSpheresBinaryRegistrationDetail
{
/** Boundary pixels this close to a grid's edge (in pixels) are left out of the surface fit: the
 * object may be cut there, and a resampled image's edge is blurred by a pixel or so. */
constexpr double EdgeMargin = 2.0;
/** Rounds of the surface fit, each on the overlap its predecessor's map gives. */
constexpr unsigned int SurfaceFitRounds = 3;
/** Closest-point iterations per round. */
constexpr unsigned int SurfaceFitIterations = 100;
} // namespace UnionOfSpheresBinaryRegistrationDetail

template <typename TImage, typename TTransform>
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::UnionOfSpheresBinaryImageRegistrationMethod()
{
  // The boundary fit here works on the objects' pixels, not on the unions' boundaries.
  SphereRegistrationType * sphereRegistration = this->GetModifiableSphereRegistration();
  RegistrationOptions      options = sphereRegistration->GetOptions();
  options.RefineBySurfaces = false;
  sphereRegistration->SetOptions(options);
}

template <typename TImage, typename TTransform>
auto
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::BinnedObject(const ImageType * image) const ->
  typename MaskType::Pointer
{
  const auto &                   region = image->GetLargestPossibleRegion();
  typename MaskType::SizeType    size;
  typename MaskType::SpacingType spacing;
  typename MaskType::PointType   origin = image->GetOrigin();
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    size[d] = region.GetSize(d) / m_EffectiveShrinkFactor;
    if (size[d] < 2)
    {
      itkExceptionMacro("an image of " << region.GetSize() << " pixels binned by " << m_EffectiveShrinkFactor
                                       << " is smaller than the 2 pixels per axis a union needs");
    }
    spacing[d] = image->GetSpacing()[d] * m_EffectiveShrinkFactor;
  }
  // A binned pixel's centre is the centre of the pixels it holds.
  typename ImageType::PointType           firstCentre;
  ContinuousIndex<double, ImageDimension> first;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    first[d] = region.GetIndex(d) + 0.5 * (m_EffectiveShrinkFactor - 1.0);
  }
  image->TransformContinuousIndexToPhysicalPoint(first, firstCentre);
  origin = firstCentre;
  auto mask = MaskType::New();
  mask->SetRegions(size);
  mask->SetSpacing(spacing);
  mask->SetOrigin(origin);
  mask->SetDirection(image->GetDirection());
  mask->Allocate(true);
  for (ImageRegionConstIteratorWithIndex<ImageType> it(image, region); !it.IsAtEnd(); ++it)
  {
    if (it.Get() != m_ForegroundValue)
    {
      continue;
    }
    typename MaskType::IndexType binned;
    bool                         inside = true;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      binned[d] = (it.GetIndex()[d] - region.GetIndex(d)) / static_cast<IndexValueType>(m_EffectiveShrinkFactor);
      inside = inside && binned[d] < static_cast<IndexValueType>(size[d]);
    }
    if (inside)
    {
      mask->SetPixel(binned, 1);
    }
  }
  return mask;
}

template <typename TImage, typename TTransform>
auto
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::BuildModel(const ImageType * image) const ->
  typename UnionOfSpheresType::Pointer
{
  // One thread: the other image's union is built beside it.
  return BinaryObjectUnion<MaskType, UnionOfSpheresType>(BinnedObject(image), 1, m_TargetNumberOfSpheres, 1);
}

template <typename TImage, typename TTransform>
std::vector<double>
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::BoundarySamples(const ImageType * image) const
{
  namespace Detail = UnionOfSpheresBinaryRegistrationDetail;
  const auto &                               region = image->GetLargestPossibleRegion();
  const auto                                 margin = static_cast<IndexValueType>(Detail::EdgeMargin);
  std::vector<typename ImageType::IndexType> boundary;
  for (ImageRegionConstIteratorWithIndex<ImageType> it(image, region); !it.IsAtEnd(); ++it)
  {
    if (it.Get() != m_ForegroundValue)
    {
      continue;
    }
    const auto index = it.GetIndex();
    bool       nearEdge = false;
    bool       outsideNeighbour = false;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      const IndexValueType low = region.GetIndex(d);
      const IndexValueType high = low + static_cast<IndexValueType>(region.GetSize(d)) - 1;
      nearEdge = nearEdge || index[d] < low + margin || index[d] > high - margin;
      for (const IndexValueType step : { -1, 1 })
      {
        auto neighbour = index;
        neighbour[d] += step;
        outsideNeighbour =
          outsideNeighbour || (region.IsInside(neighbour) && image->GetPixel(neighbour) != m_ForegroundValue);
      }
    }
    if (outsideNeighbour && !nearEdge)
    {
      boundary.push_back(index);
    }
  }
  const SizeValueType stride = std::max<SizeValueType>(
    1, (boundary.size() + m_NumberOfSurfaceSamples - 1) / std::max<SizeValueType>(1, m_NumberOfSurfaceSamples));
  std::vector<double> samples;
  samples.reserve(ImageDimension * (boundary.size() / stride + 1));
  for (SizeValueType i = 0; i < boundary.size(); i += stride)
  {
    typename ImageType::PointType point;
    image->TransformIndexToPhysicalPoint(boundary[i], point);
    samples.insert(samples.end(), point.Begin(), point.End());
  }
  return samples;
}

template <typename TImage, typename TTransform>
std::vector<double>
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::SamplesMappedInside(
  const std::vector<double> & samples, const MapType * transform, const ImageType * image)
{
  const auto &        region = image->GetLargestPossibleRegion();
  std::vector<double> inside;
  inside.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); i += ImageDimension)
  {
    typename MapType::InputPointType point;
    std::copy_n(samples.begin() + i, ImageDimension, point.Begin());
    ContinuousIndex<double, ImageDimension> index;
    image->TransformPhysicalPointToContinuousIndex(transform->TransformPoint(point), index);
    bool keep = true;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      const double low = region.GetIndex(d) + UnionOfSpheresBinaryRegistrationDetail::EdgeMargin;
      const double high = region.GetIndex(d) + static_cast<double>(region.GetSize(d)) - 1.0 -
                          UnionOfSpheresBinaryRegistrationDetail::EdgeMargin;
      keep = keep && index[d] >= low && index[d] <= high;
    }
    if (keep)
    {
      inside.insert(inside.end(), samples.begin() + i, samples.begin() + i + ImageDimension);
    }
  }
  return inside;
}

template <typename TImage, typename TTransform>
unsigned int
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::AutomaticShrinkFactor(
  const ImageType * const (&images)[2]) const
{
  // Each object's bounding box (an object without a pixel is refused): the automatic binning
  // sizes the objects, not the images, which may hold a small object in a large field.
  double boxPixels = 0.0;
  for (unsigned int j = 0; j < 2; ++j)
  {
    typename ImageType::IndexType low;
    typename ImageType::IndexType high;
    low.Fill(NumericTraits<IndexValueType>::max());
    high.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
    for (ImageRegionConstIteratorWithIndex<ImageType> it(images[j], images[j]->GetLargestPossibleRegion());
         !it.IsAtEnd();
         ++it)
    {
      if (it.Get() == m_ForegroundValue)
      {
        for (unsigned int d = 0; d < ImageDimension; ++d)
        {
          low[d] = std::min(low[d], it.GetIndex()[d]);
          high[d] = std::max(high[d], it.GetIndex()[d]);
        }
      }
    }
    if (low[0] > high[0])
    {
      itkExceptionMacro("the " << (j == 0 ? "fixed" : "moving") << " image has no pixel of ForegroundValue "
                               << static_cast<typename NumericTraits<PixelType>::PrintType>(m_ForegroundValue));
    }
    double pixels = 1.0;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      pixels *= static_cast<double>(high[d] - low[d] + 1);
    }
    boxPixels = std::max(boxPixels, pixels);
  }
  unsigned int factor = 1;
  while (boxPixels / std::pow(factor, ImageDimension) > MaximumBinnedPixels)
  {
    ++factor;
  }
  return factor;
}

template <typename TImage, typename TTransform>
auto
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::FitSurfaces(const ImageType * const (&images)[2],
                                                                             const TransformType * start) ->
  typename TransformType::ConstPointer
{
  namespace Detail = UnionOfSpheresBinaryRegistrationDetail;
  // The surface fit on the overlap of the two grids, found anew from each round's map.
  typename TransformType::ConstPointer transform = start;
  std::vector<double>                  samples[2];
  UnionOfSpheresImageStages::RunTwoSideBySide(this->GetMultiThreader(),
                                              this->GetNumberOfWorkUnits(),
                                              [&](SizeValueType j) { samples[j] = BoundarySamples(images[j]); });
  SphereAlignment alignment = SphereRegistrationType::ToAlignment(transform);
  for (unsigned int round = 0; round < Detail::SurfaceFitRounds; ++round)
  {
    const auto inverse = transform->GetInverseTransform();
    if (!inverse)
    {
      break; // a singular (affine) map: no overlap to find
    }
    const auto          fixedSamples = SamplesMappedInside(samples[0], transform, images[1]);
    const auto          movingSamples = SamplesMappedInside(samples[1], inverse.GetPointer(), images[0]);
    const SizeValueType needed = ImageDimension + 1;
    if (fixedSamples.size() < needed * ImageDimension || movingSamples.size() < needed * ImageDimension)
    {
      break;
    }
    alignment = RefineAlignmentByClosestPoints(alignment,
                                               fixedSamples,
                                               std::vector<SizeValueType>(fixedSamples.size() / ImageDimension, 0),
                                               movingSamples,
                                               std::vector<SizeValueType>(movingSamples.size() / ImageDimension, 0),
                                               Detail::SurfaceFitIterations,
                                               m_SurfaceTrimFraction,
                                               SphereRegistrationType::Kind);
    transform = SphereRegistrationType::FromAlignment(alignment);
    this->UpdateProgress(0.6f + 0.4f * static_cast<float>(round + 1) / Detail::SurfaceFitRounds);
  }
  return transform;
}

template <typename TImage, typename TTransform>
void
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::GenerateData()
{
  namespace Detail = UnionOfSpheresBinaryRegistrationDetail;
  const ImageType * images[2] = { this->GetFixedImage(), this->GetMovingImage() };
  if (m_SurfaceTrimFraction < 0.0 || m_SurfaceTrimFraction > 0.9)
  {
    itkExceptionMacro("SurfaceTrimFraction must lie in [0, 0.9]; it is " << m_SurfaceTrimFraction);
  }
  // Called whatever ShrinkFactor is: it also refuses an image without the object.
  const unsigned int automaticShrinkFactor = AutomaticShrinkFactor(images);
  m_EffectiveShrinkFactor = m_ShrinkFactor > 0 ? m_ShrinkFactor : automaticShrinkFactor;

  // The unions, side by side.
  auto                                 start = std::chrono::steady_clock::now();
  typename UnionOfSpheresType::Pointer spheres[2];
  UnionOfSpheresImageStages::RunTwoSideBySide(this->GetMultiThreader(),
                                              this->GetNumberOfWorkUnits(),
                                              [&](SizeValueType j) { spheres[j] = BuildModel(images[j]); });
  m_NumberOfFixedSpheres = spheres[0]->GetNumberOfSpheres();
  m_NumberOfMovingSpheres = spheres[1]->GetNumberOfSpheres();
  m_ModelSeconds = UnionOfSpheresImageStages::SecondsSince(start);
  this->UpdateProgress(0.4f);

  start = std::chrono::steady_clock::now();
  SphereRegistrationType * sphereRegistration = this->GetModifiableSphereRegistration();
  sphereRegistration->SetFixedSpheres(spheres[0]);
  sphereRegistration->SetMovingSpheres(spheres[1]);
  sphereRegistration->Update();
  m_SpheresTransform = sphereRegistration->GetTransform();
  sphereRegistration->SetFixedSpheres(nullptr);
  sphereRegistration->SetMovingSpheres(nullptr);
  m_RegistrationSeconds = UnionOfSpheresImageStages::SecondsSince(start);
  this->UpdateProgress(0.6f);

  start = std::chrono::steady_clock::now();
  const auto transform = m_NumberOfSurfaceSamples > 0 ? FitSurfaces(images, m_SpheresTransform) : m_SpheresTransform;
  m_SurfaceFitSeconds = UnionOfSpheresImageStages::SecondsSince(start);
  this->GetTransformOutput()->Set(transform);
  this->UpdateProgress(1.0f);
}

template <typename TImage, typename TTransform>
void
UnionOfSpheresBinaryImageRegistrationMethod<TImage, TTransform>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "ForegroundValue: " << static_cast<typename NumericTraits<PixelType>::PrintType>(m_ForegroundValue)
     << std::endl;
  os << indent << "ShrinkFactor: " << m_ShrinkFactor << " (0 = automatic; last used " << m_EffectiveShrinkFactor << ")"
     << std::endl;
  os << indent << "TargetNumberOfSpheres: " << m_TargetNumberOfSpheres << " (0 = all)" << std::endl;
  os << indent << "NumberOfSurfaceSamples: " << m_NumberOfSurfaceSamples << " (0 = no surface fit)" << std::endl;
  os << indent << "SurfaceTrimFraction: " << m_SurfaceTrimFraction << std::endl;
  os << indent << "NumberOfFixedSpheres: " << m_NumberOfFixedSpheres
     << ", NumberOfMovingSpheres: " << m_NumberOfMovingSpheres << ", ModelSeconds: " << m_ModelSeconds
     << ", RegistrationSeconds: " << m_RegistrationSeconds << ", SurfaceFitSeconds: " << m_SurfaceFitSeconds
     << std::endl;
}

} // end namespace itk

#endif
