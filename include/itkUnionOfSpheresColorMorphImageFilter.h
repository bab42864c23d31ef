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
#ifndef itkUnionOfSpheresColorMorphImageFilter_h
#define itkUnionOfSpheresColorMorphImageFilter_h

#include "itkUnionOfSpheresMorphImageFilter.h"

namespace itk
{

/** \class UnionOfSpheresColorMorphImageFilter
 * \brief Morphs one 2D colour image (RGBPixel; tested with 8-bit RGB) into another: the motion
 * comes from their luminance, and every channel is carried along it alike.
 *
 * The luminance of each input (0.299 R + 0.587 G + 0.114 B for three channels, the channels' mean
 * otherwise) goes to an inner UnionOfSpheresMorphImageFilter of float images, which builds,
 * matches and turns the unions into the motion from A to B (its default CorrespondenceField
 * rendering); each channel of A and B is then rendered along that motion (RenderAlongMotion()), so
 * the channels stay in register and the colours do not fringe. The motion is made once per input or
 * parameter change; a new T only renders again. t = 0 and t = 1 give back the inputs.
 *
 * Parameters:
 * - T (0.5, clamped to [0, 1]): the time of the output.
 * - Morph (GetModifiableMorph()): the inner filter, whose unions, matching and field options apply
 *   (its RenderMode must stay CorrespondenceField: pixel tracking has no motion to share).
 *
 * Inputs 1 (A, t = 0) and 2 (B, t = 1) on the same grid; the output has A's grid, components
 * rounded and clamped to the pixel's component type. Throws itk::ExceptionObject for mismatched
 * grids, a pixel-tracking inner filter, and whatever the inner filter refuses (NaN pixels).
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998.
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresColorMorphImageFilter : public UnionOfSpheresTwoImageFilter<TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresColorMorphImageFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresColorMorphImageFilter;
  using Superclass = UnionOfSpheresTwoImageFilter<TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresColorMorphImageFilter, UnionOfSpheresTwoImageFilter);

  /**@{*/
  /** The colour image, its pixel, the luminance image and the inner morph filter. */
  using ImageType = TImage;
  using PixelType = typename ImageType::PixelType;
  using LuminanceImageType = Image<float, 2>;
  using MorphType = UnionOfSpheresMorphImageFilter<LuminanceImageType>;
  /**@}*/
  static_assert(TImage::ImageDimension == 2, "UnionOfSpheresColorMorphImageFilter morphs 2D images");

  /**@{*/
  /** The time of the output: 0 gives image A, 1 image B (default 0.5; clamped to [0, 1]). */
  itkSetClampMacro(T, double, 0.0, 1.0);
  itkGetConstMacro(T, double);
  /**@}*/
  /**@{*/
  /** The inner morph filter of the luminance images: set the unions', matching's and field's
   * options on it. */
  itkGetModifiableObjectMacro(Morph, MorphType);
  /**@}*/
  /** Seconds of the last rendering of the channels. */
  itkGetConstMacro(RenderSeconds, double);

  /** The later of this filter's and the inner filter's modification times, so that options set on
   * the inner filter update the output. */
  ModifiedTimeType
  GetMTime() const override;

protected:
  UnionOfSpheresColorMorphImageFilter();
  ~UnionOfSpheresColorMorphImageFilter() override = default;
  /** Prints every parameter and the inner filter. */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  double                               m_T{ 0.5 };
  typename MorphType::Pointer          m_Morph{};
  typename LuminanceImageType::Pointer m_LuminanceA{};
  typename LuminanceImageType::Pointer m_LuminanceB{};
  /** The inputs the luminance images were made of (compared, never dereferenced). */
  const ImageType * m_SourceA{};
  const ImageType * m_SourceB{};
  TimeStamp         m_LuminanceTime{};
  double            m_RenderSeconds{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresColorMorphImageFilter.hxx"
#endif

#endif
