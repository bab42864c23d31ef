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

#include "itkUnionOfSpheresHeightField.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace itk
{
namespace
{

/** The boundary samples of the volume under the field (see ComputeHeightFieldSpheres()). */
std::vector<double>
SampleBoundary(const HeightFieldArrays & field, const HeightFieldSampling & sampling)
{
  const SizeValueType         nx = field.Columns;
  const SizeValueType         ny = field.Rows;
  const double                sx = field.ColumnSpacing;
  const double                sy = field.RowSpacing;
  const std::vector<double> & height = field.Heights;
  const std::vector<bool> &   inMask = field.InMask;
  std::vector<double>         points;
  points.reserve(nx * ny * 7);
  const auto addPoint = [&points](double x, double y, double z) { points.insert(points.end(), { x, y, z }); };
  // Points strictly between the top points a and b, at most WallStep apart in height.
  const auto addWall = [&](double xa, double ya, double za, double xb, double yb, double zb) {
    const double steps = std::ceil(std::abs(zb - za) / sampling.WallStep);
    if (sampling.MaximumNumberOfBoundaryPoints > 0 &&
        static_cast<double>(points.size() / 3) + steps > static_cast<double>(sampling.MaximumNumberOfBoundaryPoints))
    {
      throw std::length_error("the height field needs more than " +
                              std::to_string(sampling.MaximumNumberOfBoundaryPoints) + " boundary points");
    }
    const auto n = steps > 1.0 ? static_cast<SizeValueType>(steps) - 1 : SizeValueType{ 0 };
    for (SizeValueType k = 1; k <= n; ++k)
    {
      const double f = static_cast<double>(k) / static_cast<double>(n + 1);
      addPoint(xa + f * (xb - xa), ya + f * (yb - ya), za + f * (zb - za));
    }
  };
  for (SizeValueType y = 0; y < ny; ++y)
  {
    for (SizeValueType x = 0; x < nx; ++x)
    {
      const SizeValueType i = x + nx * y;
      if (!inMask[i])
      {
        continue;
      }
      const double px = x * sx;
      const double py = y * sy;
      const bool   onBorder = x == 0 || y == 0 || x + 1 == nx || y + 1 == ny || !inMask[i - 1] || !inMask[i + 1] ||
                            !inMask[i - nx] || !inMask[i + nx];
      addPoint(px, py, height[i]);
      if (onBorder || (x % sampling.BottomStride == 0 && y % sampling.BottomStride == 0))
      {
        addPoint(px, py, 0.0);
      }
      if (!sampling.WallSampling)
      {
        continue;
      }
      if (x + 1 < nx && inMask[i + 1])
      {
        addWall(px, py, height[i], px + sx, py, height[i + 1]);
      }
      if (y + 1 < ny && inMask[i + nx])
      {
        addWall(px, py, height[i], px, py + sy, height[i + nx]);
      }
      if (onBorder)
      {
        addWall(px, py, height[i], px, py, 0.0);
      }
    }
  }
  return points;
}

/** Whether a centre lies over a pixel quad of the mask and between the image plane and the
 * bilinear field. */
bool
IsUnderField(const HeightFieldArrays & field, const double * c)
{
  const SizeValueType nx = field.Columns;
  const double        u = c[0] / field.ColumnSpacing;
  const double        v = c[1] / field.RowSpacing;
  if (!(u >= 0.0 && v >= 0.0 && u <= nx - 1 && v <= field.Rows - 1 && c[2] >= 0.0))
  {
    return false;
  }
  const SizeValueType x0 = std::min(static_cast<SizeValueType>(u), nx - 2);
  const SizeValueType y0 = std::min(static_cast<SizeValueType>(v), field.Rows - 2);
  const SizeValueType i = x0 + nx * y0;
  const auto &        inMask = field.InMask;
  if (!(inMask[i] && inMask[i + 1] && inMask[i + nx] && inMask[i + nx + 1]))
  {
    return false;
  }
  const double fu = u - x0;
  const double fv = v - y0;
  const auto & h = field.Heights;
  const double top = (1 - fv) * ((1 - fu) * h[i] + fu * h[i + 1]) + fv * ((1 - fu) * h[i + nx] + fu * h[i + nx + 1]);
  return c[2] <= top;
}

} // namespace

HeightFieldSpheres
ComputeHeightFieldSpheres(const HeightFieldArrays & field, const HeightFieldSampling & sampling,
                          MultiThreaderBase * threader, const std::function<void(float)> & progress)
{
  const SizeValueType pixels = field.Columns * field.Rows;
  if (field.Columns < 2 || field.Rows < 2 || field.Heights.size() != pixels || field.InMask.size() != pixels)
  {
    throw std::invalid_argument("ComputeHeightFieldSpheres: the grid needs at least 2 x 2 pixels, a height and a "
                                "mask flag each");
  }
  if (sampling.BottomStride < 1 || !(sampling.WallStep > 0.0))
  {
    throw std::invalid_argument("ComputeHeightFieldSpheres: BottomStride must be at least 1, WallStep positive");
  }
  const auto          start = std::chrono::steady_clock::now();
  HeightFieldSpheres  result;
  std::vector<double> points = SampleBoundary(field, sampling);
  result.NumberOfBoundaryPoints = points.size() / 3;
  result.SamplingSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress)
  {
    progress(0.1f);
  }
  // No kept sphere is larger than this, which lets the points be triangulated in tiles: a centre
  // at height z over a mask quad has a top point above it within the quad's diagonal and at most
  // half the tallest height away in z when z is over half of it, and otherwise a bottom point
  // within `reach` (along a pixel path to the nearest bottom sample or mask border).
  const double   sx = field.ColumnSpacing;
  const double   sy = field.RowSpacing;
  const double   diagonal = std::sqrt(sx * sx + sy * sy);
  const double   reach = diagonal + (sampling.BottomStride - 1) * (sx + sy);
  const double   tallest = *std::max_element(field.Heights.begin(), field.Heights.end());
  DelaunayTiling tiling;
  tiling.LargestRadius = 1.001 * std::sqrt(0.25 * tallest * tallest + reach * reach);
  tiling.Threader = threader;
  result.Delaunay = ComputeDelaunaySpheres(
    3,
    points,
    [&field](const double * c) { return IsUnderField(field, c); },
    [&progress](float f) {
      if (progress)
      {
        progress(0.1f + 0.9f * f);
      }
    },
    tiling);
  return result;
}

} // end namespace itk
