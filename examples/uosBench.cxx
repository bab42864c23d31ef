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

#include "itkImageRegionIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkUnionOfSpheresAssignment.h"
#include "vnl/vnl_hungarian_algorithm.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <iostream>
#include <random>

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

/** The k columns nearest each row (points in the unit square, 2 coordinates each), by a grid. */
itk::SparseCosts
NearestCandidates(const std::vector<double> & a, const std::vector<double> & b, itk::SizeValueType k)
{
  const itk::SizeValueType n = b.size() / 2;
  const auto               cells = static_cast<itk::SizeValueType>(std::max(1.0, std::sqrt(n / 2.0)));
  std::vector<std::vector<itk::SizeValueType>> grid(cells * cells);
  const auto                                   cellOf = [cells](double x) {
    return std::min(cells - 1, static_cast<itk::SizeValueType>(std::max(0.0, x) * cells));
  };
  for (itk::SizeValueType j = 0; j < n; ++j)
  {
    grid[cellOf(b[2 * j]) + cells * cellOf(b[2 * j + 1])].push_back(j);
  }
  // Z-order (Morton) keys of the unit square at 2^16 x 2^16: nearby ranks are mostly nearby points.
  const auto mortonKey = [](double x, double y) {
    std::uint64_t key = 0;
    const auto    ix = static_cast<std::uint32_t>(std::min(65535.0, std::max(0.0, x * 65536.0)));
    const auto    iy = static_cast<std::uint32_t>(std::min(65535.0, std::max(0.0, y * 65536.0)));
    for (unsigned int bit = 0; bit < 16; ++bit)
    {
      key |= static_cast<std::uint64_t>((ix >> bit) & 1u) << (2 * bit);
      key |= static_cast<std::uint64_t>((iy >> bit) & 1u) << (2 * bit + 1);
    }
    return key;
  };
  const auto rankOrder = [&mortonKey](const std::vector<double> & p) {
    std::vector<std::pair<std::uint64_t, itk::SizeValueType>> keyed(p.size() / 2);
    for (itk::SizeValueType s = 0; s < keyed.size(); ++s)
    {
      keyed[s] = { mortonKey(p[2 * s], p[2 * s + 1]), s };
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<itk::SizeValueType> order(keyed.size());
    for (itk::SizeValueType r = 0; r < keyed.size(); ++r)
    {
      order[r] = keyed[r].second;
    }
    return order;
  };
  const auto                      rowOrder = rankOrder(a);
  const auto                      columnOrder = rankOrder(b);
  std::vector<itk::SizeValueType> rankPartner(a.size() / 2);
  for (itk::SizeValueType r = 0; r < rowOrder.size(); ++r)
  {
    rankPartner[rowOrder[r]] = columnOrder[r];
  }
  itk::SparseCosts                                   sparse;
  std::vector<std::pair<double, itk::SizeValueType>> found;
  sparse.Offsets.push_back(0);
  for (itk::SizeValueType i = 0; i < a.size() / 2; ++i)
  {
    const auto cx = static_cast<long>(cellOf(a[2 * i]));
    const auto cy = static_cast<long>(cellOf(a[2 * i + 1]));
    found.clear();
    // Grow square rings of cells until k points are found and the next ring is farther away.
    for (long ring = 0; ring <= static_cast<long>(cells); ++ring)
    {
      for (long y = cy - ring; y <= cy + ring; ++y)
      {
        for (long x = cx - ring; x <= cx + ring; ++x)
        {
          if (std::max(std::abs(x - cx), std::abs(y - cy)) != ring || x < 0 || y < 0 || x >= static_cast<long>(cells) ||
              y >= static_cast<long>(cells))
          {
            continue;
          }
          for (const auto j : grid[x + cells * y])
          {
            const double dx = a[2 * i] - b[2 * j];
            const double dy = a[2 * i + 1] - b[2 * j + 1];
            found.emplace_back(dx * dx + dy * dy, j);
          }
        }
      }
      const double reach = static_cast<double>(ring) / cells;
      if (found.size() >= k)
      {
        std::nth_element(found.begin(), found.begin() + (k - 1), found.end());
        if (found[k - 1].first <= reach * reach)
        {
          break;
        }
      }
    }
    const auto kept = std::min<itk::SizeValueType>(k, found.size());
    std::partial_sort(found.begin(), found.begin() + kept, found.end());
    for (itk::SizeValueType e = 0; e < kept; ++e)
    {
      sparse.Columns.push_back(found[e].second);
      sparse.Costs.push_back(found[e].first);
    }
    // One more edge, to the column of the same rank in Z order: these edges alone form an
    // assignment, so one always exists, and they are mostly short.
    const itk::SizeValueType j = rankPartner[i];
    const double             dx = a[2 * i] - b[2 * j];
    const double             dy = a[2 * i + 1] - b[2 * j + 1];
    sparse.Columns.push_back(j);
    sparse.Costs.push_back(dx * dx + dy * dy);
    sparse.Offsets.push_back(sparse.Columns.size());
  }
  return sparse;
}

/** Sparse assignment over the k nearest columns plus one edge that guarantees an assignment. */
int
BenchSparseAssign(const std::vector<double> & a, const std::vector<double> & b, const Arguments & args, Json & json)
{
  const double k = args.GetNumber("sparse", 16);
  if (k < 1 || k != std::floor(k))
  {
    throw std::invalid_argument("--sparse takes a whole number of candidates per row");
  }
  const itk::SizeValueType n = a.size() / 2;
  ResetPeakMemory();
  Stopwatch  watch;
  const auto sparse = NearestCandidates(a, b, std::min(static_cast<itk::SizeValueType>(k), n));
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

int
Bench(int argc, char ** argv)
{
  Arguments args(argc, argv, 2, { "json", "help", "quick", "invert", "vnl" });
  if (args.Has("help") || args.Positionals().empty())
  {
    std::cout << "usage: uos bench assign [--n N] [--sparse K] [--vnl] [--json]\n"
                 "Times the exact dense assignment solver on an N x N matrix (default 1000) of squared\n"
                 "distances between two random point sets; --vnl also times ITK's vnl_hungarian_algorithm;\n"
                 "--sparse K the sparse solver over each row's K nearest columns, plus one edge per row\n"
                 "to the column of the same rank in Z order, so that an assignment always exists.\n\n"
                 "usage: uos bench spheres [--real IMAGE] [--quick] [--height-scale S] [--sphericity S] [--json]\n"
                 "Times image to union of spheres on a smooth synthetic image, a noisy one and a real one\n"
                 "(default: the bundled BrainProtonDensitySliceBorder20.png) resampled to 72x66, 256x256\n"
                 "and 512x512 (--quick: the two smaller sizes), one case at a time, and prints points,\n"
                 "spheres, seconds, peak memory and fidelity per case, and the simplification stage\n"
                 "(default sphericity 0.65). --json: one JSON object.\n";
    return args.Has("help") ? 0 : 2;
  }
  if (!args.Positionals().empty() && args.Positionals()[0] == "assign")
  {
    args.Expect(1, { "json", "n", "vnl", "sparse" });
    return BenchAssign(args);
  }
  args.Expect(1, { "json", "quick", "real", "height-scale", "height-offset", "invert", "sphericity", "target" });
  if (!args.Has("target"))
  {
    args.SetDefault("sphericity", "0.65");
  }
  if (args.Positionals()[0] != "spheres")
  {
    throw std::invalid_argument("unknown benchmark '" + args.Positionals()[0] + "' (known: spheres, assign)");
  }
  const auto real =
    ReadImage<GreyImage>(args.Get("real", UnionOfSpheres_DATA_DIR "/BrainProtonDensitySliceBorder20.png"));

  std::vector<std::pair<unsigned int, unsigned int>> sizes = { { 72, 66 }, { 256, 256 } };
  if (!args.Has("quick"))
  {
    sizes.emplace_back(512, 512);
  }
  std::string cases = "[";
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
      if (!args.Has("json"))
      {
        json.Print(std::cout, false);
        std::cout << std::endl;
      }
      cases += (cases.size() > 1 ? ", " : "") + json.Str();
    }
  }
  if (args.Has("json"))
  {
    Json all;
    all.Add("benchmark", "spheres");
    all.AddRaw("cases", cases + "]");
    all.Print(std::cout, true);
  }
  return 0;
}

} // namespace uos
