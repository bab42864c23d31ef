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
#include "uosSpheres.h"

#include "itkEuler2DTransform.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkRegionOfInterestImageFilter.h"
#include "itkResampleImageFilter.h"
#include "itkUnionOfSpheresAssignment.h"
#include "itkUnionOfSpheresImageRegistrationMethod.h"
#include "itkUnionOfSpheresMatching.h"
#include "vnl/vnl_hungarian_algorithm.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <iostream>
#include <random>
#include <string>
#include <utility>

namespace uos
{
namespace
{

GreyImage::Pointer
MakeImage(unsigned int nx, unsigned int ny)
{
  auto image = GreyImage::New();
  image->SetRegions(GreyImage::SizeType{ { nx, ny } });
  image->Allocate();
  return image;
}

/** A smooth image: a few broad Gaussian bumps over a gentle ramp, 0..255. */
GreyImage::Pointer
SmoothImage(unsigned int nx, unsigned int ny)
{
  auto image = MakeImage(nx, ny);
  for (itk::ImageRegionIteratorWithIndex<GreyImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const double u = it.GetIndex()[0] / double(nx);
    const double v = it.GetIndex()[1] / double(ny);
    const double bumps = std::exp(-((u - 0.3) * (u - 0.3) + (v - 0.4) * (v - 0.4)) / 0.02) +
                         0.7 * std::exp(-((u - 0.7) * (u - 0.7) + (v - 0.6) * (v - 0.6)) / 0.05);
    it.Set(static_cast<float>(40.0 * u + 200.0 * bumps));
  }
  return image;
}

/** The smooth image plus uniform noise of +-20 grey levels (fixed seed). */
GreyImage::Pointer
NoisyImage(unsigned int nx, unsigned int ny)
{
  auto                                  image = SmoothImage(nx, ny);
  std::mt19937                          random(12345);
  std::uniform_real_distribution<float> noise(-20.0f, 20.0f);
  for (itk::ImageRegionIterator<GreyImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(it.Get() + noise(random));
  }
  return image;
}

/** A real image resampled (linear) to nx x ny pixels of spacing 1. */
GreyImage::Pointer
RealImage(const GreyImage * real, unsigned int nx, unsigned int ny)
{
  using Resampler = itk::ResampleImageFilter<GreyImage, GreyImage>;
  auto       resampler = Resampler::New();
  const auto size = real->GetLargestPossibleRegion().GetSize();
  resampler->SetInput(real);
  resampler->SetSize(GreyImage::SizeType{ { nx, ny } });
  GreyImage::SpacingType spacing;
  spacing[0] = real->GetSpacing()[0] * size[0] / nx;
  spacing[1] = real->GetSpacing()[1] * size[1] / ny;
  resampler->SetOutputSpacing(spacing);
  resampler->SetOutputOrigin(real->GetOrigin());
  resampler->SetInterpolator(itk::LinearInterpolateImageFunction<GreyImage, double>::New());
  resampler->Update();
  GreyImage::Pointer out = resampler->GetOutput();
  out->SetSpacing(1.0);
  out->SetOrigin(0.0);
  return out;
}

/** The cases of a benchmark: each printed for people as it ends, or all at the end as one JSON
 * object {"benchmark": name, "cases": [...]}. */
class BenchCases
{
public:
  BenchCases(std::string name, bool asJson)
    : m_Name(std::move(name))
    , m_AsJson(asJson)
  {}
  void
  Add(const Json & json)
  {
    if (!m_AsJson)
    {
      json.Print(std::cout, false);
      std::cout << std::endl;
    }
    m_Cases += (m_Cases.size() > 1 ? ", " : "") + json.Str();
  }
  int
  Finish() const
  {
    if (m_AsJson)
    {
      Json all;
      all.Add("benchmark", m_Name);
      all.AddRaw("cases", m_Cases + "]");
      all.Print(std::cout, true);
    }
    return 0;
  }

private:
  std::string m_Name;
  bool        m_AsJson;
  std::string m_Cases{ "[" };
};

/** Sparse assignment over the k nearest columns plus one edge that guarantees an assignment. */
int
BenchSparseAssign(const std::vector<double> & a, const std::vector<double> & b, const Arguments & args, Json & json)
{
  const double             k = args.GetWholeNumber("sparse", 16, 1, 1e6);
  const itk::SizeValueType n = a.size() / 2;
  ResetPeakMemory();
  Stopwatch  watch;
  const auto sparse = itk::NearestCandidates(2, a, b, static_cast<itk::SizeValueType>(k), true);
  json.Add("candidate_seconds", watch.Seconds());
  const auto assignment = itk::SolveSparseAssignment(n, n, sparse);
  json.Add("seconds", watch.Seconds());
  json.Add("edges", static_cast<double>(sparse.Columns.size()));
  json.Add("total_cost", assignment.TotalCost);
  json.Add("peak_mb", PeakMemoryMB());
  json.Print(std::cout, args.Has("json"));
  return 0;
}

/** Dense assignment on squared distances between two random point sets in the unit square. */
int
BenchAssign(const Arguments & args)
{
  const double n = args.GetNumber("n", 1000);
  if (n < 1 || n != std::floor(n) || n > (args.Has("sparse") ? 1e7 : 20000))
  {
    throw std::invalid_argument("--n takes a whole number from 1 to 20000 (dense) or 10,000,000 (--sparse)");
  }
  const auto                             size = static_cast<itk::SizeValueType>(n);
  std::mt19937                           random(2024);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double>                    a(2 * size);
  std::vector<double>                    b(2 * size);
  for (auto & x : a)
  {
    x = uniform(random);
  }
  for (auto & x : b)
  {
    x = uniform(random);
  }
  Json json;
  json.Add("benchmark", "assign");
  json.Add("n", n);
  if (args.Has("sparse"))
  {
    return BenchSparseAssign(a, b, args, json);
  }
  std::vector<double> cost(size * size);
  for (itk::SizeValueType i = 0; i < size; ++i)
  {
    for (itk::SizeValueType j = 0; j < size; ++j)
    {
      const double dx = a[2 * i] - b[2 * j];
      const double dy = a[2 * i + 1] - b[2 * j + 1];
      cost[i * size + j] = dx * dx + dy * dy;
    }
  }
  ResetPeakMemory();
  Stopwatch  watch;
  const auto assignment = itk::SolveDenseAssignment(size, size, cost);
  json.Add("seconds", watch.Seconds());
  json.Add("total_cost", assignment.TotalCost);
  json.Add("peak_mb", PeakMemoryMB());
  if (args.Has("vnl"))
  {
    vnl_matrix<double>              matrix(cost.data(), size, size);
    Stopwatch                       vnlWatch;
    vnl_hungarian_algorithm<double> hungarian;
    hungarian.SetCostMatrix(matrix);
    hungarian.StartAssignment();
    json.Add("vnl_seconds", vnlWatch.Seconds());
    json.Add("vnl_total_cost", hungarian.GetTotalCost());
  }
  json.Print(std::cout, args.Has("json"));
  return 0;
}

} // namespace

/** A bundled image: `name` in the folder --data names (the module's test/Input); no path of the
 * source tree is compiled in, so that an installed uos runs from anywhere. */
std::string
BenchImage(const Arguments & args, const std::string & name)
{
  if (!args.Has("data"))
  {
    throw std::invalid_argument("give --data DIR, the folder of the module's test images (test/Input in its source)");
  }
  return args.Get("data") + "/" + name;
}

/** The registration of the bundled brain slice to its turned and shifted copies, with the
 * defaults of uos register, against the data's documented motions. */
int
BenchRegister(const Arguments & args)
{
  using Rigid = itk::Euler2DTransform<double>;
  const auto            fixed = ReadImage<GreyImage>(BenchImage(args, "BrainProtonDensitySliceBorder20.png"), args);
  auto                  rotated = Rigid::New();
  Rigid::InputPointType center;
  center[0] = 110.5;
  center[1] = 128.5;
  rotated->SetCenter(center);
  rotated->SetAngle(10.0 * itk::Math::pi / 180.0);
  auto                    shifted = Rigid::New();
  Rigid::OutputVectorType shift;
  shift[0] = 13.0;
  shift[1] = 17.0;
  shifted->SetTranslation(shift);
  const std::pair<const char *, Rigid::Pointer> pairs[] = { { "BrainProtonDensitySliceRotated10.png", rotated },
                                                            { "BrainProtonDensitySliceShifted13x17y.png", shifted } };
  BenchCases                                    cases("register", args.Has("json"));
  for (const auto & pair : pairs)
  {
    const auto moving = ReadImage<GreyImage>(BenchImage(args, pair.first), args);
    auto       method = itk::UnionOfSpheresImageRegistrationMethod<GreyImage, Rigid>::New();
    method->SetFixedImage(fixed);
    method->SetMovingImage(moving);
    ResetPeakMemory();
    Stopwatch watch;
    method->Update();
    const double seconds = watch.Seconds();
    const auto * found = method->GetTransform();
    // The RMS distance between where the found and the true motions take the fixed image's pixels.
    double             squares = 0.0;
    itk::SizeValueType count = 0;
    for (itk::ImageRegionConstIteratorWithIndex<GreyImage> it(fixed, fixed->GetLargestPossibleRegion()); !it.IsAtEnd();
         ++it)
    {
      GreyImage::PointType p;
      fixed->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      squares += found->TransformPoint(p).SquaredEuclideanDistanceTo(pair.second->TransformPoint(p));
      ++count;
    }
    Json json;
    json.Add("moving", pair.first);
    json.Add("seconds", seconds);
    json.Add("angle_error_degrees", (found->GetAngle() - pair.second->GetAngle()) * 180.0 / itk::Math::pi);
    json.Add("mapping_rms_mm", std::sqrt(squares / count));
    json.Add("peak_mb", PeakMemoryMB());
    cases.Add(json);
  }
  return cases.Finish();
}


namespace
{
/** `volume` resampled linearly in the plane of its slices across axis 2 to `pixels` x `pixels` over
 * the same field of view; the slices themselves are kept. */
Volume::Pointer
ResampledInPlane(const Volume * volume, itk::SizeValueType pixels)
{
  const auto resampler = itk::ResampleImageFilter<Volume, Volume>::New();
  resampler->SetInput(volume);
  auto size = volume->GetLargestPossibleRegion().GetSize();
  auto spacing = volume->GetSpacing();
  auto origin = volume->GetOrigin();
  for (const unsigned int d : { 0u, 1u })
  {
    const double fieldOfView = spacing[d] * static_cast<double>(size[d]);
    // The first pixel's centre moves by half the change of the pixel size.
    const double           newSpacing = fieldOfView / static_cast<double>(pixels);
    itk::Vector<double, 3> shift{ 0.0 };
    shift[d] = 0.5 * (newSpacing - spacing[d]);
    origin += volume->GetDirection() * shift;
    spacing[d] = newSpacing;
    size[d] = pixels;
  }
  resampler->SetSize(size);
  resampler->SetOutputSpacing(spacing);
  resampler->SetOutputOrigin(origin);
  resampler->SetOutputDirection(volume->GetDirection());
  resampler->SetOutputStartIndex(volume->GetLargestPossibleRegion().GetIndex());
  resampler->Update();
  return resampler->GetOutput();
}
} // namespace

/** The slice filter at 128 to 1024 pixels in plane (the bundled CT resampled), keep 1 in 2,
 * against linear and ITK's demons: seconds per pair of each stage, peak memory and growth. */
int
BenchSlices(const Arguments & args)
{
  const VolumeIO::VolumeFile ct = ReadCheckedVolume(BenchImage(args, "CraniumCTInferior.mha"));
  // The first --slices slices: enough pairs to time, few enough for a short run.
  const auto slices = static_cast<itk::SizeValueType>(args.GetWholeNumber("slices", 9, 3, 54));
  auto       region = ct.Image->GetLargestPossibleRegion();
  if (region.GetSize(2) < slices)
  {
    throw std::invalid_argument("the bench volume has fewer than " + std::to_string(slices) + " slices");
  }
  region.SetSize(2, slices);
  const auto extract = itk::RegionOfInterestImageFilter<Volume, Volume>::New();
  extract->SetInput(ct.Image);
  extract->SetRegionOfInterest(region);
  extract->Update();
  std::vector<itk::SizeValueType> sizes = { 128, 256, 512 };
  if (!args.Has("quick"))
  {
    sizes.push_back(1024);
  }
  BenchCases cases("slices", args.Has("json"));
  // Seconds per pair, UoS and demons, of each size: the growth exponents between sizes.
  std::vector<std::pair<double, double>> perPair;
  for (const itk::SizeValueType pixels : sizes)
  {
    const auto volume = ResampledInPlane(extract->GetOutput(), pixels);
    ResetPeakMemory();
    Json json;
    json.Add("size", std::to_string(pixels) + "x" + std::to_string(pixels) + "x" + std::to_string(slices));
    const LeaveOutSeconds seconds = LeaveOut(args, volume, 2, json);
    const auto            pairs = static_cast<double>(seconds.Pairs);
    json.Add("pairs", pairs);
    json.Add("uos_seconds_per_pair", seconds.Uos / pairs);
    json.Add("unions_thread_seconds_per_pair", seconds.Model / pairs);
    json.Add("matching_thread_seconds_per_pair", seconds.Match / pairs);
    json.Add("field_thread_seconds_per_pair", seconds.Field / pairs);
    json.Add("render_thread_seconds_per_pair", seconds.Render / pairs);
    json.Add("linear_seconds_per_pair", seconds.Linear / pairs);
    json.Add("demons_seconds_per_pair", seconds.Demons / pairs);
    json.Add("demons_over_uos", seconds.Demons / seconds.Uos);
    if (!perPair.empty())
    {
      // t ~ pixels^e: e = log(t2 / t1) / log(pixels2 / pixels1), pixels x 4 per step.
      json.Add("uos_exponent", std::log(seconds.Uos / pairs / perPair.back().first) / std::log(4.0));
      json.Add("demons_exponent", std::log(seconds.Demons / pairs / perPair.back().second) / std::log(4.0));
    }
    perPair.emplace_back(seconds.Uos / pairs, seconds.Demons / pairs);
    cases.Add(json);
  }
  if (perPair.size() == 4)
  {
    // 256 to 1024 in plane: 16 times the pixels.
    Json json;
    json.Add("uos_exponent_256_to_1024", std::log(perPair[3].first / perPair[1].first) / std::log(16.0));
    json.Add("demons_exponent_256_to_1024", std::log(perPair[3].second / perPair[1].second) / std::log(16.0));
    cases.Add(json);
  }
  return cases.Finish();
}

/** What `uos bench --help` prints. */
const char * const benchUsage =
  "usage: uos bench assign [--n N] [--sparse K] [--vnl] [--json]\n"
  "Times the exact dense assignment solver on an N x N matrix (default 1000) of squared\n"
  "distances between two random point sets; --vnl also times ITK's vnl_hungarian_algorithm;\n"
  "--sparse K the sparse solver over each row's K nearest columns, plus one edge per row\n"
  "to the column of the same rank in Z order, so that an assignment always exists.\n\n"
  "usage: uos bench spheres (--data DIR | --real IMAGE) [--quick] [--height-scale S]\n"
  "                         [--sphericity S] [--json]\n"
  "Times image to union of spheres on a smooth synthetic image, a noisy one and a real one\n"
  "(IMAGE, or BrainProtonDensitySliceBorder20.png in DIR, the module's test/Input folder)\n"
  "resampled to 72x66, 256x256 and 512x512 (--quick: the two smaller sizes), one case at a\n"
  "time, and prints points, spheres, seconds, peak memory and fidelity per case, and the\n"
  "simplification stage (default sphericity 0.65), with the seconds of the build on one\n"
  "thread beside those on all (threads). --json: one JSON object.\n\n"
  "usage: uos bench slices --data DIR [--quick] [--slices N] [grey-mode options of uos slices] [--json]\n"
  "The leave-out protocol of uos evaluate (keep 1 in 2) on the first N slices (default 9) of the\n"
  "CT of DIR (the module's test/Input folder) resampled in plane to 128, 256, 512 and 1024 pixels\n"
  "a side (--quick: up to 512): PSNR of UoS, linear and ITK's demons, seconds per slice pair of\n"
  "each (UoS's unions, matching, field fit and refinement, and render summed over threads), peak\n"
  "memory, and how the seconds per pair grow with the pixels (the exponent e of pixels^e).\n\n"
  "usage: uos bench register --data DIR [--json]\n"
  "Registers the brain slice of DIR (the module's test/Input folder) to its copies turned by\n"
  "10 degrees and shifted by (13, 17) mm with the defaults of uos register, and prints\n"
  "seconds, the angle's error, the RMS distance between the found and the true motions over\n"
  "the slice, and peak memory.\n";

int
Bench(int argc, char ** argv)
{
  const OptionTable assignOptions{ { "n" }, { "vnl", true }, { "sparse" } };
  const OptionTable registerOptions{ { "data" } };
  const OptionTable slicesOptions = Join(SliceOptions(), { { "data" }, { "quick", true }, { "slices" } });
  const OptionTable spheresOptions{ { "quick", true },   { "data" },         { "real" },       { "height-scale" },
                                    { "height-offset" }, { "invert", true }, { "sphericity" }, { "target" } };
  Arguments args(argc, argv, 2, Join(Join(Join(assignOptions, registerOptions), spheresOptions), slicesOptions));
  if (args.Has("help") || args.Positionals().empty())
  {
    std::cout << benchUsage;
    return args.Has("help") ? 0 : 2;
  }
  if (!args.Positionals().empty() && args.Positionals()[0] == "assign")
  {
    args.Expect(1, assignOptions);
    return BenchAssign(args);
  }
  if (!args.Positionals().empty() && args.Positionals()[0] == "slices")
  {
    args.Expect(1, slicesOptions);
    return BenchSlices(args);
  }
  if (!args.Positionals().empty() && args.Positionals()[0] == "register")
  {
    args.Expect(1, registerOptions);
    return BenchRegister(args);
  }
  args.Expect(1, spheresOptions);
  if (!args.Has("target"))
  {
    args.SetDefault("sphericity", "0.65");
  }
  if (args.Positionals()[0] != "spheres")
  {
    throw std::invalid_argument("unknown benchmark '" + args.Positionals()[0] +
                                "' (known: spheres, slices, register, assign)");
  }
  const auto real = ReadImage<GreyImage>(
    args.Has("real") ? args.Get("real") : BenchImage(args, "BrainProtonDensitySliceBorder20.png"), args);

  std::vector<std::pair<unsigned int, unsigned int>> sizes = { { 72, 66 }, { 256, 256 } };
  if (!args.Has("quick"))
  {
    sizes.emplace_back(512, 512);
  }
  BenchCases cases("spheres", args.Has("json"));
  for (const auto & size : sizes)
  {
    const std::pair<const char *, GreyImage::Pointer> images[] = {
      { "smooth", SmoothImage(size.first, size.second) },
      { "noisy", NoisyImage(size.first, size.second) },
      { "real", RealImage(real, size.first, size.second) },
    };
    for (const auto & image : images)
    {
      Json json;
      json.Add("image", image.first);
      json.Add("size", std::to_string(size.first) + "x" + std::to_string(size.second));
      ResetPeakMemory();
      BuildGreySpheres(image.second, args, json);
      json.Add("peak_mb", PeakMemoryMB());
      // After the measure of memory, which the freed heap of this build would inflate.
      Json oneThread;
      BuildGreySpheres(image.second, args, oneThread, 1);
      json.Add("threads", static_cast<double>(itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads()));
      json.AddRaw("one_thread_seconds", oneThread.Get("seconds"));
      cases.Add(json);
    }
  }
  return cases.Finish();
}

} // namespace uos
