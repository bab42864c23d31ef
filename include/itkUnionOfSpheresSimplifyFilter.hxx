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
#ifndef itkUnionOfSpheresSimplifyFilter_hxx
#define itkUnionOfSpheresSimplifyFilter_hxx

#include "itkUnionOfSpheresSimplifyFilter.h"
#include "itkUnionOfSpheresClustering.h"
#include <cmath>

namespace itk
{

template <typename TInputUnionOfSpheres, typename TOutputUnionOfSpheres>
void
UnionOfSpheresSimplifyFilter<TInputUnionOfSpheres, TOutputUnionOfSpheres>::GenerateData()
{
  const InputType * input = this->GetInput();
  OutputType *      output = this->GetOutput();
  output->Initialize();
  const SizeValueType n = input->GetNumberOfSpheres();
  if (m_TargetNumberOfSpheres == 0 && !(m_Sphericity > 0.0 && m_Sphericity <= 1.0))
  {
    itkExceptionMacro("Sphericity " << m_Sphericity << " is outside (0, 1]");
  }
  if (m_TargetNumberOfSpheres > n)
  {
    itkExceptionMacro("TargetNumberOfSpheres " << m_TargetNumberOfSpheres << " exceeds the " << n << " input spheres");
  }
  if (m_MaximumNumberOfSearchSteps < 1)
  {
    itkExceptionMacro("MaximumNumberOfSearchSteps must be at least 1");
  }

  const SphereArrays spheres = input->GetSphereArrays();
  for (SizeValueType s = 0; s < n; ++s)
  {
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      if (!std::isfinite(spheres.Centers[s * Dimension + d]))
      {
        itkExceptionMacro("sphere " << s << " has a non-finite centre");
      }
    }
    if (!(spheres.Radii[s] >= 0.0) || !std::isfinite(spheres.Radii[s]))
    {
      itkExceptionMacro("sphere " << s << " has radius " << spheres.Radii[s]);
    }
  }

  SphereClusters clusters;
  if (m_TargetNumberOfSpheres == 0)
  {
    m_EffectiveSphericity = m_Sphericity;
    clusters = ClusterSpheres(spheres, m_Sphericity, [this](float f) { this->UpdateProgress(f); });
  }
  else
  {
    // The count grows with the threshold: bisect, keeping the result nearest the target.
    double        lo = 0.0;
    double        hi = 1.0;
    SizeValueType bestError = NumericTraits<SizeValueType>::max();
    for (unsigned int step = 0; step < m_MaximumNumberOfSearchSteps; ++step)
    {
      const double        threshold = 0.5 * (lo + hi);
      SphereClusters      trial = ClusterSpheres(spheres, threshold);
      const SizeValueType count = trial.Spheres.GetNumberOfSpheres();
      const SizeValueType error =
        count > m_TargetNumberOfSpheres ? count - m_TargetNumberOfSpheres : m_TargetNumberOfSpheres - count;
      if (error < bestError)
      {
        bestError = error;
        m_EffectiveSphericity = threshold;
        clusters = std::move(trial);
      }
      this->UpdateProgress(static_cast<float>(step + 1) / m_MaximumNumberOfSearchSteps);
      if (100 * bestError <= m_TargetNumberOfSpheres)
      {
        break;
      }
      (count > m_TargetNumberOfSpheres ? hi : lo) = threshold;
    }
  }
  m_NumberOfEnlargedBalls = clusters.NumberOfEnlargedBalls;

  output->AddSpheres(clusters.Spheres);
  if (clusters.Spheres.GetNumberOfSpheres() > 0)
  {
    // Neighbours only for the clustering kept (the target search tries several).
    output->SetNeighbors(ComputeOverlappingNeighbors(clusters.Spheres));
    output->SetProvenance(std::move(clusters.Members));
  }
  this->UpdateProgress(1.0f);
}

template <typename TInputUnionOfSpheres, typename TOutputUnionOfSpheres>
void
UnionOfSpheresSimplifyFilter<TInputUnionOfSpheres, TOutputUnionOfSpheres>::PrintSelf(std::ostream & os,
                                                                                     Indent         indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Sphericity: " << m_Sphericity << std::endl;
  os << indent << "TargetNumberOfSpheres: " << m_TargetNumberOfSpheres << " (0 = off)" << std::endl;
  os << indent << "MaximumNumberOfSearchSteps: " << m_MaximumNumberOfSearchSteps << std::endl;
  os << indent << "EffectiveSphericity: " << m_EffectiveSphericity << std::endl;
  os << indent << "NumberOfEnlargedBalls: " << m_NumberOfEnlargedBalls << std::endl;
}

} // end namespace itk

#endif
