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
#ifndef itkUnionOfSpheresSliceInterpolationImageFilter_hxx
#define itkUnionOfSpheresSliceInterpolationImageFilter_hxx

#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"
#include "itkUnionOfSpheresImageStages.h"
#include "itkUnionOfSpheresPixelTracking.h"
#include "itkBinShrinkImageFilter.h"
#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <set>
#include <string>

namespace itk
{

namespace UnionOfSpheresSlices
{
/** floor(a / b) for b > 0, also for negative a. */
inline IndexValueType
FloorDivide(IndexValueType a, IndexValueType b)
{
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

} // namespace UnionOfSpheresSlices

template <typename TInputImage, typename TOutputImage>
struct UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::SliceModel
{
  typename SliceImageType::Pointer Image{};
  /** Grey mode: the height-field union and its neighbour lists. */
  SphereArrays             Grey{};
  UnionOfSpheresIndexLists GreyNeighbors{};
  /** Grey mode, CorrespondenceField: the slice's pixels as floats. */
  PlaneImage Plane{};
  /** Label mode: the circles of each label of the slice, by label value. */
  std::map<InputPixelType, SphereArrays> Labels{};
};

template <typename TInputImage, typename TOutputImage>
struct UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::StageSeconds
{
  double Model{ 0.0 };
  double Match{ 0.0 };
  double Field{ 0.0 };
  double Render{ 0.0 };
};

template <typename TInputImage, typename TOutputImage>
HeightFieldModelOptions
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::DefaultModelOptions()
{
  HeightFieldModelOptions options;
  options.AutomaticHeightScaleInSpacings = 8.0;
  options.BottomSampleStride = 6;
  return options;
}

template <typename TInputImage, typename TOutputImage>
MatchingOptions
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::DefaultMatchingOptions()
{
  MatchingOptions options;
  options.RadiusWeight = 4.0;
  options.FeatureWeight = 0.0;
  options.HeightWeight = 4.0;
  options.CrossFadeLimit = 0.6;
  return options;
}

template <typename TInputImage, typename TOutputImage>
CorrespondenceFieldOptions
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::DefaultFieldOptions()
{
  // Neighbouring slices move little: two levels; and cubic sampling keeps thin bright bone sharp
  // (both chosen by the leave-out protocol on the bundled CT and T1 volumes: docs/evaluation.md).
  CorrespondenceFieldOptions options;
  options.Levels = 2;
  options.FinestFieldSigma = 2.0;
  options.TryStillStart = true;
  options.CubicSampling = true;
  return options;
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::GenerateOutputInformation()
{
  Superclass::GenerateOutputInformation();
  const InputImageType * input = this->GetInput();
  OutputImageType *      output = this->GetOutput();
  if (m_SliceAxis >= ImageDimension)
  {
    itkExceptionMacro("SliceAxis is " << m_SliceAxis << "; a volume has axes 0, 1 and 2");
  }
  const auto & inputRegion = input->GetLargestPossibleRegion();
  const auto   slices = inputRegion.GetSize(m_SliceAxis);
  if (slices < 2)
  {
    itkExceptionMacro("the input has " << slices << " slice(s) along axis " << m_SliceAxis
                                       << "; interpolating between slices needs at least two");
  }
  if (!(m_OutputSliceSpacing >= 0.0) || !std::isfinite(m_OutputSliceSpacing))
  {
    itkExceptionMacro("OutputSliceSpacing must be 0 (off) or a positive spacing, not " << m_OutputSliceSpacing);
  }
  auto spacing = input->GetSpacing();
  m_SliceFactor = m_OutputSliceSpacing > 0.0
                    ? static_cast<unsigned int>(std::max(1.0, std::round(spacing[m_SliceAxis] / m_OutputSliceSpacing)))
                    : m_NumberOfIntermediateSlices + 1;
  spacing[m_SliceAxis] /= m_SliceFactor;
  auto region = inputRegion;
  region.SetIndex(m_SliceAxis, inputRegion.GetIndex(m_SliceAxis) * static_cast<IndexValueType>(m_SliceFactor));
  region.SetSize(m_SliceAxis, (slices - 1) * m_SliceFactor + 1);
  output->SetLargestPossibleRegion(region);
  output->SetSpacing(spacing);
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::BracketingInputSlices(
  IndexValueType firstOutputSlice, IndexValueType lastOutputSlice) const -> std::pair<IndexValueType, IndexValueType>
{
  const auto factor = static_cast<IndexValueType>(m_SliceFactor);
  return { UnionOfSpheresSlices::FloorDivide(firstOutputSlice, factor),
           UnionOfSpheresSlices::FloorDivide(lastOutputSlice + factor - 1, factor) };
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  auto * input = const_cast<InputImageType *>(this->GetInput());
  if (!input)
  {
    return;
  }
  // The unions need whole slices; grey mode also needs the whole volume for its intensity window.
  auto region = input->GetLargestPossibleRegion();
  if (m_LabelMode)
  {
    const auto & requested = this->GetOutput()->GetRequestedRegion();
    const auto   first = requested.GetIndex(m_SliceAxis);
    const auto [firstInput, lastInput] =
      this->BracketingInputSlices(first, first + static_cast<IndexValueType>(requested.GetSize(m_SliceAxis)) - 1);
    region.SetIndex(m_SliceAxis, firstInput);
    region.SetSize(m_SliceAxis, static_cast<SizeValueType>(lastInput - firstInput + 1));
  }
  input->SetRequestedRegion(region);
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::EnlargeOutputRequestedRegion(DataObject *)
{
  // The requested region is rendered as it is; nothing to enlarge (overridden so that no
  // superclass forces the largest region).
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::ExtractSlice(const InputImageType * volume,
                                                                                     IndexValueType slice) const ->
  typename SliceImageType::Pointer
{
  // The slice in its own plane frame (in-plane spacing, origin 0, identity direction): all slices
  // share it, so tracked positions carry over from one to the next.
  const auto &                         inputRegion = volume->GetLargestPossibleRegion();
  const auto                           inPlane = this->InPlaneAxes();
  typename SliceImageType::RegionType  region;
  typename SliceImageType::SpacingType spacing;
  for (unsigned int d = 0; d < 2; ++d)
  {
    region.SetIndex(d, inputRegion.GetIndex(inPlane[d]));
    region.SetSize(d, inputRegion.GetSize(inPlane[d]));
    spacing[d] = volume->GetSpacing()[inPlane[d]];
  }
  auto image = SliceImageType::New();
  image->SetRegions(region);
  image->SetSpacing(spacing);
  image->Allocate();
  auto sliceRegion = inputRegion;
  sliceRegion.SetIndex(m_SliceAxis, slice);
  sliceRegion.SetSize(m_SliceAxis, 1);
  for (ImageRegionConstIteratorWithIndex<InputImageType> it(volume, sliceRegion); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    image->SetPixel({ { index[inPlane[0]], index[inPlane[1]] } }, it.Get());
  }
  return image;
}

template <typename TInputImage, typename TOutputImage>
unsigned int
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::ModelShrinkFactorFor(
  const typename SliceImageType::SizeType & size) const
{
  // The field's refinement gives the last pixel, so its unions need only the slice binned: by
  // ModelShrinkFactor, and further while the binned slice is larger than MaximumModelSize, so that
  // the unions and their matching cost the same per pair at any number of pixels. The binned slice
  // keeps at least 16 pixels a side.
  const SizeValueType largest = std::max(size[0], size[1]);
  SizeValueType       factor = m_ModelShrinkFactor;
  if (m_MaximumModelSize > 0)
  {
    factor = std::max(factor, (largest + m_MaximumModelSize - 1) / m_MaximumModelSize);
  }
  return static_cast<unsigned int>(std::max<SizeValueType>(1, std::min(factor, std::min(size[0], size[1]) / 16)));
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::BuildSliceModel(IndexValueType slice, double lo,
                                                                                        double         hi,
                                                                                        StageSeconds & seconds) const
  -> std::unique_ptr<SliceModel>
{
  auto model = std::make_unique<SliceModel>();
  model->Image = this->ExtractSlice(this->GetInput(), slice);
  const auto start = std::chrono::steady_clock::now();
  const bool alongField = m_RenderMode == UnionOfSpheresRenderMode::CorrespondenceField;
  if (!m_LabelMode && alongField && !m_UseSphereSamples)
  {
    model->Plane = UnionOfSpheresImageStages::PlaneOf(model->Image.GetPointer());
    return model;
  }
  if (!m_LabelMode)
  {
    HeightFieldModelOptions               options = m_ModelOptions;
    typename SliceImageType::ConstPointer source = model->Image;
    const unsigned int shrinkFactor = this->ModelShrinkFactorFor(model->Image->GetLargestPossibleRegion().GetSize());
    if (alongField && shrinkFactor > 1)
    {
      const auto shrink = BinShrinkImageFilter<SliceImageType, SliceImageType>::New();
      shrink->SetInput(model->Image);
      shrink->SetShrinkFactors(shrinkFactor);
      shrink->SetNumberOfWorkUnits(1); // inside a job of this filter's threader
      shrink->Update();
      source = shrink->GetOutput();
      // A given height scale is kept in spacings of the binned slice, as the automatic one is.
      if (options.HeightScale > 0.0)
      {
        options.HeightScale *= shrinkFactor;
      }
    }
    double     simplifySeconds = 0.0;
    const auto spheres = UnionOfSpheresImageStages::BuildHeightFieldUnion(
      source.GetPointer(), lo, hi, options, 1, seconds.Model, simplifySeconds);
    seconds.Model += simplifySeconds;
    model->Grey = spheres->GetSphereArrays();
    model->GreyNeighbors = spheres->GetNeighbors();
    if (alongField)
    {
      model->Plane = UnionOfSpheresImageStages::PlaneOf(model->Image.GetPointer());
    }
    return model;
  }
  std::set<InputPixelType> labels;
  for (ImageRegionConstIterator<SliceImageType> it(model->Image, model->Image->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    if (it.Get() != m_BackgroundValue)
    {
      labels.insert(it.Get());
    }
  }
  for (const InputPixelType label : labels)
  {
    const auto builder = BinaryImageToUnionOfSpheresFilter<SliceImageType, ShapeUnionType>::New();
    builder->SetInput(model->Image);
    builder->SetForegroundValue(label);
    builder->Update();
    model->Labels[label] = builder->GetOutput()->GetSphereArrays();
  }
  seconds.Model += UnionOfSpheresImageStages::SecondsSince(start);
  return model;
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::AddSliceModels(
  const std::vector<IndexValueType> & slices, double lo, double hi, SliceModels & models)
{
  std::vector<IndexValueType> missing;
  for (const IndexValueType slice : slices)
  {
    if (models.find(slice) == models.end() && std::find(missing.begin(), missing.end(), slice) == missing.end())
    {
      missing.push_back(slice);
    }
  }
  std::vector<std::unique_ptr<SliceModel>> built(missing.size());
  this->RunInParallel(missing.size(), [&](SizeValueType j, StageSeconds & stage) {
    built[j] = this->BuildSliceModel(missing[j], lo, hi, stage);
  });
  for (std::size_t j = 0; j < missing.size(); ++j)
  {
    models[missing[j]] = std::move(built[j]);
  }
  m_NumberOfSliceModels += missing.size();
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::CopyInputSlices(const InputImageType * input,
                                                                                        OutputImageType * output) const
{
  const auto &         requested = output->GetRequestedRegion();
  const auto           factor = static_cast<IndexValueType>(m_SliceFactor);
  const IndexValueType first = requested.GetIndex(m_SliceAxis);
  const IndexValueType last = first + static_cast<IndexValueType>(requested.GetSize(m_SliceAxis)) - 1;
  for (IndexValueType slice = UnionOfSpheresSlices::FloorDivide(first + factor - 1, factor); slice * factor <= last;
       ++slice)
  {
    auto region = requested;
    region.SetIndex(m_SliceAxis, slice * factor);
    region.SetSize(m_SliceAxis, 1);
    for (ImageRegionIteratorWithIndex<OutputImageType> it(output, region); !it.IsAtEnd(); ++it)
    {
      auto index = it.GetIndex();
      index[m_SliceAxis] = slice;
      it.Set(UnionOfSpheresImageStages::ToPixel<OutputPixelType>(static_cast<double>(input->GetPixel(index))));
    }
  }
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RenderGrey(const SliceModel &     a,
                                                                                   const SliceModel &     b,
                                                                                   const SphereMatching & matching,
                                                                                   IndexValueType outputSlice, double t,
                                                                                   StageSeconds & seconds)
{
  const auto           start = std::chrono::steady_clock::now();
  InterpolationOptions options;
  options.RadiusInterpolation = m_RadiusInterpolation;
  options.UseFeatureRotations = false;
  const InterpolatedSpheres at = InterpolateSpheres(a.Grey, b.Grey, matching, t, options);
  const SurfaceTracker      tracker(a.Grey, b.Grey, matching, at);

  const auto     region = this->InPlaneRequestedRegion();
  IndexValueType index[2];
  SizeValueType  size[2];
  UnionOfSpheresImageStages::RegionBounds(region, index, size);
  const std::vector<double> moves = TrackDisplacements(tracker,
                                                       UnionOfSpheresImageStages::TrackingGridOf(a.Image.GetPointer()),
                                                       index,
                                                       size,
                                                       m_DisplacementMedianRadius,
                                                       nullptr);

  using SliceInterpolatorType = LinearInterpolateImageFunction<SliceImageType, double>;
  const auto interpolatorA = SliceInterpolatorType::New();
  const auto interpolatorB = SliceInterpolatorType::New();
  interpolatorA->SetInputImage(a.Image);
  interpolatorB->SetInputImage(b.Image);
  const auto rendered = SliceImageType::New();
  rendered->CopyInformation(a.Image);
  rendered->SetRegions(region);
  rendered->Allocate();
  UnionOfSpheresImageStages::BlendTracked<SliceImageType>(
    a.Image, b.Image, *interpolatorA, *interpolatorB, moves, region, region, t, m_ConsistencyFallback, rendered);
  this->WriteSlice(this->GetOutput(), outputSlice, [&rendered](const typename SliceImageType::IndexType & pixel) {
    return rendered->GetPixel(pixel);
  });
  seconds.Render += UnionOfSpheresImageStages::SecondsSince(start);
}

template <typename TInputImage, typename TOutputImage>
std::array<unsigned int, 2>
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::InPlaneAxes() const
{
  return { { m_SliceAxis == 0 ? 1u : 0u, m_SliceAxis == 2 ? 1u : 2u } };
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::InPlaneRequestedRegion() const ->
  typename SliceImageType::RegionType
{
  const auto &                        requested = this->GetOutput()->GetRequestedRegion();
  const auto                          inPlane = this->InPlaneAxes();
  typename SliceImageType::RegionType region;
  for (unsigned int d = 0; d < 2; ++d)
  {
    region.SetIndex(d, requested.GetIndex(inPlane[d]));
    region.SetSize(d, requested.GetSize(inPlane[d]));
  }
  return region;
}

template <typename TInputImage, typename TOutputImage>
template <typename TValueAt>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::WriteSlice(OutputImageType * output,
                                                                                   IndexValueType    outputSlice,
                                                                                   const TValueAt &  valueAt) const
{
  auto region = output->GetRequestedRegion();
  region.SetIndex(m_SliceAxis, outputSlice);
  region.SetSize(m_SliceAxis, 1);
  const auto inPlane = this->InPlaneAxes();
  for (ImageRegionIteratorWithIndex<OutputImageType> it(output, region); !it.IsAtEnd(); ++it)
  {
    const auto & index = it.GetIndex();
    it.Set(UnionOfSpheresImageStages::ToPixel<OutputPixelType>(
      static_cast<double>(valueAt({ { index[inPlane[0]], index[inPlane[1]] } }))));
  }
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::AddDepth(const SphereArrays &  spheres,
                                                                                 double                weight,
                                                                                 std::vector<double> & depth) const
{
  // depth(p) = max over circles of (radius - |p - centre|): inside the union, how deep; outside,
  // minus the distance to it. Only the band within `margin` of the union is computed; beyond it
  // the depth counts as -margin, so a label missing from one slice recedes from the other.
  const auto          region = this->InPlaneRequestedRegion();
  const auto &        spacing = this->GetInput()->GetSpacing();
  const auto          inPlane = this->InPlaneAxes();
  const double        step[2] = { spacing[inPlane[0]], spacing[inPlane[1]] };
  const double        margin = this->DepthMargin();
  std::vector<double> own(region.GetNumberOfPixels(), -margin);
  for (SizeValueType s = 0; s < spheres.GetNumberOfSpheres(); ++s)
  {
    const double * center = &spheres.Centers[2 * s];
    const double   reach = spheres.Radii[s] + margin;
    IndexValueType begin[2];
    IndexValueType end[2];
    for (unsigned int d = 0; d < 2; ++d)
    {
      begin[d] = std::max(region.GetIndex(d), static_cast<IndexValueType>(std::ceil((center[d] - reach) / step[d])));
      end[d] = std::min(region.GetIndex(d) + static_cast<IndexValueType>(region.GetSize(d)),
                        static_cast<IndexValueType>(std::floor((center[d] + reach) / step[d])) + 1);
    }
    for (IndexValueType y = begin[1]; y < end[1]; ++y)
    {
      for (IndexValueType x = begin[0]; x < end[0]; ++x)
      {
        const double dx = step[0] * static_cast<double>(x) - center[0];
        const double dy = step[1] * static_cast<double>(y) - center[1];
        double &     value = own[static_cast<SizeValueType>(x - region.GetIndex(0)) +
                             region.GetSize(0) * static_cast<SizeValueType>(y - region.GetIndex(1))];
        value = std::max(value, spheres.Radii[s] - std::sqrt(dx * dx + dy * dy));
      }
    }
  }
  for (std::size_t p = 0; p < depth.size(); ++p)
  {
    depth[p] += weight * std::max(own[p], -margin);
  }
}

template <typename TInputImage, typename TOutputImage>
double
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::DepthMargin() const
{
  const auto & spacing = this->GetInput()->GetSpacing();
  const auto   inPlane = this->InPlaneAxes();
  return 4.0 * std::max(spacing[inPlane[0]], spacing[inPlane[1]]);
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RenderLabels(const SliceModel & a,
                                                                                     const SliceModel & b,
                                                                                     IndexValueType     outputSlice,
                                                                                     double t, StageSeconds & seconds)
{
  const auto               start = std::chrono::steady_clock::now();
  const auto               region = this->InPlaneRequestedRegion();
  std::set<InputPixelType> labels;
  for (const auto * model : { &a, &b })
  {
    for (const auto & entry : model->Labels)
    {
      labels.insert(entry.first);
    }
  }
  const SphereArrays          none{ 2, {}, {} };
  std::vector<double>         best(region.GetNumberOfPixels(), 0.0);
  std::vector<InputPixelType> winner(region.GetNumberOfPixels(), m_BackgroundValue);
  std::vector<double>         depth(region.GetNumberOfPixels());
  for (const InputPixelType value : labels)
  {
    std::fill(depth.begin(), depth.end(), 0.0);
    const auto inA = a.Labels.find(value);
    const auto inB = b.Labels.find(value);
    this->AddDepth(inA != a.Labels.end() ? inA->second : none, 1.0 - t, depth);
    this->AddDepth(inB != b.Labels.end() ? inB->second : none, t, depth);
    for (std::size_t p = 0; p < depth.size(); ++p)
    {
      if (depth[p] > best[p])
      {
        best[p] = depth[p];
        winner[p] = value;
      }
    }
  }
  const auto width = region.GetSize(0);
  this->WriteSlice(this->GetOutput(), outputSlice, [&](const typename SliceImageType::IndexType & index) {
    return winner[static_cast<SizeValueType>(index[0] - region.GetIndex(0)) +
                  width * static_cast<SizeValueType>(index[1] - region.GetIndex(1))];
  });
  seconds.Render += UnionOfSpheresImageStages::SecondsSince(start);
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::OutputSlicesOf(
  IndexValueType pair, const OutputRegionType & requested) const -> std::pair<IndexValueType, IndexValueType>
{
  const auto factor = static_cast<IndexValueType>(m_SliceFactor);
  return { std::max(pair * factor + 1, requested.GetIndex(m_SliceAxis)),
           std::min(pair * factor + factor - 1,
                    requested.GetIndex(m_SliceAxis) + static_cast<IndexValueType>(requested.GetSize(m_SliceAxis)) -
                      1) };
}

template <typename TInputImage, typename TOutputImage>
PlaneField
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::CorrespondenceFieldOf(
  const SliceModel & a, const SliceModel & b, StageSeconds & seconds) const
{
  // The slices' plane frame: physical = spacing * index, buffer = index - the region's first index.
  const auto &             spacing = a.Image->GetSpacing();
  const auto &             first = a.Image->GetLargestPossibleRegion().GetIndex();
  std::vector<FieldSample> samples;
  if (m_UseSphereSamples)
  {
    const auto      start = std::chrono::steady_clock::now();
    SphereAlignment identity;
    identity.Dimension = 3;
    const SphereMatching matching =
      MatchSpheres(a.Grey, a.GreyNeighbors, b.Grey, b.GreyNeighbors, identity, m_MatchingOptions);
    samples =
      UnionOfSpheresImageStages::FieldSamplesOf(a.Grey, b.Grey, matching, [&](const double * center, double * buffer) {
        for (unsigned int d = 0; d < 2; ++d)
        {
          buffer[d] = center[d] / spacing[d] - static_cast<double>(first[d]);
        }
      });
    seconds.Match += UnionOfSpheresImageStages::SecondsSince(start);
  }
  const auto                 start = std::chrono::steady_clock::now();
  CorrespondenceFieldOptions options = m_FieldOptions;
  if (m_FieldSmoothingScale > 0.0)
  {
    options.FieldSigma = std::max(1.0, 2.0 * m_FieldSmoothingScale / (spacing[0] + spacing[1]));
  }
  // The refinement starts no finer than 128 pixels a side, where the unions' motion is a few pixels.
  const auto & size = a.Image->GetLargestPossibleRegion().GetSize();
  for (SizeValueType coarsest = std::max(size[0], size[1]) >> (std::max(1u, options.Levels) - 1); coarsest > 128;
       coarsest = (coarsest + 1) / 2)
  {
    ++options.Levels;
  }
  PlaneField field = ComputeCorrespondenceField(a.Plane, b.Plane, samples, options);
  seconds.Field += UnionOfSpheresImageStages::SecondsSince(start);
  return field;
}

template <typename TInputImage, typename TOutputImage>
template <typename TJob>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RunInParallel(std::size_t  jobs,
                                                                                      const TJob & job)
{
  UnionOfSpheresImageStages::CreateGlobalsBeforeThreads(); // each job builds and updates ITK filters
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  std::vector<StageSeconds>       seconds(jobs);
  std::vector<std::exception_ptr> errors(jobs);
  threader->ParallelizeArray(
    0,
    jobs,
    [&](SizeValueType j) {
      try
      {
        job(j, seconds[j]);
      }
      catch (...)
      {
        errors[j] = std::current_exception();
      }
    },
    nullptr);
  for (std::size_t j = 0; j < jobs; ++j)
  {
    m_ModelSeconds += seconds[j].Model;
    m_MatchSeconds += seconds[j].Match;
    m_FieldSeconds += seconds[j].Field;
    m_RenderSeconds += seconds[j].Render;
  }
  // The first error: an itk::ExceptionObject as it was thrown, any other as one.
  for (const auto & error : errors)
  {
    if (!error)
    {
      continue;
    }
    try
    {
      std::rethrow_exception(error);
    }
    catch (const ExceptionObject &)
    {
      throw;
    }
    catch (const std::exception & e)
    {
      itkExceptionMacro(<< e.what());
    }
  }
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::InterpolateAlongFields(
  const std::vector<IndexValueType> & pairs, double lo, double hi)
{
  // Fields for the rendered pairs and, for the cubic, their neighbours, computed in windows of as
  // many fields as work units; a pair is rendered as soon as its fields are there, and what no later
  // pair needs is released, so memory is bounded by a few slices whatever the volume's length.
  const IndexValueType inputBegin = this->GetInput()->GetLargestPossibleRegion().GetIndex(m_SliceAxis);
  const IndexValueType lastPair =
    inputBegin + static_cast<IndexValueType>(this->GetInput()->GetLargestPossibleRegion().GetSize(m_SliceAxis)) - 2;
  const IndexValueType reach = m_CubicAcrossSlices ? 1 : 0;
  const IndexValueType firstField = std::max(inputBegin, pairs.front() - reach);
  const IndexValueType lastField = std::min(lastPair, pairs.back() + reach);
  const auto           window = static_cast<IndexValueType>(std::max(1u, this->GetNumberOfWorkUnits()));

  std::vector<PlaneField>              fields(static_cast<std::size_t>(lastField - firstField + 1));
  SliceModels                          models;
  std::map<IndexValueType, PlaneImage> planes;
  std::size_t                          rendered = 0;
  IndexValueType                       released = firstField;
  for (IndexValueType begin = firstField; begin <= lastField; begin += window)
  {
    const IndexValueType        end = std::min(lastField, begin + window - 1);
    std::vector<IndexValueType> slices;
    for (IndexValueType slice = begin; slice <= end + 1; ++slice)
    {
      slices.push_back(slice);
    }
    this->AddSliceModels(slices, lo, hi, models);
    this->RunInParallel(static_cast<std::size_t>(end - begin + 1), [&](SizeValueType j, StageSeconds & stage) {
      const IndexValueType field = begin + static_cast<IndexValueType>(j);
      fields[static_cast<std::size_t>(field - firstField)] =
        this->CorrespondenceFieldOf(*models.at(field), *models.at(field + 1), stage);
    });
    // Only slice end + 1 serves a later field (and keeps its pixels in its model); the render needs
    // the others' pixels alone.
    for (auto it = models.begin(); it != models.end();)
    {
      if (it->first == end + 1)
      {
        ++it;
        continue;
      }
      planes[it->first] = std::move(it->second->Plane);
      it = models.erase(it);
    }
    const auto planeOf = [&](IndexValueType slice) -> const PlaneImage & {
      const auto model = models.find(slice);
      return model != models.end() ? model->second->Plane : planes.at(slice);
    };

    // The pairs whose fields (and, for the cubic, their neighbours') are all there.
    const IndexValueType        ready = end == lastField ? lastField : end - reach;
    std::vector<IndexValueType> now;
    while (rendered < pairs.size() && pairs[rendered] <= ready)
    {
      now.push_back(pairs[rendered++]);
    }
    this->RenderPairsAlongFields(
      now,
      firstField,
      lastField,
      planeOf,
      [&](IndexValueType pair) -> const PlaneField & { return fields[static_cast<std::size_t>(pair - firstField)]; },
      this->GetOutput());
    // A later pair q reaches back to plane and field q - reach.
    const IndexValueType needed = rendered < pairs.size() ? pairs[rendered] - reach : lastField + 2;
    planes.erase(planes.begin(), planes.lower_bound(needed));
    for (; released < std::min(needed, end + 1) && !m_KeepCorrespondenceFields; ++released)
    {
      fields[static_cast<std::size_t>(released - firstField)] = PlaneField{};
    }
    this->UpdateProgress(static_cast<float>(rendered) / static_cast<float>(pairs.size()));
  }
  if (m_KeepCorrespondenceFields)
  {
    m_FirstFieldPair = firstField;
    m_CorrespondenceFields = std::move(fields);
  }
}

template <typename TInputImage, typename TOutputImage>
template <typename TPlaneOf, typename TFieldOf>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RenderPairsAlongFields(
  const std::vector<IndexValueType> & pairs, IndexValueType firstField, IndexValueType lastField,
  const TPlaneOf & planeOf, const TFieldOf & fieldOf, OutputImageType * output)
{
  const auto factor = static_cast<IndexValueType>(m_SliceFactor);
  const auto first = this->GetInput()->GetLargestPossibleRegion().GetIndex();
  const auto inPlane = this->InPlaneAxes();
  const bool sharp = m_FieldOptions.CubicSampling;
  this->RunInParallel(pairs.size(), [&](SizeValueType j, StageSeconds & stage) {
    const auto           start = std::chrono::steady_clock::now();
    const IndexValueType pair = pairs[j];
    const bool           cubic = m_CubicAcrossSlices && pair > firstField && pair < lastField;
    const auto [firstSlice, lastSlice] = this->OutputSlicesOf(pair, output->GetRequestedRegion());
    for (IndexValueType outputSlice = firstSlice; outputSlice <= lastSlice; ++outputSlice)
    {
      const double     t = static_cast<double>(outputSlice - pair * factor) / static_cast<double>(factor);
      const PlaneImage frame = cubic ? RenderAlongField(planeOf(pair),
                                                        planeOf(pair + 1),
                                                        fieldOf(pair),
                                                        t,
                                                        sharp,
                                                        &planeOf(pair - 1),
                                                        &fieldOf(pair - 1),
                                                        &planeOf(pair + 2),
                                                        &fieldOf(pair + 1))
                                     : RenderAlongField(planeOf(pair), planeOf(pair + 1), fieldOf(pair), t, sharp);
      this->WriteSlice(output, outputSlice, [&](const typename SliceImageType::IndexType & index) {
        return frame.Pixels[static_cast<SizeValueType>(index[0] - first[inPlane[0]]) +
                            frame.Width * static_cast<SizeValueType>(index[1] - first[inPlane[1]])];
      });
    }
    stage.Render += UnionOfSpheresImageStages::SecondsSince(start);
  });
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RenderAlongFields(const InputImageType * volume,
                                                                                          OutputImageType *      output)
{
  const std::vector<IndexValueType> pairs = this->RequestedPairs(output->GetRequestedRegion());
  if (pairs.empty())
  {
    return;
  }
  const IndexValueType lastField = m_FirstFieldPair + static_cast<IndexValueType>(m_CorrespondenceFields.size()) - 1;
  if (pairs.front() < m_FirstFieldPair || pairs.back() > lastField)
  {
    itkExceptionMacro("no correspondence fields are kept for the slices between input slices "
                      << pairs.front() << " and " << pairs.back() + 1
                      << "; update in grey mode, RenderMode CorrespondenceField, with KeepCorrespondenceFields on and "
                         "the same requested region first");
  }
  // The planes the pairs' trajectories pass through: for the cubic, one slice beyond each side.
  const IndexValueType    reach = m_CubicAcrossSlices ? 1 : 0;
  const IndexValueType    firstPlane = std::max(m_FirstFieldPair, pairs.front() - reach);
  const IndexValueType    lastPlane = std::min(lastField + 1, pairs.back() + 1 + reach);
  std::vector<PlaneImage> planes(static_cast<std::size_t>(lastPlane - firstPlane + 1));
  this->RunInParallel(planes.size(), [&](SizeValueType j, StageSeconds &) {
    planes[j] = UnionOfSpheresImageStages::PlaneOf(
      this->ExtractSlice(volume, firstPlane + static_cast<IndexValueType>(j)).GetPointer());
  });
  this->RenderPairsAlongFields(
    pairs,
    m_FirstFieldPair,
    lastField,
    [&](IndexValueType slice) -> const PlaneImage & { return planes[static_cast<std::size_t>(slice - firstPlane)]; },
    [&](IndexValueType pair) -> const PlaneField & {
      return m_CorrespondenceFields[static_cast<std::size_t>(pair - m_FirstFieldPair)];
    },
    output);
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RenderAlongCorrespondenceFields(
  const InputImageType * volume) -> typename OutputImageType::Pointer
{
  const InputImageType * input = this->GetInput();
  if (!volume || !input || volume->GetLargestPossibleRegion() != input->GetLargestPossibleRegion() ||
      volume->GetBufferedRegion() != volume->GetLargestPossibleRegion())
  {
    itkExceptionMacro(
      "the volume to render along the correspondence fields must be buffered whole on the input's grid");
  }
  const OutputImageType * output = this->GetOutput();
  auto                    rendered = OutputImageType::New();
  rendered->CopyInformation(output);
  rendered->SetRegions(output->GetRequestedRegion());
  rendered->Allocate();
  this->CopyInputSlices(volume, rendered);
  this->RenderAlongFields(volume, rendered);
  return rendered;
}

template <typename TInputImage, typename TOutputImage>
auto
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::RequestedPairs(
  const OutputRegionType & requested) const -> std::vector<IndexValueType>
{
  // Pair p (input slices p and p + 1) renders output slices p F + 1 .. p F + F - 1.
  const auto           factor = static_cast<IndexValueType>(m_SliceFactor);
  const IndexValueType firstOutput = requested.GetIndex(m_SliceAxis);
  const IndexValueType lastOutput = firstOutput + static_cast<IndexValueType>(requested.GetSize(m_SliceAxis)) - 1;
  const IndexValueType firstPair = UnionOfSpheresSlices::FloorDivide(firstOutput - 1, factor);
  const IndexValueType lastPair = UnionOfSpheresSlices::FloorDivide(lastOutput - 1, factor);
  const auto &         inputRegion = this->GetInput()->GetLargestPossibleRegion();
  const IndexValueType inputBegin = inputRegion.GetIndex(m_SliceAxis);
  const IndexValueType inputEnd = inputBegin + static_cast<IndexValueType>(inputRegion.GetSize(m_SliceAxis));
  std::vector<IndexValueType> pairs;
  for (IndexValueType pair = std::max(firstPair, inputBegin); pair <= lastPair && pair + 1 < inputEnd; ++pair)
  {
    if (factor > 1 && pair * factor + 1 <= lastOutput && pair * factor + factor - 1 >= firstOutput)
    {
      pairs.push_back(pair);
    }
  }
  return pairs;
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::InterpolatePair(const SliceModel & a,
                                                                                        const SliceModel & b,
                                                                                        IndexValueType     pair,
                                                                                        StageSeconds &     seconds)
{
  const auto factor = static_cast<IndexValueType>(m_SliceFactor);
  const auto [first, last] = this->OutputSlicesOf(pair, this->GetOutput()->GetRequestedRegion());
  const auto timeOf = [&](IndexValueType outputSlice) {
    return static_cast<double>(outputSlice - pair * factor) / static_cast<double>(factor);
  };

  if (!m_LabelMode)
  {
    const auto      start = std::chrono::steady_clock::now();
    SphereAlignment identity;
    identity.Dimension = 3;
    const SphereMatching matching =
      MatchSpheres(a.Grey, a.GreyNeighbors, b.Grey, b.GreyNeighbors, identity, m_MatchingOptions);
    seconds.Match += UnionOfSpheresImageStages::SecondsSince(start);
    for (IndexValueType outputSlice = first; outputSlice <= last; ++outputSlice)
    {
      this->RenderGrey(a, b, matching, outputSlice, timeOf(outputSlice), seconds);
    }
    return;
  }

  for (IndexValueType outputSlice = first; outputSlice <= last; ++outputSlice)
  {
    this->RenderLabels(a, b, outputSlice, timeOf(outputSlice), seconds);
  }
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::GenerateData()
{
  this->AllocateOutputs();
  this->UpdateProgress(0.0f);
  m_NumberOfSliceModels = 0;
  m_ModelSeconds = 0.0;
  m_MatchSeconds = 0.0;
  m_FieldSeconds = 0.0;
  m_RenderSeconds = 0.0;
  m_CorrespondenceFields = {};
  const InputImageType * input = this->GetInput();
  this->CopyInputSlices(input, this->GetOutput());

  const std::vector<IndexValueType> pairs = this->RequestedPairs(this->GetOutput()->GetRequestedRegion());
  if (pairs.empty())
  {
    this->UpdateProgress(1.0f);
    return;
  }

  double lo = 0.0;
  double hi = 0.0;
  if (!m_LabelMode)
  {
    // NaN compares false with everything: the range alone would not see it, and the unions are not
    // always built (UseSphereSamples off).
    if (!std::numeric_limits<InputPixelType>::is_integer)
    {
      for (ImageRegionConstIteratorWithIndex<InputImageType> it(input, input->GetBufferedRegion()); !it.IsAtEnd(); ++it)
      {
        if (!std::isfinite(static_cast<double>(it.Get())))
        {
          itkExceptionMacro("voxel " << it.GetIndex() << " of the input is not finite ("
                                     << static_cast<double>(it.Get()) << ")");
        }
      }
    }
    std::tie(lo, hi) = UnionOfSpheresImageStages::JointIntensityRange<InputImageType>({ input });
  }

  if (!m_LabelMode && m_RenderMode == UnionOfSpheresRenderMode::CorrespondenceField)
  {
    this->InterpolateAlongFields(pairs, lo, hi);
    return;
  }

  this->InterpolateByModels(pairs, lo, hi);
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::InterpolateByModels(
  const std::vector<IndexValueType> & pairs, double lo, double hi)
{
  // Groups of as many pairs as work units: the group's missing slice models are built in parallel,
  // then its pairs are interpolated in parallel; models no later pair needs are released.
  const auto  groupSize = static_cast<std::size_t>(std::max(1u, this->GetNumberOfWorkUnits()));
  SliceModels models;
  for (std::size_t group = 0; group < pairs.size(); group += groupSize)
  {
    const std::size_t           groupEnd = std::min(pairs.size(), group + groupSize);
    std::vector<IndexValueType> slices;
    for (std::size_t p = group; p < groupEnd; ++p)
    {
      slices.push_back(pairs[p]);
      slices.push_back(pairs[p] + 1);
    }
    this->AddSliceModels(slices, lo, hi, models);
    this->RunInParallel(groupEnd - group, [&](SizeValueType j, StageSeconds & stage) {
      const IndexValueType pair = pairs[group + j];
      this->InterpolatePair(*models.at(pair), *models.at(pair + 1), pair, stage);
    });
    // Only the group's last slice can serve a later pair.
    const IndexValueType keep = pairs[groupEnd - 1] + 1;
    for (auto it = models.begin(); it != models.end();)
    {
      it = it->first == keep ? std::next(it) : models.erase(it);
    }
    this->UpdateProgress(static_cast<float>(groupEnd) / static_cast<float>(pairs.size()));
  }
}

template <typename TInputImage, typename TOutputImage>
void
UnionOfSpheresSliceInterpolationImageFilter<TInputImage, TOutputImage>::PrintSelf(std::ostream & os,
                                                                                  Indent         indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SliceAxis: " << m_SliceAxis << std::endl;
  os << indent << "NumberOfIntermediateSlices: " << m_NumberOfIntermediateSlices << std::endl;
  os << indent << "OutputSliceSpacing: " << m_OutputSliceSpacing << " (0 = off)" << std::endl;
  os << indent << "SliceFactor: " << m_SliceFactor << std::endl;
  os << indent << "LabelMode: " << m_LabelMode << std::endl;
  os << indent
     << "BackgroundValue: " << static_cast<typename NumericTraits<InputPixelType>::PrintType>(m_BackgroundValue)
     << std::endl;
  os << indent << "ModelOptions: " << m_ModelOptions << std::endl;
  os << indent << "MatchingOptions: " << m_MatchingOptions << std::endl;
  os << indent << "RadiusInterpolation: "
     << (m_RadiusInterpolation == UnionOfSpheresRadiusInterpolation::Linear ? "Linear" : "Volume") << std::endl;
  os << indent << "RenderMode: " << m_RenderMode << std::endl;
  os << indent << "FieldOptions: " << m_FieldOptions << std::endl;
  os << indent << "FieldSmoothingScale: " << m_FieldSmoothingScale << " (0 = FieldOptions' FieldSigma)" << std::endl;
  os << indent << "CubicAcrossSlices: " << m_CubicAcrossSlices << std::endl;
  os << indent << "ModelShrinkFactor: " << m_ModelShrinkFactor << std::endl;
  os << indent << "MaximumModelSize: " << m_MaximumModelSize << " (0 = no limit)" << std::endl;
  os << indent << "UseSphereSamples: " << m_UseSphereSamples << std::endl;
  os << indent << "DisplacementMedianRadius: " << m_DisplacementMedianRadius << std::endl;
  os << indent << "ConsistencyFallback: " << m_ConsistencyFallback << std::endl;
  os << indent << "KeepCorrespondenceFields: " << m_KeepCorrespondenceFields << " (" << m_CorrespondenceFields.size()
     << " kept)" << std::endl;
  os << indent << "NumberOfSliceModels: " << m_NumberOfSliceModels << std::endl;
  os << indent << "ModelSeconds: " << m_ModelSeconds << ", MatchSeconds: " << m_MatchSeconds
     << ", FieldSeconds: " << m_FieldSeconds << ", RenderSeconds: " << m_RenderSeconds << std::endl;
}

} // end namespace itk

#endif
