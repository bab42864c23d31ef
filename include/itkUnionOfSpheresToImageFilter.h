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
#ifndef itkUnionOfSpheresToImageFilter_h
#define itkUnionOfSpheresToImageFilter_h

#include "itkImageSource.h"
#include "itkUnionOfSpheres.h"

namespace itk
{

/** \class UnionOfSpheresToImageFilter
 * \brief Rasterises a union of spheres onto an image grid, as a height field or as a binary image.
 *
 * Two modes, chosen by the dimensions:
 * - Height mode (union dimension = image dimension + 1, as from ImageToUnionOfSpheresFilter):
 *   each pixel gets the height of the top of the union above its centre, max over spheres of
 *   zc + sqrt(r^2 - d^2), d the in-plane distance from the pixel centre to the sphere centre;
 *   pixels no sphere covers get OutsideValue. ImageToUnionOfSpheresFilter::HeightToIntensity()
 *   maps heights back to intensities.
 * - Inside mode (same dimensions, as from BinaryImageToUnionOfSpheresFilter): InsideValue where the
 *   pixel centre lies in some sphere, OutsideValue elsewhere.
 *
 * The grid is set with SetOutputParametersFromImage() or the Size, StartIndex, Origin, Spacing and
 * Direction setters (defaults: size 0, unit spacing, identity direction). A pixel whose centre
 * lies on a sphere to within 1e-9 of its radius counts as covered. Cost: the sum of the spheres'
 * footprints in pixels, spread over the threads; the output is the same for any thread count.
 *
 * Parameters: InsideValue (default 1), OutsideValue (default 0).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputUnionOfSpheres, typename TOutputImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresToImageFilter : public ImageSource<TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresToImageFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresToImageFilter;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresToImageFilter, ImageSource);

  /**@{*/
  /** The union's type and the output image's types. */
  using InputType = TInputUnionOfSpheres;
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename OutputImageType::PixelType;
  using OutputRegionType = typename OutputImageType::RegionType;
  using SizeType = typename OutputImageType::SizeType;
  using IndexType = typename OutputImageType::IndexType;
  using PointType = typename OutputImageType::PointType;
  using SpacingType = typename OutputImageType::SpacingType;
  using DirectionType = typename OutputImageType::DirectionType;
  /**@}*/
  /** Dimension of the output image. */
  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;
  /** Whether the union is a height field over the image (one dimension more): height mode. */
  static constexpr bool HeightMode = InputType::PointDimension == ImageDimension + 1;

  static_assert(InputType::PointDimension == ImageDimension || HeightMode,
                "the union must have the image's dimension (inside mode) or one more (height mode)");

  using Superclass::SetInput;
  /** The union to rasterise. */
  void
  SetInput(const InputType * input);
  /** The union to rasterise. */
  const InputType *
  GetInput() const;

  /**@{*/
  /** Size of the output grid, in pixels (default 0). */
  itkSetMacro(Size, SizeType);
  itkGetConstReferenceMacro(Size, SizeType);
  /**@}*/
  /**@{*/
  /** Index of the output grid's first pixel (default 0). */
  itkSetMacro(StartIndex, IndexType);
  itkGetConstReferenceMacro(StartIndex, IndexType);
  /**@}*/
  /**@{*/
  /** Physical position of the first pixel's centre (default 0). */
  itkSetMacro(Origin, PointType);
  itkGetConstReferenceMacro(Origin, PointType);
  /**@}*/
  /**@{*/
  /** Pixel spacing of the output grid (default 1). */
  itkSetMacro(Spacing, SpacingType);
  itkGetConstReferenceMacro(Spacing, SpacingType);
  /**@}*/
  /**@{*/
  /** Direction cosines of the output grid (default identity). */
  itkSetMacro(Direction, DirectionType);
  itkGetConstReferenceMacro(Direction, DirectionType);
  /**@}*/
  /**@{*/
  /** Inside mode: the value of pixels whose centre lies in the union (default 1). */
  itkSetMacro(InsideValue, OutputPixelType);
  itkGetConstMacro(InsideValue, OutputPixelType);
  /**@}*/
  /**@{*/
  /** The value of pixels no sphere covers (default 0). */
  itkSetMacro(OutsideValue, OutputPixelType);
  itkGetConstMacro(OutsideValue, OutputPixelType);
  /**@}*/

  /** Copy size, start index, origin, spacing and direction from an image. */
  void
  SetOutputParametersFromImage(const ImageBase<ImageDimension> * image);

protected:
  UnionOfSpheresToImageFilter();
  ~UnionOfSpheresToImageFilter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Sets up the output's grid. */
  void
  GenerateOutputInformation() override;
  /** Rasterises the spheres whose footprints meet `region`. */
  void
  DynamicThreadedGenerateData(const OutputRegionType & region) override;

private:
  /** The pixels of a row that a sphere covers: i in [First, Last], where the squared distance from
   * the row's pixel i to the centre, minus r^2, is (A i + B) i + C. */
  struct CoveredRun
  {
    IndexValueType First{ 0 };
    IndexValueType Last{ -1 };
    double         A{ 0.0 };
    double         B{ 0.0 };
    double         C{ 0.0 };
  };

  /** The index box, within `region`, of the pixels the sphere of `planarCenter` and radius r may
   * cover; false if there are none. */
  bool
  FootprintInRegion(const OutputImageType * output, const PointType & planarCenter, double r,
                    const OutputRegionType & region, IndexType & low, IndexType & high) const;

  /** The run of the row through `rowIndex` (its index 0 ignored) that the sphere covers, clamped to
   * [low, high]; empty (First > Last) if it covers none. `r2` is the squared radius. */
  CoveredRun
  CoveredRunOfRow(const OutputImageType * output, IndexType rowIndex, const PointType & planarCenter, double r2,
                  IndexValueType low, IndexValueType high) const;

  SizeType        m_Size{};
  IndexType       m_StartIndex{};
  PointType       m_Origin{};
  SpacingType     m_Spacing{ 1.0 };
  DirectionType   m_Direction{ DirectionType::GetIdentity() };
  OutputPixelType m_InsideValue{ NumericTraits<OutputPixelType>::OneValue() };
  OutputPixelType m_OutsideValue{ NumericTraits<OutputPixelType>::ZeroValue() };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresToImageFilter.hxx"
#endif

#endif
