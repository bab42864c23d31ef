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
#ifndef itkUnionOfSpheresShapeInterpolationImageFilter_hxx
#define itkUnionOfSpheresShapeInterpolationImageFilter_hxx

#include "itkUnionOfSpheresShapeInterpolationImageFilter.h"
#include "itkUnionOfSpheresBinaryObjectUnion.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"
#include "itkUnionOfSpheresModelCache.h"
#include "itkUnionOfSpheresRegistration.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace itk
{

namespace UnionOfSpheresShapes
{
/** The mask (1 inside, 0 outside) of the pixels of `image` for which isShape(pixel) holds, on the
 * image's grid, and how many there are. */
template <typename TImage, typename TPredicate>
typename Image<unsigned char, TImage::ImageDimension>::Pointer
MaskOf(const TImage * image, TPredicate isShape, SizeValueType & count)
{
  using MaskType = Image<unsigned char, TImage::ImageDimension>;
  const auto mask = MaskType::New();
  mask->CopyInformation(image);
  mask->SetRegions(image->GetLargestPossibleRegion());
  mask->Allocate();
  ImageRegionConstIterator<TImage> in(image, image->GetLargestPossibleRegion());
  ImageRegionIterator<MaskType>    out(mask, mask->GetLargestPossibleRegion());
  count = 0;
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    const bool inside = isShape(in.Get());
    out.Set(inside ? 1 : 0);
    count += inside;
  }
  return mask;
}

/** A level below which `count` of `values` lie: midway between the count-th smallest and the
 * next, or, where they tie, the side of the tied values that comes nearer the count. */
inline double
LevelBelowWhich(std::vector<float> values, SizeValueType count)
{
  if (count == 0)
  {
    return -std::numeric_limits<double>::infinity();
  }
  if (count >= values.size())
  {
    return std::numeric_limits<double>::infinity();
  }
  const auto next = values.begin() + static_cast<std::ptrdiff_t>(count);
  std::nth_element(values.begin(), next, values.end());
  const float above = *next;
  const float below = *std::max_element(values.begin(), next);
  if (below < above)
  {
    return 0.5 * (static_cast<double>(below) + static_cast<double>(above));
  }
  const auto less =
    static_cast<SizeValueType>(std::count_if(values.begin(), next, [below](float v) { return v < below; }));
  const auto tied = static_cast<SizeValueType>(std::count(values.begin(), values.end(), below));
  return less + tied - count < count - less ? std::nextafter(below, std::numeric_limits<float>::infinity()) : below;
}

/** A signed distance map sampled at a physical point (multilinear); beyond the image it grows by
 * the distance to the image, so far points stay outside every shape. */
template <typename TDistanceImage>
class DistanceSampler
{
public:
  explicit DistanceSampler(const TDistanceImage * map)
    : m_Map(map)
    , m_Interpolator(LinearInterpolateImageFunction<TDistanceImage, double>::New())
  {
    m_Interpolator->SetInputImage(map);
    const auto & region = map->GetLargestPossibleRegion();
    for (unsigned int d = 0; d < TDistanceImage::ImageDimension; ++d)
    {
      m_Low[d] = static_cast<double>(region.GetIndex(d));
      m_High[d] = static_cast<double>(region.GetIndex(d) + static_cast<IndexValueType>(region.GetSize(d)) - 1);
    }
  }

  double
  operator()(const typename TDistanceImage::PointType & point) const
  {
    using ContinuousIndexType = ContinuousIndex<double, TDistanceImage::ImageDimension>;
    ContinuousIndexType index;
    m_Map->TransformPhysicalPointToContinuousIndex(point, index);
    bool clamped = false;
    for (unsigned int d = 0; d < TDistanceImage::ImageDimension; ++d)
    {
      const double inside = std::clamp(index[d], m_Low[d], m_High[d]);
      clamped = clamped || inside != index[d];
      index[d] = inside;
    }
    const double value = m_Interpolator->EvaluateAtContinuousIndex(index);
    if (!clamped)
    {
      return value;
    }
    typename TDistanceImage::PointType border;
    m_Map->TransformContinuousIndexToPhysicalPoint(index, border);
    return value + point.EuclideanDistanceTo(border);
  }

private:
  const TDistanceImage *                                                   m_Map;
  typename LinearInterpolateImageFunction<TDistanceImage, double>::Pointer m_Interpolator;
  std::array<double, TDistanceImage::ImageDimension>                       m_Low{};
  std::array<double, TDistanceImage::ImageDimension>                       m_High{};
};
/** The blend at t of the signed distances of label k at a point tracked to A and to B (the last
 * label: the whole shape), A's scaled by the alignment; a label missing from one side takes its
 * fade distance there, and distances outside a shape count at most `outsideCap`. */
template <typename TDistanceImage>
class DistanceBlend
{
public:
  using DistanceMaps = std::vector<typename TDistanceImage::Pointer>;
  using PointType = typename TDistanceImage::PointType;

  DistanceBlend(const DistanceMaps & mapsA, const DistanceMaps & mapsB, const std::vector<double> & fadeDistances,
                double scaleA, double outsideCap, double t)
    : m_SamplersA(SamplersOf(mapsA))
    , m_SamplersB(SamplersOf(mapsB))
    , m_FadeDistances(fadeDistances)
    , m_ScaleA(scaleA)
    , m_OutsideCap(outsideCap)
    , m_T(t)
  {}

  double
  operator()(SizeValueType k, const PointType & inA, const PointType & inB) const
  {
    const double distanceA = m_SamplersA[k] ? m_ScaleA * (*m_SamplersA[k])(inA) : m_FadeDistances[k];
    const double distanceB = m_SamplersB[k] ? (*m_SamplersB[k])(inB) : m_FadeDistances[k];
    return (1.0 - m_T) * std::min(m_OutsideCap, distanceA) + m_T * std::min(m_OutsideCap, distanceB);
  }

private:
  using Sampler = DistanceSampler<TDistanceImage>;

  static std::vector<std::unique_ptr<Sampler>>
  SamplersOf(const DistanceMaps & maps)
  {
    std::vector<std::unique_ptr<Sampler>> samplers;
    for (const auto & map : maps)
    {
      samplers.push_back(map ? std::make_unique<Sampler>(map.GetPointer()) : nullptr);
    }
    return samplers;
  }

  std::vector<std::unique_ptr<Sampler>> m_SamplersA;
  std::vector<std::unique_ptr<Sampler>> m_SamplersB;
  const std::vector<double> &           m_FadeDistances;
  double                                m_ScaleA;
  double                                m_OutsideCap;
  double                                m_T;
};

/** The label of an image at a tracked point: its nearest pixel's, `background` outside the image. */
template <typename TImage>
typename TImage::PixelType
LabelAt(const TImage * image, const typename TImage::PointType & point, typename TImage::PixelType background)
{
  typename TImage::IndexType index;
  return image->TransformPhysicalPointToIndex(point, index) ? image->GetPixel(index) : background;
}

/** Calls visit(it, offset, inA, inB) for each pixel of `output` whose offset `wanted` takes, with
 * the pixel tracked at t to A and B, on the threader's work units. */
template <typename TImage, typename TWanted, typename TVisit>
void
ForEachTrackedPixel(TImage * output, MultiThreaderBase * threader, const ShapeCorrespondence & correspondence, double t,
                    const TWanted & wanted, const TVisit & visit)
{
  using RegionType = typename TImage::RegionType;
  threader->template ParallelizeImageRegion<TImage::ImageDimension>(
    output->GetBufferedRegion(),
    [&](const RegionType & region) {
      typename TImage::PointType x;
      typename TImage::PointType inA;
      typename TImage::PointType inB;
      for (ImageRegionIteratorWithIndex<TImage> it(output, region); !it.IsAtEnd(); ++it)
      {
        const OffsetValueType offset = output->ComputeOffset(it.GetIndex());
        if (!wanted(offset))
        {
          continue;
        }
        output->TransformIndexToPhysicalPoint(it.GetIndex(), x);
        correspondence.Track(x.GetDataPointer(), t, inA.GetDataPointer(), inB.GetDataPointer());
        visit(it, offset, inA, inB);
      }
    },
    nullptr);
}
} // namespace UnionOfSpheresShapes

template <typename TLabelImage>
void
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

template <typename TLabelImage>
auto
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::CurrentBuildKey() const -> BuildKey
{
  return { m_BackgroundValue,
           m_AllLabels,
           m_Label,
           m_AlignByMoments,
           m_RefineAlignment,
           m_AlignmentTransform.GetPointer(),
           m_AlignmentTransform ? m_AlignmentTransform->GetMTime() : 0,
           m_UseSphereResidual,
           m_TargetNumberOfSpheres,
           m_MatchingOptions,
           m_CorrespondenceSigma };
}

template <typename TLabelImage>
auto
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::ShapeMask(const ImageType * image, double & volume) const ->
  typename MaskType::Pointer
{
  bool          hasNaN = false;
  SizeValueType inside = 0;
  const auto    mask = UnionOfSpheresShapes::MaskOf(
    image,
    [&](PixelType value) {
      hasNaN = hasNaN || value != value;
      return m_AllLabels ? value != m_BackgroundValue : value == m_Label;
    },
    inside);
  if (hasNaN)
  {
    itkExceptionMacro("a shape image has NaN pixels");
  }
  if (inside == 0)
  {
    itkExceptionMacro("a shape image has no shape: "
                      << (m_AllLabels ? "every pixel is BackgroundValue " : "no pixel has Label ")
                      << static_cast<typename NumericTraits<PixelType>::PrintType>(m_AllLabels ? m_BackgroundValue
                                                                                               : m_Label));
  }
  volume = static_cast<double>(inside) * PixelVolume(image);
  return mask;
}

template <typename TLabelImage>
double
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::PixelVolume(const ImageBase<ImageDimension> * image)
{
  double volume = 1.0;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    volume *= image->GetSpacing()[d];
  }
  return volume;
}

template <typename TLabelImage>
SphereArrays
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::ShapePixels(const MaskType * mask)
{
  // The shape's own pixels, as equal spheres, give its exact moments; a union's spheres overlap,
  // so their summed volumes overstate wide parts (a disc's Delaunay circles all have about its radius).
  SphereArrays pixels;
  pixels.Dimension = ImageDimension;
  for (ImageRegionConstIteratorWithIndex<MaskType> it(mask, mask->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    if (it.Get())
    {
      typename ImageType::PointType point;
      mask->TransformIndexToPhysicalPoint(it.GetIndex(), point);
      pixels.Centers.insert(pixels.Centers.end(), point.Begin(), point.End());
      pixels.Radii.push_back(1.0);
    }
  }
  return pixels;
}

template <typename TLabelImage>
auto
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::BuildModel(const MaskType * mask) const ->
  typename UnionOfSpheresType::Pointer
{
  return BinaryObjectUnion<MaskType, UnionOfSpheresType>(mask, 1, m_TargetNumberOfSpheres);
}

template <typename TLabelImage>
SphereAlignment
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::ComputeAlignment(const ImageType *    imageA,
                                                                           const ImageType *    imageB,
                                                                           const SphereArrays & a,
                                                                           const SphereArrays & b) const
{
  constexpr unsigned int D = ImageDimension;
  SphereAlignment        alignment;
  alignment.Dimension = D;
  alignment.Matrix.fill(0.0);
  for (unsigned int d = 0; d < D; ++d)
  {
    alignment.Matrix[d * D + d] = 1.0;
  }
  if (m_AlignmentTransform)
  {
    const auto & matrix = m_AlignmentTransform->GetMatrix();
    const auto & offset = m_AlignmentTransform->GetOffset();
    for (unsigned int i = 0; i < D; ++i)
    {
      for (unsigned int j = 0; j < D; ++j)
      {
        alignment.Matrix[i * D + j] = matrix[i][j];
      }
      alignment.Offset[i] = offset[i];
    }
    alignment.Scale = std::pow(std::abs(vnl_determinant(matrix.GetVnlMatrix())), 1.0 / D);
  }
  else if (m_AlignByMoments)
  {
    alignment = AlignByMoments(a, b);
    if (m_RefineAlignment)
    {
      std::vector<double>        boundaryA;
      std::vector<SizeValueType> labelsA;
      std::vector<double>        boundaryB;
      std::vector<SizeValueType> labelsB;
      this->LabelBoundaries(imageA, boundaryA, labelsA);
      this->LabelBoundaries(imageB, boundaryB, labelsB);
      constexpr unsigned int iterations = 50;
      constexpr double       trimFraction = 0.1;
      alignment = RefineAlignmentByClosestPoints(alignment,
                                                 boundaryA,
                                                 labelsA,
                                                 boundaryB,
                                                 labelsB,
                                                 iterations,
                                                 trimFraction,
                                                 UnionOfSpheresTransformKind::Rigid);
    }
  }
  return alignment;
}

template <typename TLabelImage>
void
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::LabelBoundaries(const ImageType *            image,
                                                                          std::vector<double> &        points,
                                                                          std::vector<SizeValueType> & labels) const
{
  const auto & region = image->GetLargestPossibleRegion();
  const auto   isShape = [&](PixelType value) { return m_AllLabels ? value != m_BackgroundValue : value == m_Label; };
  std::vector<typename ImageType::IndexType> boundary;
  for (ImageRegionConstIteratorWithIndex<ImageType> it(image, region); !it.IsAtEnd(); ++it)
  {
    if (!isShape(it.Get()))
    {
      continue;
    }
    bool onBoundary = false;
    for (unsigned int d = 0; d < ImageDimension && !onBoundary; ++d)
    {
      for (const IndexValueType step : { -1, 1 })
      {
        auto neighbor = it.GetIndex();
        neighbor[d] += step;
        onBoundary = onBoundary || !region.IsInside(neighbor) || image->GetPixel(neighbor) != it.Get();
      }
    }
    if (onBoundary)
    {
      boundary.push_back(it.GetIndex());
    }
  }
  // Every k-th boundary pixel, so that a large volume costs no more than a few ten thousand.
  constexpr SizeValueType maximumSamples = 20000;
  const SizeValueType     stride = boundary.size() / maximumSamples + 1;
  for (SizeValueType i = 0; i < boundary.size(); i += stride)
  {
    typename ImageType::PointType point;
    image->TransformIndexToPhysicalPoint(boundary[i], point);
    points.insert(points.end(), point.Begin(), point.End());
    labels.push_back(static_cast<SizeValueType>(image->GetPixel(boundary[i])));
  }
}

template <typename TLabelImage>
auto
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::SignedDistance(const MaskType * mask) ->
  typename DistanceImageType::Pointer
{
  // Maurer's map is 0 on the object's rim pixels and at least one spacing outside; moving it by
  // half a pixel puts the zero level between them, where the pixel boundary is.
  const auto distance = SignedMaurerDistanceMapImageFilter<MaskType, DistanceImageType>::New();
  distance->SetInput(mask);
  distance->SetUseImageSpacing(true);
  distance->SetSquaredDistance(false);
  distance->SetInsideIsPositive(false);
  distance->SetBackgroundValue(0);
  distance->Update();
  typename DistanceImageType::Pointer map = distance->GetOutput();
  map->DisconnectPipeline();
  const auto & spacing = mask->GetSpacing();
  const double halfPixel = 0.5 * *std::min_element(spacing.Begin(), spacing.End());
  for (ImageRegionIterator<DistanceImageType> it(map, map->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(static_cast<float>(it.Get() - halfPixel));
  }
  return map;
}

template <typename TLabelImage>
auto
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::ComputeDistanceMaps(const ImageType * image,
                                                                              const MaskType *  shape) const
  -> DistanceMaps
{
  DistanceMaps maps;
  for (const PixelType label : m_Labels)
  {
    SizeValueType count = 0;
    const auto    mask = UnionOfSpheresShapes::MaskOf(
      image, [label](PixelType value) { return value == label; }, count);
    maps.push_back(count > 0 ? SignedDistance(mask) : nullptr);
  }
  // The whole shape, whose blend decides what is inside; the labels only share it out.
  maps.push_back(m_Labels.size() > 1 ? SignedDistance(shape) : maps.front());
  return maps;
}

template <typename TLabelImage>
double
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::GreatestDepth(const DistanceImageType * map)
{
  double depth = 0.0;
  for (ImageRegionConstIterator<DistanceImageType> it(map, map->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    depth = std::max(depth, -static_cast<double>(it.Get()));
  }
  return depth;
}

template <typename TLabelImage>
void
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::BuildModels()
{
  const auto        start = std::chrono::steady_clock::now();
  const ImageType * a = this->GetInput(0);
  const ImageType * b = this->GetInput(1);
  // Each input's shape mask, once for the moments, the models and the whole-shape distances.
  const auto         maskA = this->ShapeMask(a, m_VolumeA);
  const auto         maskB = this->ShapeMask(b, m_VolumeB);
  const SphereArrays pixelsA = ShapePixels(maskA);
  const SphereArrays pixelsB = ShapePixels(maskB);
  try
  {
    const SphereAlignment alignment = this->ComputeAlignment(a, b, pixelsA, pixelsB);
    m_Correspondence = std::make_unique<ShapeCorrespondence>(alignment, pixelsA, pixelsB);
    m_SpheresA = nullptr;
    m_SpheresB = nullptr;
    m_Matching = SphereMatching{};
    m_Matching.Alignment = alignment;
    if (m_UseSphereResidual)
    {
      m_SpheresA = this->BuildModel(maskA);
      this->UpdateProgress(0.3f);
      m_SpheresB = this->BuildModel(maskB);
      this->UpdateProgress(0.6f);
      const SphereArrays arraysA = m_SpheresA->GetSphereArrays();
      const SphereArrays arraysB = m_SpheresB->GetSphereArrays();
      m_Matching = MatchSpheres(
        arraysA, m_SpheresA->GetNeighbors(), arraysB, m_SpheresB->GetNeighbors(), alignment, m_MatchingOptions);
      m_Correspondence->AddSphereResidual(arraysA, arraysB, m_Matching, m_CorrespondenceSigma);
    }
  }
  catch (const std::invalid_argument & error)
  {
    itkExceptionMacro(<< error.what());
  }
  this->UpdateProgress(0.8f);

  std::set<PixelType> labels;
  if (m_AllLabels)
  {
    for (const ImageType * image : { a, b })
    {
      for (ImageRegionConstIterator<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
      {
        if (it.Get() != m_BackgroundValue)
        {
          labels.insert(it.Get());
        }
      }
    }
  }
  else
  {
    labels.insert(m_Label);
  }
  m_Labels.assign(labels.begin(), labels.end());
  m_DistancesA = this->ComputeDistanceMaps(a, maskA);
  m_DistancesB = this->ComputeDistanceMaps(b, maskB);
  // A label missing from one side fades: its distance there is its greatest depth on the other
  // side, so it is gone (or appears) at t = 0.5.
  m_FadeDistances.assign(m_Labels.size(), 0.0);
  for (SizeValueType k = 0; k < m_Labels.size(); ++k)
  {
    m_FadeDistances[k] = GreatestDepth(m_DistancesA[k] ? m_DistancesA[k] : m_DistancesB[k]);
  }
  // Distances outside a shape count at most the shapes' thickness (their greatest depths): then
  // what fills in (or empties) goes by its depth in the other shape, deep parts first, and a
  // closing gap (the mouth of a C) does not shut in a hole that neither input has.
  m_OutsideCap = m_Matching.Alignment.Scale * GreatestDepth(m_DistancesA.back()) + GreatestDepth(m_DistancesB.back());

  m_BuiltWith = this->CurrentBuildKey();
  m_BuildTime.Modified();
  ++m_NumberOfModelBuilds;
  m_BuildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}


template <typename TLabelImage>
template <typename TBlendOfLabel>
auto
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::LabelOfTrackedPoint(const PointType &     inA,
                                                                              const PointType &     inB,
                                                                              const TBlendOfLabel & blendOfLabel) const
  -> PixelType
{
  const PixelType labelA = UnionOfSpheresShapes::LabelAt(this->GetInput(0), inA, m_BackgroundValue);
  if (labelA != m_BackgroundValue &&
      labelA == UnionOfSpheresShapes::LabelAt(this->GetInput(1), inB, m_BackgroundValue) &&
      std::binary_search(m_Labels.begin(), m_Labels.end(), labelA))
  {
    // Both inputs have the same label where the point comes from and goes to: it keeps it, as thin
    // labels do under nearest-neighbour resampling (blended distances would thin them).
    return labelA;
  }
  // Where they differ: the label that is deepest, or least far, at this point.
  PixelType label = m_BackgroundValue;
  double    deepest = std::numeric_limits<double>::max();
  for (SizeValueType k = 0; k < m_Labels.size(); ++k)
  {
    const double blended = blendOfLabel(k);
    if (blended < deepest)
    {
      deepest = blended;
      label = m_Labels[k];
    }
  }
  return label;
}

template <typename TLabelImage>
void
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::GenerateData()
{
  this->UpdateProgress(0.0f);
  if (ModelsAreOutOfDate({ this->GetInput(0), this->GetInput(1) },
                         m_NumberOfModelBuilds,
                         m_BuiltWith,
                         this->CurrentBuildKey(),
                         m_BuildTime))
  {
    this->BuildModels();
  }
  const auto start = std::chrono::steady_clock::now();
  this->AllocateOutputs();
  ImageType *         output = this->GetOutput();
  const SizeValueType numberOfLabels = m_Labels.size(); // the last map is the whole shape's
  const UnionOfSpheresShapes::DistanceBlend<DistanceImageType> blend(
    m_DistancesA, m_DistancesB, m_FadeDistances, m_Matching.Alignment.Scale, m_OutsideCap, m_T);
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());

  // The blend of the whole shape's distances at every pixel.
  std::vector<float> shapeBlend(output->GetBufferedRegion().GetNumberOfPixels());
  UnionOfSpheresShapes::ForEachTrackedPixel(
    output,
    threader,
    *m_Correspondence,
    m_T,
    [](OffsetValueType) { return true; },
    [&](const auto &, OffsetValueType offset, const auto & inA, const auto & inB) {
      shapeBlend[offset] = static_cast<float>(blend(numberOfLabels, inA, inB));
    });
  this->UpdateProgress(0.4f);

  // The shape is where the blend is below the cut: 0, or with LinearVolume the level below which
  // the pixels make up (1 - t) V_A + t V_B: a shift of the boundary by a fraction of a pixel, which
  // takes out the lattice's steps in the voxel count as the shape moves.
  const double cut =
    m_LinearVolume
      ? UnionOfSpheresShapes::LevelBelowWhich(
          shapeBlend,
          static_cast<SizeValueType>(std::round(((1.0 - m_T) * m_VolumeA + m_T * m_VolumeB) / PixelVolume(output))))
      : 0.0;

  // The labels of the shape's pixels; the rest is background.
  output->FillBuffer(m_BackgroundValue);
  UnionOfSpheresShapes::ForEachTrackedPixel(
    output,
    threader,
    *m_Correspondence,
    m_T,
    [&](OffsetValueType offset) { return shapeBlend[offset] < cut; },
    [&](auto & it, OffsetValueType, const auto & inA, const auto & inB) {
      it.Set(this->LabelOfTrackedPoint(inA, inB, [&](SizeValueType k) { return blend(k, inA, inB); }));
    });
  m_RenderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  this->UpdateProgress(1.0f);
}

template <typename TLabelImage>
void
UnionOfSpheresShapeInterpolationImageFilter<TLabelImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  using PrintType = typename NumericTraits<PixelType>::PrintType;
  Superclass::PrintSelf(os, indent);
  os << indent << "T: " << m_T << std::endl;
  os << indent << "BackgroundValue: " << static_cast<PrintType>(m_BackgroundValue) << std::endl;
  os << indent << "AllLabels: " << m_AllLabels << std::endl;
  os << indent << "Label: " << static_cast<PrintType>(m_Label) << std::endl;
  os << indent << "AlignByMoments: " << m_AlignByMoments << std::endl;
  os << indent << "RefineAlignment: " << m_RefineAlignment << std::endl;
  os << indent << "AlignmentTransform: " << m_AlignmentTransform.GetPointer() << std::endl;
  os << indent << "TargetNumberOfSpheres: " << m_TargetNumberOfSpheres << " (0 = no simplification)" << std::endl;
  os << indent << "MatchingOptions: position " << m_MatchingOptions.PositionWeight << ", radius "
     << m_MatchingOptions.RadiusWeight << ", feature " << m_MatchingOptions.FeatureWeight << ", height "
     << m_MatchingOptions.HeightWeight << ", normalized lengths " << m_MatchingOptions.NormalizeLengths
     << ", candidates " << m_MatchingOptions.CandidatesPerSphere << ", extra spheres grow "
     << m_MatchingOptions.ExtraSpheresGrow << ", CrossFadeLimit " << m_MatchingOptions.CrossFadeLimit << std::endl;
  os << indent << "UseSphereResidual: " << m_UseSphereResidual << std::endl;
  os << indent << "CorrespondenceSigma: " << m_CorrespondenceSigma << " (0 = automatic)" << std::endl;
  os << indent << "LinearVolume: " << m_LinearVolume << std::endl;
  os << indent << "NumberOfModelBuilds: " << m_NumberOfModelBuilds << std::endl;
}

} // end namespace itk

#endif
