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
#ifndef itkUnionOfSpheresInterpolator_hxx
#define itkUnionOfSpheresInterpolator_hxx

#include "itkUnionOfSpheresInterpolator.h"
#include <stdexcept>

namespace itk
{

template <typename TUnionOfSpheres>
void
UnionOfSpheresInterpolator<TUnionOfSpheres>::SetMatching(const SphereMatching & matching)
{
  m_Matching = matching;
  this->Modified();
}

template <typename TUnionOfSpheres>
InterpolatedSpheres
UnionOfSpheresInterpolator<TUnionOfSpheres>::Evaluate(double t) const
{
  if (!m_SpheresA || !m_SpheresB)
  {
    itkExceptionMacro("both unions of spheres (A and B) must be set");
  }
  InterpolationOptions options;
  options.RadiusInterpolation = m_RadiusInterpolation;
  options.UseFeatureRotations = m_UseFeatureRotations;
  try
  {
    return InterpolateSpheres(m_SpheresA->GetSphereArrays(), m_SpheresB->GetSphereArrays(), m_Matching, t, options);
  }
  catch (const std::exception & e)
  {
    itkExceptionMacro(<< e.what());
  }
}

template <typename TUnionOfSpheres>
auto
UnionOfSpheresInterpolator<TUnionOfSpheres>::EvaluateUnionOfSpheres(double t) const ->
  typename UnionOfSpheresType::Pointer
{
  const InterpolatedSpheres at = this->Evaluate(t);
  auto                      spheres = UnionOfSpheresType::New();
  spheres->AddSpheres(at.Spheres);
  return spheres;
}

template <typename TUnionOfSpheres>
void
UnionOfSpheresInterpolator<TUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SpheresA: " << m_SpheresA.GetPointer() << std::endl;
  os << indent << "SpheresB: " << m_SpheresB.GetPointer() << std::endl;
  os << indent << "RadiusInterpolation: "
     << (m_RadiusInterpolation == UnionOfSpheresRadiusInterpolation::Linear ? "Linear" : "Volume") << std::endl;
  os << indent << "UseFeatureRotations: " << m_UseFeatureRotations << std::endl;
  os << indent << "Matching pairs: " << m_Matching.Pairs.size() << std::endl;
}

} // end namespace itk

#endif
