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
#include "itkAffineTransform.h"
#include "itkCastImageFilter.h"
#include "itkImageFileWriter.h"
#include "itkResampleImageFilter.h"
#include "itkSimilarity2DTransform.h"
#include "itkSimilarity3DTransform.h"
#include "itkTransformFileWriter.h"
#include "itkTransformIOFactory.h"
#include "itkUnionOfSpheresIntensityRefinement.h"
#include "itkUnionOfSpheresBinaryImageRegistrationMethod.h"
#include "itkUnionOfSpheresImageRegistrationMethod.h"
#include "itkUnionOfSpheresMirrorSymmetry.h"
#include "itkUnionOfSpheresRegistrationMethod.h"
#include "itkVersorRigid3DTransform.h"
#include "itkEuler2DTransform.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "uosSpheres.h"

#include <cmath>
#include <iostream>

namespace uos
{
namespace
{

/** The options of the grey images' and the objects' registration, which uos register and uos mirror
 * share. */
const OptionTable registrationOptions{
  { "shrink" },  { "sphericity" }, { "height-scale" },           { "invert", true },
  { "weights" }, { "trim" },       { "outlier-factor" },         { "binary", true },
  { "label" },   { "target" },     { "no-surface-refine", true }
};

/** The sphere registration's parameters from --weights, --trim and --outlier-factor. */
template <typename TMethod>
void
ConfigureSphereRegistration(TMethod * method, const Arguments & args)
{
  const itk::MatchingOptions weights = ParseMatchingOptions(args);
  itk::RegistrationOptions   options = method->GetOptions();
  options.PositionWeight = weights.PositionWeight;
  options.RadiusWeight = weights.RadiusWeight;
  options.HeightWeight = weights.HeightWeight;
  options.TrimFraction = args.GetNumberInRange("trim", options.TrimFraction, 0.0, 0.9);
  options.OutlierFactor = args.GetNumberAtLeast("outlier-factor", options.OutlierFactor, 0.0);
  if (options.OutlierFactor > 0.0 && options.OutlierFactor < 1.0)
  {
    throw std::invalid_argument("--outlier-factor takes 0 (off) or a number of at least 1, not " +
                                args.Get("outlier-factor"));
  }
  method->SetOptions(options);
}

/** iterations, pairs_kept and rms of a registration. */
void
ReportFit(unsigned int iterations, itk::SizeValueType pairsKept, double rms, Json & json)
{
  json.Add("iterations", iterations);
  json.Add("pairs_kept", static_cast<double>(pairsKept));
  json.Add("rms", rms);
}

/** matrix, offset, angle_degrees (2D) and scale of a transform. */
template <typename TTransform>
void
DescribeTransform(const TTransform * transform, Json & json)
{
  constexpr unsigned int D = TTransform::InputSpaceDimension;
  const auto             matrix = transform->GetMatrix();
  const auto             offset = transform->GetOffset();
  std::ostringstream     m;
  std::ostringstream     o;
  m.precision(10);
  o.precision(10);
  for (unsigned int r = 0; r < D; ++r)
  {
    for (unsigned int c = 0; c < D; ++c)
    {
      m << (r + c ? ", " : "[") << matrix[r][c];
    }
    o << (r ? ", " : "[") << offset[r];
  }
  json.AddRaw("matrix", m.str() + "]");
  json.AddRaw("offset", o.str() + "]");
  const double scale = std::pow(std::abs(vnl_determinant(matrix.GetVnlMatrix())), 1.0 / D);
  if (D == 2)
  {
    json.Add("angle_degrees", std::atan2(matrix[1][0], matrix[0][0]) * 180.0 / itk::Math::pi);
  }
  json.Add("scale", scale);
}

/** Describes the transform and writes it to --out if asked. */
template <typename TTransform>
void
ReportTransform(const TTransform * transform, const Arguments & args, Json & json)
{
  DescribeTransform(transform, json);
  if (args.Has("out"))
  {
    auto writer = itk::TransformFileWriterTemplate<double>::New();
    writer->SetInput(transform);
    writer->SetFileName(args.Get("out"));
    writer->Update();
  }
}

/** `image` resampled onto `grid`'s grid through `transform` (linear interpolation). */
template <typename TImage, typename TTransform>
typename TImage::Pointer
Resampled(const TImage * image, const TTransform * transform, const TImage * grid)
{
  auto resampler = itk::ResampleImageFilter<TImage, TImage>::New();
  resampler->SetInput(image);
  resampler->SetTransform(transform);
  resampler->SetOutputParametersFromImage(grid);
  resampler->Update();
  return resampler->GetOutput();
}

/** Resamples `moving` onto `fixed`'s grid through `transform` and writes it (8 bits for PNG/JPEG). */
template <typename TImage, typename TTransform>
void
WriteResampled(const TImage * fixed, const TImage * moving, const TTransform * transform, const std::string & file)
{
  const auto resampled = Resampled(moving, transform, fixed);
  const auto extension = file.substr(file.find_last_of('.') + 1);
  if (extension == "png" || extension == "jpg" || extension == "jpeg")
  {
    using Byte = itk::Image<unsigned char, TImage::ImageDimension>;
    auto cast = itk::CastImageFilter<TImage, Byte>::New();
    cast->SetInput(resampled);
    auto writer = itk::ImageFileWriter<Byte>::New();
    writer->SetInput(cast->GetOutput());
    writer->SetFileName(file);
    writer->Update();
    return;
  }
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(resampled);
  writer->SetFileName(file);
  writer->Update();
}

/** A grey registration (UnionOfSpheresImageRegistrationMethod) configured coarse to fine: every
 * start on the images binned --shrink F (default 2), then, unless `coarseOnly`, one on the full
 * images; --height-scale, --invert, --sphericity and the sphere registration's options. */
template <typename TMethod>
void
ConfigureGreyRegistration(TMethod * method, const Arguments & args, bool coarseOnly = false)
{
  const double              shrink = args.GetWholeNumber("shrink", 2, 1, 64);
  std::vector<unsigned int> levels{ static_cast<unsigned int>(shrink) };
  if (shrink > 1 && !coarseOnly)
  {
    levels.push_back(1);
  }
  method->SetShrinkFactorsPerLevel(levels);
  itk::HeightFieldModelOptions model;
  model.HeightScale = args.GetNumberAtLeast("height-scale", 0.0, 0.0);
  model.InvertIntensity = args.Has("invert");
  model.Sphericity = SphericityOption(args, 0.65);
  method->SetModelOptions(model);
  ConfigureSphereRegistration(method->GetModifiableSphereRegistration(), args);
}

/** levels: the figures of each level of an updated grey registration. */
template <typename TMethod>
void
ReportGreyLevels(const TMethod * method, Json & json)
{
  std::string levelFigures;
  for (const auto & level : method->GetLevelResults())
  {
    Json figures;
    Json a;
    Json b;
    a.Add("spheres", static_cast<double>(level.NumberOfFixedSpheres));
    a.Add("seconds", level.FixedModelSeconds);
    b.Add("spheres", static_cast<double>(level.NumberOfMovingSpheres));
    b.Add("seconds", level.MovingModelSeconds);
    figures.Add("shrink", level.ShrinkFactor);
    figures.AddRaw("fixed", a.Str());
    figures.AddRaw("moving", b.Str());
    figures.Add("register_seconds", level.RegistrationSeconds);
    ReportFit(level.NumberOfIterations, level.NumberOfPairsKept, level.RMS, figures);
    levelFigures += (levelFigures.empty() ? "[" : ", ") + figures.Str();
  }
  json.AddRaw("levels", levelFigures + "]");
}

/** A binary registration (UnionOfSpheresBinaryImageRegistrationMethod) configured by --shrink,
 * --target, --no-surface-refine and the sphere registration's options. */
template <typename TMethod>
void
ConfigureBinaryRegistration(TMethod * method, const Arguments & args)
{
  if (args.Has("shrink"))
  {
    method->SetShrinkFactor(static_cast<unsigned int>(args.GetWholeNumber("shrink", 0, 1, 64)));
  }
  method->SetTargetNumberOfSpheres(
    static_cast<itk::SizeValueType>(args.GetWholeNumber("target", method->GetTargetNumberOfSpheres(), 0, 1e9)));
  if (args.Has("no-surface-refine"))
  {
    method->SetNumberOfSurfaceSamples(0);
  }
  ConfigureSphereRegistration(method->GetModifiableSphereRegistration(), args);
}

/** The figures of an updated binary registration. */
template <typename TMethod>
void
ReportBinaryFit(const TMethod * method, Json & json)
{
  const auto * spheres = method->GetSphereRegistration();
  json.Add("shrink", method->GetEffectiveShrinkFactor());
  json.Add("fixed_spheres", static_cast<double>(method->GetNumberOfFixedSpheres()));
  json.Add("moving_spheres", static_cast<double>(method->GetNumberOfMovingSpheres()));
  json.Add("model_seconds", method->GetModelSeconds());
  json.Add("register_seconds", method->GetRegistrationSeconds());
  json.Add("surface_fit_seconds", method->GetSurfaceFitSeconds());
  ReportFit(spheres->GetNumberOfIterations(), spheres->GetNumberOfPairsKept(), spheres->GetRMS(), json);
}

/** Coarse to fine (ConfigureGreyRegistration()), the levels' figures in `json`. */
template <typename TTransform>
typename TTransform::ConstPointer
RegisterGreyImages(const GreyImage * fixed, const GreyImage * moving, const Arguments & args, Json & json,
                   bool coarseOnly = false)
{
  auto method = itk::UnionOfSpheresImageRegistrationMethod<GreyImage, TTransform>::New();
  method->SetFixedImage(fixed);
  method->SetMovingImage(moving);
  ConfigureGreyRegistration(method.GetPointer(), args, coarseOnly);
  method->Update();
  ReportGreyLevels(method.GetPointer(), json);
  return method->GetTransform();
}

template <typename TTransform>
void
RegisterGrey(const Arguments & args, Json & json)
{
  const auto fixed = ReadImage<GreyImage>(args.Positionals()[0], args);
  const auto moving = ReadImage<GreyImage>(args.Positionals()[1], args);
  // With --refine, ITK's intensity registration polishes the binned images' result in place of the
  // full images' unions, in a tenth of the time their building takes.
  auto transform = RegisterGreyImages<TTransform>(fixed, moving, args, json, args.Has("refine"));
  if (args.Has("refine"))
  {
    // The spheres' transform as the start of ITK's v4 intensity registration.
    Json      spheres;
    Stopwatch watch;
    DescribeTransform(transform.GetPointer(), spheres);
    json.AddRaw("spheres_result", spheres.Str());
    transform = itk::RefineTransformByIntensity(fixed.GetPointer(), moving.GetPointer(), transform.GetPointer());
    json.Add("refine_seconds", watch.Seconds());
  }
  ReportTransform(transform.GetPointer(), args, json);
  if (args.Has("resampled"))
  {
    WriteResampled(fixed.GetPointer(), moving.GetPointer(), transform.GetPointer(), args.Get("resampled"));
  }
}

template <unsigned int VDimension, typename TTransform>
void
RegisterBinary(const Arguments & args, Json & json)
{
  using Method = itk::UnionOfSpheresBinaryImageRegistrationMethod<itk::Image<int, VDimension>, TTransform>;
  auto method = Method::New();
  for (unsigned int j = 0; j < 2; ++j)
  {
    const auto object = ReadObject<VDimension>(args.Positionals()[j], args);
    if (!itk::UnionOfSpheresImageStages::JointIntensityRange<itk::Image<int, VDimension>>({ object }).second)
    {
      throw std::invalid_argument(EmptyObjectMessage(args.Positionals()[j], args));
    }
    j == 0 ? method->SetFixedImage(object) : method->SetMovingImage(object);
  }
  ConfigureBinaryRegistration(method.GetPointer(), args);
  WatchProgress(method, "register");
  method->Update();
  ReportBinaryFit(method.GetPointer(), json);
  typename TTransform::ConstPointer transform = method->GetTransform();
  ReportTransform(transform.GetPointer(), args, json);
  if (args.Has("resampled"))
  {
    using Image = itk::Image<float, VDimension>;
    WriteResampled(ReadImage<Image>(args.Positionals()[0], args).GetPointer(),
                   ReadImage<Image>(args.Positionals()[1], args).GetPointer(),
                   transform.GetPointer(),
                   args.Get("resampled"));
  }
}

} // namespace


/** What `uos register --help` prints. */
const char * const registerUsage =
  "usage: uos register FIXED MOVING --transform rigid|similarity|affine [--out T.tfm]\n"
  "                   [--resampled OUT] [--refine] [--binary | --label V] [--shrink F]\n"
  "                   [--sphericity S | --target N] [--weights wp,ws,wf,wz] [--trim F]\n"
  "                   [--outlier-factor K]\n"
  "                   [--no-surface-refine] [--json]\n"
  "Registers two images by matching their unions of spheres, with no starting guess: moments,\n"
  "then matching, least-squares fit and trimming repeated, from every orientation the\n"
  "axes leave open (2D: a sweep of the rotation, each angle placed where like spheres vote).\n"
  "Grey 2D images (height fields; every start on the images binned F x F, --shrink F\n"
  "default 2, then one refinement on the full images) or, with --binary / --label V, the\n"
  "objects of 2D or 3D binary images: their unions built on the images binned F x F (x F)\n"
  "(--shrink F, default the least that leaves 300000 pixels) and simplified to --target N spheres (default\n"
  "4000), then the fit refined by closest points between the objects' boundary pixels where\n"
  "the two grids overlap. --weights as in uos match (wf does not apply: partners are the\n"
  "nearest by position, radius and height).\n"
  "  --sphericity S    (grey) how much the unions are simplified (default 0.65; up to 1, least)\n"
  "  --trim F          share of the matches with the largest residuals each fit leaves out\n"
  "                    (default 0.2, 0 to 0.9)\n"
  "  --outlier-factor K  each fit also leaves out matches more than K times the median\n"
  "                    residual off, down to half of them (default 2, at least 1; 0: off)\n"
  "  --no-surface-refine  (binary) the spheres' fit as it is, without the boundary fit\n"
  "  --out T.tfm       the transform as an ITK transform file\n"
  "  --resampled OUT   the moving image resampled onto the fixed grid\n"
  "  --refine          (grey) the binned images' result as the start of ITK's v4 intensity\n"
  "                    registration (mean squares, regular-step gradient descent) on the full\n"
  "                    images, in place of the full images' spheres (a third of the time; it\n"
  "                    ends at the mean squares optimum); spheres_result keeps the spheres' own\n"
  "                    transform\n"
  "  --json            matrix (row-major) and offset (x_moving = matrix * x_fixed + offset,\n"
  "                    ITK's convention), angle_degrees (2D), scale, iterations, pairs_kept,\n"
  "                    rms (mm), seconds per stage\n";

int
Register(int argc, char ** argv)
{
  Arguments args(
    argc, argv, 2, Join(registrationOptions, { { "transform" }, { "out" }, { "refine", true }, { "resampled" } }));
  if (args.Has("help"))
  {
    std::cout << registerUsage;
    return 0;
  }
  args.Expect(2);
  CheckOutputs({ args.Positionals()[0], args.Positionals()[1] }, { args.Get("out"), args.Get("resampled") });
  CheckImageWriter(args.Get("resampled"));
  CheckFileOutput(args.Get("out"));
  if (args.Has("out") && !itk::TransformIOFactoryTemplate<double>::CreateTransformIO(args.Get("out").c_str(),
                                                                                     itk::IOFileModeEnum::WriteMode))
  {
    throw std::invalid_argument("cannot write the output " + args.Get("out") +
                                ": no ITK transform writer takes its extension (give .tfm, .txt, .mat or .h5)");
  }
  const std::string kind = args.Get("transform", "rigid");
  if (kind != "rigid" && kind != "similarity" && kind != "affine")
  {
    throw std::invalid_argument("--transform takes rigid, similarity or affine");
  }
  const unsigned int dimension = ImageDimensionOf(args.Positionals()[0]);
  if (dimension != ImageDimensionOf(args.Positionals()[1]))
  {
    throw std::invalid_argument("the fixed and the moving image have different dimensions");
  }
  Json      json;
  Stopwatch total;
  json.Add("transform", kind);
  const bool binary = args.Has("binary") || args.Has("label");
  // Simplified grey unions register much faster.
  args.SetDefault("sphericity", "0.65");
  if (dimension == 2 && !binary)
  {
    kind == "rigid"        ? RegisterGrey<itk::Euler2DTransform<double>>(args, json)
    : kind == "similarity" ? RegisterGrey<itk::Similarity2DTransform<double>>(args, json)
                           : RegisterGrey<itk::AffineTransform<double, 2>>(args, json);
  }
  else if (dimension == 2)
  {
    kind == "rigid"        ? RegisterBinary<2, itk::Euler2DTransform<double>>(args, json)
    : kind == "similarity" ? RegisterBinary<2, itk::Similarity2DTransform<double>>(args, json)
                           : RegisterBinary<2, itk::AffineTransform<double, 2>>(args, json);
  }
  else if (dimension == 3 && binary)
  {
    kind == "rigid"        ? RegisterBinary<3, itk::VersorRigid3DTransform<double>>(args, json)
    : kind == "similarity" ? RegisterBinary<3, itk::Similarity3DTransform<double>>(args, json)
                           : RegisterBinary<3, itk::AffineTransform<double, 3>>(args, json);
  }
  else
  {
    throw std::invalid_argument("grey images must be 2D; 3D images register as binary shapes (--binary / --label)");
  }
  json.Add("seconds", total.Seconds());
  json.Print(std::cout, args.Has("json"));
  return 0;
}

namespace
{
/** (a + b) / 2, pixel by pixel, on a's grid. */
GreyImage::ConstPointer
Superimposed(const GreyImage * a, const GreyImage * b)
{
  auto out = GreyImage::New();
  out->CopyInformation(a);
  out->SetRegions(a->GetLargestPossibleRegion());
  out->Allocate();
  itk::ImageRegionConstIterator<GreyImage> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<GreyImage> ib(b, b->GetLargestPossibleRegion());
  for (itk::ImageRegionIterator<GreyImage> it(out, out->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it, ++ia, ++ib)
  {
    it.Set(0.5f * (ia.Get() + ib.Get()));
  }
  return out.GetPointer();
}

} // namespace

namespace
{
/** A point or vector of `dimension` entries as a JSON array. */
std::string
JsonArray(const std::array<double, 3> & values, unsigned int dimension)
{
  std::ostringstream text;
  text.precision(10);
  for (unsigned int d = 0; d < dimension; ++d)
  {
    text << (d ? ", " : "[") << values[d];
  }
  return text.str() + "]";
}

/** The image type of uos mirror: grey in 2D, an object's 0/1 voxels in 3D. */
template <unsigned int VDimension>
using MirrorInput = std::conditional_t<VDimension == 2, GreyImage, itk::Image<int, 3>>;

/** The image uos mirror works on: a 2D grey image, or the 3D object of --binary, --label or
 * --threshold (ReadObject()); a constant image or an empty object is refused. */
template <unsigned int VDimension>
typename MirrorInput<VDimension>::Pointer
ReadMirrorInput(const Arguments & args)
{
  using Image = MirrorInput<VDimension>;
  typename Image::Pointer image;
  if constexpr (VDimension == 2)
  {
    image = ReadImage<GreyImage>(args.Positionals()[0], args);
    const auto range = itk::UnionOfSpheresImageStages::JointIntensityRange<GreyImage>({ image });
    if (range.first == range.second)
    {
      throw std::invalid_argument("the image is constant (" + std::to_string(range.first) +
                                  "): every line through it is a symmetry line");
    }
  }
  else
  {
    if (!args.Has("binary") && !args.Has("label") && !args.Has("threshold"))
    {
      // Without a choice the object is every non-zero voxel: wrong for a grey volume (a CT in HU).
      const auto values = ReadImage<itk::Image<float, 3>>(args.Positionals()[0], args);
      for (itk::ImageRegionConstIterator<itk::Image<float, 3>> it(values, values->GetLargestPossibleRegion());
           !it.IsAtEnd();
           ++it)
      {
        if (it.Get() < 0.0f || it.Get() != std::floor(it.Get()))
        {
          throw std::invalid_argument(args.Positionals()[0] + " has negative or fractional values, as a grey volume " +
                                      "does: give --threshold T (a CT's bone: 300), --label V, or --binary for its " +
                                      "non-zero voxels");
        }
      }
    }
    image = ReadObject<3>(args.Positionals()[0], args);
    if (!itk::UnionOfSpheresImageStages::JointIntensityRange<Image>({ image }).second)
    {
      throw std::invalid_argument(EmptyObjectMessage(args.Positionals()[0], args));
    }
  }
  return image;
}

/** --overlay: the image with its reflection before and after the found motion (3D: an axial and
 * a coronal view of each). */
template <typename TImage, typename TMirror>
void
WriteMirrorOverlay(const TImage * image, const TMirror * mirror, const std::string & fileName)
{
  constexpr unsigned int                          VDimension = TImage::ImageDimension;
  const TImage *                                  reflected = mirror->GetReflectedImage();
  const auto                                      after = Resampled(reflected, mirror->GetTransform(), image);
  std::vector<itk::Image<float, 2>::ConstPointer> views;
  for (const unsigned int cut : VDimension == 2 ? std::vector<unsigned int>{ 2 } : std::vector<unsigned int>{ 2, 1 })
  {
    const auto view = MontageView<TImage>(image, cut);
    views.push_back(Superimposed(view, MontageView<TImage>(reflected, cut)));
    views.push_back(Superimposed(view, MontageView<TImage>(after, cut)));
  }
  WriteMontage(views, fileName);
}

/** uos mirror on a 2D grey image (VDimension 2) or a 3D object: the symmetry, the rigid motion
 * and (--overlay) the image and its reflection superimposed before and after, in 3D as an axial
 * and a coronal cut. */
template <unsigned int VDimension>
void
MirrorImage(const Arguments & args, unsigned int axis, Json & json)
{
  using Image = MirrorInput<VDimension>;
  const auto image = ReadMirrorInput<VDimension>(args);
  auto       mirror = itk::UnionOfSpheresMirrorSymmetry<Image>::New();
  mirror->SetInput(image);
  mirror->SetMirrorAxis(axis);
  mirror->SetSplitObjects(args.Has("split"));
  if constexpr (VDimension == 2)
  {
    ConfigureGreyRegistration(mirror->GetModifiableRegistration(), args);
  }
  else
  {
    ConfigureBinaryRegistration(mirror->GetModifiableRegistration(), args);
  }
  WatchProgress(mirror, "mirror");
  mirror->Update();
  if constexpr (VDimension == 2)
  {
    ReportGreyLevels(mirror->GetRegistration(), json);
  }
  else
  {
    ReportBinaryFit(mirror->GetRegistration(), json);
  }
  const auto & plane = mirror->GetSymmetryPlane();
  if constexpr (VDimension == 2)
  {
    // The line's angle from the image axis it would follow if the image were symmetric as it lies.
    const auto & direction = image->GetDirection();
    const double along[2] = { direction[0][1 - axis], direction[1][1 - axis] };
    const double line[2] = { -plane.Normal[1], plane.Normal[0] };
    double       angle = std::atan2(along[0] * line[1] - along[1] * line[0], along[0] * line[0] + along[1] * line[1]) *
                   180.0 / itk::Math::pi;
    angle = angle > 90.0 ? angle - 180.0 : angle <= -90.0 ? angle + 180.0 : angle;
    json.Add("symmetry_angle_degrees", angle);
  }
  json.AddRaw("symmetry_normal", JsonArray(plane.Normal, VDimension));
  json.AddRaw("symmetry_point", JsonArray(plane.Point, VDimension));
  ReportTransform(mirror->GetTransform(), args, json);
  if constexpr (VDimension == 3)
  {
    // The turn of the rigid motion: with --split, how far one object is turned against the mirror
    // image of the other.
    const auto & matrix = mirror->GetTransform()->GetMatrix();
    const double cosine = 0.5 * (matrix[0][0] + matrix[1][1] + matrix[2][2] - 1.0);
    json.Add("rotation_degrees", std::acos(std::max(-1.0, std::min(1.0, cosine))) * 180.0 / itk::Math::pi);
  }
  if (args.Has("overlay"))
  {
    WriteMirrorOverlay(image.GetPointer(), mirror.GetPointer(), args.Get("overlay"));
  }
}
} // namespace


/** What `uos mirror --help` prints. */
const char * const mirrorUsage =
  "usage: uos mirror IMAGE [--axis x|y|z] [--overlay FILE.png] [--shrink F] [--trim F]\n"
  "                 [--outlier-factor K] [2D: --sphericity S] [3D: --threshold T | --label V | --binary]\n"
  "                 [3D: --target N] [3D: --split] [--json]\n"
  "Finds the mirror symmetry of an image (one half of a head or pelvis against the other, one leg\n"
  "against the other): reflects the image about its centre plane across --axis (default x, the\n"
  "image's first axis: left-right in a DICOM volume), registers the image to its reflection with a\n"
  "rigid transform by matching their spheres, and reports the symmetry plane (a line in 2D) and\n"
  "the rigid motion that brings one side onto the other. A 2D image is registered as a grey\n"
  "image (options as uos register); a 3D one as its object (options as uos register --binary):\n"
  "its non-zero voxels (--binary, the default), those of --label V, or those above\n"
  "--threshold T (a CT's bone: --threshold 300).\n"
  "  --split  (3D) two separate objects (two legs): the one on the low side of the axis is\n"
  "          registered to the mirror image of the other; the motion is their rigid difference\n"
  "          (rotation_degrees: its turn), the plane the one that best maps one onto the other\n"
  "  --overlay FILE.png  the image and its reflection superimposed, before and after (3D: an\n"
  "          axial and a coronal cut through the middle)\n"
  "  --json  symmetry_normal (unit) and symmetry_point (on the plane, physical), 2D also\n"
  "          symmetry_angle_degrees (the line's angle from the image's y axis, or x axis with\n"
  "          --axis y), matrix, offset and angle_degrees (2D) of the rigid motion (fixed: the\n"
  "          image, moving: the reflection), the registration's figures and seconds\n";

int
Mirror(int argc, char ** argv)
{
  Arguments args(
    argc, argv, 2, Join(registrationOptions, { { "axis" }, { "overlay" }, { "threshold" }, { "split", true } }));
  if (args.Has("help"))
  {
    std::cout << mirrorUsage;
    return 0;
  }
  args.Expect(1);
  CheckOutputs({ args.Positionals()[0] }, { args.Get("overlay") });
  CheckImageWriter(args.Get("overlay"));
  args.SetDefault("sphericity", "0.65");
  const unsigned int dimension = ImageDimensionOf(args.Positionals()[0]);
  const std::string  axisName = args.Get("axis", "x");
  const unsigned int axis = axisName == "x" ? 0 : axisName == "y" ? 1 : axisName == "z" ? 2 : 3;
  if (axis >= dimension)
  {
    throw std::invalid_argument(dimension == 2 ? "--axis takes x or y" : "--axis takes x, y or z");
  }
  Json      json;
  Stopwatch total;
  if (dimension == 2)
  {
    MirrorImage<2>(args, axis, json);
  }
  else
  {
    MirrorImage<3>(args, axis, json);
  }
  json.Add("seconds", total.Seconds());
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
