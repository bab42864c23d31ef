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
#ifndef itkMeshToUnionOfSpheresFilter_hxx
#define itkMeshToUnionOfSpheresFilter_hxx

#include "itkMeshToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresDelaunay.h"
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace itk
{

template <typename TInputMesh, typename TOutputUnionOfSpheres>
void
MeshToUnionOfSpheresFilter<TInputMesh, TOutputUnionOfSpheres>::GenerateData()
{
  const InputMeshType * input = this->GetInput();
  OutputType *          output = this->GetOutput();
  if (m_SamplingSpacing < 0.0)
  {
    itkExceptionMacro("SamplingSpacing must be 0 (automatic) or positive, not " << m_SamplingSpacing);
  }
  this->UpdateProgress(0.0f);

  // Point identifiers need not be contiguous: number the points as they come.
  TriangleMeshArrays                                                         mesh;
  std::unordered_map<typename InputMeshType::PointIdentifier, SizeValueType> indexOf;
  const auto *                                                               points = input->GetPoints();
  if (points != nullptr)
  {
    for (auto it = points->Begin(); it != points->End(); ++it)
    {
      indexOf[it.Index()] = mesh.Points.size() / 3;
      mesh.Points.insert(mesh.Points.end(), it.Value().Begin(), it.Value().End());
    }
  }
  const auto * cells = input->GetCells();
  if (cells != nullptr)
  {
    for (auto it = cells->Begin(); it != cells->End(); ++it)
    {
      const auto * cell = it.Value();
      if (cell == nullptr || cell->GetDimension() < 2)
      {
        continue;
      }
      if (cell->GetNumberOfPoints() != 3)
      {
        itkExceptionMacro("cell " << it.Index() << " has " << cell->GetNumberOfPoints()
                                  << " points; only triangles bound a solid here (triangulate the mesh first)");
      }
      for (auto id = cell->PointIdsBegin(); id != cell->PointIdsEnd(); ++id)
      {
        const auto found = indexOf.find(*id);
        if (found == indexOf.end())
        {
          itkExceptionMacro("cell " << it.Index() << " refers to point " << *id << ", which the mesh does not have");
        }
        mesh.Triangles.push_back(found->second);
      }
    }
  }

  m_EffectiveSamplingSpacing = m_SamplingSpacing;
  if (m_EffectiveSamplingSpacing == 0.0 && !mesh.Points.empty())
  {
    const auto bounds = input->GetBoundingBox();
    m_EffectiveSamplingSpacing = std::sqrt(bounds->GetDiagonalLength2()) / 100.0;
  }
  DelaunaySpheres spheres;
  try
  {
    spheres = ComputeMeshSpheres(
      mesh, m_EffectiveSamplingSpacing, m_MaximumNumberOfSamples, m_NumberOfSurfaceSamples, [this](float f) {
        this->UpdateProgress(0.05f + 0.9f * f);
      });
  }
  catch (const std::invalid_argument & error)
  {
    itkExceptionMacro(<< error.what());
  }

  output->Initialize();
  output->AddSpheres(spheres.Spheres);
  output->SetNeighbors(std::move(spheres.Neighbors));
  this->UpdateProgress(1.0f);
}

template <typename TInputMesh, typename TOutputUnionOfSpheres>
void
MeshToUnionOfSpheresFilter<TInputMesh, TOutputUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SamplingSpacing: " << m_SamplingSpacing << " (0 = automatic)" << std::endl;
  os << indent << "MaximumNumberOfSamples: " << m_MaximumNumberOfSamples << std::endl;
  os << indent << "EffectiveSamplingSpacing: " << m_EffectiveSamplingSpacing << std::endl;
  os << indent << "NumberOfSurfaceSamples: " << m_NumberOfSurfaceSamples << std::endl;
}

} // end namespace itk

#endif
