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
#ifndef itkUnionOfSpheresColorSliceInterpolationImageFilter_h
#define itkUnionOfSpheresColorSliceInterpolationImageFilter_h

#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"

namespace itk
{

/** \class UnionOfSpheresColorSliceInterpolationImageFilter
 * \brief New slices between the slices of a colour volume (RGBPixel or any fixed-length vector
 * pixel): the correspondence comes from the luminance, and every channel is carried along it alike.
 *
 * The volume's luminance (0.299 R + 0.587 G + 0.114 B for three channels, the channels' mean
 * otherwise) goes to an inner UnionOfSpheresSliceInterpolationImageFilter of float volumes, which
 * builds and matches the slices' unions and fits the correspondence fields between neighbouring
 * slices (its default grey CorrespondenceField mode); each channel is then rendered along those
 * fields (RenderAlongCorrespondenceFields()), so the channels stay in register and the colours do
 * not fringe. The output grid is the inner filter's: input slices copied bit for bit, F - 1 new
 * slices per gap.
 *
 * Parameters:
 * - SliceInterpolator (GetModifiableSliceInterpolator()): the inner filter, whose slice axis, slice
 *   factor, unions', matching's and field's options apply. It must stay in grey mode with RenderMode
 *   CorrespondenceField: labels and pixel tracking have no field to share.
 *
 * The input is requested whole; the output's requested region is honoured (only its slices are
 * rendered). Throws itk::ExceptionObject for a label-mode or pixel-tracking inner filter and for
 * whatever the inner filter refuses (fewer than two slices, NaN pixels).
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998.
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresColorSliceInterpolationImageFilter : public ImageToImageFilter<TImage, TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresColorSliceInterpolationImageFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresColorSliceInterpolationImageFilter;
  using Superclass = ImageToImageFilter<TImage, TImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresColorSliceInterpolationImageFilter, ImageToImageFilter);

  /**@{*/
  /** The colour volume, its pixel, the luminance volume and the inner slice filter. */
  using ImageType = TImage;
  using PixelType = typename ImageType::PixelType;
  using LuminanceImageType = Image<float, 3>;
  using SliceInterpolatorType = UnionOfSpheresSliceInterpolationImageFilter<LuminanceImageType>;
  /**@}*/
  static_assert(TImage::ImageDimension == 3, "UnionOfSpheresColorSliceInterpolationImageFilter interpolates volumes");

  /**@{*/
  /** The inner slice filter of the luminance volume: set the slice axis, the slice factor and the
   * unions', matching's and field's options on it. */
  itkGetModifiableObjectMacro(SliceInterpolator, SliceInterpolatorType);
  /**@}*/

  /** The later of this filter's and the inner filter's modification times, so that options set on
   * the inner filter update the output. */
  ModifiedTimeType
  GetMTime() const override;

protected:
  UnionOfSpheresColorSliceInterpolationImageFilter();
  ~UnionOfSpheresColorSliceInterpolationImageFilter() override = default;
  /** Prints every parameter and the inner filter. */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** The output grid of the inner filter. */
  void
  GenerateOutputInformation() override;
  /** Requests the whole input: the luminance's intensity window is the whole volume's. */
  void
  GenerateInputRequestedRegion() override;
  /** The requested region is rendered as it is (nothing to enlarge). */
  void
  EnlargeOutputRequestedRegion(DataObject * output) override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  typename SliceInterpolatorType::Pointer m_SliceInterpolator{};
  /** The luminance volume: its grid set with the output information, its pixels by GenerateData(). */
  typename LuminanceImageType::Pointer m_Luminance{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresColorSliceInterpolationImageFilter.hxx"
#endif

#endif
