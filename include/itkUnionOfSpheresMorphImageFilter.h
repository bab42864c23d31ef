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
#ifndef itkUnionOfSpheresMorphImageFilter_h
#define itkUnionOfSpheresMorphImageFilter_h

#include "itkUnionOfSpheresTwoImageFilter.h"
#include "itkInterpolateImageFunction.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresCorrespondenceField.h"
#include "itkUnionOfSpheresInterpolator.h"
#include <limits>
#include "itkUnionOfSpheresHeightFieldModelOptions.h"
#include <tuple>

namespace itk
{

/** \class UnionOfSpheresMorphImageFilter
 * \brief Morphs one 2D grey image into another through matched unions of spheres: the image at t.
 *
 * Both images become unions of spheres through their height fields (ImageToUnionOfSpheresFilter,
 * one intensity window for both: their joint range), which are simplified
 * (UnionOfSpheresSimplifyFilter) and matched (UnionOfSpheresMatcher).
 *
 * Two renderings (RenderMode). By default (CorrespondenceField), the unions are matched after A's
 * is aligned onto B's by a global motion: the spheres' own affine registration of the images
 * (UnionOfSpheresImageRegistrationMethod, on the images binned 2 x 2), or no move or the shift of
 * the intensity centroids where either explains B within 10% as well (a disc fits a half turn as
 * well as a shift). The matched pairs, in that frame, are samples of a smooth residual field
 * (FitCorrespondenceField(), robust), which symmetric demons iterations on A mapped by the global
 * motion and B refine (RefineCorrespondenceField()). The frame at t follows the global motion along
 * its constant-velocity path (a turn goes round an arc about its fixed point) plus the residual
 * part-way, and blends A and B: see PlaneMotion and RenderAlongMotion(). No seams between spheres;
 * content only one image shows fades in place; an object farther than its own size, or turned by
 * any angle, moves as a whole. The motion is computed once per build; a new T only renders again.
 *
 * With PixelTracking (the paper's rendering) the union at t
 * (UnionOfSpheresInterpolator) is rendered by pixel tracking (Tam & Fournier, Fig. 12): each
 * output pixel takes the sphere whose upper surface is highest above it, carries that surface
 * point to the sphere's partners in A and B, samples the images there (Interpolator, physical
 * space) and outputs (1 - t) A(pA) + t B(pB). Pixels no sphere covers, and samples that fall
 * outside an image, take the plain blend (1 - t) A(p) + t B(p). At t = 0 and t = 1 the output is
 * input 1 and input 2.
 *
 * The models are built, simplified and matched once and reused for every t: changing T only
 * renders again; changing an input, ModelOptions or ResampleInput2 builds them again
 * (NumberOfModelBuilds counts); changing MatchingOptions, RenderMode or FieldOptions matches them
 * again (NumberOfMatchings counts).
 *
 * Inputs: input 1 (A, t = 0) and input 2 (B, t = 1) on the same grid (size, origin, spacing,
 * direction), or, with ResampleInput2, B is resampled onto A's grid first (linear interpolation).
 * The output has input 1's grid. Integer pixel types are rounded and clamped.
 *
 * Pixel tracking of large motions (an object moving farther than its own size): raise
 * RadiusWeight and HeightWeight (16, say) so tall spheres keep partners of their size, set
 * CandidatesPerSphere to 0 (dense, for images up to about 100 x 100) or raise it, turn
 * ConsistencyFallback off and set OcclusionMargin to 1, so the ground an object leaves (or covers)
 * shows the ground instead of a fading copy of the object.
 *
 * Parameters (defaults, ranges):
 * - T: the time, 0.5; values outside [0, 1] are clamped.
 * - ModelOptions (HeightFieldModelOptions): HeightScale (0: 16 mean spacings) and HeightOffset (-1:
 *   one mean spacing), InvertIntensity (off), BottomSampleStride (2): as in
 *   ImageToUnionOfSpheresFilter; Sphericity (0.65, in (0, 1]) and TargetNumberOfSpheres (0: off): as
 *   in UnionOfSpheresSimplifyFilter.
 * - MatchingOptions: PositionWeight (1), RadiusWeight (1), FeatureWeight (0.5), HeightWeight (1),
 *   NormalizeLengths (on), CandidatesPerSphere (16), ExtraSpheresGrow (on): as in
 *   UnionOfSpheresMatcher (no alignment).
 * - MatchingOptions::CrossFadeLimit (0.6 here, [0, 1], 0 off): a matched pair whose intensities (sphere tops) differ by
 *   more than this share of the window is re-paired, each sphere with a cheaper partner of like
 *   intensity (MatchingOptions::CrossFadeLimit), so a blob that grows pushes its rim outwards
 *   instead of fading a halo in (docs/evaluation.md has the growing blob's figures).
 * - RenderMode (CorrespondenceField) and FieldOptions (CorrespondenceFieldOptions, defaults as
 *   there): see above.
 * - RadiusInterpolation (Linear) and UseFeatureRotations (off: on, each sphere's texture turns
 *   with its feature rotation as in the paper, which scores worse on real MR slices).
 * The following apply to PixelTracking (and the interpolator's pixel sampling, to both modes):
 * - DisplacementMedianRadius (2, >= 0): the tracked displacements to A and B are replaced by their
 *   median over a (2r + 1)^2 window, which removes the speckle of isolated wrong matches; 0 off.
 * - ConsistencyFallback (on): where the tracked samples disagree more than the plain ones,
 *   |A(pA) - B(pB)| > |A(p) - B(p)|, the pixel takes the plain blend. Right for similar images
 *   (neighbouring slices); for objects that move farther than their own size it trims their rim, so
 *   turn it off there.
 * - OcclusionMargin (infinity: off; >= 0): a surface point carried to A (or B) that lies deeper
 *   than this many radii of its sphere under that union's surface is hidden there: it was covered
 *   by something else, so that image's sample at it would show the wrong thing (a fading copy of
 *   an object that moved away). The pixel then takes the other image's sample for both; where both
 *   are hidden, the plain blend. Not in the paper. Off by default: on neighbouring slices, which
 *   hide little of each other, it costs a little.
 * - ResampleInput2 (off): resample B onto A's grid instead of throwing when the grids differ.
 * - Interpolator: how A and B are sampled; default LinearInterpolateImageFunction.
 *
 * Throws itk::ExceptionObject for a missing input, mismatched grids (unless ResampleInput2),
 * NaN pixels and anything the stages reject. The output is the same for any number
 * of threads. Progress is reported.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998.
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresMorphImageFilter : public UnionOfSpheresTwoImageFilter<TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresMorphImageFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresMorphImageFilter;
  using Superclass = UnionOfSpheresTwoImageFilter<TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresMorphImageFilter, UnionOfSpheresTwoImageFilter);

  /**@{*/
  /** The image, pixel, union and interpolator types. */
  using ImageType = TImage;
  using PixelType = typename ImageType::PixelType;
  using UnionOfSpheresType = UnionOfSpheres<double, 3>;
  using InterpolatorType = InterpolateImageFunction<ImageType, double>;
  /**@}*/

  static_assert(TImage::ImageDimension == 2, "UnionOfSpheresMorphImageFilter morphs 2D images");


  /**@{*/
  /** The time of the output: 0 gives image A, 1 image B (default 0.5; values outside [0, 1] are
   * clamped). */
  itkSetClampMacro(T, double, 0.0, 1.0);
  itkGetConstMacro(T, double);
  /**@}*/
  /**@{*/
  /** How each image becomes a union: height scale and offset, inversion, bottom sample stride,
   * sphericity and target count of the simplification (HeightFieldModelOptions; its defaults, so
   * HeightScale 0 means 16 mean pixel spacings). A change builds the unions again. */
  itkSetMacro(ModelOptions, HeightFieldModelOptions);
  itkGetConstReferenceMacro(ModelOptions, HeightFieldModelOptions);
  /**@}*/
  /**@{*/
  /** How the unions are matched: the cost's weights, candidates and the rest of MatchingOptions
   * (its defaults, except CrossFadeLimit 0.6). A change matches the unions again without building
   * them again. */
  itkSetMacro(MatchingOptions, MatchingOptions);
  itkGetConstReferenceMacro(MatchingOptions, MatchingOptions);
  /**@}*/
  /**@{*/
  /** Render along the motion of the matched spheres (CorrespondenceField, default) or by pixel
   * tracking (PixelTracking). */
  itkSetEnumMacro(RenderMode, UnionOfSpheresRenderMode);
  itkGetEnumMacro(RenderMode, UnionOfSpheresRenderMode);
  /**@}*/
  /**@{*/
  /** CorrespondenceField: the field's fit and refinement. */
  itkSetMacro(FieldOptions, CorrespondenceFieldOptions);
  itkGetConstReferenceMacro(FieldOptions, CorrespondenceFieldOptions);
  /**@}*/
  /**@{*/
  /** PixelTracking: how radii go from A to B, Linear (default) or Volume. */
  itkSetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  itkGetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  /**@}*/
  /**@{*/
  /** PixelTracking: each sphere's texture turns with its feature rotation, as in the paper (default off: it
   * scores worse on real MR slices). */
  itkSetMacro(UseFeatureRotations, bool);
  itkGetConstMacro(UseFeatureRotations, bool);
  itkBooleanMacro(UseFeatureRotations);
  /**@}*/
  /**@{*/
  /** Radius r of the (2r + 1)^2 median window over the tracked displacements, which removes
   * isolated wrong matches (default 2; 0: off). */
  itkSetMacro(DisplacementMedianRadius, unsigned int);
  itkGetConstMacro(DisplacementMedianRadius, unsigned int);
  /**@}*/
  /**@{*/
  /** Where the tracked samples disagree more than the plain ones, the pixel takes the plain blend
   * (default on; off for objects that move farther than their size). */
  itkSetMacro(ConsistencyFallback, bool);
  itkGetConstMacro(ConsistencyFallback, bool);
  itkBooleanMacro(ConsistencyFallback);
  /**@}*/
  /**@{*/
  /** A tracked point that lies deeper under its model's surface than this many radii of its sphere
   * is hidden in that image, and the pixel takes the other image's sample for both (default
   * infinity: off; about 1 for large motions; >= 0). */
  itkSetMacro(OcclusionMargin, double);
  itkGetConstMacro(OcclusionMargin, double);
  /**@}*/
  /**@{*/
  /** Resample image B onto A's grid (linear) instead of throwing when the grids differ (default
   * off). */
  itkSetMacro(ResampleInput2, bool);
  itkGetConstMacro(ResampleInput2, bool);
  itkBooleanMacro(ResampleInput2);
  /**@}*/
  /**@{*/
  /** How images A and B are sampled at the tracked points (default LinearInterpolateImageFunction). */
  itkSetObjectMacro(Interpolator, InterpolatorType);
  itkGetModifiableObjectMacro(Interpolator, InterpolatorType);
  /**@}*/

  /** The simplified model of image A of the last build. */
  itkGetConstObjectMacro(SpheresA, UnionOfSpheresType);
  /**@{*/
  /** The simplified model of image B of the last build. */
  itkGetConstObjectMacro(SpheresB, UnionOfSpheresType);
  const SphereMatching &
  GetMatching() const
  {
    return m_SphereInterpolator->GetMatching();
  }
  /**@}*/
  /** CorrespondenceField: the motion from A to B of the last build (its global part in A's buffer
   * pixels), which RenderAlongMotion() renders; UnionOfSpheresColorMorphImageFilter carries every
   * channel of a colour image along it. */
  const PlaneMotion &
  GetMotion() const
  {
    return m_Motion;
  }
  /** How many times the models were built; a sequence of T on the same inputs builds them once. */
  itkGetConstMacro(NumberOfModelBuilds, SizeValueType);
  /** How many times the models were matched (each build, and each change of the matching's options). */
  itkGetConstMacro(NumberOfMatchings, SizeValueType);
  /** Seconds of the last build's stages (both images): building the unions. */
  itkGetConstMacro(BuildSeconds, double);
  /** Seconds of the last build's simplification (both images). */
  itkGetConstMacro(SimplifySeconds, double);
  /** Seconds of the last build's matching (and, CorrespondenceField, the field's fit and refinement). */
  itkGetConstMacro(MatchSeconds, double);
  /** Seconds of the last rendering. */
  itkGetConstMacro(RenderSeconds, double);

protected:
  UnionOfSpheresMorphImageFilter();
  ~UnionOfSpheresMorphImageFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Checks the inputs' grids (see the class description). */
  void
  VerifyInputInformation() ITKv5_CONST override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  /** What the unions were built with: a change builds them again. */
  struct BuildKey
  {
    HeightFieldModelOptions Model;
    bool                    ResampleInput2;
    bool
    operator!=(const BuildKey & other) const
    {
      return std::tie(Model, ResampleInput2) != std::tie(other.Model, other.ResampleInput2);
    }
  };
  /** What the matching and the motion were made with: a change matches the unions again. */
  struct MatchKey
  {
    MatchingOptions            Matching;
    UnionOfSpheresRenderMode   RenderMode;
    CorrespondenceFieldOptions Field;
    bool
    operator!=(const MatchKey & other) const
    {
      return std::tie(Matching, RenderMode, Field) != std::tie(other.Matching, other.RenderMode, other.Field);
    }
  };
  BuildKey
  CurrentBuildKey() const
  {
    return { m_ModelOptions, m_ResampleInput2 };
  }
  MatchKey
  CurrentMatchKey() const
  {
    return { m_MatchingOptions, m_RenderMode, m_FieldOptions };
  }
  static MatchingOptions
  DefaultMatchingOptions();
  /** Resamples B if asked, and builds and simplifies both unions. */
  void
  BuildModels(const ImageType * a, const ImageType * b);
  /** Matches the unions (in field mode after the global motion) and, in field mode, makes the motion. */
  void
  MatchModels(const ImageType * a);
  /** A's spheres onto B's by the spheres' affine registration of the images (identity if it fails). */
  SphereAlignment
  AffineAlignment(const ImageType * a, const ImageType * b) const;
  /** `alignment` (physical) as a map of A's buffer positions. */
  static PlaneAffine
  InBufferPixels(const ImageType * image, const SphereAlignment & alignment);
  /** No move or the centroids' shift where either explains B within 10% of the registered motion's
   * mean squared difference; else the registered motion (physical, as the matcher takes it). */
  SphereAlignment
  SimplestGlobalMotion(const ImageType * a, const SphereAlignment & registered) const;
  /** The motion of the last build's matching with `global` as its affine part, refined by the images. */
  void
  ComputeField(const ImageType * a, const PlaneAffine & global);
  /** Renders the frame at T along the field into the requested region. */
  void
  RenderAlongCorrespondenceField();
  /** Renders the frame at T by pixel tracking into the requested region. */
  void
  RenderByPixelTracking();
  typename UnionOfSpheresType::Pointer
  BuildModel(const ImageType * image, double lo, double hi);

  double                                    m_T{ 0.5 };
  HeightFieldModelOptions                   m_ModelOptions{};
  MatchingOptions                           m_MatchingOptions{ DefaultMatchingOptions() };
  UnionOfSpheresRadiusInterpolation         m_RadiusInterpolation{ UnionOfSpheresRadiusInterpolation::Linear };
  bool                                      m_UseFeatureRotations{ false };
  unsigned int                              m_DisplacementMedianRadius{ 2 };
  bool                                      m_ConsistencyFallback{ true };
  double                                    m_OcclusionMargin{ std::numeric_limits<double>::infinity() };
  bool                                      m_ResampleInput2{ false };
  UnionOfSpheresRenderMode                  m_RenderMode{ UnionOfSpheresRenderMode::CorrespondenceField };
  CorrespondenceFieldOptions                m_FieldOptions{};
  PlaneImage                                m_PlaneA{};
  PlaneImage                                m_PlaneB{};
  PlaneMotion                               m_Motion{};
  typename InterpolatorType::Pointer        m_Interpolator{};
  typename UnionOfSpheresType::ConstPointer m_SpheresA{};
  typename UnionOfSpheresType::ConstPointer m_SpheresB{};
  SphereArrays                              m_ArraysA{};
  SphereArrays                              m_ArraysB{};
  typename ImageType::ConstPointer          m_ImageB{};
  typename UnionOfSpheresInterpolator<UnionOfSpheresType>::Pointer m_SphereInterpolator{};
  BuildKey                                                         m_BuiltWith{};
  MatchKey                                                         m_MatchedWith{};
  SizeValueType                                                    m_NumberOfMatchings{ 0 };
  TimeStamp                                                        m_BuildTime{};
  SizeValueType                                                    m_NumberOfModelBuilds{ 0 };
  double                                                           m_BuildSeconds{ 0.0 };
  double                                                           m_SimplifySeconds{ 0.0 };
  double                                                           m_MatchSeconds{ 0.0 };
  double                                                           m_RenderSeconds{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresMorphImageFilter.hxx"
#endif

#endif
