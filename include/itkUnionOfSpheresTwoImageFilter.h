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
#ifndef itkUnionOfSpheresTwoImageFilter_h
#define itkUnionOfSpheresTwoImageFilter_h

#include "itkImageToImageFilter.h"

namespace itk
{

/** \class UnionOfSpheresTwoImageFilter
 * \brief The base of the filters that make an image in between two: image A (input 1, t = 0) and
 * image B (input 2, t = 1), both required and requested whole, since a point of the output may
 * come from anywhere in either.
 *
 * No parameters of its own. Derived: UnionOfSpheresMorphImageFilter,
 * UnionOfSpheresColorMorphImageFilter, UnionOfSpheresShapeInterpolationImageFilter.
 *
 * \ingroup UnionOfSpheres
 */
template <typename TImage>
class ITK_TEMPLATE_EXPORT UnionOfSpheresTwoImageFilter : public ImageToImageFilter<TImage, TImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresTwoImageFilter);

  /** This class. */
  using Self = UnionOfSpheresTwoImageFilter;
  /** Its base. */
  using Superclass = ImageToImageFilter<TImage, TImage>;
  /** A smart pointer to it. */
  using Pointer = SmartPointer<Self>;
  /** A smart pointer to it, const. */
  using ConstPointer = SmartPointer<const Self>;

  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresTwoImageFilter, ImageToImageFilter);

  /** Image A (t = 0). */
  void
  SetInput1(const TImage * image)
  {
    this->SetNthInput(0, const_cast<TImage *>(image));
  }
  /** Image B (t = 1). */
  void
  SetInput2(const TImage * image)
  {
    this->SetNthInput(1, const_cast<TImage *>(image));
  }

protected:
  UnionOfSpheresTwoImageFilter() { this->SetNumberOfRequiredInputs(2); }
  ~UnionOfSpheresTwoImageFilter() override = default;
  /** Requests the whole of both inputs. */
  void
  GenerateInputRequestedRegion() override
  {
    for (unsigned int i = 0; i < 2; ++i)
    {
      auto * input = const_cast<TImage *>(this->GetInput(i));
      if (input)
      {
        input->SetRequestedRegionToLargestPossibleRegion();
      }
    }
  }
};

} // end namespace itk

#endif
