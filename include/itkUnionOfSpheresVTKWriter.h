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
#ifndef itkUnionOfSpheresVTKWriter_h
#define itkUnionOfSpheresVTKWriter_h

#include "itkProcessObject.h"
#include "itkUnionOfSpheres.h"
#include <string>

namespace itk
{

/** \class UnionOfSpheresVTKWriter
 * \brief Writes a union of spheres as VTK legacy polydata for ParaView.
 *
 * The file holds the sphere centres as points (a 2D union gets z = 0), one vertex cell per sphere,
 * one line per neighbour pair (each pair once), and a point array `radius`. In ParaView, a Glyph
 * filter with a sphere source scaled by `radius` shows the union. Binary legacy format (big-endian,
 * as the format requires). The file is written under a temporary name and renamed, so a failed
 * write leaves no half file.
 *
 * Parameters: FileName (required), WriteNeighbors (default true).
 *
 * \ingroup UnionOfSpheres
 */
template <typename TInputUnionOfSpheres>
class ITK_TEMPLATE_EXPORT UnionOfSpheresVTKWriter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(UnionOfSpheresVTKWriter);

  /** Standard class type aliases. */
  /**@{*/
  using Self = UnionOfSpheresVTKWriter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  /**@}*/

  /** Method for creation through the object factory. */
  itkNewMacro(Self);
  /** Run-time type information (and related methods). */
  itkTypeMacro(UnionOfSpheresVTKWriter, ProcessObject);

  /** The type of the union written. */
  using InputType = TInputUnionOfSpheres;

  using Superclass::SetInput;
  /** The union to write. */
  void
  SetInput(const InputType * input)
  {
    this->ProcessObject::SetNthInput(0, const_cast<InputType *>(input));
  }
  /** The union to write. */
  const InputType *
  GetInput() const
  {
    return itkDynamicCastInDebugMode<const InputType *>(this->ProcessObject::GetInput(0));
  }

  /**@{*/
  /** The file to write (required). */
  itkSetStringMacro(FileName);
  itkGetStringMacro(FileName);
  /**@}*/
  /**@{*/
  /** Write one line per neighbour pair (default on). */
  itkSetMacro(WriteNeighbors, bool);
  itkGetConstMacro(WriteNeighbors, bool);
  itkBooleanMacro(WriteNeighbors);
  /**@}*/

  /** Bring the input up to date and write the file. */
  void
  Write();

  /** Same as Write(), as ITK's writers do: a writer has no output to drive the pipeline. */
  void
  Update() override
  {
    this->Write();
  }

protected:
  UnionOfSpheresVTKWriter() { this->SetNumberOfRequiredInputs(1); }
  ~UnionOfSpheresVTKWriter() override = default;
  /** Prints every parameter (and the results of the last update, if any). */
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** Does the work of Update(). */
  void
  GenerateData() override;

private:
  std::string m_FileName{};
  bool        m_WriteNeighbors{ true };
};

} // end namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkUnionOfSpheresVTKWriter.hxx"
#endif

#endif
