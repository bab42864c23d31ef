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
#ifndef itkUnionOfSpheresImageRegistrationMethod_h
#define itkUnionOfSpheresImageRegistrationMethod_h

#include "itkUnionOfSpheresHeightFieldModelOptions.h"
#include "itkUnionOfSpheresImageRegistrationBase.h"
#include <vector>

namespace itk
{

/** \class UnionOfSpheresImageRegistrationMethod
 * \brief Registers two 2D grey images through their unions of spheres, coarse to fine, with no
 * starting guess: images in, transform out.
 *
 * At each level both images are binned by the level's shrink factor (BinShrinkImageFilter), made
 * height-field unions over the joint intensity range of the two images (ImageToUnionOfSpheresFilter,
 * then UnionOfSpheresSimplifyFilter, as ModelOptions says), and registered by SphereRegistration, a
 * UnionOfSpheresRegistrationMethod: the first level from every start of the central moments (or
 * from InitialTransform), every later level from the one before. The coarse level finds a rotation
 * of any size at a fraction of the cost; the full images then fix the last tenths of a degree (a
 * binned image is sampled at a phase that moves with the motion, which biases its fit by up to a
 * millimetre on the brain slices of the tests).
 *
 * This is what `uos register` does for grey images, and the usual way to call the sphere
 * registration on images: ITK's ImageRegistrationMethodv4 plays the same part for intensity metrics,
 * and its result is a good initial transform for one (see RefineTransformByIntensity()).
 *
 * Parameters (defaults, ranges):
 * - ShrinkFactorsPerLevel ({2, 1}; not empty, each >= 1): the binning of each level, coarse to fine.
 *   A single coarse level ({2}) is about three times quicker and a few tenths of a degree less
 *   exact (docs/evaluation.md).
 * - ModelOptions (HeightFieldModelOptions's defaults): height scale and offset, inversion, bottom
 *   sample stride, sphericity and target count of the simplification, the same at every level
 *   (the height scale is in physical units, so a binned level keeps the full images' relief).
 * - InitialTransform (none): if set, the first level's only start.
 * - SphereRegistration (GetModifiableSphereRegistration()): the method each level runs; set its
 *   weights, trimming, iteration limit and tolerance on it (its inputs and initial transform are this
 *   method's to set).
 *
 * Results, after Update(): GetTransform() (fixed to moving, ITK's convention, as
 * ResampleImageFilter takes it) and GetLevelResults(), one LevelResult per level. Progress is
 * reported per level. The two images' unions of a level are built side by side on the method's
 * multithreader (at most two work units); the result does not depend on it. Throws itk::ExceptionObject for missing
 * inputs, an empty or zero shrink factor, a constant image (its union is a flat slab that any rotation maps onto
 * itself), images too small for a level's binning, and whatever the stages refuse.
 *
 * \par References
 * S. K. Tam and A. Fournier, "Image interpolation using unions of spheres", The Visual Computer,
 * 1998 (the height-field unions). V. Ranjan and A. Fournier, "Shape interpolations with unions of
 * spheres" (alignment by moments, matching).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage, typename TTransform>
class ITK_TEMPLATE_EXPORT UnionOfSpheresImageRegistrationMethod
  : public UnionOfSpheresImageRegistrationBase<TImage, TTransform, UnionOfSpheres<double, 3>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresImageRegistrationMethod);

  /**@{*/
  /** Standard class type aliases. */
  using Self = UnionOfSpheresImageRegistrationMethod;
  using Superclass = UnionOfSpheresImageRegistrationBase<TImage, TTransform, UnionOfSpheres<double, 3>>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresImageRegistrationMethod, UnionOfSpheresImageRegistrationBase);

  static_assert(TImage::ImageDimension == 2, "the height-field unions are those of 2D grey images");

  /**@{*/
  /** The images', the unions', the transform's and the sphere registration's types. */
  using typename Superclass::ImageType;
  using typename Superclass::UnionOfSpheresType;
  using typename Superclass::TransformType;
  using typename Superclass::DecoratedTransformType;
  using typename Superclass::SphereRegistrationType;
  /**@}*/

  /** What one level found, and what it took. */
  struct LevelResult
  {
    /** The level's binning. */
    unsigned int ShrinkFactor{ 1 };
    /** Spheres of the simplified fixed union. */
    SizeValueType NumberOfFixedSpheres{ 0 };
    /** Spheres of the simplified moving union. */
    SizeValueType NumberOfMovingSpheres{ 0 };
    /** Seconds of binning, building and simplifying the fixed union (built beside the moving one). */
    double FixedModelSeconds{ 0.0 };
    /** Seconds of binning, building and simplifying the moving union. */
    double MovingModelSeconds{ 0.0 };
    /** Seconds of the sphere registration. */
    double RegistrationSeconds{ 0.0 };
    /** Iterations of the sphere registration's winning start. */
    unsigned int NumberOfIterations{ 0 };
    /** Matched pairs of its last fit, after trimming. */
    SizeValueType NumberOfPairsKept{ 0 };
    /** Root mean square distance of those pairs' centres under the level's transform, physical units. */
    double RMS{ 0.0 };
  };


  /**@{*/
  /** The binning of each level, coarse to fine (default {2, 1}; not empty, each >= 1). */
  void
  SetShrinkFactorsPerLevel(const std::vector<unsigned int> & factors);
  const std::vector<unsigned int> &
  GetShrinkFactorsPerLevel() const
  {
    return m_ShrinkFactorsPerLevel;
  }
  /**@}*/
  /**@{*/
  /** How each level's images become unions (default HeightFieldModelOptions's defaults). */
  itkSetMacro(ModelOptions, HeightFieldModelOptions);
  itkGetConstReferenceMacro(ModelOptions, HeightFieldModelOptions);
  /**@}*/
  /**@{*/
  /** Optional: the first level's only start (default none: every start of the moments). */
  itkSetConstObjectMacro(InitialTransform, TransformType);
  itkGetConstObjectMacro(InitialTransform, TransformType);
  /**@}*/

  /** One result per level of the last update, coarse to fine. */
  const std::vector<LevelResult> &
  GetLevelResults() const
  {
    return m_LevelResults;
  }

protected:
  UnionOfSpheresImageRegistrationMethod();
  ~UnionOfSpheresImageRegistrationMethod() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  /** The simplified union of `image` binned by `shrinkFactor`, over the window [lo, hi]. */
  typename UnionOfSpheresType::Pointer
  BuildModel(const ImageType * image, unsigned int shrinkFactor, double lo, double hi, double & seconds) const;

  std::vector<unsigned int>            m_ShrinkFactorsPerLevel{ 2, 1 };
  HeightFieldModelOptions              m_ModelOptions{};
  typename TransformType::ConstPointer m_InitialTransform{};
  std::vector<LevelResult>             m_LevelResults{};
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresImageRegistrationMethod.hxx"
#endif

#endif
