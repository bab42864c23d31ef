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
#ifndef itkUnionOfSpheresShapeInterpolationImageFilter_h
#define itkUnionOfSpheresShapeInterpolationImageFilter_h

#include "itkUnionOfSpheresTwoImageFilter.h"
#include "itkMatrixOffsetTransformBase.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresShapeCorrespondence.h"
#include <memory>
#include <tuple>

namespace itk
{

/** \class UnionOfSpheresShapeInterpolationImageFilter
 * \brief The in-between shape at t of two binary or label images, 2D or 3D.
 *
 * The method follows Ranjan & Fournier's separation of the change from A to B into a rigid part
 * T_r (translation, scale, rotation: brought into registration first and interpolated as a pose)
 * and an intrinsic part T_i (ShapeCorrespondence):
 * - T_r: the central moments of the shapes' pixels align A onto B (AlignByMoments), or a given
 *   AlignmentTransform does, or nothing (the shapes interpolate where they are). Pixels, not the
 *   spheres of a union, give the moments: a union's spheres overlap, so the sums of their volumes
 *   overstate the wide parts of a shape.
 * - T_i: the stretch that maps A's aligned second moments onto B's (the optimal-transport map
 *   between their Gaussians), interpolated as L^t so the volume changes by det(L)^t; with
 *   UseSphereResidual, also a smooth field of what the matched spheres (BinaryImageToUnionOfSpheresFilter,
 *   UnionOfSpheresSimplifyFilter, MatchSpheres()) move beyond the stretch.
 *
 * Each output pixel is tracked to its origin pA in A and its image pB in B. It is inside where
 * (1 - t) s dA(pA) + t dB(pB) < 0, the blend of the whole shape's signed distances (physical
 * units, s the alignment's scale; distances outside a shape count at most the two shapes'
 * greatest depths, so a closing gap such as the mouth of a C does not shut in a hole). Inside, a
 * pixel whose origin in A and image in B have the same label (nearest pixel) keeps it, so thin
 * labels stay as thick as they are; elsewhere the label whose own blended distance is least wins,
 * so labels partition the shape. With LinearVolume the blend is cut not at 0 but at the level that
 * gives the shape the volume (1 - t) V_A + t V_B: a uniform shift of its boundary by a fraction of
 * a pixel (more where the blend's own volume strays), which makes the voxel count go steadily from
 * one shape's to the other's instead of in the steps a lattice gives a sliding shape. t = 0 gives
 * back A and t = 1 gives back B (on input 1's grid); every frame is as connected as the two
 * shapes pulled onto each other. The paper rasterises the union
 * of the interpolated spheres instead; with one-to-one matches between unions of different
 * layouts that union swells between the ends and breaks into pieces, and the matched spheres'
 * moves beyond the stretch proved to be mostly noise (hence UseSphereResidual off by default).
 *
 * The alignment, the correspondence and the distance maps are built once and reused for every T:
 * changing T only renders again; changing an input or a model parameter rebuilds them
 * (NumberOfModelBuilds counts).
 *
 * Inputs: input 1 (A, t = 0) and input 2 (B, t = 1), any grids (physical space throughout;
 * orthonormal directions). The output has input 1's grid.
 *
 * Parameters (defaults, ranges):
 * - T: the time, 0.5; values outside [0, 1] are clamped.
 * - BackgroundValue (0): the pixel value that is no shape.
 * - AllLabels (on): every label other than BackgroundValue is interpolated; off: only Label
 *   (default 1), the rest of the output is BackgroundValue.
 * - AlignByMoments (on): align A's centre of mass, volume and principal axes onto B's; where two
 *   principal moments are within 5% (a disc, a ball, a cylinder) the turn about them is left out,
 *   since the moments cannot tell it. A set AlignmentTransform (a similarity mapping points of A
 *   onto B, any MatrixOffsetTransformBase) takes precedence.
 * - RefineAlignment (on): after the moments, turn and shift A onto B by iterative closest points
 *   between the boundary pixels of each label (RefineAlignmentByClosestPoints(); 50 iterations,
 *   the farthest 10% of pairs left out; the moments' scale stays): a nearly round shape with inner
 *   structure, such as a head's tissues, is turned by what the moments cannot see.
 * - UseSphereResidual (off): add the matched spheres' residual moves to the stretch.
 * - TargetNumberOfSpheres (1000, 0 = no simplification), MatchingOptions (MatchSpheres()'s
 *   defaults) and CorrespondenceSigma (0 = automatic: the sum of the models' volume-weighted mean
 *   radii; > 0 in physical units; larger is stiffer): the models, matching and spread of the
 *   sphere residual; used only with UseSphereResidual.
 *
 * - LinearVolume (on): cut the blend at the level that gives the whole shape the volume
 *   (1 - t) V_A + t V_B, to within the pixels that tie at that level; off: cut at 0. Not in the
 *   papers. It makes the whole output the region it generates.
 *
 * A label found in only one input fades: it erodes away by t = 0.5 (or grows from t = 0.5 on).
 *
 * Throws itk::ExceptionObject for a missing input, NaN pixels, an input without shape (no pixel of
 * Label, or only background), a non-similarity AlignmentTransform, and anything the stages reject.
 * The output is the same for any number of threads. Progress is reported.
 *
 * \par References
 * V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres" (alignment by moments,
 * separation of T_r and T_i, matching of unions). S. K. Tam and A. Fournier, "Image interpolation
 * using unions of spheres", The Visual Computer, 1998 (tracking pixels between the ends).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TLabelImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresShapeInterpolationImageFilter : public UnionOfSpheresTwoImageFilter<TLabelImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresShapeInterpolationImageFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresShapeInterpolationImageFilter;
  using Superclass = UnionOfSpheresTwoImageFilter<TLabelImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresShapeInterpolationImageFilter, UnionOfSpheresTwoImageFilter);

  /**@{*/
  /** The image, pixel, union and alignment transform types. */
  using ImageType = TLabelImage;
  using PixelType = typename ImageType::PixelType;
  static constexpr unsigned int ImageDimension = ImageType::ImageDimension;
  using UnionOfSpheresType = UnionOfSpheres<double, ImageDimension>;
  using AlignmentTransformType = MatrixOffsetTransformBase<double, ImageDimension, ImageDimension>;
  /**@}*/

  static_assert(ImageDimension == 2 || ImageDimension == 3, "shapes are 2D or 3D");

  /**@{*/
  /** The time of the output: 0 gives shape A, 1 shape B (default 0.5; values outside [0, 1] are
   * clamped). */
  itkSetClampMacro(T, double, 0.0, 1.0);
  itkGetConstMacro(T, double);
  /**@}*/
  /**@{*/
  /** The pixel value that is no shape (default 0). */
  itkSetMacro(BackgroundValue, PixelType);
  itkGetConstMacro(BackgroundValue, PixelType);
  /**@}*/
  /**@{*/
  /** Interpolate every label other than BackgroundValue (default on); off, only Label. */
  itkSetMacro(AllLabels, bool);
  itkGetConstMacro(AllLabels, bool);
  itkBooleanMacro(AllLabels);
  /**@}*/
  /**@{*/
  /** The one label interpolated when AllLabels is off (default 1). */
  itkSetMacro(Label, PixelType);
  itkGetConstMacro(Label, PixelType);
  /**@}*/
  /**@{*/
  /** Align A's centre of mass, volume and principal axes onto B's before interpolating (default
   * on). */
  itkSetMacro(AlignByMoments, bool);
  itkGetConstMacro(AlignByMoments, bool);
  itkBooleanMacro(AlignByMoments);
  /**@}*/
  /**@{*/
  /** Refine the moments' turn and shift by closest points between the labels' boundaries (default
   * on). */
  itkSetMacro(RefineAlignment, bool);
  itkGetConstMacro(RefineAlignment, bool);
  itkBooleanMacro(RefineAlignment);
  /**@}*/
  /**@{*/
  /** A similarity mapping points of A onto B, used instead of the moments when set (default none). */
  itkSetConstObjectMacro(AlignmentTransform, AlignmentTransformType);
  itkGetConstObjectMacro(AlignmentTransform, AlignmentTransformType);
  /**@}*/
  /**@{*/
  /** Spheres per model for the matching of the sphere residual, 0: no simplification (default
   * 1000). */
  itkSetMacro(TargetNumberOfSpheres, SizeValueType);
  itkGetConstMacro(TargetNumberOfSpheres, SizeValueType);
  /**@}*/
  /**@{*/
  /** The matching's options for the sphere residual (MatchSpheres()'s defaults). */
  itkSetMacro(MatchingOptions, MatchingOptions);
  itkGetConstReferenceMacro(MatchingOptions, MatchingOptions);
  /**@}*/
  /**@{*/
  /** Add the matched spheres' moves beyond the stretch to the correspondence (default off). */
  itkSetMacro(UseSphereResidual, bool);
  itkGetConstMacro(UseSphereResidual, bool);
  itkBooleanMacro(UseSphereResidual);
  /**@}*/
  /**@{*/
  /** How far a matched pair's move spreads, physical units, > 0; larger is stiffer (default 0: the
   * sum of the models' volume-weighted mean radii). */
  itkSetMacro(CorrespondenceSigma, double);
  itkGetConstMacro(CorrespondenceSigma, double);
  /**@}*/
  /**@{*/
  /** Make the whole shape's volume go linearly from A's to B's (default on): the blend is cut at the
   * level that gives that volume instead of at 0. */
  itkSetMacro(LinearVolume, bool);
  itkGetConstMacro(LinearVolume, bool);
  itkBooleanMacro(LinearVolume);
  /**@}*/

  /**@{*/
  /** The models of the last build (simplified), their matching (with the alignment used) and the
   * sigma the correspondence used. */
  itkGetConstObjectMacro(SpheresA, UnionOfSpheresType);
  itkGetConstObjectMacro(SpheresB, UnionOfSpheresType);
  const SphereMatching &
  GetMatching() const
  {
    return m_Matching;
  }
  double
  GetEffectiveCorrespondenceSigma() const
  {
    return m_Correspondence ? m_Correspondence->GetSigma() : 0.0;
  }
  /**@}*/
  /** How many times the models were built; a sequence of T on the same inputs builds them once. */
  itkGetConstMacro(NumberOfModelBuilds, SizeValueType);
  /**@{*/
  /** Seconds of the last build (unions, simplification, matching, distance maps) and rendering. */
  itkGetConstMacro(BuildSeconds, double);
  itkGetConstMacro(RenderSeconds, double);
  /**@}*/

protected:
  UnionOfSpheresShapeInterpolationImageFilter() = default;
  ~UnionOfSpheresShapeInterpolationImageFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** The inputs may lie on different grids. */
  void
  VerifyInputInformation() ITKv5_CONST override
  {}
  /** Generates the whole output: the volume of the shape is a property of all of it. */
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  using PointType = typename ImageType::PointType;
  using DistanceImageType = Image<float, ImageDimension>;
  using MaskType = Image<unsigned char, ImageDimension>;
  /** What the models were built with: a change of any of it builds them again. */
  struct BuildKey
  {
    PixelType                      BackgroundValue;
    bool                           AllLabels;
    PixelType                      Label;
    bool                           AlignByMoments;
    bool                           RefineAlignment;
    const AlignmentTransformType * AlignmentTransform;
    ModifiedTimeType               AlignmentTransformTime;
    bool                           UseSphereResidual;
    SizeValueType                  TargetNumberOfSpheres;
    MatchingOptions                Matching;
    double                         CorrespondenceSigma;

    /** Every member, in order: what comparison goes through. */
    auto
    Tied() const
    {
      return std::tie(BackgroundValue,
                      AllLabels,
                      Label,
                      AlignByMoments,
                      RefineAlignment,
                      AlignmentTransform,
                      AlignmentTransformTime,
                      UseSphereResidual,
                      TargetNumberOfSpheres,
                      Matching,
                      CorrespondenceSigma);
    }
    bool
    operator!=(const BuildKey & other) const
    {
      return Tied() != other.Tied();
    }
  };
  /** The signed distance maps of one input, one per label (same order as m_Labels). */
  using DistanceMaps = std::vector<typename DistanceImageType::Pointer>;

  BuildKey
  CurrentBuildKey() const;
  /** 1 on an input's shape (Label, or every label), 0 elsewhere, and the shape's physical volume
   * (area in 2D); throws for NaN pixels or no shape. */
  typename MaskType::Pointer
  ShapeMask(const ImageType * image, double & volume) const;
  /** The physical centres of the pixels of a shape mask (radii 1), for its moments. */
  static SphereArrays
  ShapePixels(const MaskType * mask);
  /** The physical volume (area in 2D) of one pixel of an image. */
  static double
  PixelVolume(const ImageBase<ImageDimension> * image);
  void
  BuildModels();
  /** The simplified union of one input's shape. */
  typename UnionOfSpheresType::Pointer
  BuildModel(const MaskType * mask) const;
  /** The alignment of A onto B: given, by the moments of the shapes' pixels, or the identity. */
  SphereAlignment
  ComputeAlignment(const ImageType * imageA, const ImageType * imageB, const SphereArrays & pixelsA,
                   const SphereArrays & pixelsB) const;
  /** Physical centres and labels of the shape's pixels that touch another value (at most about
   * 20000, evenly taken), for RefineAlignment. */
  void
  LabelBoundaries(const ImageType * image, std::vector<double> & points, std::vector<SizeValueType> & labels) const;
  /** One signed distance map per label (null where the label is missing), then that of `shape` (the
   * whole shape's mask). */
  DistanceMaps
  ComputeDistanceMaps(const ImageType * image, const MaskType * shape) const;
  /** Negative inside, zero on the pixel boundary, physical units. */
  static typename DistanceImageType::Pointer
  SignedDistance(const MaskType * mask);
  static double
  GreatestDepth(const DistanceImageType * map);
  /** The label of the output at a point tracked to A and B: theirs where both have the same
   * label, else the label of least blended distance (`blendOfLabel(k)` for label k). */
  template <typename TBlendOfLabel>
  PixelType
  LabelOfTrackedPoint(const PointType & inA, const PointType & inB, const TBlendOfLabel & blendOfLabel) const;

  double                                        m_T{ 0.5 };
  PixelType                                     m_BackgroundValue{};
  bool                                          m_AllLabels{ true };
  PixelType                                     m_Label{ 1 };
  bool                                          m_AlignByMoments{ true };
  bool                                          m_RefineAlignment{ true };
  typename AlignmentTransformType::ConstPointer m_AlignmentTransform{};
  SizeValueType                                 m_TargetNumberOfSpheres{ 1000 };
  MatchingOptions                               m_MatchingOptions{};
  bool                                          m_UseSphereResidual{ false };
  double                                        m_CorrespondenceSigma{ 0.0 };
  bool                                          m_LinearVolume{ true };

  typename UnionOfSpheresType::ConstPointer m_SpheresA{};
  typename UnionOfSpheresType::ConstPointer m_SpheresB{};
  SphereMatching                            m_Matching{};
  std::unique_ptr<ShapeCorrespondence>      m_Correspondence{};
  std::vector<PixelType>                    m_Labels{};
  DistanceMaps                              m_DistancesA{};
  DistanceMaps                              m_DistancesB{};
  std::vector<double>                       m_FadeDistances{};
  double                                    m_OutsideCap{ 0.0 };
  double                                    m_VolumeA{ 0.0 };
  double                                    m_VolumeB{ 0.0 };
  BuildKey                                  m_BuiltWith{};
  TimeStamp                                 m_BuildTime{};
  SizeValueType                             m_NumberOfModelBuilds{ 0 };
  double                                    m_BuildSeconds{ 0.0 };
  double                                    m_RenderSeconds{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresShapeInterpolationImageFilter.hxx"
#endif

#endif
