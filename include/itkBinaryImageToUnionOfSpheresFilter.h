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
#ifndef itkBinaryImageToUnionOfSpheresFilter_h
#define itkBinaryImageToUnionOfSpheresFilter_h

#include "itkImageToMeshFilter.h"
#include "itkUnionOfSpheres.h"

namespace itk
{

/** \class BinaryImageToUnionOfSpheresFilter
 * \brief Turns the object of a 2D or 3D binary or label image into a union of circles or spheres.
 *
 * The object is the set of pixels equal to ForegroundValue, taken as the union of their pixel
 * squares (voxel boxes) in physical space. Its boundary is sampled on the faces between the object
 * and the rest (the image border counts as outside): at the pixel corners, and, where spacing is
 * anisotropic, at extra nodes that keep samples at most the smallest spacing apart (corners alone
 * leave long voxel faces unsampled, and spheres bulge through them). The samples are triangulated
 * (Delaunay, 2D or 3D, exact predicates) and the circumsphere of every cell whose centre lies
 * inside the object is kept (a centre on a pixel face is inside only if the pixels on both sides
 * are); co-spherical cells give one sphere. These are the maximal empty spheres of the boundary
 * samples, so the union approximates the object and their centres trace its medial axis.
 * Neighbours are spheres of cells that share a face. The filter hands the object's pixels to
 * ComputeBinaryMaskSpheres(), compiled once, which does all of this.
 *
 * As in ImageToUnionOfSpheresFilter, spheres are computed in the image's own frame and placed by
 * its origin and direction (orthonormal directions only).
 *
 * Parameters:
 * - ForegroundValue: the pixel value of the object (a label). Default: the largest value of the
 *   pixel type, as ITK's binary filters.
 *
 * An image without foreground gives an empty union (a valid result, not an error). A 2D image
 * gives a union of circles (output dimension 2), a 3D one a union of spheres.
 *
 * \par References
 * V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres" (binary objects:
 * boundary samples, Delaunay, inside spheres).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputImage, typename TOutputUnionOfSpheres = UnionOfSpheres<double, TInputImage::ImageDimension>>
class ITK_TEMPLATE_EXPORT BinaryImageToUnionOfSpheresFilter
  : public ImageToMeshFilter<TInputImage, TOutputUnionOfSpheres>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(BinaryImageToUnionOfSpheresFilter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = BinaryImageToUnionOfSpheresFilter;
  using Superclass = ImageToMeshFilter<TInputImage, TOutputUnionOfSpheres>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(BinaryImageToUnionOfSpheresFilter, ImageToMeshFilter);

  /**@{*/
  /** The image, pixel and output types. */
  using InputImageType = TInputImage;
  using InputPixelType = typename InputImageType::PixelType;
  using OutputType = TOutputUnionOfSpheres;
  /**@}*/
  /** Dimension of the image and of the spheres, 2 or 3. */
  static constexpr unsigned int ImageDimension = TInputImage::ImageDimension;

  static_assert(ImageDimension == 2 || ImageDimension == 3, "binary images must be 2D or 3D");
  static_assert(TOutputUnionOfSpheres::PointDimension == ImageDimension,
                "a binary image gives a union of spheres of its own dimension");

  /**@{*/
  /** The pixel value of the object (default: the pixel type's largest value). */
  itkSetMacro(ForegroundValue, InputPixelType);
  itkGetConstMacro(ForegroundValue, InputPixelType);
  /**@}*/

  /** Boundary points used by the last update. */
  itkGetConstMacro(NumberOfBoundaryPoints, SizeValueType);

protected:
  BinaryImageToUnionOfSpheresFilter();
  ~BinaryImageToUnionOfSpheresFilter() override = default;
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
  InputPixelType m_ForegroundValue{ NumericTraits<InputPixelType>::max() };
  SizeValueType  m_NumberOfBoundaryPoints{ 0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkBinaryImageToUnionOfSpheresFilter.hxx"
#endif

#endif
