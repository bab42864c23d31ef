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
#ifndef itkUnionOfSpheresSliceInterpolationImageFilter_h
#define itkUnionOfSpheresSliceInterpolationImageFilter_h

#include "itkImageToImageFilter.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresCorrespondenceField.h"
#include "itkUnionOfSpheresInterpolation.h"
#include "itkUnionOfSpheresHeightFieldModelOptions.h"
#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace itk
{

/** \class UnionOfSpheresSliceInterpolationImageFilter
 * \brief New slices between the slices of a volume, each pair of neighbouring slices morphed
 * through matched unions of spheres.
 *
 * Every input slice (perpendicular to SliceAxis) becomes a union of spheres once; for each pair of
 * neighbouring slices the slices between them are rendered at t = k / F, k = 1 .. F - 1, where
 * F = NumberOfIntermediateSlices + 1 is the slice factor.
 *
 * - Grey mode (default): each slice's height field becomes a simplified union of spheres (one
 *   intensity window for the whole volume), and the unions of neighbouring slices are matched. By
 *   default (RenderMode CorrespondenceField) the matched pairs' moves are fitted by a smooth
 *   displacement field between the two slices, robustly, which symmetric demons iterations then
 *   refine by the slices' intensities; the new slice at t takes slice A at p - t u(p) and slice B at
 *   p + (1 - t) u(p). With CubicAcrossSlices the trajectory goes on through the slices before and
 *   after the pair (their own fields) and the four samples are blended by a Catmull-Rom cubic, so
 *   anatomy that changes unevenly from slice to slice is followed. RenderMode PixelTracking renders
 *   by Tam & Fournier's pixel tracking instead, as UnionOfSpheresMorphImageFilter can, with feature
 *   rotations off.
 * - Label mode (LabelMode on): each label of a slice becomes its own union of circles
 *   (BinaryImageToUnionOfSpheresFilter), and each union gives a depth field: depth(p) = the largest
 *   radius minus distance to the centre over its circles, positive inside the union, minus the
 *   distance to it outside (computed within 4 in-plane spacings; beyond, that margin). Between two
 *   slices a label's depth is blended, (1 - t) depthA + t depthB, so its shape changes and shifts
 *   gradually; a label present in one slice only recedes from it and ends between them. A voxel takes
 *   the label of the deepest positive blended depth (ties go to the smaller label value), else
 *   BackgroundValue. Every output value is therefore the background or a label of a bracketing
 *   slice: no label is invented, unlike a linear blend of label values. (Matching the circles
 *   instead, as in grey mode, was tried: on fragmented real label maps it was slow and scored far
 *   below a linear blend.)
 *
 * The output has the input's origin and direction; its spacing along SliceAxis is the input's
 * divided by F, its size there (n - 1) F + 1, and output slice k F is input slice k, copied
 * bit-exactly. The slices' in-plane geometry (spacing, also anisotropic) is used for the unions.
 *
 * Parameters (defaults, ranges):
 * - SliceAxis (the last axis, 0 .. 2): the axis across the slices.
 * - NumberOfIntermediateSlices (1, >= 0): new slices per gap.
 * - OutputSliceSpacing (0: off; > 0): the wanted spacing along SliceAxis; it overrides
 *   NumberOfIntermediateSlices with F = max(1, round(input spacing / OutputSliceSpacing)), so the
 *   input slices stay on the output grid and the output spacing is input spacing / F.
 * - LabelMode (off) and BackgroundValue (0): see above.
 * - ModelOptions: how a grey slice becomes a union (HeightFieldModelOptions: height scale and
 *   offset, inversion, bottom sample stride, sphericity and target count of the simplification).
 *   Defaults as there, except that AutomaticHeightScaleInSpacings is 8 here (half the
 *   single-image default) and BottomSampleStride is 6.
 * - MatchingOptions, grey mode: the weights and candidates of MatchSpheres(), no alignment.
 *   Defaults: PositionWeight 1, RadiusWeight 4, FeatureWeight 0, HeightWeight 4, 16 candidates,
 *   CrossFadeLimit 0.6 (bright-to-dark pairs re-paired with partners of like intensity).
 *   The grey defaults come from the leave-out protocol of `uos evaluate` on real CT and MR volumes
 *   (docs/evaluation.md): neighbouring slices need fewer, flatter spheres than two unrelated images.
 * - RadiusInterpolation (Linear), grey mode: how radii go from A to B.
 * - RenderMode (CorrespondenceField), grey mode: see above.
 * - FieldOptions, grey mode, CorrespondenceField: the field's fit and refinement
 *   (CorrespondenceFieldOptions; defaults as there, except Levels 2, FinestFieldSigma 2,
 *   TryStillStart on and CubicSampling on). Levels is raised until the coarsest level is at most 128 pixels a side (a
 *   512 x 512 slice gets three), so that the refinement starts where the unions' motion is a few
 *   pixels.
 * - FieldSmoothingScale (3, >= 0; physical units), grey mode, CorrespondenceField: the field's
 *   regularisation in physical units, so that it means the same anatomy at any pixel size: the
 *   refinement smooths at FieldSmoothingScale / (mean in-plane spacing) pixels, at least 1, in place
 *   of FieldOptions' FieldSigma; 0 takes FieldOptions' FieldSigma as it is.
 * - ModelShrinkFactor (2, 1 .. 64), grey mode, CorrespondenceField: the unions are built from the
 *   slices binned by this factor (at most down to 16 pixels a side; the height scale kept in
 *   spacings of the binned slice).
 * - MaximumModelSize (48, 0 .. 4096; pixels; 0: no limit), grey mode, CorrespondenceField: the
 *   binning grows beyond ModelShrinkFactor until the binned slice's longer side is at most this
 *   many pixels. Between neighbouring slices the unions carry the large motion and the refinement
 *   the detail, so the unions and their matching cost the same per pair whatever the pixels
 *   (docs/evaluation.md: 48 against 64 scores the same on the bundled volumes, twice as quick
 *   unions; 32 loses the thin bright shell of the tests).
 * - UseSphereSamples (on), grey mode, CorrespondenceField: the fields start from the matched
 *   spheres' moves; off, from zero (the refinement alone, no unions built).
 * - CubicAcrossSlices (on), grey mode, CorrespondenceField: the Catmull-Rom blend through four
 *   slices (the first and last gap of the volume blend linearly).
 * - DisplacementMedianRadius (2, >= 0) and ConsistencyFallback (on), grey mode, PixelTracking: as in
 *   UnionOfSpheresMorphImageFilter.
 *
 * Pairs are processed in parallel with the filter's multithreader, in groups of as many pairs as
 * work units, and the unions of a group's slices are released once both of their pairs are done,
 * so memory stays bounded by the number of work units. The output is the same for any number of
 * threads. The output requested region is honoured (only its slices and its in-plane part are
 * rendered), so the filter streams. In grey mode the input is requested whole, because the
 * intensity window is the whole volume's; in label mode only the slices that bracket the request.
 * In grey mode with CorrespondenceField the fields are computed in windows of as many pairs as
 * work units and each pair is rendered as soon as its fields are there, so that the memory beyond
 * the input and the output is a few slices' worth whatever the number of slices (unless
 * KeepCorrespondenceFields). Progress is reported per group of pairs.
 *
 * Throws itk::ExceptionObject for fewer than two slices along SliceAxis, a SliceAxis out of range,
 * a negative or non-finite OutputSliceSpacing, NaN pixels, and anything the stages reject.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998 (grey mode). V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres"
 * (the unions of label mode).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputImage, typename TOutputImage = TInputImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresSliceInterpolationImageFilter
  : public ImageToImageFilter<TInputImage, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresSliceInterpolationImageFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresSliceInterpolationImageFilter;
  using Superclass = ImageToImageFilter<TInputImage, TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresSliceInterpolationImageFilter, ImageToImageFilter);

  /**@{*/
  /** The image, pixel and region types. */
  using InputImageType = TInputImage;
  using OutputImageType = TOutputImage;
  using InputPixelType = typename InputImageType::PixelType;
  using OutputPixelType = typename OutputImageType::PixelType;
  using OutputRegionType = typename OutputImageType::RegionType;
  /**@}*/
  /** Dimension of the volumes, 3. */
  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;
  static_assert(ImageDimension == 3, "UnionOfSpheresSliceInterpolationImageFilter interpolates slices of volumes");
  static_assert(TOutputImage::ImageDimension == 3, "the output is a volume");

  /**@{*/
  /** The axis across the slices, 0 .. 2 (default 2, the last). */
  itkSetMacro(SliceAxis, unsigned int);
  itkGetConstMacro(SliceAxis, unsigned int);
  /**@}*/
  /**@{*/
  /** New slices per gap between two input slices, >= 0 (default 1). */
  itkSetMacro(NumberOfIntermediateSlices, unsigned int);
  itkGetConstMacro(NumberOfIntermediateSlices, unsigned int);
  /**@}*/
  /**@{*/
  /** The wanted spacing along SliceAxis, > 0; overrides NumberOfIntermediateSlices with the nearest
   * whole factor (default 0: off). */
  itkSetMacro(OutputSliceSpacing, double);
  itkGetConstMacro(OutputSliceSpacing, double);
  /**@}*/
  /**@{*/
  /** Interpolate a label volume, label by label, through the unions of its shapes (default off:
   * grey). */
  itkSetMacro(LabelMode, bool);
  itkGetConstMacro(LabelMode, bool);
  itkBooleanMacro(LabelMode);
  /**@}*/
  /**@{*/
  /** Label mode: the value that is no label (default 0). */
  itkSetMacro(BackgroundValue, InputPixelType);
  itkGetConstMacro(BackgroundValue, InputPixelType);
  /**@}*/
  /**@{*/
  /** Grey mode: how a slice becomes a union (HeightFieldModelOptions; AutomaticHeightScaleInSpacings
   * defaults to 8 here, BottomSampleStride to 6). */
  itkSetMacro(ModelOptions, HeightFieldModelOptions);
  itkGetConstReferenceMacro(ModelOptions, HeightFieldModelOptions);
  /**@}*/
  /**@{*/
  /** Grey mode: the matching's weights and candidates (defaults: PositionWeight 1, RadiusWeight 4,
   * FeatureWeight 0, HeightWeight 4, 16 candidates, CrossFadeLimit 0.6). */
  itkSetMacro(MatchingOptions, MatchingOptions);
  itkGetConstReferenceMacro(MatchingOptions, MatchingOptions);
  /**@}*/
  /**@{*/
  /** Grey mode: how radii go from one slice's spheres to the next's, Linear (default) or
   * Volume. */
  itkSetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  itkGetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  /**@}*/
  /**@{*/
  /** Grey mode: render along a smooth correspondence field (CorrespondenceField, default) or by
   * pixel tracking (PixelTracking). */
  itkSetEnumMacro(RenderMode, UnionOfSpheresRenderMode);
  itkGetEnumMacro(RenderMode, UnionOfSpheresRenderMode);
  /**@}*/
  /**@{*/
  /** Grey mode, CorrespondenceField: the field's fit and refinement. */
  itkSetMacro(FieldOptions, CorrespondenceFieldOptions);
  itkGetConstReferenceMacro(FieldOptions, CorrespondenceFieldOptions);
  /**@}*/
  /**@{*/
  /** Grey mode, CorrespondenceField: the field's smoothing in physical units (default 3; 0: FieldOptions'
   * FieldSigma in pixels). */
  itkSetClampMacro(FieldSmoothingScale, double, 0.0, NumericTraits<double>::max());
  itkGetConstMacro(FieldSmoothingScale, double);
  /**@}*/
  /**@{*/
  /** Grey mode, CorrespondenceField: blend along trajectories through four slices by a Catmull-Rom
   * cubic (default on), or linearly between the bracketing two. */
  itkSetMacro(CubicAcrossSlices, bool);
  itkGetConstMacro(CubicAcrossSlices, bool);
  itkBooleanMacro(CubicAcrossSlices);
  /**@}*/
  /**@{*/
  /** Grey mode, CorrespondenceField: the slices are binned by this factor (>= 1, default 2) before
   * they become unions: the unions give the large motion, the refinement on the full slices the
   * detail. */
  itkSetClampMacro(ModelShrinkFactor, unsigned int, 1, 64);
  itkGetConstMacro(ModelShrinkFactor, unsigned int);
  /**@}*/
  /**@{*/
  /** Grey mode, CorrespondenceField: the largest side, in pixels, of the binned slices the unions are
   * built from; the binning grows beyond ModelShrinkFactor until it fits (default 64; 0: no limit). */
  itkSetClampMacro(MaximumModelSize, unsigned int, 0, 4096);
  itkGetConstMacro(MaximumModelSize, unsigned int);
  /**@}*/
  /**@{*/
  /** Grey mode, CorrespondenceField: start each field from the matched spheres' moves (default on),
   * or from zero, the refinement alone (no unions are built): the ablation that shows what the
   * spheres add. */
  itkSetMacro(UseSphereSamples, bool);
  itkGetConstMacro(UseSphereSamples, bool);
  itkBooleanMacro(UseSphereSamples);
  /**@}*/
  /**@{*/
  /** Grey mode, PixelTracking: radius r of the (2r + 1)^2 median window over the tracked displacements (default 2;
   * 0: off). */
  itkSetMacro(DisplacementMedianRadius, unsigned int);
  itkGetConstMacro(DisplacementMedianRadius, unsigned int);
  /**@}*/
  /**@{*/
  /** Grey mode, PixelTracking: where the tracked samples disagree more than the plain ones, the pixel takes the
   * plain blend (default on). */
  itkSetMacro(ConsistencyFallback, bool);
  itkGetConstMacro(ConsistencyFallback, bool);
  /**@}*/

  /**@{*/
  /** Grey mode, CorrespondenceField: keep the correspondence fields of the last update (about two
   * floats per voxel), so that RenderAlongCorrespondenceFields() can carry other volumes on the
   * input's grid, such as a colour volume's channels, along them (default off). */
  itkSetMacro(KeepCorrespondenceFields, bool);
  itkGetConstMacro(KeepCorrespondenceFields, bool);
  itkBooleanMacro(KeepCorrespondenceFields);
  /**@}*/
  /** Renders `volume` (buffered whole, on the input's grid) along the correspondence fields kept by
   * the last update: an image on the output's grid over its requested region, the input slices
   * copied as they are. Throws itk::ExceptionObject when no fields are kept for that region or the
   * grid differs. */
  typename OutputImageType::Pointer
  RenderAlongCorrespondenceFields(const InputImageType * volume);

  /** The slice factor F of the last output information: output slices per input gap. */
  itkGetConstMacro(SliceFactor, unsigned int);
  /** Slice models built by the last update (each input slice it needed, once). */
  itkGetConstMacro(NumberOfSliceModels, SizeValueType);
  /**@{*/
  /** Seconds of the last update summed over threads: building (and simplifying) the slices'
   * unions, matching them, fitting and refining the fields (grey mode, CorrespondenceField),
   * rendering the new slices. */
  itkGetConstMacro(ModelSeconds, double);
  itkGetConstMacro(MatchSeconds, double);
  itkGetConstMacro(FieldSeconds, double);
  itkGetConstMacro(RenderSeconds, double);
  /**@}*/

protected:
  UnionOfSpheresSliceInterpolationImageFilter() = default;
  ~UnionOfSpheresSliceInterpolationImageFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Sets up the output's grid. */
  void
  GenerateOutputInformation() override;
  /** Requests the input slices that bracket the output request (grey mode: the whole volume, whose
   * intensity window is used). */
  void
  GenerateInputRequestedRegion() override;
  /** The requested region is rendered as it is (nothing to enlarge). */
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  using SliceImageType = Image<InputPixelType, 2>;
  using GreyUnionType = UnionOfSpheres<double, 3>;
  using ShapeUnionType = UnionOfSpheres<double, 2>;
  struct SliceModel;
  struct StageSeconds;

  static HeightFieldModelOptions
  DefaultModelOptions();
  static MatchingOptions
  DefaultMatchingOptions();
  static CorrespondenceFieldOptions
  DefaultFieldOptions();
  /** The input slices [first, last] that bracket the output slices [first, last] along the axis. */
  std::pair<IndexValueType, IndexValueType>
  BracketingInputSlices(IndexValueType firstOutputSlice, IndexValueType lastOutputSlice) const;
  /** The two axes of a slice, in order. */
  std::array<unsigned int, 2>
  InPlaneAxes() const;
  typename SliceImageType::RegionType
  InPlaneRequestedRegion() const;
  /** Slice `slice` of a volume on the input's grid, in the slices' plane frame. */
  typename SliceImageType::Pointer
  ExtractSlice(const InputImageType * volume, IndexValueType slice) const;
  /** Grey mode, CorrespondenceField: the binning of a slice of this size before it becomes a union. */
  unsigned int
  ModelShrinkFactorFor(const typename SliceImageType::SizeType & size) const;
  /** The models of slices, by slice index, that a run keeps while later pairs need them. */
  using SliceModels = std::map<IndexValueType, std::unique_ptr<SliceModel>>;
  /** Builds the models of `slices` that `models` lacks (each once, in parallel) and adds them. */
  void
  AddSliceModels(const std::vector<IndexValueType> & slices, double lo, double hi, SliceModels & models);
  std::unique_ptr<SliceModel>
  BuildSliceModel(IndexValueType slice, double lo, double hi, StageSeconds & seconds) const;
  /** Copies the input slices of `input` that fall in the requested region of `output`. */
  void
  CopyInputSlices(const InputImageType * input, OutputImageType * output) const;
  void
  InterpolatePair(const SliceModel & a, const SliceModel & b, IndexValueType pair, StageSeconds & seconds);
  /** Labels, and grey mode by pixel tracking: interpolates the given pairs from their slices'
   * models, in groups of as many pairs as work units. */
  void
  InterpolateByModels(const std::vector<IndexValueType> & pairs, double lo, double hi);
  /** The output slices of `pair` (output slices pair F + 1 .. pair F + F - 1 within `requested`). */
  std::pair<IndexValueType, IndexValueType>
  OutputSlicesOf(IndexValueType pair, const OutputRegionType & requested) const;
  /** The pairs of input slices (by their first slice) with output slices in `requested`. */
  std::vector<IndexValueType>
  RequestedPairs(const OutputRegionType & requested) const;
  /** Grey mode, CorrespondenceField: the midpoint field between two slices' planes. */
  PlaneField
  CorrespondenceFieldOf(const SliceModel & a, const SliceModel & b, StageSeconds & seconds) const;
  /** Grey mode, CorrespondenceField: the given pairs' fields (and, for the cubic, their neighbours')
   * computed in windows of as many as work units, each pair rendered as soon as its fields are
   * there; kept in m_CorrespondenceFields with KeepCorrespondenceFields. */
  void
  InterpolateAlongFields(const std::vector<IndexValueType> & pairs, double lo, double hi);
  /** Grey mode, CorrespondenceField: renders the new slices of `pairs` into `output`'s requested
   * region from planeOf(slice) along fieldOf(pair), fields firstField .. lastField. */
  template <typename TPlaneOf, typename TFieldOf>
  void
  RenderPairsAlongFields(const std::vector<IndexValueType> & pairs, IndexValueType firstField, IndexValueType lastField,
                         const TPlaneOf & planeOf, const TFieldOf & fieldOf, OutputImageType * output);
  /** Grey mode, CorrespondenceField: renders the new slices of `output`'s requested region from
   * `volume` along m_CorrespondenceFields. */
  void
  RenderAlongFields(const InputImageType * volume, OutputImageType * output);
  /** Runs job(j, seconds) for j < jobs on the filter's threader; sums the seconds and rethrows the
   * first error (an itk::ExceptionObject as it was thrown, any other as one). */
  template <typename TJob>
  void
  RunInParallel(std::size_t jobs, const TJob & job);
  void
  RenderGrey(const SliceModel & a, const SliceModel & b, const SphereMatching & matching, IndexValueType outputSlice,
             double t, StageSeconds & seconds);
  void
  RenderLabels(const SliceModel & a, const SliceModel & b, IndexValueType outputSlice, double t,
               StageSeconds & seconds);
  /** Adds weight * (the depth of a union of circles) over the in-plane requested region. */
  void
  AddDepth(const SphereArrays & spheres, double weight, std::vector<double> & depth) const;
  /** How far outside a union its depth is computed (4 in-plane spacings). */
  double
  DepthMargin() const;
  /** Writes valueAt(in-plane index) over the in-plane requested region of a slice of `output`. */
  template <typename TValueAt>
  void
  WriteSlice(OutputImageType * output, IndexValueType outputSlice, const TValueAt & valueAt) const;

  unsigned int                      m_SliceAxis{ ImageDimension - 1 };
  unsigned int                      m_NumberOfIntermediateSlices{ 1 };
  double                            m_OutputSliceSpacing{ 0.0 };
  bool                              m_LabelMode{ false };
  InputPixelType                    m_BackgroundValue{};
  HeightFieldModelOptions           m_ModelOptions{ DefaultModelOptions() };
  MatchingOptions                   m_MatchingOptions{ DefaultMatchingOptions() };
  UnionOfSpheresRadiusInterpolation m_RadiusInterpolation{ UnionOfSpheresRadiusInterpolation::Linear };
  unsigned int                      m_DisplacementMedianRadius{ 2 };
  bool                              m_ConsistencyFallback{ true };
  UnionOfSpheresRenderMode          m_RenderMode{ UnionOfSpheresRenderMode::CorrespondenceField };
  CorrespondenceFieldOptions        m_FieldOptions{ DefaultFieldOptions() };
  double                            m_FieldSmoothingScale{ 3.0 };
  bool                              m_CubicAcrossSlices{ true };
  unsigned int                      m_ModelShrinkFactor{ 2 };
  unsigned int                      m_MaximumModelSize{ 48 };
  bool                              m_UseSphereSamples{ true };
  bool                              m_KeepCorrespondenceFields{ false };
  unsigned int                      m_SliceFactor{ 2 };
  /** The fields between input slices p and p + 1, p = m_FirstFieldPair, m_FirstFieldPair + 1, ... */
  std::vector<PlaneField> m_CorrespondenceFields{};
  IndexValueType          m_FirstFieldPair{ 0 };
  SizeValueType           m_NumberOfSliceModels{ 0 };
  double                  m_ModelSeconds{ 0.0 };
  double                  m_MatchSeconds{ 0.0 };
  double                  m_FieldSeconds{ 0.0 };
  double                  m_RenderSeconds{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresSliceInterpolationImageFilter.hxx"
#endif

#endif
