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
#ifndef itkUnionOfSpheresBinaryObjectUnion_h
#define itkUnionOfSpheresBinaryObjectUnion_h

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresSimplifyFilter.h"

namespace itk
{

/** \brief The union of spheres of the pixels of `foreground` in `mask`
 * (BinaryImageToUnionOfSpheresFilter), simplified to `targetNumberOfSpheres` when it has more
 * (UnionOfSpheresSimplifyFilter; 0: as built; a smaller union is never grown), disconnected from
 * the pipeline. `workUnits`: of both filters, 0 for their defaults (1 where another union is built
 * beside it).
 * \ingroup UnionOfSpheres */
template <typename TMask, typename TSpheres>
typename TSpheres::Pointer
BinaryObjectUnion(const TMask * mask, typename TMask::PixelType foreground, SizeValueType targetNumberOfSpheres,
                  ThreadIdType workUnits = 0)
{
  const auto builder = BinaryImageToUnionOfSpheresFilter<TMask, TSpheres>::New();
  builder->SetInput(mask);
  builder->SetForegroundValue(foreground);
  if (workUnits > 0)
  {
    builder->SetNumberOfWorkUnits(workUnits);
  }
  builder->Update();
  typename TSpheres::Pointer spheres = builder->GetOutput();
  if (targetNumberOfSpheres > 0 && spheres->GetNumberOfSpheres() > targetNumberOfSpheres)
  {
    const auto simplifier = UnionOfSpheresSimplifyFilter<TSpheres>::New();
    simplifier->SetInput(spheres);
    simplifier->SetTargetNumberOfSpheres(targetNumberOfSpheres);
    if (workUnits > 0)
    {
      simplifier->SetNumberOfWorkUnits(workUnits);
    }
    simplifier->Update();
    spheres = simplifier->GetOutput();
  }
  spheres->DisconnectPipeline();
  return spheres;
}

} // end namespace itk

#endif
