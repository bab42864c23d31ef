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
#ifndef itkUnionOfSpheresModelCache_h
#define itkUnionOfSpheresModelCache_h

#include "itkDataObject.h"
#include <algorithm>
#include <initializer_list>

namespace itk
{

/** \brief Whether the models a filter built from `inputs` must be built again: never built,
 * built with other parameters, or an input modified or updated since the build. Filters that
 * render many T from the same models (morph, shapes) ask this in GenerateData().
 * \ingroup UnionOfSpheres
 */
template <typename TParameters>
bool
ModelsAreOutOfDate(std::initializer_list<const DataObject *> inputs, SizeValueType numberOfBuilds,
                   const TParameters & builtWith, const TParameters & parameters, const TimeStamp & buildTime)
{
  if (numberOfBuilds == 0 || builtWith != parameters)
  {
    return true;
  }
  for (const DataObject * input : inputs)
  {
    if (input && std::max(input->GetMTime(), input->GetUpdateMTime()) > buildTime.GetMTime())
    {
      return true;
    }
  }
  return false;
}

} // end namespace itk

#endif
