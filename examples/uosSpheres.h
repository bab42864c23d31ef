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
#ifndef uosSpheres_h
#define uosSpheres_h

#include "itkImage.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "uosCommon.h"

namespace uos
{

using GreyImage = itk::Image<float, 2>;
using GreySpheres = itk::UnionOfSpheres<double, 3>;
using GreyBuilder = itk::ImageToUnionOfSpheresFilter<GreyImage, GreySpheres>;

/** Builds the union of a grey image with the height options of `args` (--height-scale,
 * --height-offset, --invert), measures it, and adds the figures to `json`. */
GreySpheres::Pointer
BuildGreySpheres(const GreyImage * image, const Arguments & args, Json & json);

} // namespace uos

#endif
