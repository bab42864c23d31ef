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

#include "itkImageToImageFilter.h"
#include "itkInterpolateImageFunction.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresInterpolator.h"
#include <tuple>

namespace itk
{

/** \class UnionOfSpheresMorphImageFilter
 * \brief Morphs one 2D grey image into another through matched unions of spheres: the image at t.
 *
 * Both images become unions of spheres through their height fields (ImageToUnionOfSpheresFilter,
 * one intensity window for both: their joint range), which are simplified
 * (UnionOfSpheresSimplifyFilter) and matched (UnionOfSpheresMatcher). The union at t
 * (UnionOfSpheresInterpolator) is rendered by pixel tracking (Tam & Fournier, Fig. 12): each
 * output pixel takes the sphere whose upper surface is highest above it, carries that surface
 * point to the sphere's partners in A and B, samples the images there (Interpolator, physical
 * space) and outputs (1 - t) A(pA) + t B(pB). Pixels no sphere covers, and samples that fall
 * outside an image, take the plain blend (1 - t) A(p) + t B(p). At t = 0 and t = 1 the output is
 * input 1 and input 2.
 *
 * The models are built, simplified and matched once and reused for every t: changing T only
 * renders again; changing an input or a model parameter rebuilds them (NumberOfModelBuilds counts).
 *
 * Inputs: input 1 (A, t = 0) and input 2 (B, t = 1) on the same grid (size, origin, spacing,
 * direction), or, with ResampleInput2, B is resampled onto A's grid first (linear interpolation).
 * The output has input 1's grid. Integer pixel types are rounded and clamped.
 *
 * Large motions (an object moving farther than its own size, unlike neighbouring slices): raise
 * RadiusWeight and HeightWeight (16, say) so tall spheres keep partners of their size, set
 * CandidatesPerSphere to 0 (dense, for images up to about 100 x 100) or raise it, and turn
 * ConsistencyFallback off.
 *
 * Parameters (defaults, ranges):
 * - T: the time, 0.5; values outside [0, 1] are clamped.
 * - HeightScale (0: 16 mean spacings) and HeightOffset (-1: one mean spacing), InvertIntensity
 *   (off): as in ImageToUnionOfSpheresFilter.
 * - Sphericity (0.65, in (0, 1]) and TargetNumberOfSpheres (0: off): as in
 *   UnionOfSpheresSimplifyFilter.
 * - PositionWeight (1), RadiusWeight (1), FeatureWeight (0.5), HeightWeight (1),
 *   CandidatesPerSphere (16), ExtraSpheresGrow (on): as in UnionOfSpheresMatcher (no alignment).
 * - RadiusInterpolation (Linear) and UseFeatureRotations (off: on, each sphere's texture turns
 *   with its feature rotation as in the paper, which measured 2.6 dB worse on real MR slices).
 * - DisplacementMedianRadius (2, >= 0): the tracked displacements to A and B are replaced by their
 *   median over a (2r + 1)^2 window, which removes the speckle of isolated wrong matches; 0 off.
 * - ConsistencyFallback (on): where the tracked samples disagree more than the plain ones,
 *   |A(pA) - B(pB)| > |A(p) - B(p)|, the pixel takes the plain blend. Right for similar images
 *   (neighbouring slices); for objects that move farther than their own size it trims their rim, so
 *   turn it off there.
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
class ITK_TEMPLATE_EXPORT UnionOfSpheresMorphImageFilter : public ImageToImageFilter<TImage, TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresMorphImageFilter);

  using Self = UnionOfSpheresMorphImageFilter;
  using Superclass = ImageToImageFilter<TImage, TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(UnionOfSpheresMorphImageFilter, ImageToImageFilter);

  using ImageType = TImage;
  using PixelType = typename ImageType::PixelType;
  using UnionOfSpheresType = UnionOfSpheres<double, 3>;
  using InterpolatorType = InterpolateImageFunction<ImageType, double>;

  static_assert(TImage::ImageDimension == 2, "UnionOfSpheresMorphImageFilter morphs 2D images");

  /** Image A (t = 0). */
  void
  SetInput1(const ImageType * image);
  /** Image B (t = 1). */
  void
  SetInput2(const ImageType * image);

  itkSetClampMacro(T, double, 0.0, 1.0);
  itkGetConstMacro(T, double);
  itkSetMacro(HeightScale, double);
  itkGetConstMacro(HeightScale, double);
  itkSetMacro(HeightOffset, double);
  itkGetConstMacro(HeightOffset, double);
  itkSetMacro(InvertIntensity, bool);
  itkGetConstMacro(InvertIntensity, bool);
  itkBooleanMacro(InvertIntensity);
  itkSetMacro(Sphericity, double);
  itkGetConstMacro(Sphericity, double);
  itkSetMacro(TargetNumberOfSpheres, SizeValueType);
  itkGetConstMacro(TargetNumberOfSpheres, SizeValueType);
  itkSetMacro(PositionWeight, double);
  itkGetConstMacro(PositionWeight, double);
  itkSetMacro(RadiusWeight, double);
  itkGetConstMacro(RadiusWeight, double);
  itkSetMacro(FeatureWeight, double);
  itkGetConstMacro(FeatureWeight, double);
  itkSetMacro(HeightWeight, double);
  itkGetConstMacro(HeightWeight, double);
  itkSetMacro(CandidatesPerSphere, SizeValueType);
  itkGetConstMacro(CandidatesPerSphere, SizeValueType);
  itkSetMacro(ExtraSpheresGrow, bool);
  itkGetConstMacro(ExtraSpheresGrow, bool);
  itkBooleanMacro(ExtraSpheresGrow);
  itkSetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  itkGetEnumMacro(RadiusInterpolation, UnionOfSpheresRadiusInterpolation);
  itkSetMacro(UseFeatureRotations, bool);
  itkGetConstMacro(UseFeatureRotations, bool);
  itkBooleanMacro(UseFeatureRotations);
  itkSetMacro(DisplacementMedianRadius, unsigned int);
  itkGetConstMacro(DisplacementMedianRadius, unsigned int);
  itkSetMacro(ConsistencyFallback, bool);
  itkGetConstMacro(ConsistencyFallback, bool);
  itkBooleanMacro(ConsistencyFallback);
  itkSetMacro(ResampleInput2, bool);
  itkGetConstMacro(ResampleInput2, bool);
  itkBooleanMacro(ResampleInput2);
  itkSetObjectMacro(Interpolator, InterpolatorType);
  itkGetModifiableObjectMacro(Interpolator, InterpolatorType);

  /** The models of the last build (simplified) and their matching. */
  itkGetConstObjectMacro(SpheresA, UnionOfSpheresType);
  itkGetConstObjectMacro(SpheresB, UnionOfSpheresType);
  const SphereMatching &
  GetMatching() const
  {
    return m_SphereInterpolator->GetMatching();
  }
  /** How many times the models were built; a sequence of T on the same inputs builds them once. */
  itkGetConstMacro(NumberOfModelBuilds, SizeValueType);
  /** Seconds of the last build's stages (both images) and of the last rendering. */
  itkGetConstMacro(BuildSeconds, double);
  itkGetConstMacro(SimplifySeconds, double);
  itkGetConstMacro(MatchSeconds, double);
  itkGetConstMacro(RenderSeconds, double);

protected:
  UnionOfSpheresMorphImageFilter();
  ~UnionOfSpheresMorphImageFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  void
  VerifyInputInformation() ITKv5_CONST override;
  void
  GenerateInputRequestedRegion() override;
  void
  GenerateData() override;

private:
  using ModelParameters =
    std::tuple<double, double, bool, double, SizeValueType, double, double, double, double, SizeValueType, bool, bool>;
  ModelParameters
  GetModelParameters() const;
  void
  BuildModels(const ImageType * a, const ImageType * b);
  typename UnionOfSpheresType::Pointer
  BuildModel(const ImageType * image, double lo, double hi);

  double                                    m_T{ 0.5 };
  double                                    m_HeightScale{ 0.0 };
  double                                    m_HeightOffset{ -1.0 };
  bool                                      m_InvertIntensity{ false };
  double                                    m_Sphericity{ 0.65 };
  SizeValueType                             m_TargetNumberOfSpheres{ 0 };
  double                                    m_PositionWeight{ 1.0 };
  double                                    m_RadiusWeight{ 1.0 };
  double                                    m_FeatureWeight{ 0.5 };
  double                                    m_HeightWeight{ 1.0 };
  SizeValueType                             m_CandidatesPerSphere{ 16 };
  bool                                      m_ExtraSpheresGrow{ true };
  UnionOfSpheresRadiusInterpolation         m_RadiusInterpolation{ UnionOfSpheresRadiusInterpolation::Linear };
  bool                                      m_UseFeatureRotations{ false };
  unsigned int                              m_DisplacementMedianRadius{ 2 };
  bool                                      m_ConsistencyFallback{ true };
  bool                                      m_ResampleInput2{ false };
  typename InterpolatorType::Pointer        m_Interpolator{};
  typename UnionOfSpheresType::ConstPointer m_SpheresA{};
  typename UnionOfSpheresType::ConstPointer m_SpheresB{};
  SphereArrays                              m_ArraysA{};
  SphereArrays                              m_ArraysB{};
  typename ImageType::ConstPointer          m_ImageB{};
  typename UnionOfSpheresInterpolator<UnionOfSpheresType>::Pointer m_SphereInterpolator{};
  ModelParameters                                                  m_BuiltWith{};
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
