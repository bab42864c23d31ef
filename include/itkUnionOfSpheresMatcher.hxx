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
#ifndef itkUnionOfSpheresMatcher_hxx
#define itkUnionOfSpheresMatcher_hxx

#include "itkUnionOfSpheresMatcher.h"
#include <stdexcept>

namespace itk
{

template <typename TUnionOfSpheres>
void
UnionOfSpheresMatcher<TUnionOfSpheres>::SetGivenAlignment(const SphereAlignment & alignment)
{
  if (alignment.Dimension != Dimension)
  {
    itkExceptionMacro("the given alignment is " << alignment.Dimension << "D, the unions " << Dimension << "D");
  }
  m_GivenAlignment = alignment;
  m_Alignment = AlignmentMode::Given;
  this->Modified();
}

template <typename TUnionOfSpheres>
void
UnionOfSpheresMatcher<TUnionOfSpheres>::Compute()
{
  if (!m_SpheresA || !m_SpheresB)
  {
    itkExceptionMacro("both unions of spheres (A and B) must be set");
  }
  for (const auto * spheres : { m_SpheresA.GetPointer(), m_SpheresB.GetPointer() })
  {
    if (spheres->GetNeighbors().GetNumberOfLists() != spheres->GetNumberOfSpheres())
    {
      itkExceptionMacro("a union of " << spheres->GetNumberOfSpheres()
                                      << " spheres has no neighbour lists (build it with a filter of this module)");
    }
  }
  const SphereArrays a = m_SpheresA->GetSphereArrays();
  const SphereArrays b = m_SpheresB->GetSphereArrays();
  try
  {
    SphereAlignment alignment;
    alignment.Dimension = Dimension;
    if (m_Alignment == AlignmentMode::Moments)
    {
      alignment = AlignByMoments(a, b);
    }
    else if (m_Alignment == AlignmentMode::Given)
    {
      alignment = m_GivenAlignment;
    }
    m_Matching =
      MatchSpheres(a, m_SpheresA->GetNeighbors(), b, m_SpheresB->GetNeighbors(), alignment, m_MatchingOptions);
  }
  catch (const std::exception & e)
  {
    itkExceptionMacro(<< e.what());
  }
}

template <typename TUnionOfSpheres>
void
UnionOfSpheresMatcher<TUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SpheresA: " << m_SpheresA.GetPointer() << std::endl;
  os << indent << "SpheresB: " << m_SpheresB.GetPointer() << std::endl;
  os << indent << "MatchingOptions: " << m_MatchingOptions << std::endl;
  os << indent << "Alignment: "
     << (m_Alignment == AlignmentMode::None      ? "None"
         : m_Alignment == AlignmentMode::Moments ? "Moments"
                                                 : "Given")
     << std::endl;
  os << indent << "Pairs: " << m_Matching.Pairs.size() << ", TotalCost: " << m_Matching.TotalCost << std::endl;
}

} // end namespace itk

#endif
