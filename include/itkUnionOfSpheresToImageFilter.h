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

  using Self = UnionOfSpheresToImageFilter;
  using Superclass = ImageSource<TOutputImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(UnionOfSpheresToImageFilter, ImageSource);

  using InputType = TInputUnionOfSpheres;
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename OutputImageType::PixelType;
  using OutputRegionType = typename OutputImageType::RegionType;
  using SizeType = typename OutputImageType::SizeType;
  using IndexType = typename OutputImageType::IndexType;
  using PointType = typename OutputImageType::PointType;
  using SpacingType = typename OutputImageType::SpacingType;
  using DirectionType = typename OutputImageType::DirectionType;
  static constexpr unsigned int ImageDimension = TOutputImage::ImageDimension;
  static constexpr bool         HeightMode = InputType::PointDimension == ImageDimension + 1;

  static_assert(InputType::PointDimension == ImageDimension || HeightMode,
                "the union must have the image's dimension (inside mode) or one more (height mode)");

  using Superclass::SetInput;
  void
  SetInput(const InputType * input);
  const InputType *
  GetInput() const;

  itkSetMacro(Size, SizeType);
  itkGetConstReferenceMacro(Size, SizeType);
  itkSetMacro(StartIndex, IndexType);
  itkGetConstReferenceMacro(StartIndex, IndexType);
  itkSetMacro(Origin, PointType);
  itkGetConstReferenceMacro(Origin, PointType);
  itkSetMacro(Spacing, SpacingType);
  itkGetConstReferenceMacro(Spacing, SpacingType);
  itkSetMacro(Direction, DirectionType);
  itkGetConstReferenceMacro(Direction, DirectionType);
  itkSetMacro(InsideValue, OutputPixelType);
  itkGetConstMacro(InsideValue, OutputPixelType);
  itkSetMacro(OutsideValue, OutputPixelType);
  itkGetConstMacro(OutsideValue, OutputPixelType);

  /** Copy size, start index, origin, spacing and direction from an image. */
  void
  SetOutputParametersFromImage(const ImageBase<ImageDimension> * image);

protected:
  UnionOfSpheresToImageFilter();
  ~UnionOfSpheresToImageFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  void
  GenerateOutputInformation() override;
  void
  DynamicThreadedGenerateData(const OutputRegionType & region) override;

private:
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
