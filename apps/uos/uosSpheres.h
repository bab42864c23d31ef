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

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImage.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkMesh.h"
#include "itkUnionOfSpheresFidelity.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include "itkUnionOfSpheresVTKWriter.h"
#include "uosCommon.h"
#include <cmath>
#include <sstream>
#include <string>

namespace uos
{

using GreyImage = itk::Image<float, 2>;
using GreySpheres = itk::UnionOfSpheres<double, 3>;
using GreyBuilder = itk::ImageToUnionOfSpheresFilter<GreyImage, GreySpheres>;
using TriangleMesh = itk::Mesh<double, 3>;
using MeshSpheres = itk::UnionOfSpheres<double, 3>;

/** Whether a file is a mesh: a format ITK's mesh readers know (OFF, OBJ, VTK polydata, ...) and
 * its image readers do not. */
bool
IsMeshFile(const std::string & fileName);

/** Refuses a mesh file whose header claims more points or cells than the file can hold (OFF and
 * legacy VTK, whose ITK readers trust the counts and would loop or allocate by them). */
void
CheckMeshFile(const std::string & fileName);

/** Reads a mesh file, checked first (CheckMeshFile()). */
TriangleMesh::Pointer
ReadMesh(const std::string & fileName);

/** Builds the union of the solid inside a closed triangle mesh, its surface sampled
 * `samplingSpacing` apart (0 = automatic), and adds the figures to `json`. */
MeshSpheres::Pointer
BuildMeshSpheres(const TriangleMesh * mesh, double samplingSpacing, Json & json);

/** Simplifies by clustering when --sphericity or --target is given (else returns the input). */
template <typename TSpheres>
typename TSpheres::Pointer
SimplifyIfAsked(TSpheres * spheres, const Arguments & args, Json & json)
{
  if (!args.Has("sphericity") && !args.Has("target"))
  {
    return spheres;
  }
  if (args.Has("sphericity") && args.Has("target"))
  {
    throw std::invalid_argument("give --sphericity or --target, not both");
  }
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<TSpheres>::New();
  simplifier->SetInput(spheres);
  simplifier->SetSphericity(SphericityOption(args, 0.65));
  simplifier->SetTargetNumberOfSpheres(
    static_cast<itk::SizeValueType>(args.Has("target") ? args.GetWholeNumber("target", 0, 1, 1e9) : 0.0));
  WatchProgress(simplifier, "simplify");
  Stopwatch watch;
  simplifier->Update();
  json.Add("simplified_spheres", static_cast<double>(simplifier->GetOutput()->GetNumberOfSpheres()));
  json.Add("simplify_seconds", watch.Seconds());
  json.Add("sphericity", simplifier->GetEffectiveSphericity());
  typename TSpheres::Pointer simplified = simplifier->GetOutput();
  simplified->DisconnectPipeline();
  return simplified;
}

/** The object of a 2D or 3D binary or label image file as a 0/1 image: its non-zero pixels, those
 * equal to --label, or (a grey image, a CT in HU) those above --threshold. Read as double, so that a float file's
 * labels (0.5, NaN, 1e30) are seen as they are, never cast to an integer type that cannot hold them; a pixel that is
 * not finite is refused (ReadImage()). */
template <unsigned int VDimension>
typename itk::Image<int, VDimension>::Pointer
ReadObject(const std::string & fileName, const Arguments & args)
{
  using LabelImage = itk::Image<int, VDimension>;
  const auto   values = ReadImage<itk::Image<double, VDimension>>(fileName, args);
  const double label =
    args.Has("label") ? args.GetWholeNumber("label", 1, -std::ldexp(1.0, 53), std::ldexp(1.0, 53)) : 0.0;
  const double threshold = args.GetNumber("threshold", 0.0);
  auto         image = LabelImage::New();
  image->CopyInformation(values);
  image->SetRegions(values->GetLargestPossibleRegion());
  image->Allocate();
  itk::ImageRegionConstIterator<itk::Image<double, VDimension>> in(values, values->GetLargestPossibleRegion());
  for (itk::ImageRegionIterator<LabelImage> out(image, image->GetLargestPossibleRegion()); !out.IsAtEnd(); ++in, ++out)
  {
    out.Set(args.Has("label") ? in.Get() == label : args.Has("threshold") ? in.Get() > threshold : in.Get() != 0.0);
  }
  return image;
}

/** The message for an object file without a pixel of the object. */
inline std::string
EmptyObjectMessage(const std::string & fileName, const Arguments & args)
{
  return fileName +
         (args.Has("label")       ? " has no pixel of --label " + args.Get("label")
          : args.Has("threshold") ? " has no pixel above --threshold " + args.Get("threshold")
                                  : std::string(" has no non-zero pixel")) +
         ": the object is empty";
}

/** Builds the union of the object of a 2D or 3D binary image file (ReadObject()), measures it,
 * simplifies it if asked, and adds the figures to `json`. */
template <unsigned int VDimension>
typename itk::UnionOfSpheres<double, VDimension>::Pointer
BuildBinarySpheres(const std::string & fileName, const Arguments & args, Json & json)
{
  using LabelImage = itk::Image<int, VDimension>;
  using Spheres = itk::UnionOfSpheres<double, VDimension>;
  const auto image = ReadObject<VDimension>(fileName, args);
  const int  foreground = 1;
  auto       builder = itk::BinaryImageToUnionOfSpheresFilter<LabelImage, Spheres>::New();
  builder->SetInput(image);
  builder->SetForegroundValue(foreground);
  WatchProgress(builder, "spheres");
  Stopwatch watch;
  builder->Update();
  const double seconds = watch.Seconds();
  if (builder->GetOutput()->GetNumberOfSpheres() == 0)
  {
    throw std::invalid_argument(EmptyObjectMessage(fileName, args));
  }
  const auto fidelity = itk::MeasureBinaryFidelity(image.GetPointer(), foreground, builder->GetOutput());
  json.Add("spheres", static_cast<double>(builder->GetOutput()->GetNumberOfSpheres()));
  json.Add("points", static_cast<double>(builder->GetNumberOfBoundaryPoints()));
  json.Add("seconds", seconds);
  json.Add("coverage", fidelity.Coverage);
  json.Add("area_ratio", fidelity.AreaRatio);
  return SimplifyIfAsked(builder->GetOutput(), args, json);
}

/** Builds the union of a grey image with the height options of `args` (--height-scale,
 * --height-offset, --invert) on `workUnits` work units (0: ITK's default), measures it, and adds
 * the figures to `json`. */
GreySpheres::Pointer
BuildGreySpheres(const GreyImage * image, const Arguments & args, Json & json, unsigned int workUnits = 0);

/** Writes a union of spheres as VTK polydata. */
template <typename TSpheres>
void
WriteSpheres(const TSpheres * spheres, const std::string & fileName)
{
  auto writer = itk::UnionOfSpheresVTKWriter<TSpheres>::New();
  writer->SetInput(spheres);
  writer->SetFileName(fileName);
  writer->Write();
}

} // namespace uos

#endif
