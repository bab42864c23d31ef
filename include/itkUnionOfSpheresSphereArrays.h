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
#ifndef itkUnionOfSpheresSphereArrays_h
#define itkUnionOfSpheresSphereArrays_h

#include "UnionOfSpheresExport.h"
#include "itkIntTypes.h"
#include <vector>

namespace itk
{

/** \brief Spheres as plain arrays, the currency of the compiled core: `Dimension` coordinates per
 * centre, one radius each.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT SphereArrays
{
  /** Dimension of the spheres, 2 or 3. */
  unsigned int Dimension{ 3 };
  /** Dimension coordinates per sphere. */
  std::vector<double> Centers{};
  /** One radius per sphere. */
  std::vector<double> Radii{};

  /** Number of spheres. */
  SizeValueType
  GetNumberOfSpheres() const
  {
    return Radii.size();
  }
};

} // end namespace itk

#endif
