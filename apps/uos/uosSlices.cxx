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
// uos slices (upsampling a volume or DICOM series between its slices) and uos evaluate (the
// leave-out protocol: UoS against linear interpolation on slices whose truth is known).

#include "itkDiffeomorphicDemonsRegistrationFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkWarpImageFilter.h"
#include "itkUnionOfSpheresColorSliceInterpolationImageFilter.h"
#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"
#include "uosCommon.h"
#include "itksys/SystemTools.hxx"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace uos
{
namespace
{
using SliceFilter = itk::UnionOfSpheresSliceInterpolationImageFilter<Volume>;

const OptionTable sliceOptions{ { "factor" },
                                { "spacing" },
                                { "axis" },
                                { "labels", true },
                                { "sphericity" },
                                { "height-scale" },
                                { "median" },
                                { "weights" },
                                { "candidates" },
                                { "bottom-stride" },
                                { "cross-fade-limit" },
                                { "pixel-tracking", true },
                                { "field-levels" },
                                { "field-iterations" },
                                { "field-smoothing" },
                                { "no-sphere-samples", true } };

} // namespace

const OptionTable &
SliceOptions()
{
  return sliceOptions;
}

namespace
{
/** Sets the options of the command line on a slice filter (--axis, --labels, --sphericity,
 * --height-scale, --bottom-stride, --median, --weights, --candidates, --cross-fade-limit,
 * --pixel-tracking, --field-*, --no-sphere-samples). */
void
ConfigureSliceFilter(const Arguments & args, SliceFilter * filter)
{
  filter->SetSliceAxis(static_cast<unsigned int>(args.GetWholeNumber("axis", 2, 0, 2)));
  filter->SetLabelMode(args.Has("labels"));
  filter->SetRenderMode(args.Has("pixel-tracking") ? itk::UnionOfSpheresRenderMode::PixelTracking
                                                   : itk::UnionOfSpheresRenderMode::CorrespondenceField);
  itk::HeightFieldModelOptions model = filter->GetModelOptions();
  model.Sphericity = SphericityOption(args, model.Sphericity);
  model.HeightScale = args.GetNumberAtLeast("height-scale", model.HeightScale, 0.0);
  model.BottomSampleStride =
    static_cast<unsigned int>(args.GetWholeNumber("bottom-stride", model.BottomSampleStride, 1, 1024));
  filter->SetModelOptions(model);
  // The slice filter's own matching defaults unless the command line sets them.
  itk::MatchingOptions matching = ParseMatchingOptions(args, filter->GetMatchingOptions());
  matching.CrossFadeLimit = args.GetNumber("cross-fade-limit", matching.CrossFadeLimit);
  filter->SetMatchingOptions(matching);
  itk::CorrespondenceFieldOptions field = filter->GetFieldOptions();
  field.Levels = static_cast<unsigned int>(args.GetWholeNumber("field-levels", field.Levels, 1, 16));
  field.Iterations = static_cast<unsigned int>(args.GetWholeNumber("field-iterations", field.Iterations, 0, 10000));
  filter->SetFieldOptions(field);
  const double smoothing = args.GetNumber("field-smoothing", filter->GetFieldSmoothingScale());
  if (!(smoothing > 0) || !std::isfinite(smoothing))
  {
    throw std::invalid_argument("--field-smoothing takes a positive length in mm");
  }
  filter->SetFieldSmoothingScale(smoothing);
  filter->SetUseSphereSamples(!args.Has("no-sphere-samples"));
  filter->SetDisplacementMedianRadius(static_cast<unsigned int>(args.GetWholeNumber("median", 2, 0, 50)));
}

/** The slice filter of `input` with the options of the command line. */
SliceFilter::Pointer
MakeSliceFilter(const Arguments & args, const Volume * input)
{
  auto filter = SliceFilter::New();
  filter->SetInput(input);
  ConfigureSliceFilter(args, filter);
  const SliceFilter * watched = filter;
  WatchProgress(filter, "slices", [watched](double progress) {
    const auto pairs = watched->GetInput()->GetLargestPossibleRegion().GetSize(watched->GetSliceAxis()) - 1;
    return std::to_string(std::lround(progress * static_cast<double>(pairs))) + "/" + std::to_string(pairs) + " pairs";
  });
  return filter;
}

/** --factor N or --spacing S on a slice filter. */
void
SetSliceFactor(const Arguments & args, SliceFilter * filter)
{
  if (args.Has("factor") == args.Has("spacing"))
  {
    throw std::invalid_argument("give one of --factor N or --spacing S");
  }
  if (args.Has("factor"))
  {
    const double factor = args.GetWholeNumber("factor", 0, 1, MaximumSliceFactor);
    filter->SetNumberOfIntermediateSlices(static_cast<unsigned int>(factor) - 1);
    return;
  }
  const double spacing = args.GetNumber("spacing", 0);
  if (!(spacing > 0))
  {
    throw std::invalid_argument("--spacing takes a positive spacing in mm");
  }
  filter->SetOutputSliceSpacing(spacing);
}

/** Throws unless `path` is a DICOM directory or a file format that holds volumes and that an ITK
 * image writer takes: a PNG, JPEG or BMP file would keep one slice of the result. */
void
CheckVolumeFormat(const std::string & path)
{
  if (VolumeIO::IsDicomDirectoryPath(path))
  {
    return;
  }
  const std::string extension = itksys::SystemTools::LowerCase(itksys::SystemTools::GetFilenameLastExtension(path));
  for (const char * flat : { ".png", ".jpg", ".jpeg", ".bmp" })
  {
    if (extension == flat)
    {
      throw std::invalid_argument("the output " + path + " is a 2D format, which would keep one slice of the volume; " +
                                  "write a volume format (.nii.gz, .mha, .nrrd) or a DICOM directory");
    }
  }
  CheckImageWriter(path);
}

/** Throws when --spacing asks for more than MaximumSliceFactor new slices per gap, or the output
 * would not fit in --max-memory. */
void
CheckSliceRequest(const Arguments & args, SliceFilter * filter)
{
  filter->UpdateOutputInformation();
  if (filter->GetSliceFactor() > MaximumSliceFactor)
  {
    throw std::invalid_argument("--spacing " + std::to_string(filter->GetOutputSliceSpacing()) +
                                " asks for a slice factor of " + std::to_string(filter->GetSliceFactor()) +
                                "; at most " + std::to_string(static_cast<int>(MaximumSliceFactor)));
  }
  // Measured on a 256 x 256 x 54 CT at factors 2 to 8: peak = about 8 bytes per output voxel (the
  // output, its written copy) and 30 per input voxel (slice models, fields); rounded up.
  const auto & size = filter->GetOutput()->GetLargestPossibleRegion().GetSize();
  const double outputVoxels =
    static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  const double inputVoxels = static_cast<double>(filter->GetInput()->GetLargestPossibleRegion().GetNumberOfPixels());
  CheckMemory(args,
              12.0 * outputVoxels + 32.0 * inputVoxels,
              "the output of " + std::to_string(size[0]) + " x " + std::to_string(size[1]) + " x " +
                std::to_string(size[2]) + " voxels");
}

/** Whether a file (not a DICOM directory) holds a volume of 8-bit RGB pixels. */
bool
IsColourVolumeFile(const std::string & path)
{
  if (VolumeIO::IsDicomDirectoryPath(path))
  {
    return false;
  }
  CheckImageFileIsWhole(path);
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
  if (!io)
  {
    return false;
  }
  io->SetFileName(path);
  io->ReadImageInformation();
  // A 2D file goes on to ReadVolume(), which refuses it.
  return io->GetNumberOfDimensions() >= 3 && io->GetNumberOfComponents() == 3 &&
         io->GetComponentType() == itk::IOComponentEnum::UCHAR;
}

/** uos slices on an 8-bit RGB volume: the correspondence from its luminance, every channel
 * carried along it. */
int
ColourSlices(const Arguments & args)
{
  if (args.Has("labels") || args.Has("pixel-tracking") || args.Has("sagittal"))
  {
    throw std::invalid_argument("--labels, --pixel-tracking and --sagittal take grey volumes; colour volumes are "
                                "interpolated along the correspondence fields of their luminance");
  }
  using ColourVolume = itk::Image<itk::RGBPixel<unsigned char>, 3>;
  auto filter = itk::UnionOfSpheresColorSliceInterpolationImageFilter<ColourVolume>::New();
  filter->SetInput(ReadImage<ColourVolume>(args.Positionals()[0], args));
  ConfigureSliceFilter(args, filter->GetModifiableSliceInterpolator());
  SetSliceFactor(args, filter->GetModifiableSliceInterpolator());
  filter->UpdateOutputInformation();
  CheckSliceRequest(args, filter->GetModifiableSliceInterpolator());
  WatchProgress(filter, "slices");
  Stopwatch watch;
  filter->Update();
  const double seconds = watch.Seconds();
  WriteImage(filter->GetOutput(), args.Positionals()[1]);

  const SliceFilter * inner = filter->GetSliceInterpolator();
  Json                json;
  json.Add("colour", "rgb");
  json.Add("factor", inner->GetSliceFactor());
  json.Add("output_spacing", filter->GetOutput()->GetSpacing()[inner->GetSliceAxis()]);
  json.Add("seconds", seconds);
  json.Add("peak_mb", PeakMemoryMB());
  json.Print(std::cout, args.Has("json"));
  return 0;
}

/** ITK's linear resampling of `input` onto `grid`: between slices, the linear blend. */
Volume::Pointer
LinearOnto(const Volume * input, const Volume * grid)
{
  const auto resampler = itk::ResampleImageFilter<Volume, Volume>::New();
  resampler->SetInput(input);
  resampler->SetOutputParametersFromImage(grid);
  resampler->SetInterpolator(itk::LinearInterpolateImageFunction<Volume, double>::New());
  resampler->Update();
  return resampler->GetOutput();
}

/** The in-plane axes of slices across `axis`, in order. */
std::array<unsigned int, 2>
InPlaneAxes(unsigned int axis)
{
  return { { axis == 0 ? 1u : 0u, axis == 2 ? 1u : 2u } };
}

/** Slice `index` across `axis` as plain floats (buffer order of the in-plane axes). */
itk::PlaneImage
PlaneOf(const Volume * volume, unsigned int axis, itk::IndexValueType index)
{
  const auto      axes = InPlaneAxes(axis);
  auto            region = volume->GetLargestPossibleRegion();
  itk::PlaneImage plane;
  plane.Width = region.GetSize(axes[0]);
  plane.Height = region.GetSize(axes[1]);
  plane.Pixels.resize(plane.Width * plane.Height);
  region.SetIndex(axis, index);
  region.SetSize(axis, 1);
  const auto first = region.GetIndex();
  for (itk::ImageRegionConstIterator<Volume> it(volume, region); !it.IsAtEnd(); ++it)
  {
    const auto & at = it.GetIndex();
    plane.Pixels[static_cast<std::size_t>(at[axes[0]] - first[axes[0]]) +
                 plane.Width * static_cast<std::size_t>(at[axes[1]] - first[axes[1]])] = it.Get();
  }
  return plane;
}

/** Writes a plane into slice `index` across `axis` of `volume`. */
void
SetPlane(Volume * volume, unsigned int axis, itk::IndexValueType index, const itk::PlaneImage & plane)
{
  const auto axes = InPlaneAxes(axis);
  auto       region = volume->GetLargestPossibleRegion();
  region.SetIndex(axis, index);
  region.SetSize(axis, 1);
  const auto first = region.GetIndex();
  for (itk::ImageRegionIterator<Volume> it(volume, region); !it.IsAtEnd(); ++it)
  {
    const auto & at = it.GetIndex();
    it.Set(plane.Pixels[static_cast<std::size_t>(at[axes[0]] - first[axes[0]]) +
                        plane.Width * static_cast<std::size_t>(at[axes[1]] - first[axes[1]])]);
  }
}

/** A baseline of slice interpolation: `sparse` upsampled onto `grid` (sparse's slices every
 * `factor` output slices), each new slice made by `render(planes, k, t)` from the planes of
 * `sparse` (k: the pair of planes k and k + 1). */
template <typename TRender>
Volume::Pointer
UpsampleBy(const Volume * sparse, const Volume * grid, unsigned int axis, itk::IndexValueType factor,
           const TRender & render)
{
  auto output = Volume::New();
  output->CopyInformation(grid);
  output->SetRegions(grid->GetLargestPossibleRegion());
  output->Allocate();
  const itk::IndexValueType    sparseFirst = sparse->GetLargestPossibleRegion().GetIndex(axis);
  const itk::IndexValueType    outputFirst = grid->GetLargestPossibleRegion().GetIndex(axis);
  std::vector<itk::PlaneImage> planes(sparse->GetLargestPossibleRegion().GetSize(axis));
  for (std::size_t k = 0; k < planes.size(); ++k)
  {
    planes[k] = PlaneOf(sparse, axis, sparseFirst + static_cast<itk::IndexValueType>(k));
    SetPlane(output, axis, outputFirst + static_cast<itk::IndexValueType>(k) * factor, planes[k]);
  }
  for (std::size_t k = 0; k + 1 < planes.size(); ++k)
  {
    for (itk::IndexValueType j = 1; j < factor; ++j)
    {
      SetPlane(output,
               axis,
               outputFirst + static_cast<itk::IndexValueType>(k) * factor + j,
               render(planes, k, static_cast<double>(j) / static_cast<double>(factor)));
    }
  }
  return output;
}

/** Catmull-Rom across slices, no registration (linear in the first and last gap). */
Volume::Pointer
CubicAcrossSlicesOnto(const Volume * sparse, const Volume * grid, unsigned int axis, itk::IndexValueType factor)
{
  itk::PlaneField still;
  return UpsampleBy(
    sparse, grid, axis, factor, [&](const std::vector<itk::PlaneImage> & planes, std::size_t k, double t) {
      const itk::PlaneImage & a = planes[k];
      if (still.X.size() != a.Pixels.size())
      {
        still.Width = a.Width;
        still.Height = a.Height;
        still.X.assign(a.Pixels.size(), 0.0f);
        still.Y = still.X;
      }
      if (k == 0 || k + 2 == planes.size())
      {
        return itk::RenderAlongField(a, planes[k + 1], still, t);
      }
      return itk::RenderAlongField(a, planes[k + 1], still, t, false, &planes[k - 1], &still, &planes[k + 2], &still);
    });
}

/** Registration-based interpolation as an ITK user builds it: ITK's diffeomorphic demons (50
 * iterations, field sigma 1.5) from each slice to the next, then both slices warped part-way along
 * the field by ITK's WarpImageFilter (linear) and blended. */
Volume::Pointer
DemonsOnto(const Volume * sparse, const Volume * grid, unsigned int axis, itk::IndexValueType factor)
{
  using Plane = itk::Image<float, 2>;
  using Field = itk::Image<itk::Vector<float, 2>, 2>;
  const auto axes = InPlaneAxes(axis);
  const auto toImage = [&](const itk::PlaneImage & plane) {
    auto image = Plane::New();
    image->SetRegions(Plane::SizeType{ { plane.Width, plane.Height } });
    image->SetSpacing(itk::Vector<double, 2>{
      std::array<double, 2>{ sparse->GetSpacing()[axes[0]], sparse->GetSpacing()[axes[1]] }.data() });
    image->Allocate();
    std::copy(plane.Pixels.begin(), plane.Pixels.end(), image->GetBufferPointer());
    return image;
  };
  // image(x + scale * field(x)), ITK's warp with its default linear interpolation.
  const auto warp = [](const Plane * image, const Field * field, float scale) {
    auto scaled = Field::New();
    scaled->CopyInformation(field);
    scaled->SetRegions(field->GetLargestPossibleRegion());
    scaled->Allocate();
    const auto count = field->GetLargestPossibleRegion().GetNumberOfPixels();
    for (itk::SizeValueType p = 0; p < count; ++p)
    {
      scaled->GetBufferPointer()[p] = field->GetBufferPointer()[p] * scale;
    }
    const auto warper = itk::WarpImageFilter<Plane, Plane, Field>::New();
    warper->SetInput(image);
    warper->SetDisplacementField(scaled);
    warper->SetOutputParametersFromImage(image);
    // Outside the slice, its darkest value (air), not 0 (which is soft tissue in CT).
    warper->SetEdgePaddingValue(*std::min_element(
      image->GetBufferPointer(), image->GetBufferPointer() + image->GetLargestPossibleRegion().GetNumberOfPixels()));
    warper->Update();
    return Plane::Pointer(warper->GetOutput());
  };
  std::size_t    fieldPair = ~std::size_t{ 0 };
  Field::Pointer field;
  Plane::Pointer imageA;
  Plane::Pointer imageB;
  return UpsampleBy(
    sparse, grid, axis, factor, [&](const std::vector<itk::PlaneImage> & planes, std::size_t k, double t) {
      if (k != fieldPair)
      {
        imageA = toImage(planes[k]);
        imageB = toImage(planes[k + 1]);
        const auto demons = itk::DiffeomorphicDemonsRegistrationFilter<Plane, Plane, Field>::New();
        demons->SetFixedImage(imageA);
        demons->SetMovingImage(imageB);
        demons->SetNumberOfIterations(50);
        demons->SetStandardDeviations(1.5);
        demons->Update();
        field = demons->GetOutput();
        fieldPair = k;
      }
      // A(x) matches B(x + d(x)): at t, A from x - t d(x) and B from x + (1 - t) d(x).
      const auto      fromA = warp(imageA, field, static_cast<float>(-t));
      const auto      fromB = warp(imageB, field, static_cast<float>(1.0 - t));
      itk::PlaneImage frame = planes[k];
      for (std::size_t p = 0; p < frame.Pixels.size(); ++p)
      {
        frame.Pixels[p] =
          static_cast<float>((1.0 - t) * fromA->GetBufferPointer()[p] + t * fromB->GetBufferPointer()[p]);
      }
      return frame;
    });
}

/** Slice `index` across `axis` as a 2D image at the volume's physical scale (rows: the other axes). */
itk::Image<float, 2>::Pointer
SliceOf(const Volume * volume, unsigned int axis, itk::IndexValueType index)
{
  using Frame = itk::Image<float, 2>;
  const unsigned int axes[2] = { axis == 0 ? 1u : 0u, axis == 2 ? 1u : 2u };
  auto               region = volume->GetLargestPossibleRegion();
  auto               frame = Frame::New();
  Frame::SpacingType spacing;
  for (unsigned int d = 0; d < 2; ++d)
  {
    spacing[d] = volume->GetSpacing()[axes[d]];
  }
  frame->SetRegions(Frame::SizeType{ { region.GetSize(axes[0]), region.GetSize(axes[1]) } });
  frame->SetSpacing(spacing);
  frame->Allocate();
  region.SetIndex(axis, index);
  region.SetSize(axis, 1);
  const auto begin = volume->GetLargestPossibleRegion().GetIndex();
  const auto rows = static_cast<itk::IndexValueType>(region.GetSize(axes[1]));
  for (itk::ImageRegionConstIterator<Volume> it(volume, region); !it.IsAtEnd(); ++it)
  {
    // The last axis runs upwards in the picture.
    const auto & at = it.GetIndex();
    frame->SetPixel({ { at[axes[0]] - begin[axes[0]], rows - 1 - (at[axes[1]] - begin[axes[1]]) } }, it.Get());
  }
  return frame;
}

/** A frame resampled to square pixels of its finest spacing, so that the picture has the right shape. */
itk::Image<float, 2>::ConstPointer
SquarePixels(const itk::Image<float, 2> * frame)
{
  using Frame = itk::Image<float, 2>;
  const double    finest = std::min(frame->GetSpacing()[0], frame->GetSpacing()[1]);
  Frame::SizeType size;
  for (unsigned int d = 0; d < 2; ++d)
  {
    size[d] = static_cast<itk::SizeValueType>(
      std::lround(static_cast<double>(frame->GetLargestPossibleRegion().GetSize(d)) * frame->GetSpacing()[d] / finest));
  }
  const auto resampler = itk::ResampleImageFilter<Frame, Frame>::New();
  resampler->SetInput(frame);
  resampler->SetSize(size);
  resampler->SetOutputSpacing(finest);
  resampler->SetOutputOrigin(frame->GetOrigin());
  resampler->Update();
  return resampler->GetOutput();
}

/** Per-slice SSIM (Gaussian window sigma 1.5, 11 x 11, K1 = 0.01, K2 = 0.03, dynamic range `range`),
 * averaged over the pixels whose window lies inside the slice (as scikit-image does). */
double
StructuralSimilarity(const itk::Image<float, 2> * x, const itk::Image<float, 2> * y, double range)
{
  const auto     size = x->GetLargestPossibleRegion().GetSize();
  const long     width = static_cast<long>(size[0]);
  const long     height = static_cast<long>(size[1]);
  constexpr long radius = 5;
  if (width <= 2 * radius || height <= 2 * radius)
  {
    throw std::invalid_argument("slices must be larger than 11 x 11 for SSIM");
  }
  double weights[2 * radius + 1];
  double total = 0;
  for (long k = -radius; k <= radius; ++k)
  {
    total += weights[k + radius] = std::exp(-0.5 * static_cast<double>(k * k) / (1.5 * 1.5));
  }
  for (double & w : weights)
  {
    w /= total;
  }
  const float * px = x->GetBufferPointer();
  const float * py = y->GetBufferPointer();
  // Separable filtering of x, y, x^2, y^2, xy: rows first, then columns over the inner pixels.
  const auto smooth = [&](const auto & value) {
    std::vector<double> rows(static_cast<std::size_t>(width * height), 0.0);
    for (long j = 0; j < height; ++j)
    {
      for (long i = radius; i < width - radius; ++i)
      {
        double sum = 0;
        for (long k = -radius; k <= radius; ++k)
        {
          sum += weights[k + radius] * value(j * width + i + k);
        }
        rows[static_cast<std::size_t>(j * width + i)] = sum;
      }
    }
    std::vector<double> result(static_cast<std::size_t>(width * height), 0.0);
    for (long j = radius; j < height - radius; ++j)
    {
      for (long i = radius; i < width - radius; ++i)
      {
        double sum = 0;
        for (long k = -radius; k <= radius; ++k)
        {
          sum += weights[k + radius] * rows[static_cast<std::size_t>((j + k) * width + i)];
        }
        result[static_cast<std::size_t>(j * width + i)] = sum;
      }
    }
    return result;
  };
  const auto   mx = smooth([px](long o) { return static_cast<double>(px[o]); });
  const auto   my = smooth([py](long o) { return static_cast<double>(py[o]); });
  const auto   xx = smooth([px](long o) { return static_cast<double>(px[o]) * px[o]; });
  const auto   yy = smooth([py](long o) { return static_cast<double>(py[o]) * py[o]; });
  const auto   xy = smooth([px, py](long o) { return static_cast<double>(px[o]) * py[o]; });
  const double c1 = (0.01 * range) * (0.01 * range);
  const double c2 = (0.03 * range) * (0.03 * range);
  double       sum = 0;
  for (long j = radius; j < height - radius; ++j)
  {
    for (long i = radius; i < width - radius; ++i)
    {
      const auto   o = static_cast<std::size_t>(j * width + i);
      const double vx = xx[o] - mx[o] * mx[o];
      const double vy = yy[o] - my[o] * my[o];
      const double cxy = xy[o] - mx[o] * my[o];
      sum += (2 * mx[o] * my[o] + c1) * (2 * cxy + c2) / ((mx[o] * mx[o] + my[o] * my[o] + c1) * (vx + vy + c2));
    }
  }
  return sum / static_cast<double>((width - 2 * radius) * (height - 2 * radius));
}

/** Scores of rebuilt slices against the truth. */
struct Scores
{
  double                               SquaredError{ 0 };
  double                               AbsoluteError{ 0 };
  double                               Voxels{ 0 };
  double                               Similarity{ 0 };
  double                               Slices{ 0 };
  std::map<int, std::array<double, 3>> Overlap{}; // label -> (both, in truth, in result)
  double                               InventedVoxels{ 0 };
  std::vector<float>                   AbsoluteErrors{};

  void
  AddSlice(const itk::Image<float, 2> * truth, const itk::Image<float, 2> * result, double range, bool labels,
           const std::set<int> & bracketingLabels)
  {
    itk::ImageRegionConstIterator<itk::Image<float, 2>> t(truth, truth->GetLargestPossibleRegion());
    itk::ImageRegionConstIterator<itk::Image<float, 2>> r(result, result->GetLargestPossibleRegion());
    for (; !t.IsAtEnd(); ++t, ++r)
    {
      const double d = static_cast<double>(r.Get()) - t.Get();
      SquaredError += d * d;
      AbsoluteError += std::abs(d);
      ++Voxels;
      if (!labels)
      {
        AbsoluteErrors.push_back(static_cast<float>(std::abs(d)));
      }
      else
      {
        const int truthLabel = static_cast<int>(std::lround(t.Get()));
        const int resultLabel = static_cast<int>(std::lround(r.Get()));
        Overlap[truthLabel][1] += 1;
        Overlap[resultLabel][2] += 1;
        Overlap[truthLabel][0] += truthLabel == resultLabel ? 1 : 0;
        InventedVoxels += resultLabel != 0 && bracketingLabels.count(resultLabel) == 0 ? 1 : 0;
      }
    }
    if (!labels)
    {
      Similarity += StructuralSimilarity(truth, result, range);
    }
    ++Slices;
  }

  void
  Report(Json & json, const std::string & prefix, double range, bool labels, double seconds) const
  {
    if (labels)
    {
      double      sum = 0;
      int         count = 0;
      std::string perLabel = "{";
      for (const auto & entry : Overlap)
      {
        if (entry.first == 0 || entry.second[1] == 0)
        {
          continue;
        }
        const double dice = 2 * entry.second[0] / (entry.second[1] + entry.second[2]);
        perLabel += (count ? ", \"" : "\"") + std::to_string(entry.first) + "\": " + std::to_string(dice);
        sum += dice;
        ++count;
      }
      json.AddRaw(prefix + "dice", perLabel + "}");
      json.Add(prefix + "mean_dice", count ? sum / count : 0.0);
      json.Add(prefix + "invented_voxels", InventedVoxels);
    }
    else
    {
      json.Add(prefix + "psnr", 10 * std::log10(range * range / (SquaredError / Voxels)));
      json.Add(prefix + "ssim", Similarity / Slices);
      json.Add(prefix + "mae", AbsoluteError / Voxels);
      std::vector<float> errors = AbsoluteErrors;
      const auto at = errors.begin() + static_cast<std::ptrdiff_t>(0.999 * static_cast<double>(errors.size() - 1));
      std::nth_element(errors.begin(), at, errors.end());
      json.Add(prefix + "p999_abs_error", *at);
    }
    json.Add(prefix + "seconds", seconds);
  }
};

std::set<int>
LabelsOf(const itk::Image<float, 2> * slice)
{
  std::set<int> labels;
  for (itk::ImageRegionConstIterator<itk::Image<float, 2>> it(slice, slice->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    labels.insert(static_cast<int>(std::lround(it.Get())));
  }
  return labels;
}

} // namespace

int
Slices(int argc, char ** argv)
{
  Arguments args(argc, argv, 2, Join(sliceOptions, { { "sagittal" } }));
  if (args.Has("help"))
  {
    std::cout << "usage: uos slices IN OUT (--factor N | --spacing S) [--axis A] [--labels] [--sagittal FILE.png]\n"
                 "                  [--sphericity S] [--height-scale H] [--median R] [--weights wp,ws,wf,wz]\n"
                 "                  [--candidates K] [--bottom-stride N] [--cross-fade-limit L] [--pixel-tracking]\n"
                 "                  [--field-levels N] [--field-iterations N] [--field-smoothing MM]\n"
                 "                  [--no-sphere-samples] [--json]\n\n"
                 "New slices between the slices of a volume. IN: a volume file or a DICOM series directory;\n"
                 "an 8-bit RGB volume file is interpolated along the correspondence of its luminance.\n"
                 "OUT: any ITK image file, or a directory for a DICOM series (new series, patient and study kept).\n"
                 "--factor N: N - 1 new slices per gap. --spacing S: the nearest whole factor to that spacing.\n"
                 "--axis A: the axis across the slices (default 2). --labels: a label volume, shapes interpolated.\n"
                 "--sagittal FILE.png: a slice across the new slices (the middle one along axis 0, or 1 when A is 0),\n"
                 "linear interpolation on the left, UoS on the right.\n"
                 "--no-sphere-samples: each field from zero, refined by the slices alone (no unions): what the\n"
                 "spheres add, for comparison.\n";
    return 0;
  }
  args.Expect(2);
  CheckOutputs({ args.Positionals()[0] }, { args.Positionals()[1], args.Get("sagittal") });
  CheckVolumeFormat(args.Positionals()[1]);
  CheckImageWriter(args.Get("sagittal"));
  VolumeIO::CheckVolumeOutput(args.Positionals()[1]);
  if (IsColourVolumeFile(args.Positionals()[0]))
  {
    return ColourSlices(args);
  }
  CheckImageFits(args, args.Positionals()[0], sizeof(Volume::PixelType));
  VolumeIO::VolumeFile input = ReadCheckedVolume(args.Positionals()[0]);
  auto                 filter = MakeSliceFilter(args, input.Image);
  SetSliceFactor(args, filter);
  CheckSliceRequest(args, filter);
  Stopwatch watch;
  filter->Update();
  const double       seconds = watch.Seconds();
  const unsigned int axis = filter->GetSliceAxis();
  const auto         factor = filter->GetSliceFactor();
  Volume::Pointer    output = filter->GetOutput();
  const auto         inSize = input.Image->GetLargestPossibleRegion().GetSize();
  const auto         outSize = output->GetLargestPossibleRegion().GetSize();
  Json               json;
  json.AddRaw("input_size",
              "[" + std::to_string(inSize[0]) + ", " + std::to_string(inSize[1]) + ", " + std::to_string(inSize[2]) +
                "]");
  json.AddRaw("output_size",
              "[" + std::to_string(outSize[0]) + ", " + std::to_string(outSize[1]) + ", " + std::to_string(outSize[2]) +
                "]");
  json.Add("factor", factor);
  json.Add("output_spacing", output->GetSpacing()[axis]);
  json.Add("slice_models", static_cast<double>(filter->GetNumberOfSliceModels()));
  json.Add("seconds", seconds);
  json.Add("model_seconds", filter->GetModelSeconds());
  json.Add("match_seconds", filter->GetMatchSeconds());
  json.Add("field_seconds", filter->GetFieldSeconds());
  json.Add("render_seconds", filter->GetRenderSeconds());
  // The input is not needed for writing (unless for the sagittal view): freed first, so that the
  // written copy of the output does not add to it.
  output->DisconnectPipeline();
  filter = nullptr;
  if (!args.Has("sagittal"))
  {
    input.Image = nullptr;
  }
  // DICOM slices along the slice axis that are input slices are acquired; the others are made.
  std::vector<bool> acquired(outSize[2], false);
  for (std::size_t k = 0; axis == 2 && k < acquired.size(); k += factor)
  {
    acquired[k] = true;
  }
  VolumeIO::WriteVolume(output, args.Positionals()[1], input.Component, input.Tags, acquired);
  json.Add("peak_mb", PeakMemoryMB());
  if (args.Has("sagittal"))
  {
    const unsigned int across = axis == 0 ? 1 : 0;
    const auto         linear = LinearOnto(input.Image, output);
    const auto         middle =
      output->GetLargestPossibleRegion().GetIndex(across) + static_cast<itk::IndexValueType>(outSize[across] / 2);
    WriteMontage({ SquarePixels(SliceOf(linear, across, middle)), SquarePixels(SliceOf(output, across, middle)) },
                 args.Get("sagittal"));
    json.Add("sagittal", args.Get("sagittal"));
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

namespace
{
/** The volume of every `factor`-th slice of `truth` along `axis`, at `factor` times the spacing:
 * what uos evaluate rebuilds the others from. */
Volume::Pointer
KeptSlices(const Volume * truth, unsigned int axis, itk::IndexValueType factor)
{
  const auto & region = truth->GetLargestPossibleRegion();
  const auto   kept = static_cast<itk::SizeValueType>((region.GetSize(axis) - 1) / factor) + 1;
  if (kept < 2)
  {
    throw std::invalid_argument("the volume has too few slices along the axis to keep two at --keep " +
                                std::to_string(factor));
  }
  auto sparse = Volume::New();
  sparse->CopyInformation(truth);
  auto sparseRegion = region;
  sparseRegion.SetSize(axis, kept);
  sparse->SetRegions(sparseRegion);
  auto spacing = truth->GetSpacing();
  spacing[axis] *= static_cast<double>(factor);
  sparse->SetSpacing(spacing);
  sparse->Allocate();
  for (itk::ImageRegionIterator<Volume> it(sparse, sparseRegion); !it.IsAtEnd(); ++it)
  {
    auto index = it.GetIndex();
    index[axis] = region.GetIndex(axis) + (index[axis] - region.GetIndex(axis)) * factor;
    it.Set(truth->GetPixel(index));
  }
  return sparse;
}

/** One way of rebuilding the left-out slices: its output (on the grid of the kept slices' span),
 * its seconds and its scores. */
struct Rebuild
{
  std::string          Name;
  Volume::ConstPointer Output;
  double               Seconds{ 0.0 };
  Scores               Score{};
};

/** Scores every rebuild's left-out slices (those of the kept slices' span that are not a multiple
 * of `factor` from its start) against `truth`, and adds the figures to `json`. */
void
ScoreRebuiltSlices(const Volume * truth, unsigned int axis, itk::IndexValueType factor, bool labels,
                   std::vector<Rebuild> & rebuilds, Json & json)
{
  const auto [lo, hi] = itk::UnionOfSpheresImageStages::JointIntensityRange<Volume>({ truth });
  const double              range = hi - lo;
  const itk::IndexValueType truthStart = truth->GetLargestPossibleRegion().GetIndex(axis);
  const itk::IndexValueType rebuiltStart = rebuilds.front().Output->GetLargestPossibleRegion().GetIndex(axis);
  const auto span = static_cast<itk::IndexValueType>(rebuilds.front().Output->GetLargestPossibleRegion().GetSize(axis));
  for (itk::IndexValueType j = 0; j + 1 < span; ++j)
  {
    if (j % factor == 0)
    {
      continue;
    }
    const itk::IndexValueType at = truthStart + j;
    const auto                truthSlice = SliceOf(truth, axis, at);
    std::set<int>             bracketing;
    if (labels)
    {
      // The labels of the two kept slices: any other output label is invented.
      bracketing = LabelsOf(SliceOf(truth, axis, at - j % factor));
      const auto after = LabelsOf(SliceOf(truth, axis, at - j % factor + factor));
      bracketing.insert(after.begin(), after.end());
    }
    for (auto & rebuild : rebuilds)
    {
      rebuild.Score.AddSlice(truthSlice, SliceOf(rebuild.Output, axis, rebuiltStart + j), range, labels, bracketing);
    }
  }
  json.Add("keep", static_cast<double>(factor));
  json.Add("rebuilt_slices", rebuilds.front().Score.Slices);
  for (const auto & rebuild : rebuilds)
  {
    rebuild.Score.Report(json, rebuild.Name + "_", range, labels, rebuild.Seconds);
  }
}
} // namespace

/** The leave-out protocol of uos evaluate on `truth`: keeps every `factor`-th slice, rebuilds the
 * others with UoS (the options of the command line) and the baselines, and adds the scores and
 * seconds to `json` (with the peak memory after the UoS rebuild). */
LeaveOutSeconds
LeaveOut(const Arguments & args, const Volume * truth, itk::IndexValueType factor, Json & json)
{
  if (args.Has("factor") || args.Has("spacing"))
  {
    throw std::invalid_argument("the leave-out test sets the slice factor itself (--keep K): --factor and --spacing "
                                "are for uos slices");
  }
  auto           filter = MakeSliceFilter(args, truth);
  const unsigned axis = filter->GetSliceAxis();
  const bool     labels = filter->GetLabelMode();
  const auto     sparse = KeptSlices(truth, axis, factor);
  filter->SetInput(sparse);
  filter->SetNumberOfIntermediateSlices(static_cast<unsigned int>(factor - 1));
  CheckSliceRequest(args, filter);
  std::vector<Rebuild> rebuilds;
  LeaveOutSeconds      seconds;
  seconds.Pairs = sparse->GetLargestPossibleRegion().GetSize(axis) - 1;
  Stopwatch watch;
  filter->Update();
  seconds.Uos = watch.Seconds();
  const double uosPeak = PeakMemoryMB();
  rebuilds.push_back({ "uos", filter->GetOutput(), seconds.Uos });
  watch = Stopwatch();
  auto linear = LinearOnto(sparse, filter->GetOutput());
  if (labels)
  {
    // A linear blend of label values, rounded: what label interpolation must not do.
    for (itk::ImageRegionIterator<Volume> it(linear, linear->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      it.Set(std::round(it.Get()));
    }
  }
  seconds.Linear = watch.Seconds();
  rebuilds.push_back({ "linear", linear, seconds.Linear });
  if (!labels)
  {
    // The two other baselines a user would try on grey volumes: cubic across slices and
    // registration-based interpolation.
    watch = Stopwatch();
    const auto cubic = CubicAcrossSlicesOnto(sparse, filter->GetOutput(), axis, factor);
    rebuilds.push_back({ "cubic", cubic, watch.Seconds() });
    watch = Stopwatch();
    const auto demons = DemonsOnto(sparse, filter->GetOutput(), axis, factor);
    seconds.Demons = watch.Seconds();
    rebuilds.push_back({ "demons", demons, seconds.Demons });
  }
  ScoreRebuiltSlices(truth, axis, factor, labels, rebuilds, json);
  seconds.Model = filter->GetModelSeconds();
  seconds.Match = filter->GetMatchSeconds();
  seconds.Field = filter->GetFieldSeconds();
  seconds.Render = filter->GetRenderSeconds();
  json.Add("uos_model_seconds", seconds.Model);
  json.Add("uos_match_seconds", seconds.Match);
  json.Add("uos_field_seconds", seconds.Field);
  json.Add("uos_render_seconds", seconds.Render);
  json.Add("uos_peak_mb", uosPeak);
  return seconds;
}

int
Evaluate(int argc, char ** argv)
{
  Arguments args(argc, argv, 2, Join(sliceOptions, { { "keep" } }));
  if (args.Has("help"))
  {
    std::cout
      << "usage: uos evaluate VOLUME --keep K [--axis A] [--labels] [grey-mode options of uos slices] [--json]\n\n"
         "Leave-out test: keeps slices 0, K, 2K, ..., rebuilds the others from their two kept neighbours\n"
         "with UoS and, side by side, linear interpolation, a Catmull-Rom cubic across slices and ITK's\n"
         "diffeomorphic demons (50 iterations, sigma 1.5, both slices warped part-way and blended), and\n"
         "scores only the rebuilt slices against the truth: PSNR (peak = max - min of the volume), SSIM\n"
         "(Gaussian 11 x 11, sigma 1.5), MAE and the 99.9th percentile of |error|, with seconds; with\n"
         "--labels, Dice per label, mean Dice and voxels of invented labels. --no-sphere-samples: the\n"
         "UoS rebuild without its spheres (each field refined from zero), to see what they add.\n";
    return 0;
  }
  args.Expect(1);
  const auto factor = static_cast<itk::IndexValueType>(args.GetWholeNumber("keep", 0, 2, MaximumSliceFactor));
  CheckImageFits(args, args.Positionals()[0], sizeof(Volume::PixelType));
  const VolumeIO::VolumeFile truthFile = ReadCheckedVolume(args.Positionals()[0]);
  Json                       json;
  LeaveOut(args, truthFile.Image, factor, json);
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace uos
