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
#ifndef itkUnionOfSpheresVTKWriter_hxx
#define itkUnionOfSpheresVTKWriter_hxx

#include "itkUnionOfSpheresVTKWriter.h"
#include "itkByteSwapper.h"
#include <cstdio>
#include <fstream>
#include <vector>

namespace itk
{

template <typename TInputUnionOfSpheres>
void
UnionOfSpheresVTKWriter<TInputUnionOfSpheres>::Write()
{
  auto * input = const_cast<InputType *>(this->GetInput());
  if (!input)
  {
    itkExceptionMacro("no input set");
  }
  if (m_FileName.empty())
  {
    itkExceptionMacro("no FileName set");
  }
  input->Update();
  this->InvokeEvent(StartEvent());
  this->GenerateData();
  this->InvokeEvent(EndEvent());
}

template <typename TInputUnionOfSpheres>
void
UnionOfSpheresVTKWriter<TInputUnionOfSpheres>::GenerateData()
{
  const InputType *   input = this->GetInput();
  const SizeValueType n = input->GetNumberOfSpheres();
  const auto &        neighbors = input->GetNeighbors();

  std::vector<float> coordinates(3 * n, 0.0f);
  std::vector<float> radii(n);
  for (SizeValueType s = 0; s < n; ++s)
  {
    for (unsigned int d = 0; d < InputType::PointDimension && d < 3; ++d)
    {
      coordinates[3 * s + d] = static_cast<float>(input->GetCenter(s)[d]);
    }
    radii[s] = static_cast<float>(input->GetRadius(s));
  }
  std::vector<int32_t> vertices;
  vertices.reserve(2 * n);
  for (SizeValueType s = 0; s < n; ++s)
  {
    vertices.insert(vertices.end(), { 1, static_cast<int32_t>(s) });
  }
  std::vector<int32_t> lines;
  if (m_WriteNeighbors && neighbors.GetNumberOfLists() == n)
  {
    for (SizeValueType s = 0; s < n; ++s)
    {
      for (const auto t : neighbors[s])
      {
        if (t > s)
        {
          lines.insert(lines.end(), { 2, static_cast<int32_t>(s), static_cast<int32_t>(t) });
        }
      }
    }
  }
  ByteSwapper<float>::SwapRangeFromSystemToBigEndian(coordinates.data(), coordinates.size());
  ByteSwapper<float>::SwapRangeFromSystemToBigEndian(radii.data(), radii.size());
  ByteSwapper<int32_t>::SwapRangeFromSystemToBigEndian(vertices.data(), vertices.size());
  ByteSwapper<int32_t>::SwapRangeFromSystemToBigEndian(lines.data(), lines.size());

  const std::string temporary = m_FileName + ".part";
  {
    std::ofstream out(temporary, std::ios::binary);
    const auto    writeBlock = [&out](const auto & values) {
      out.write(reinterpret_cast<const char *>(values.data()),
                static_cast<std::streamsize>(values.size() * sizeof(values[0])));
      out << "\n";
    };
    out << "# vtk DataFile Version 3.0\nunion of spheres: " << n << " spheres\nBINARY\nDATASET POLYDATA\n";
    out << "POINTS " << n << " float\n";
    writeBlock(coordinates);
    out << "VERTICES " << n << " " << vertices.size() << "\n";
    writeBlock(vertices);
    if (!lines.empty())
    {
      out << "LINES " << lines.size() / 3 << " " << lines.size() << "\n";
      writeBlock(lines);
    }
    out << "POINT_DATA " << n << "\nSCALARS radius float 1\nLOOKUP_TABLE default\n";
    writeBlock(radii);
    out.close();
    if (!out)
    {
      std::remove(temporary.c_str());
      itkExceptionMacro("could not write " << temporary);
    }
  }
  if (std::rename(temporary.c_str(), m_FileName.c_str()) != 0)
  {
    std::remove(temporary.c_str());
    itkExceptionMacro("could not rename " << temporary << " to " << m_FileName);
  }
}

template <typename TInputUnionOfSpheres>
void
UnionOfSpheresVTKWriter<TInputUnionOfSpheres>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << m_FileName << std::endl;
  os << indent << "WriteNeighbors: " << m_WriteNeighbors << std::endl;
}

} // end namespace itk

#endif
