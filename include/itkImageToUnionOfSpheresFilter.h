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
#ifndef itkImageToUnionOfSpheresFilter_h
#define itkImageToUnionOfSpheresFilter_h

#include "itkImage.h"
#include "itkImageToMeshFilter.h"
#include "itkUnionOfSpheres.h"
#include "itkUnionOfSpheresHeightField.h"
#include "itkUnionOfSpheresImageFrame.h"

namespace itk
{

/** \class ImageToUnionOfSpheresFilter
 * \brief Turns a 2D grey image into a 3D union of spheres through its height field.
 *
 * Each pixel becomes a point of the top surface (x, y, z) with
 * z = HeightOffset + HeightScale * m(I), where m maps the intensity window [lo, hi] linearly to
 * [0, 1] (or to [1, 0] with InvertIntensity, which turns dark features into peaks). x and y are the
 * pixel's physical position (origin, spacing and direction of the image), z is along the image
 * normal. The volume under the surface, down to the image plane z = 0, is sampled on its boundary:
 * top points, bottom points under every pixel, points down the side walls of the image border,
 * and points down every steep wall between neighbouring pixels whose heights differ by more than
 * WallSampleSpacing (without these, spheres overhang the lower side of an edge). The boundary
 * points are tetrahedralised (Delaunay, exact predicates); the circumsphere of every tetrahedron
 * whose centre lies inside the volume (within the domain of the pixel centres, 0 <= z <= the
 * bilinear height there) is kept; co-spherical tetrahedra give one sphere. Neighbours are spheres
 * of tetrahedra that share a face.
 *
 * No kept sphere can be larger than the distance from its centre to the nearest top or bottom
 * point, which the tallest height and the bottom stride bound; that bound lets the points be cut
 * into slabs triangulated on the filter's threads (see DelaunayTiling). The spheres are exactly
 * those of the whole triangulation and are the same, in the same order, for any number of work
 * units.
 *
 * The triangulation is computed in the image's own frame (index times spacing) and the result is
 * then placed by the image's origin and direction, a rigid motion that maps spheres to spheres:
 * the same pixels give the same spheres wherever the image lies, and coordinates stay small.
 *
 * Parameters:
 * - HeightScale: height, in physical units, of the whole intensity window. Default 0, which means
 *   derived from the image: AutomaticHeightScaleInSpacings (16) times the mean pixel spacing. Any
 *   positive value is accepted; the union reproduces the height field to within a fraction of a
 *   spacing, so in intensity units the error falls as the scale grows, while the number of wall
 *   points and spheres grows with it.
 * - HeightOffset: height of the window's lower end above the image plane, physical units. Default
 *   -1, which means one mean pixel spacing. At 0 the top and bottom points of dark pixels coincide
 *   and leave them uncovered; much larger values make every sphere grow. Range >= 0.
 * - IntensityWindowMinimum / IntensityWindowMaximum: the window [lo, hi]; intensities outside it
 *   are clamped. Default: the minimum and maximum of the image (inside the mask), see
 *   AutomaticIntensityWindow. A window of zero width (a constant image) maps every pixel to 0,
 *   which gives a valid flat slab of height HeightOffset.
 * - InvertIntensity: map hi to 0 and lo to 1. Default false.
 * - BottomSampleStride: bottom points are placed under every k-th pixel along each axis (and
 *   under every pixel of the border of the image or mask). Default 2, which quarters the bottom
 *   points (a third fewer points in all) with no loss of coverage or height fidelity on the
 *   module's real test images; 1 samples under every pixel. Range >= 1.
 * - WallSampling: sample steep walls and the image border. Default true.
 * - WallSampleSpacing: spacing of those samples, physical units. Default 0, meaning the smallest
 *   pixel spacing. Range > 0.
 * - MaximumNumberOfBoundaryPoints: the most boundary points the filter will triangulate (default
 *   5,000,000, about 2 GB in the triangulation; 0: no limit). A height scale thousands of pixels
 *   high would need far more wall samples; the filter then throws before it allocates them.
 * - MaskImage (input 1, optional): pixels whose mask value is 0 are left out of the union.
 *
 * The input must be at least 2x2 pixels, finite (NaN or infinite pixels throw) and have an
 * orthonormal direction matrix. Progress is reported. The output holds the spheres, their
 * neighbour lists, and no provenance.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 14, 1998 (steps 1 to 3: height field, Delaunay tetrahedralisation, inside spheres).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputImage, typename TOutputUnionOfSpheres = UnionOfSpheres<double, 3>>
class ITK_TEMPLATE_EXPORT ImageToUnionOfSpheresFilter : public ImageToMeshFilter<TInputImage, TOutputUnionOfSpheres>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ImageToUnionOfSpheresFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = ImageToUnionOfSpheresFilter;
  using Superclass = ImageToMeshFilter<TInputImage, TOutputUnionOfSpheres>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(ImageToUnionOfSpheresFilter, ImageToMeshFilter);

  /**@{*/
  /** The image, pixel, output and mask types. */
  using InputImageType = TInputImage;
  using InputPixelType = typename InputImageType::PixelType;
  using OutputType = TOutputUnionOfSpheres;
  using MaskImageType = Image<unsigned char, TInputImage::ImageDimension>;
  /**@}*/

  static_assert(TInputImage::ImageDimension == 2, "ImageToUnionOfSpheresFilter takes 2D images");
  static_assert(TOutputUnionOfSpheres::PointDimension == 3, "a 2D height field gives a 3D union of spheres");

  /** Multiple of the mean pixel spacing used as HeightScale when it is 0. */
  static constexpr double AutomaticHeightScaleInSpacings = 16.0;

  /**@{*/
  /** Height of the whole intensity window, physical units, > 0 (default 0:
   * AutomaticHeightScaleInSpacings times the mean pixel spacing). */
  itkSetMacro(HeightScale, double);
  itkGetConstMacro(HeightScale, double);
  /**@}*/
  /**@{*/
  /** Height of the window's lower end above the image plane, physical units, >= 0 (default -1: one
   * mean pixel spacing). */
  itkSetMacro(HeightOffset, double);
  itkGetConstMacro(HeightOffset, double);
  /**@}*/
  /**@{*/
  /** Map the window's top to height 0 and its bottom to the full height, so dark features become
   * peaks (default off). */
  itkSetMacro(InvertIntensity, bool);
  itkGetConstMacro(InvertIntensity, bool);
  itkBooleanMacro(InvertIntensity);
  /**@}*/
  /**@{*/
  /** Bottom points under every k-th pixel along each axis, >= 1 (default 2). */
  itkSetMacro(BottomSampleStride, unsigned int);
  itkGetConstMacro(BottomSampleStride, unsigned int);
  /**@}*/
  /**@{*/
  /** Sample the steep walls between neighbouring pixels and the image border (default on). */
  itkSetMacro(WallSampling, bool);
  itkGetConstMacro(WallSampling, bool);
  itkBooleanMacro(WallSampling);
  /**@}*/
  /**@{*/
  /** Spacing of the wall samples, physical units, > 0 (default 0: the smallest pixel spacing). */
  itkSetMacro(WallSampleSpacing, double);
  itkGetConstMacro(WallSampleSpacing, double);
  /**@}*/
  /**@{*/
  /** The most boundary points to triangulate (default 5,000,000; 0: no limit). */
  itkSetMacro(MaximumNumberOfBoundaryPoints, SizeValueType);
  itkGetConstMacro(MaximumNumberOfBoundaryPoints, SizeValueType);
  /**@}*/

  /**@{*/
  /** Set the intensity window [lo, hi] and turn AutomaticIntensityWindow off. */
  void
  SetIntensityWindow(double lo, double hi);
  itkGetConstMacro(IntensityWindowMinimum, double);
  itkGetConstMacro(IntensityWindowMaximum, double);
  /**@}*/
  /**@{*/
  /** When on (the default), the window is the image's range, computed at each update. */
  itkSetMacro(AutomaticIntensityWindow, bool);
  itkGetConstMacro(AutomaticIntensityWindow, bool);
  itkBooleanMacro(AutomaticIntensityWindow);
  /**@}*/

  /**@{*/
  /** Optional mask on the input's grid: zero pixels are left out. */
  void
  SetMaskImage(const MaskImageType * mask);
  const MaskImageType *
  GetMaskImage() const;
  /**@}*/

  /**@{*/
  /** Values used by the last update (after automatic choices). */
  itkGetConstMacro(EffectiveHeightScale, double);
  itkGetConstMacro(EffectiveHeightOffset, double);
  itkGetConstMacro(NumberOfBoundaryPoints, SizeValueType);
  /**@}*/
  /**@{*/
  /** Seconds of the last update's stages: sampling the boundary, triangulating, extracting spheres. */
  itkGetConstMacro(SamplingSeconds, double);
  itkGetConstMacro(TriangulationSeconds, double);
  itkGetConstMacro(SphereSeconds, double);
  /**@}*/

  /**@{*/
  /** Height of intensity `value` in the last update's mapping, and back. */
  double
  IntensityToHeight(double value) const;
  double
  HeightToIntensity(double height) const;
  /**@}*/

protected:
  ImageToUnionOfSpheresFilter();
  ~ImageToUnionOfSpheresFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** The default would copy the input image's information onto the point set, which refuses it. */
  void
  GenerateOutputInformation() override
  {}
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  /** The input's pixels as heights, and the mask, in the frame's order; sets the intensity window
   * (when automatic) and the effective height scale and offset. Throws for a non-finite pixel, a
   * mask that leaves no pixel and a bad HeightScale. */
  HeightFieldArrays
  MakeHeightField(const UnionOfSpheresImageFrame<2> & frame);

  double        m_HeightScale{ 0.0 };
  double        m_HeightOffset{ -1.0 };
  double        m_IntensityWindowMinimum{ 0.0 };
  double        m_IntensityWindowMaximum{ 0.0 };
  bool          m_AutomaticIntensityWindow{ true };
  bool          m_InvertIntensity{ false };
  unsigned int  m_BottomSampleStride{ 2 };
  bool          m_WallSampling{ true };
  double        m_WallSampleSpacing{ 0.0 };
  SizeValueType m_MaximumNumberOfBoundaryPoints{ 5000000 };
  double        m_EffectiveHeightScale{ 0.0 };
  double        m_EffectiveHeightOffset{ 0.0 };
  SizeValueType m_NumberOfBoundaryPoints{ 0 };
  double        m_SamplingSeconds{ 0.0 };
  double        m_TriangulationSeconds{ 0.0 };
  double        m_SphereSeconds{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkImageToUnionOfSpheresFilter.hxx"
#endif

#endif
