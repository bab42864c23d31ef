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
#ifndef uosRegister_h
#define uosRegister_h

// Pieces of uos register that uos mirror uses too.

#include "uosSpheres.h"
#include <utility>

namespace uos
{

/** The union of spheres a registration uses: the image binned `shrink` x `shrink`, as a height field
 * over the window [lo, hi], simplified at --sphericity (default 0.65). */
GreySpheres::Pointer
BuildRegistrationSpheres(const GreyImage * image, double lo, double hi, unsigned int shrink, const Arguments & args,
                         Json & json);

} // namespace uos

#endif
