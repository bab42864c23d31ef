/*=========================================================================
 *
 *  Copyright NumFOCUS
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
#ifndef itkUnionOfSpheresBinaryImageRegistrationMethod_h
#define itkUnionOfSpheresBinaryImageRegistrationMethod_h

#include "itkImage.h"
#include "itkUnionOfSpheresImageRegistrationBase.h"
#include <vector>

namespace itk
{

/** \class UnionOfSpheresBinaryImageRegistrationMethod
 * \brief Registers the objects of two binary or label images, 2D or 3D, through their unions of
 * spheres, with no starting guess, then fits the objects' surfaces: images in, transform out.
 *
 * Both objects (the pixels of ForegroundValue) are binned by ShrinkFactor (a binned pixel is
 * inside if any of its pixels is: thin walls survive), made unions of spheres
 * (BinaryImageToUnionOfSpheresFilter) side by side on the method's threader, and simplified to
 * TargetNumberOfSpheres; SphereRegistration registers them from every start of their moments (in
 * 3D the principal axes' sign flips), which finds a turn of any size. The map is then refined by
 * iterative closest points (RefineAlignmentByClosestPoints()) between the boundary pixels of the
 * two full-resolution objects, the whole surface of each: a smooth outline (a head) whose spheres
 * pin its pose only to a degree or two is fitted to a fraction of one. Boundary pixels near an
 * image's edge, and those whose mapped position falls outside or near the edge of the other
 * image's grid, are left out (three rounds, the overlap found anew from each): where an object is
 * cut by the field of view, the cut is not a surface the other image shares.
 *
 * Parameters (defaults, ranges):
 * - ForegroundValue (1): the object's pixel value.
 * - ShrinkFactor (0: automatic, the smallest that bins each object's bounding box to at most
 *   MaximumBinnedPixels, 300000 pixels; else >= 1): the binning before the unions. The unions
 *   only need to find the pose within the surface fit's reach, and a volume binned by 2 has its
 *   union built about four times quicker (a quarter of the boundary).
 * - TargetNumberOfSpheres (4000; 0: no simplification): spheres per simplified union.
 * - NumberOfSurfaceSamples (20000; 0: no surface fit): boundary pixels per object for the surface
 *   fit, evenly thinned in raster order.
 * - SurfaceTrimFraction (0.1, [0, 0.9]): share of the farthest closest-point pairs left out of
 *   each surface fit.
 * - SphereRegistration (GetModifiableSphereRegistration()): the sphere registration, whose options
 *   (trimming, weights, iterations) are set on it; its own surface refinement is off by default,
 *   as the surface fit here does it on the pixels.
 *
 * Results, after Update(): GetTransform() (fixed to moving, ITK's convention, as
 * ResampleImageFilter takes it), GetSpheresTransform() (the sphere registration's map, before the
 * surface fit), the unions' sizes and the seconds of each stage. Progress is reported per stage.
 * Deterministic, for any number of threads. Throws itk::ExceptionObject for missing inputs, an
 * image without a pixel of ForegroundValue, an image too small for the binning, and whatever
 * the stages refuse.
 *
 * \par References
 * V. Ranjan and A. Fournier, "Shape interpolations with unions of spheres" (alignment by moments,
 * matching). P. J. Besl and N. D. McKay, "A method for registration of 3-D shapes", IEEE TPAMI
 * 14(2), 1992 (iterative closest points).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage, typename TTransform>
class ITK_TEMPLATE_EXPORT UnionOfSpheresBinaryImageRegistrationMethod
  : public UnionOfSpheresImageRegistrationBase<TImage, TTransform, UnionOfSpheres<double, TImage::ImageDimension>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresBinaryImageRegistrationMethod);

  /**@{*/
  /** Standard class type aliases. */
  using Self = UnionOfSpheresBinaryImageRegistrationMethod;
  using Superclass =
    UnionOfSpheresImageRegistrationBase<TImage, TTransform, UnionOfSpheres<double, TImage::ImageDimension>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresBinaryImageRegistrationMethod, UnionOfSpheresImageRegistrationBase);

  /** The images' pixel type. */
  using PixelType = typename TImage::PixelType;
  /** Dimension of the images, the unions and the transform. */
  static constexpr unsigned int ImageDimension = TImage::ImageDimension;

  /**@{*/
  /** The images', the unions', the transform's and the sphere registration's types. */
  using typename Superclass::ImageType;
  using typename Superclass::UnionOfSpheresType;
  using typename Superclass::TransformType;
  using typename Superclass::DecoratedTransformType;
  using typename Superclass::SphereRegistrationType;
  /**@}*/


  /**@{*/
  /** The object's pixel value (default 1). */
  itkSetMacro(ForegroundValue, PixelType);
  itkGetConstMacro(ForegroundValue, PixelType);
  /**@}*/
  /** The most pixels a binned object's bounding box has under the automatic ShrinkFactor. */
  static constexpr SizeValueType MaximumBinnedPixels = 300000;
  /**@{*/
  /** The binning before the unions, >= 1, or 0 (default) for automatic. */
  itkSetMacro(ShrinkFactor, unsigned int);
  itkGetConstMacro(ShrinkFactor, unsigned int);
  /**@}*/
  /** The binning of the last update (ShrinkFactor, or the automatic one). */
  itkGetConstMacro(EffectiveShrinkFactor, unsigned int);
  /**@{*/
  /** Spheres per simplified union (default 4000; 0: the unions as built). */
  itkSetMacro(TargetNumberOfSpheres, SizeValueType);
  itkGetConstMacro(TargetNumberOfSpheres, SizeValueType);
  /**@}*/
  /**@{*/
  /** Boundary pixels per object for the surface fit (default 20000; 0: no surface fit). */
  itkSetMacro(NumberOfSurfaceSamples, SizeValueType);
  itkGetConstMacro(NumberOfSurfaceSamples, SizeValueType);
  /**@}*/
  /**@{*/
  /** Share of the farthest closest-point pairs each surface fit leaves out, [0, 0.9] (default 0.1). */
  itkSetMacro(SurfaceTrimFraction, double);
  itkGetConstMacro(SurfaceTrimFraction, double);
  /**@}*/

  /** The sphere registration's transform, before the surface fit. */
  itkGetConstObjectMacro(SpheresTransform, TransformType);
  /**@{*/
  /** Spheres of the simplified fixed and moving unions of the last update. */
  itkGetConstMacro(NumberOfFixedSpheres, SizeValueType);
  itkGetConstMacro(NumberOfMovingSpheres, SizeValueType);
  /**@}*/
  /**@{*/
  /** Seconds of the last update's stages: binning and building both unions (side by side), the
   * sphere registration, and the surface fit. */
  itkGetConstMacro(ModelSeconds, double);
  itkGetConstMacro(RegistrationSeconds, double);
  itkGetConstMacro(SurfaceFitSeconds, double);
  /**@}*/

protected:
  UnionOfSpheresBinaryImageRegistrationMethod();
  ~UnionOfSpheresBinaryImageRegistrationMethod() override = default;
  /** Prints every parameter (and the results of the last update). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  using MaskType = Image<unsigned char, ImageDimension>;
  /** Any map of the images' space, as the transforms' inverses are. */
  using MapType = Transform<double, ImageDimension, ImageDimension>;

  /** The object of `image` binned by ShrinkFactor, 1 inside, 0 outside. */
  typename MaskType::Pointer
  BinnedObject(const ImageType * image) const;
  /** The simplified union of the object of `image`. */
  typename UnionOfSpheresType::Pointer
  BuildModel(const ImageType * image) const;
  /** Physical positions of the object's boundary pixels (inside, with a face neighbour outside),
   * not within the edge margin of the grid, thinned to NumberOfSurfaceSamples. */
  std::vector<double>
  BoundarySamples(const ImageType * image) const;
  /** The least binning that leaves each object's bounding box at most MaximumBinnedPixels;
   * throws for an image without the object. */
  unsigned int
  AutomaticShrinkFactor(const ImageType * const (&images)[2]) const;
  /** The map `start` refined by closest points between the objects' boundary pixels, on the
   * overlap of the two grids (SurfaceFitRounds rounds). */
  typename TransformType::ConstPointer
  FitSurfaces(const ImageType * const (&images)[2], const TransformType * start);
  /** `samples` whose position under `transform` lies inside `image`'s grid, away from its edge. */
  static std::vector<double>
  SamplesMappedInside(const std::vector<double> & samples, const MapType * transform, const ImageType * image);

  PixelType                            m_ForegroundValue{ 1 };
  unsigned int                         m_ShrinkFactor{ 0 };
  unsigned int                         m_EffectiveShrinkFactor{ 1 };
  SizeValueType                        m_TargetNumberOfSpheres{ 4000 };
  SizeValueType                        m_NumberOfSurfaceSamples{ 20000 };
  double                               m_SurfaceTrimFraction{ 0.1 };
  typename TransformType::ConstPointer m_SpheresTransform{};
  SizeValueType                        m_NumberOfFixedSpheres{ 0 };
  SizeValueType                        m_NumberOfMovingSpheres{ 0 };
  double                               m_ModelSeconds{ 0.0 };
  double                               m_RegistrationSeconds{ 0.0 };
  double                               m_SurfaceFitSeconds{ 0.0 };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresBinaryImageRegistrationMethod.hxx"
#endif

#endif
