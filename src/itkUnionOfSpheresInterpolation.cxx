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
#include "itkUnionOfSpheresInterpolation.h"

#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace itk
{
namespace
{
void
SlerpFromIdentity(unsigned int dimension, const double * rotation, double t, double * out)
{
  if (dimension == 2)
  {
    const double angle = t * std::atan2(rotation[2], rotation[0]);
    out[0] = std::cos(angle);
    out[1] = -std::sin(angle);
    out[2] = std::sin(angle);
    out[3] = std::cos(angle);
    return;
  }
  const Eigen::Matrix3d    full = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation);
  const Eigen::Quaterniond q(full);
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Map(out) =
    Eigen::Quaterniond::Identity().slerp(t, q).toRotationMatrix();
}

double
InterpolateRadius(double ra, double rb, double t, unsigned int dimension, UnionOfSpheresRadiusInterpolation mode)
{
  if (mode == UnionOfSpheresRadiusInterpolation::Linear)
  {
    return (1.0 - t) * ra + t * rb;
  }
  const double power = static_cast<double>(dimension);
  return std::pow((1.0 - t) * std::pow(ra, power) + t * std::pow(rb, power), 1.0 / power);
}
} // namespace

InterpolatedSpheres
InterpolateSpheres(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching, double t,
                   const InterpolationOptions & options)
{
  if (!(t >= 0.0 && t <= 1.0))
  {
    throw std::invalid_argument("InterpolateSpheres: t must lie in [0, 1]");
  }
  if (a.Dimension != b.Dimension || (a.Dimension != 2 && a.Dimension != 3))
  {
    throw std::invalid_argument("InterpolateSpheres: both models must have the same dimension, 2 or 3");
  }
  const unsigned int  D = a.Dimension;
  InterpolatedSpheres result;
  result.T = t;
  result.Spheres.Dimension = D;
  for (SizeValueType p = 0; p < matching.Pairs.size(); ++p)
  {
    const SpherePair & pair = matching.Pairs[p];
    const bool         hasA = pair.A != SpherePair::None;
    const bool         hasB = pair.B != SpherePair::None;
    if ((!hasA && !hasB) || (hasA && pair.A >= a.GetNumberOfSpheres()) || (hasB && pair.B >= b.GetNumberOfSpheres()))
    {
      throw std::invalid_argument("InterpolateSpheres: the matching does not belong to these models");
    }
    const double * ca = hasA ? &a.Centers[pair.A * D] : &b.Centers[pair.B * D];
    const double * cb = hasB ? &b.Centers[pair.B * D] : ca;
    const double   radius =
      InterpolateRadius(hasA ? a.Radii[pair.A] : 0.0, hasB ? b.Radii[pair.B] : 0.0, t, D, options.RadiusInterpolation);
    if (!(radius > 0.0))
    {
      continue;
    }
    for (unsigned int d = 0; d < D; ++d)
    {
      result.Spheres.Centers.push_back((1.0 - t) * ca[d] + t * cb[d]);
    }
    result.Spheres.Radii.push_back(radius);
    result.Pair.push_back(p);
    const std::size_t offset = result.Rotations.size();
    result.Rotations.resize(offset + D * D);
    if (options.UseFeatureRotations && hasA && hasB)
    {
      SlerpFromIdentity(D, pair.Rotation.data(), t, &result.Rotations[offset]);
    }
    else
    {
      for (unsigned int d = 0; d < D; ++d)
      {
        result.Rotations[offset + d * (D + 1)] = 1.0;
      }
    }
  }
  result.UseFeatureRotations = options.UseFeatureRotations;
  return result;
}

/** Sphere indices per cell of a regular grid over the footprints (CSR), in increasing order. */
struct SurfaceTracker::Grid
{
  double                     MinX{ 0.0 };
  double                     MinY{ 0.0 };
  double                     Cell{ 1.0 };
  SizeValueType              CellsX{ 0 };
  SizeValueType              CellsY{ 0 };
  std::vector<SizeValueType> Offsets{};
  std::vector<SizeValueType> Spheres{};

  bool
  CellOf(double x, double y, SizeValueType & cell) const
  {
    const double i = std::floor((x - MinX) / Cell);
    const double j = std::floor((y - MinY) / Cell);
    if (!(i >= 0.0 && j >= 0.0 && i < static_cast<double>(CellsX) && j < static_cast<double>(CellsY)))
    {
      return false;
    }
    cell = static_cast<SizeValueType>(j) * CellsX + static_cast<SizeValueType>(i);
    return true;
  }
};

SurfaceTracker::SurfaceTracker(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching,
                               const InterpolatedSpheres & at)
  : m_A(a)
  , m_B(b)
  , m_Matching(matching)
  , m_At(at)
  , m_Grid(new Grid)
{
  const SphereArrays & s = at.Spheres;
  if (s.Dimension != 3 || a.Dimension != 3 || b.Dimension != 3)
  {
    throw std::invalid_argument("SurfaceTracker: pixel tracking needs height-field (3D) models");
  }
  const SizeValueType n = s.GetNumberOfSpheres();
  if (n == 0)
  {
    return;
  }
  double minX = std::numeric_limits<double>::max();
  double minY = minX;
  double maxX = -minX;
  double maxY = -minX;
  double meanRadius = 0.0;
  for (SizeValueType k = 0; k < n; ++k)
  {
    const double r = s.Radii[k];
    minX = std::min(minX, s.Centers[3 * k] - r);
    maxX = std::max(maxX, s.Centers[3 * k] + r);
    minY = std::min(minY, s.Centers[3 * k + 1] - r);
    maxY = std::max(maxY, s.Centers[3 * k + 1] + r);
    meanRadius += r / static_cast<double>(n);
  }
  Grid & grid = *m_Grid;
  // Cells about the size of a typical footprint keep the lists short; a cap on the cell count
  // bounds the memory when a few spheres are far apart.
  constexpr double maximumCells = 4.0e6;
  grid.Cell = std::max(meanRadius, std::sqrt((maxX - minX) * (maxY - minY) / maximumCells));
  grid.MinX = minX;
  grid.MinY = minY;
  grid.CellsX = static_cast<SizeValueType>((maxX - minX) / grid.Cell) + 1;
  grid.CellsY = static_cast<SizeValueType>((maxY - minY) / grid.Cell) + 1;
  grid.Offsets.assign(grid.CellsX * grid.CellsY + 1, 0);
  const auto forEachCell = [&](SizeValueType k, auto && visit) {
    const double r = s.Radii[k];
    const auto   cellIndex = [&](double v, double lo) { return static_cast<SizeValueType>((v - lo) / grid.Cell); };
    const SizeValueType i0 = cellIndex(s.Centers[3 * k] - r, minX);
    const SizeValueType i1 = std::min(cellIndex(s.Centers[3 * k] + r, minX), grid.CellsX - 1);
    const SizeValueType j0 = cellIndex(s.Centers[3 * k + 1] - r, minY);
    const SizeValueType j1 = std::min(cellIndex(s.Centers[3 * k + 1] + r, minY), grid.CellsY - 1);
    for (SizeValueType j = j0; j <= j1; ++j)
    {
      for (SizeValueType i = i0; i <= i1; ++i)
      {
        visit(j * grid.CellsX + i);
      }
    }
  };
  for (SizeValueType k = 0; k < n; ++k)
  {
    forEachCell(k, [&](SizeValueType cell) { ++grid.Offsets[cell + 1]; });
  }
  for (SizeValueType c = 0; c + 1 < grid.Offsets.size(); ++c)
  {
    grid.Offsets[c + 1] += grid.Offsets[c];
  }
  grid.Spheres.resize(grid.Offsets.back());
  std::vector<SizeValueType> fill(grid.Offsets.begin(), grid.Offsets.end() - 1);
  for (SizeValueType k = 0; k < n; ++k)
  {
    forEachCell(k, [&](SizeValueType cell) { grid.Spheres[fill[cell]++] = k; });
  }
}

SurfaceTracker::~SurfaceTracker() = default;

bool
SurfaceTracker::Track(const double p[2], double inA[2], double inB[2]) const
{
  SizeValueType cell = 0;
  if (m_Grid->Offsets.empty() || !m_Grid->CellOf(p[0], p[1], cell))
  {
    return false;
  }
  const SphereArrays & s = m_At.Spheres;
  SizeValueType        highest = SpherePair::None;
  double               top = -std::numeric_limits<double>::infinity();
  for (SizeValueType e = m_Grid->Offsets[cell]; e < m_Grid->Offsets[cell + 1]; ++e)
  {
    const SizeValueType k = m_Grid->Spheres[e];
    const double        dx = p[0] - s.Centers[3 * k];
    const double        dy = p[1] - s.Centers[3 * k + 1];
    const double        rise2 = s.Radii[k] * s.Radii[k] - dx * dx - dy * dy;
    if (rise2 >= 0.0 && s.Centers[3 * k + 2] + std::sqrt(rise2) > top)
    {
      top = s.Centers[3 * k + 2] + std::sqrt(rise2);
      highest = k;
    }
  }
  if (highest == SpherePair::None)
  {
    return false;
  }
  // The surface point in the sphere's own frame at t: u = R(t)^T (q - c) / r, a unit vector.
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor3>       rotationAtT(&m_At.Rotations[9 * highest]);
  const Eigen::Map<const Eigen::Vector3d> center(&s.Centers[3 * highest]);
  const Eigen::Vector3d u = rotationAtT.transpose() * (Eigen::Vector3d(p[0], p[1], top) - center) / s.Radii[highest];
  const SpherePair &    pair = m_Matching.Pairs[m_At.Pair[highest]];
  inA[0] = p[0];
  inA[1] = p[1];
  inB[0] = p[0];
  inB[1] = p[1];
  if (pair.A != SpherePair::None)
  {
    const Eigen::Vector3d q = Eigen::Map<const Eigen::Vector3d>(&m_A.Centers[3 * pair.A]) + m_A.Radii[pair.A] * u;
    inA[0] = q[0];
    inA[1] = q[1];
  }
  if (pair.B != SpherePair::None)
  {
    const Eigen::Vector3d turned = (m_At.UseFeatureRotations && pair.A != SpherePair::None)
                                     ? Eigen::Map<const RowMajor3>(pair.Rotation.data()) * u
                                     : u;
    const Eigen::Vector3d q = Eigen::Map<const Eigen::Vector3d>(&m_B.Centers[3 * pair.B]) + m_B.Radii[pair.B] * turned;
    inB[0] = q[0];
    inB[1] = q[1];
  }
  return true;
}

std::vector<double>
TrackDisplacements(const SurfaceTracker & tracker, const TrackingGrid & grid, const IndexValueType regionIndex[2],
                   const SizeValueType regionSize[2], unsigned int medianRadius, MultiThreaderBase * threader)
{
  IndexValueType fieldBegin[2];
  IndexValueType fieldEnd[2];
  for (unsigned int d = 0; d < 2; ++d)
  {
    const auto bufferEnd = grid.BufferIndex[d] + static_cast<IndexValueType>(grid.BufferSize[d]);
    const auto regionEnd = regionIndex[d] + static_cast<IndexValueType>(regionSize[d]);
    if (regionIndex[d] < grid.BufferIndex[d] || regionEnd > bufferEnd)
    {
      throw std::invalid_argument("TrackDisplacements: the region is not inside the buffer");
    }
    fieldBegin[d] = std::max(grid.BufferIndex[d], regionIndex[d] - static_cast<IndexValueType>(medianRadius));
    fieldEnd[d] = std::min(bufferEnd, regionEnd + static_cast<IndexValueType>(medianRadius));
  }
  const auto parallelRows = [threader](IndexValueType first, IndexValueType last, const auto & row) {
    if (threader && last - first > 1)
    {
      threader->ParallelizeArray(
        0,
        static_cast<SizeValueType>(last - first),
        [&row, first](SizeValueType y) { row(first + static_cast<IndexValueType>(y)); },
        nullptr);
    }
    else
    {
      for (IndexValueType y = first; y < last; ++y)
      {
        row(y);
      }
    }
  };
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();

  // Pass 1: the raw tracked moves over the region and the median window around it.
  const auto          fieldWidth = static_cast<SizeValueType>(fieldEnd[0] - fieldBegin[0]);
  std::vector<double> field(4 * fieldWidth * static_cast<SizeValueType>(fieldEnd[1] - fieldBegin[1]), nan);
  const auto          fieldAt = [&](IndexValueType x, IndexValueType y) {
    return &field[4 * (static_cast<SizeValueType>(x - fieldBegin[0]) +
                       fieldWidth * static_cast<SizeValueType>(y - fieldBegin[1]))];
  };
  parallelRows(fieldBegin[1], fieldEnd[1], [&](IndexValueType y) {
    for (IndexValueType x = fieldBegin[0]; x < fieldEnd[0]; ++x)
    {
      const double u = grid.Spacing[0] * static_cast<double>(x);
      const double v = grid.Spacing[1] * static_cast<double>(y);
      const double p[2] = { grid.Origin[0] + grid.Direction[0] * u + grid.Direction[1] * v,
                            grid.Origin[1] + grid.Direction[2] * u + grid.Direction[3] * v };
      double       inA[2];
      double       inB[2];
      if (tracker.Track(p, inA, inB))
      {
        double * move = fieldAt(x, y);
        move[0] = inA[0] - p[0];
        move[1] = inA[1] - p[1];
        move[2] = inB[0] - p[0];
        move[3] = inB[1] - p[1];
      }
    }
  });
  if (medianRadius == 0 && fieldBegin[0] == regionIndex[0] && fieldBegin[1] == regionIndex[1])
  {
    return field;
  }

  // Pass 2: per component, the median of the window's covered moves.
  const auto          radius = static_cast<IndexValueType>(medianRadius);
  std::vector<double> moves(4 * regionSize[0] * regionSize[1], nan);
  parallelRows(regionIndex[1], regionIndex[1] + static_cast<IndexValueType>(regionSize[1]), [&](IndexValueType y) {
    std::vector<double> window[4];
    for (IndexValueType x = regionIndex[0]; x < regionIndex[0] + static_cast<IndexValueType>(regionSize[0]); ++x)
    {
      if (std::isnan(fieldAt(x, y)[0]))
      {
        continue;
      }
      for (auto & values : window)
      {
        values.clear();
      }
      for (IndexValueType ny = std::max(fieldBegin[1], y - radius); ny < std::min(fieldEnd[1], y + radius + 1); ++ny)
      {
        for (IndexValueType nx = std::max(fieldBegin[0], x - radius); nx < std::min(fieldEnd[0], x + radius + 1); ++nx)
        {
          const double * m = fieldAt(nx, ny);
          for (unsigned int c = 0; !std::isnan(m[0]) && c < 4; ++c)
          {
            window[c].push_back(m[c]);
          }
        }
      }
      double * move = &moves[4 * (static_cast<SizeValueType>(x - regionIndex[0]) +
                                  regionSize[0] * static_cast<SizeValueType>(y - regionIndex[1]))];
      for (unsigned int c = 0; c < 4; ++c)
      {
        const auto middle = window[c].begin() + static_cast<std::ptrdiff_t>(window[c].size() / 2);
        std::nth_element(window[c].begin(), middle, window[c].end());
        move[c] = *middle;
      }
    }
  });
  return moves;
}

} // end namespace itk
