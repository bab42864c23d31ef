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
#include "itkUnionOfSpheresShapeCorrespondence.h"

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

/** Sphere indices per cell of a regular grid over the spheres' footprints in the image plane
 * (CSR, in increasing order): it finds the highest sphere above a point at a cost that does not grow
 * with their number. */
struct SurfaceTracker::Grid
{
  explicit Grid(const SphereArrays & spheres)
    : m_Spheres(spheres)
  {
    const SizeValueType n = spheres.GetNumberOfSpheres();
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
      const double r = spheres.Radii[k];
      minX = std::min(minX, spheres.Centers[3 * k] - r);
      maxX = std::max(maxX, spheres.Centers[3 * k] + r);
      minY = std::min(minY, spheres.Centers[3 * k + 1] - r);
      maxY = std::max(maxY, spheres.Centers[3 * k + 1] + r);
      meanRadius += r / static_cast<double>(n);
    }
    // Cells about the size of a typical footprint keep the lists short; a cap on the cell count
    // bounds the memory when a few spheres are far apart.
    constexpr double maximumCells = 4.0e6;
    m_Cell = std::max(meanRadius, std::sqrt((maxX - minX) * (maxY - minY) / maximumCells));
    m_MinX = minX;
    m_MinY = minY;
    m_CellsX = static_cast<SizeValueType>((maxX - minX) / m_Cell) + 1;
    m_CellsY = static_cast<SizeValueType>((maxY - minY) / m_Cell) + 1;
    m_Offsets.assign(m_CellsX * m_CellsY + 1, 0);
    const auto forEachCell = [&](SizeValueType k, auto && visit) {
      const double r = spheres.Radii[k];
      const auto   cellIndex = [&](double v, double lo) { return static_cast<SizeValueType>((v - lo) / m_Cell); };
      const SizeValueType i0 = cellIndex(spheres.Centers[3 * k] - r, minX);
      const SizeValueType i1 = std::min(cellIndex(spheres.Centers[3 * k] + r, minX), m_CellsX - 1);
      const SizeValueType j0 = cellIndex(spheres.Centers[3 * k + 1] - r, minY);
      const SizeValueType j1 = std::min(cellIndex(spheres.Centers[3 * k + 1] + r, minY), m_CellsY - 1);
      for (SizeValueType j = j0; j <= j1; ++j)
      {
        for (SizeValueType i = i0; i <= i1; ++i)
        {
          visit(j * m_CellsX + i);
        }
      }
    };
    for (SizeValueType k = 0; k < n; ++k)
    {
      forEachCell(k, [&](SizeValueType cell) { ++m_Offsets[cell + 1]; });
    }
    for (SizeValueType c = 0; c + 1 < m_Offsets.size(); ++c)
    {
      m_Offsets[c + 1] += m_Offsets[c];
    }
    m_Members.resize(m_Offsets.back());
    std::vector<SizeValueType> fill(m_Offsets.begin(), m_Offsets.end() - 1);
    for (SizeValueType k = 0; k < n; ++k)
    {
      forEachCell(k, [&](SizeValueType cell) { m_Members[fill[cell]++] = k; });
    }
  }

  /** The sphere whose upper surface is highest above (x, y), and that height in `top`; None when
   * no sphere covers the point. */
  SizeValueType
  Highest(double x, double y, double & top) const
  {
    const double i = std::floor((x - m_MinX) / m_Cell);
    const double j = std::floor((y - m_MinY) / m_Cell);
    if (m_Offsets.empty() ||
        !(i >= 0.0 && j >= 0.0 && i < static_cast<double>(m_CellsX) && j < static_cast<double>(m_CellsY)))
    {
      return SpherePair::None;
    }
    const SizeValueType cell = static_cast<SizeValueType>(j) * m_CellsX + static_cast<SizeValueType>(i);
    SizeValueType       highest = SpherePair::None;
    top = -std::numeric_limits<double>::infinity();
    for (SizeValueType e = m_Offsets[cell]; e < m_Offsets[cell + 1]; ++e)
    {
      const SizeValueType k = m_Members[e];
      const double        dx = x - m_Spheres.Centers[3 * k];
      const double        dy = y - m_Spheres.Centers[3 * k + 1];
      const double        rise2 = m_Spheres.Radii[k] * m_Spheres.Radii[k] - dx * dx - dy * dy;
      if (rise2 >= 0.0 && m_Spheres.Centers[3 * k + 2] + std::sqrt(rise2) > top)
      {
        top = m_Spheres.Centers[3 * k + 2] + std::sqrt(rise2);
        highest = k;
      }
    }
    return highest;
  }

private:
  const SphereArrays &       m_Spheres;
  double                     m_MinX{ 0.0 };
  double                     m_MinY{ 0.0 };
  double                     m_Cell{ 1.0 };
  SizeValueType              m_CellsX{ 0 };
  SizeValueType              m_CellsY{ 0 };
  std::vector<SizeValueType> m_Offsets{};
  std::vector<SizeValueType> m_Members{};
};

SurfaceTracker::SurfaceTracker(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching,
                               const InterpolatedSpheres & at, double occlusionMargin)
  : m_A(a)
  , m_B(b)
  , m_Matching(matching)
  , m_At(at)
  , m_OcclusionMargin(occlusionMargin)
{
  if (at.Spheres.Dimension != 3 || a.Dimension != 3 || b.Dimension != 3)
  {
    throw std::invalid_argument("SurfaceTracker: pixel tracking needs height-field (3D) models");
  }
  if (!(occlusionMargin >= 0.0))
  {
    throw std::invalid_argument("SurfaceTracker: the occlusion margin must be >= 0 (infinity: off)");
  }
  m_Grid = std::make_unique<Grid>(at.Spheres);
  if (std::isfinite(occlusionMargin))
  {
    m_GridA = std::make_unique<Grid>(a);
    m_GridB = std::make_unique<Grid>(b);
  }
}

SurfaceTracker::~SurfaceTracker() = default;

bool
SurfaceTracker::Track(const double p[2], double inA[2], double inB[2]) const
{
  double              top = 0.0;
  const SizeValueType highest = m_Grid->Highest(p[0], p[1], top);
  if (highest == SpherePair::None)
  {
    return false;
  }
  // The surface point in the sphere's own frame at t: u = R(t)^T (q - c) / r, a unit vector.
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const SphereArrays &                    s = m_At.Spheres;
  const Eigen::Map<const RowMajor3>       rotationAtT(&m_At.Rotations[9 * highest]);
  const Eigen::Map<const Eigen::Vector3d> center(&s.Centers[3 * highest]);
  const Eigen::Vector3d u = rotationAtT.transpose() * (Eigen::Vector3d(p[0], p[1], top) - center) / s.Radii[highest];
  const SpherePair &    pair = m_Matching.Pairs[m_At.Pair[highest]];
  // A point that lies under its model's surface there shows nothing of that image: it is marked
  // NaN. Points on the seams between overlapping spheres are slightly under it, hence the margin.
  const double margin = m_OcclusionMargin;
  const auto   carry = [margin](const Grid *            grid,
                              const SphereArrays &    model,
                              SizeValueType           sphere,
                              const Eigen::Vector3d & direction,
                              double                  out[2]) {
    const Eigen::Vector3d q =
      Eigen::Map<const Eigen::Vector3d>(&model.Centers[3 * sphere]) + model.Radii[sphere] * direction;
    double surface = -std::numeric_limits<double>::infinity();
    if (grid)
    {
      grid->Highest(q[0], q[1], surface);
    }
    const bool shown = q[2] >= surface - margin * model.Radii[sphere];
    out[0] = shown ? q[0] : std::numeric_limits<double>::quiet_NaN();
    out[1] = shown ? q[1] : std::numeric_limits<double>::quiet_NaN();
  };
  inA[0] = p[0];
  inA[1] = p[1];
  inB[0] = p[0];
  inB[1] = p[1];
  if (pair.A != SpherePair::None)
  {
    carry(m_GridA.get(), m_A, pair.A, u, inA);
  }
  if (pair.B != SpherePair::None)
  {
    const Eigen::Vector3d turned = (m_At.UseFeatureRotations && pair.A != SpherePair::None)
                                     ? Eigen::Map<const RowMajor3>(pair.Rotation.data()) * u
                                     : u;
    carry(m_GridB.get(), m_B, pair.B, turned, inB);
  }
  return true;
}

namespace
{
/** Calls row(y) for y in [first, last), on the threader's work units when given. */
template <typename TRow>
void
ForEachRow(MultiThreaderBase * threader, IndexValueType first, IndexValueType last, const TRow & row)
{
  if (threader && last - first > 1)
  {
    threader->ParallelizeArray(
      0,
      static_cast<SizeValueType>(last - first),
      [&row, first](SizeValueType y) { row(first + static_cast<IndexValueType>(y)); },
      nullptr);
    return;
  }
  for (IndexValueType y = first; y < last; ++y)
  {
    row(y);
  }
}

/** Four moves per pixel (to A, then to B) over [Begin, End), NaN where a side is not tracked. */
struct MoveField
{
  IndexValueType      Begin[2]{ 0, 0 };
  IndexValueType      End[2]{ 0, 0 };
  SizeValueType       Width{ 0 };
  std::vector<double> Values{};

  double *
  At(IndexValueType x, IndexValueType y)
  {
    return &Values[4 * (static_cast<SizeValueType>(x - Begin[0]) + Width * static_cast<SizeValueType>(y - Begin[1]))];
  }
  const double *
  At(IndexValueType x, IndexValueType y) const
  {
    return &Values[4 * (static_cast<SizeValueType>(x - Begin[0]) + Width * static_cast<SizeValueType>(y - Begin[1]))];
  }
};

/** Fills `field` with the tracked moves of its pixels. */
void
TrackRawMoves(const SurfaceTracker & tracker, const TrackingGrid & grid, MoveField & field,
              MultiThreaderBase * threader)
{
  ForEachRow(threader, field.Begin[1], field.End[1], [&](IndexValueType y) {
    for (IndexValueType x = field.Begin[0]; x < field.End[0]; ++x)
    {
      const double u = grid.Spacing[0] * static_cast<double>(x);
      const double v = grid.Spacing[1] * static_cast<double>(y);
      const double p[2] = { grid.Origin[0] + grid.Direction[0] * u + grid.Direction[1] * v,
                            grid.Origin[1] + grid.Direction[2] * u + grid.Direction[3] * v };
      double       inA[2];
      double       inB[2];
      if (tracker.Track(p, inA, inB))
      {
        double * move = field.At(x, y);
        move[0] = inA[0] - p[0];
        move[1] = inA[1] - p[1];
        move[2] = inB[0] - p[0];
        move[3] = inB[1] - p[1];
      }
    }
  });
}

/** Per component, the median of the covered moves of `field` within `radius` of (x, y), written to
 * `move`; `window` is scratch. A side's two components are NaN together; the pixel's own hidden
 * side stays hidden. */
void
MedianMove(const MoveField & field, IndexValueType x, IndexValueType y, IndexValueType radius,
           std::vector<double> (&window)[4], double * move)
{
  const double * own = field.At(x, y);
  for (auto & values : window)
  {
    values.clear();
  }
  for (IndexValueType ny = std::max(field.Begin[1], y - radius); ny < std::min(field.End[1], y + radius + 1); ++ny)
  {
    for (IndexValueType nx = std::max(field.Begin[0], x - radius); nx < std::min(field.End[0], x + radius + 1); ++nx)
    {
      const double * m = field.At(nx, ny);
      for (unsigned int c = 0; c < 4; ++c)
      {
        if (!std::isnan(m[c]) && !std::isnan(own[c]))
        {
          window[c].push_back(m[c]);
        }
      }
    }
  }
  for (unsigned int c = 0; c < 4; ++c)
  {
    if (window[c].empty())
    {
      continue;
    }
    const auto middle = window[c].begin() + static_cast<std::ptrdiff_t>(window[c].size() / 2);
    std::nth_element(window[c].begin(), middle, window[c].end());
    move[c] = *middle;
  }
}
} // namespace

std::vector<double>
TrackDisplacements(const SurfaceTracker & tracker, const TrackingGrid & grid, const IndexValueType regionIndex[2],
                   const SizeValueType regionSize[2], unsigned int medianRadius, MultiThreaderBase * threader)
{
  // Pass 1: the raw tracked moves over the region and the median window around it.
  MoveField field;
  for (unsigned int d = 0; d < 2; ++d)
  {
    const auto bufferEnd = grid.BufferIndex[d] + static_cast<IndexValueType>(grid.BufferSize[d]);
    const auto regionEnd = regionIndex[d] + static_cast<IndexValueType>(regionSize[d]);
    if (regionIndex[d] < grid.BufferIndex[d] || regionEnd > bufferEnd)
    {
      throw std::invalid_argument("TrackDisplacements: the region is not inside the buffer");
    }
    field.Begin[d] = std::max(grid.BufferIndex[d], regionIndex[d] - static_cast<IndexValueType>(medianRadius));
    field.End[d] = std::min(bufferEnd, regionEnd + static_cast<IndexValueType>(medianRadius));
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  field.Width = static_cast<SizeValueType>(field.End[0] - field.Begin[0]);
  field.Values.assign(4 * field.Width * static_cast<SizeValueType>(field.End[1] - field.Begin[1]), nan);
  TrackRawMoves(tracker, grid, field, threader);
  if (medianRadius == 0 && field.Begin[0] == regionIndex[0] && field.Begin[1] == regionIndex[1])
  {
    return std::move(field.Values);
  }

  // Pass 2: per component, the median of the window's covered moves.
  std::vector<double> moves(4 * regionSize[0] * regionSize[1], nan);
  ForEachRow(
    threader, regionIndex[1], regionIndex[1] + static_cast<IndexValueType>(regionSize[1]), [&](IndexValueType y) {
      std::vector<double> window[4];
      for (IndexValueType x = regionIndex[0]; x < regionIndex[0] + static_cast<IndexValueType>(regionSize[0]); ++x)
      {
        const double * own = field.At(x, y);
        if (std::isnan(own[0]) && std::isnan(own[2]))
        {
          continue; // not covered, or hidden on both sides: nothing to take the median of
        }
        MedianMove(field,
                   x,
                   y,
                   static_cast<IndexValueType>(medianRadius),
                   window,
                   &moves[4 * (static_cast<SizeValueType>(x - regionIndex[0]) +
                               regionSize[0] * static_cast<SizeValueType>(y - regionIndex[1]))]);
      }
    });
  return moves;
}

namespace
{
/** The mean and covariance of a shape's samples (the third axis of a 2D shape set to 1), with a
 * floor on the spread: a flat shape (one pixel thick) still needs an invertible covariance. */
void
ComputeGaussianMoments(const SphereArrays & samples, Eigen::Vector3d & mean, Eigen::Matrix3d & covariance)
{
  const unsigned int D = samples.Dimension;
  const auto         n = static_cast<double>(samples.GetNumberOfSpheres());
  mean.setZero();
  covariance.setZero();
  for (SizeValueType i = 0; i < samples.GetNumberOfSpheres(); ++i)
  {
    for (unsigned int d = 0; d < D; ++d)
    {
      mean[d] += samples.Centers[i * D + d] / n;
    }
  }
  for (SizeValueType i = 0; i < samples.GetNumberOfSpheres(); ++i)
  {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (unsigned int d = 0; d < D; ++d)
    {
      x[d] = samples.Centers[i * D + d] - mean[d];
    }
    covariance += x * x.transpose() / n;
  }
  const double floor = 1e-3 * covariance.trace() / D + std::numeric_limits<double>::min();
  for (unsigned int d = 0; d < D; ++d)
  {
    covariance(d, d) += floor;
  }
  if (D == 2)
  {
    covariance(2, 2) = 1.0;
  }
}

/** The rotation of a similarity alignment (its matrix over its scale); throws unless the alignment
 * is a scaled proper rotation. */
Eigen::Matrix3d
RotationOfSimilarity(const SphereAlignment & alignment)
{
  const unsigned int D = alignment.Dimension;
  Eigen::Matrix3d    rotation = Eigen::Matrix3d::Identity();
  for (unsigned int i = 0; i < D; ++i)
  {
    for (unsigned int j = 0; j < D; ++j)
    {
      rotation(i, j) = alignment.Matrix[i * D + j] / alignment.Scale;
    }
  }
  if (!(alignment.Scale > 0.0) || !((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() < 1e-6) ||
      rotation.determinant() < 0.0)
  {
    throw std::invalid_argument("ShapeCorrespondence: the alignment is not a similarity (a scaled proper rotation)");
  }
  return rotation;
}

/** The optimal-transport map between two Gaussians' covariances, L = C^-1/2 (C^1/2 C_B C^1/2)^1/2
 * C^-1/2 (C the first). */
Eigen::Matrix3d
TransportStretch(const Eigen::Matrix3d & covariance, const Eigen::Matrix3d & covarianceB)
{
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> roots(covariance);
  const Eigen::Matrix3d                                root = roots.operatorSqrt();
  const Eigen::Matrix3d                                inverseRoot = roots.operatorInverseSqrt();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> middle(root * covarianceB * root);
  return inverseRoot * middle.operatorSqrt() * inverseRoot;
}

/** The volume-weighted mean sphere radius of a model: its typical half-thickness. */
double
MeanRadius(const SphereArrays & s)
{
  double volume = 0.0;
  double moment = 0.0;
  for (const double r : s.Radii)
  {
    volume += std::pow(r, s.Dimension);
    moment += std::pow(r, s.Dimension + 1);
  }
  return volume > 0.0 ? moment / volume : 0.0;
}

/** The samples of a residual field (positions and moves, D coordinates each, and weights), and the
 * box that holds every sphere they come from. */
struct ResidualSamples
{
  std::vector<double>   Positions{};
  std::vector<double>   Moves{};
  std::vector<double>   Weights{};
  std::array<double, 3> Low{
    { std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max() }
  };
  std::array<double, 3> High{
    { -std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), -std::numeric_limits<double>::max() }
  };
};

/** Spreads the weighted moves of `samples` over the grid nodes within `reach` by a Gaussian of
 * `sigma`, and normalises; a faint uniform sample of the mean move keeps the field defined, and
 * smooth, everywhere. Returns D values per node, x fastest. */
std::vector<double>
SpreadResidual(const ResidualSamples & samples, unsigned int D, double sigma, double reach,
               const std::array<double, 3> & origin, double spacing, const std::array<SizeValueType, 3> & size)
{
  SizeValueType numberOfNodes = 1;
  for (unsigned int d = 0; d < D; ++d)
  {
    numberOfNodes *= size[d];
  }
  const SizeValueType   strideY = size[0];
  const SizeValueType   strideZ = size[0] * size[1];
  const double          spread = -0.5 / (sigma * sigma);
  std::vector<double>   weightSums(numberOfNodes, 0.0);
  std::vector<double>   field(numberOfNodes * D, 0.0);
  std::array<double, 3> meanMove{ { 0, 0, 0 } };
  double                weightTotal = 0.0;
  double                weightMaximum = 0.0;
  for (SizeValueType k = 0; k < samples.Weights.size(); ++k)
  {
    const double * p = &samples.Positions[k * D];
    const double * move = &samples.Moves[k * D];
    const double   weight = samples.Weights[k];
    SizeValueType  first[3] = { 0, 0, 0 };
    SizeValueType  last[3] = { 0, 0, 0 };
    for (unsigned int d = 0; d < D; ++d)
    {
      first[d] = static_cast<SizeValueType>(std::max(0.0, std::ceil((p[d] - reach - origin[d]) / spacing)));
      last[d] = std::min(size[d] - 1, static_cast<SizeValueType>(std::floor((p[d] + reach - origin[d]) / spacing)));
      meanMove[d] += weight * move[d];
    }
    weightTotal += weight;
    weightMaximum = std::max(weightMaximum, weight);
    for (SizeValueType z = first[2]; z <= last[2]; ++z)
    {
      const double dz = D == 3 ? origin[2] + spacing * z - p[2] : 0.0;
      for (SizeValueType y = first[1]; y <= last[1]; ++y)
      {
        const double dy = origin[1] + spacing * y - p[1];
        for (SizeValueType x = first[0]; x <= last[0]; ++x)
        {
          const double        dx = origin[0] + spacing * x - p[0];
          const double        w = weight * std::exp(spread * (dx * dx + dy * dy + dz * dz));
          const SizeValueType node = z * strideZ + y * strideY + x;
          weightSums[node] += w;
          for (unsigned int d = 0; d < D; ++d)
          {
            field[node * D + d] += w * move[d];
          }
        }
      }
    }
  }
  const double faint = 1e-3 * weightMaximum;
  for (SizeValueType node = 0; node < numberOfNodes; ++node)
  {
    for (unsigned int d = 0; d < D; ++d)
    {
      field[node * D + d] = (field[node * D + d] + faint * meanMove[d] / weightTotal) / (weightSums[node] + faint);
    }
  }
  return field;
}
/** The samples of the residual field of matched models: each pair's move in the aligned frame
 * beyond the stretch, weighted by its volume. `mapA(p, q)` takes a centre of A to the aligned frame,
 * `stretchDisplacement(q, v)` gives the stretch's move at q. */
template <typename TMapA, typename TStretchDisplacement>
ResidualSamples
CollectResidualSamples(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching, double scale,
                       const TMapA & mapA, const TStretchDisplacement & stretchDisplacement)
{
  const unsigned int D = a.Dimension;
  ResidualSamples    samples;
  for (const SpherePair & pair : matching.Pairs)
  {
    if (pair.A == SpherePair::None || pair.B == SpherePair::None)
    {
      continue;
    }
    if (pair.A >= a.GetNumberOfSpheres() || pair.B >= b.GetNumberOfSpheres())
    {
      throw std::invalid_argument("ShapeCorrespondence: the matching does not belong to these models");
    }
    double mapped[3];
    mapA(&a.Centers[pair.A * D], mapped);
    double stretchMove[3];
    stretchDisplacement(mapped, stretchMove);
    const double radiusA = scale * a.Radii[pair.A];
    const double radiusB = b.Radii[pair.B];
    for (unsigned int d = 0; d < D; ++d)
    {
      const double target = b.Centers[pair.B * D + d];
      samples.Positions.push_back(mapped[d]);
      samples.Moves.push_back(target - mapped[d] - stretchMove[d]);
      samples.Low[d] = std::min({ samples.Low[d], mapped[d] - radiusA, target - radiusB });
      samples.High[d] = std::max({ samples.High[d], mapped[d] + radiusA, target + radiusB });
    }
    samples.Weights.push_back(std::pow(radiusA, D) + std::pow(radiusB, D));
  }
  if (samples.Weights.empty())
  {
    throw std::invalid_argument("ShapeCorrespondence: the matching has no pairs");
  }
  return samples;
}
} // namespace

ShapeCorrespondence::ShapeCorrespondence(const SphereAlignment & alignment, const SphereArrays & samplesA,
                                         const SphereArrays & samplesB)
{
  const unsigned int D = alignment.Dimension;
  m_Dimension = D;
  if ((D != 2 && D != 3) || samplesA.Dimension != D || samplesB.Dimension != D)
  {
    throw std::invalid_argument("ShapeCorrespondence: the shapes and the alignment must be both 2D or both 3D");
  }
  if (samplesA.GetNumberOfSpheres() == 0 || samplesB.GetNumberOfSpheres() == 0)
  {
    throw std::invalid_argument("ShapeCorrespondence: a shape has no samples");
  }

  // The alignment as a pose: scale, proper rotation, and the centres it pivots on.
  m_Scale = alignment.Scale;
  const Eigen::Matrix3d rotation = RotationOfSimilarity(alignment);
  for (unsigned int i = 0; i < D; ++i)
  {
    for (unsigned int j = 0; j < D; ++j)
    {
      m_Rotation[i * D + j] = rotation(i, j);
    }
  }
  Eigen::Vector3d meanA;
  Eigen::Vector3d meanB;
  Eigen::Matrix3d covarianceA;
  Eigen::Matrix3d covarianceB;
  ComputeGaussianMoments(samplesA, meanA, covarianceA);
  ComputeGaussianMoments(samplesB, meanB, covarianceB);
  for (unsigned int i = 0; i < D; ++i)
  {
    m_CenterA[i] = meanA[i];
    m_CenterB[i] = alignment.Offset[i];
    for (unsigned int j = 0; j < D; ++j)
    {
      m_CenterB[i] += alignment.Matrix[i * D + j] * meanA[j];
    }
  }
  // The second-order part of the change: the optimal-transport map between the shapes' Gaussians
  // (A's aligned). It is symmetric positive definite, so (1 - t) I + t L stays invertible: a ball
  // becomes an ellipsoid by stretching, not by chance pairings of its many alike spheres.
  const Eigen::Matrix3d stretch =
    TransportStretch(m_Scale * m_Scale * rotation * covarianceA * rotation.transpose(), covarianceB);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> stretchRoots(stretch);
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Map(m_StretchAxes.data()) = stretchRoots.eigenvectors();
  for (unsigned int k = 0; k < 3; ++k)
  {
    m_StretchValues[k] = std::max(stretchRoots.eigenvalues()[k], std::numeric_limits<double>::min());
  }
  for (unsigned int i = 0; i < D; ++i)
  {
    for (unsigned int j = 0; j < D; ++j)
    {
      m_Stretch[i * D + j] = stretch(i, j);
    }
    m_StretchFrom[i] = m_CenterB[i];
    m_StretchTo[i] = meanB[i];
  }
}

void
ShapeCorrespondence::AddSphereResidual(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching,
                                       double sigma)
{
  const unsigned int D = m_Dimension;
  if (a.Dimension != D || b.Dimension != D)
  {
    throw std::invalid_argument("ShapeCorrespondence: the models are not of the shapes' dimension");
  }
  if (a.GetNumberOfSpheres() == 0 || b.GetNumberOfSpheres() == 0)
  {
    throw std::invalid_argument("ShapeCorrespondence: a model has no spheres");
  }
  if (!(sigma >= 0.0) || !std::isfinite(sigma))
  {
    throw std::invalid_argument("ShapeCorrespondence: sigma must be >= 0 and finite");
  }
  // By default the typical half-thickness of the shapes, in the aligned frame.
  m_Sigma = sigma > 0.0 ? sigma : m_Scale * MeanRadius(a) + MeanRadius(b);
  if (!(m_Sigma > 0.0) || !std::isfinite(m_Sigma))
  {
    throw std::invalid_argument("ShapeCorrespondence: the models have no volume");
  }
  const auto mapA = [this, D](const double * p, double * q) {
    for (unsigned int i = 0; i < D; ++i)
    {
      q[i] = m_CenterB[i];
      for (unsigned int j = 0; j < D; ++j)
      {
        q[i] += m_Scale * m_Rotation[i * D + j] * (p[j] - m_CenterA[j]);
      }
    }
  };
  const ResidualSamples samples = CollectResidualSamples(
    a, b, matching, m_Scale, mapA, [this](const double * q, double * v) { this->StretchDisplacement(q, v); });

  // Grid over all spheres plus the Gaussian's reach; far points clamp to its border.
  const double reach = 3.0 * m_Sigma;
  m_GridSpacing = 0.5 * m_Sigma;
  double nodes = 1.0;
  for (unsigned int d = 0; d < D; ++d)
  {
    nodes *= (samples.High[d] - samples.Low[d] + 2.0 * reach) / m_GridSpacing + 1.0;
  }
  constexpr double maximumNodes = 4.0e6;
  if (nodes > maximumNodes)
  {
    m_GridSpacing *= std::pow(nodes / maximumNodes, 1.0 / D);
  }
  for (unsigned int d = 0; d < D; ++d)
  {
    m_GridOrigin[d] = samples.Low[d] - reach;
    m_GridSize[d] =
      static_cast<SizeValueType>(std::ceil((samples.High[d] - samples.Low[d] + 2.0 * reach) / m_GridSpacing)) + 1;
  }
  m_Field = SpreadResidual(samples, D, m_Sigma, reach, m_GridOrigin, m_GridSpacing, m_GridSize);
  m_HasResidual = true;
}


void
ShapeCorrespondence::StretchDisplacement(const double * q, double * v) const
{
  const unsigned int D = m_Dimension;
  for (unsigned int i = 0; i < D; ++i)
  {
    v[i] = m_StretchTo[i] - q[i];
    for (unsigned int j = 0; j < D; ++j)
    {
      v[i] += m_Stretch[i * D + j] * (q[j] - m_StretchFrom[j]);
    }
  }
}

void
ShapeCorrespondence::Displacement(const double * q, double * v) const
{
  double residual[3];
  this->ResidualDisplacement(q, residual);
  this->StretchDisplacement(q, v);
  for (unsigned int d = 0; d < m_Dimension; ++d)
  {
    v[d] += residual[d];
  }
}

void
ShapeCorrespondence::ResidualDisplacement(const double * q, double * v) const
{
  const unsigned int D = m_Dimension;
  if (!m_HasResidual)
  {
    for (unsigned int d = 0; d < D; ++d)
    {
      v[d] = 0.0;
    }
    return;
  }
  SizeValueType base[3] = { 0, 0, 0 };
  double        fraction[3] = { 0, 0, 0 };
  for (unsigned int d = 0; d < D; ++d)
  {
    const double u = std::clamp((q[d] - m_GridOrigin[d]) / m_GridSpacing, 0.0, static_cast<double>(m_GridSize[d] - 1));
    base[d] = std::min(static_cast<SizeValueType>(u), m_GridSize[d] > 1 ? m_GridSize[d] - 2 : 0);
    fraction[d] = m_GridSize[d] > 1 ? u - static_cast<double>(base[d]) : 0.0;
  }
  for (unsigned int d = 0; d < D; ++d)
  {
    v[d] = 0.0;
  }
  const unsigned int corners = 1u << D;
  for (unsigned int corner = 0; corner < corners; ++corner)
  {
    double        w = 1.0;
    SizeValueType node = 0;
    SizeValueType stride = 1;
    for (unsigned int d = 0; d < D; ++d)
    {
      const bool upper = (corner >> d) & 1u;
      w *= upper ? fraction[d] : 1.0 - fraction[d];
      node += (base[d] + (upper && m_GridSize[d] > 1 ? 1 : 0)) * stride;
      stride *= m_GridSize[d];
    }
    for (unsigned int d = 0; d < D; ++d)
    {
      v[d] += w * m_Field[node * D + d];
    }
  }
}

void
ShapeCorrespondence::ToAlignedFrame(const double * x, double t, double * y) const
{
  // The pose at t maps the aligned frame onto the frame at t: turning R_t R^T about the moving
  // centre and scaling by s^(t - 1); y is the inverse of that map at x.
  const unsigned int D = m_Dimension;
  double             rotationAtT[9];
  SlerpFromIdentity(D, m_Rotation.data(), t, rotationAtT);
  double relative[3];
  double turned[3];
  for (unsigned int d = 0; d < D; ++d)
  {
    relative[d] = x[d] - ((1.0 - t) * m_CenterA[d] + t * m_CenterB[d]);
  }
  for (unsigned int i = 0; i < D; ++i)
  {
    turned[i] = 0.0;
    for (unsigned int j = 0; j < D; ++j)
    {
      turned[i] += rotationAtT[j * D + i] * relative[j];
    }
  }
  const double scale = std::pow(m_Scale, 1.0 - t);
  for (unsigned int i = 0; i < D; ++i)
  {
    y[i] = m_CenterB[i];
    for (unsigned int j = 0; j < D; ++j)
    {
      y[i] += scale * m_Rotation[i * D + j] * turned[j];
    }
  }
}

void
ShapeCorrespondence::Track(const double * x, double t, double * inA, double * inB) const
{
  const unsigned int D = m_Dimension;
  t = std::clamp(t, 0.0, 1.0);
  double y[3] = { 0, 0, 0 };
  this->ToAlignedFrame(x, t, y);
  // The shape at t in the aligned frame is Phi_t(q) = m + t (mB - m) + L^t (q - m) + t r(q), with
  // m and mB the aligned A's and B's centres, L the stretch and r the residual: L^t (not
  // (1 - t) I + t L) makes the volume change monotonically, by det(L)^t. y = Phi_t(q) is solved
  // for the stretch exactly and for the smooth residual by fixed-point iteration.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  for (unsigned int d = 0; d < D; ++d)
  {
    shift[d] = m_StretchFrom[d] + t * (m_StretchTo[d] - m_StretchFrom[d]);
  }
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> axes(m_StretchAxes.data());
  const auto                                                           power = [&](double exponent) {
    Eigen::Vector3d values;
    for (unsigned int k = 0; k < 3; ++k)
    {
      values[k] = std::pow(m_StretchValues[k], exponent);
    }
    return Eigen::Matrix3d(axes * values.asDiagonal() * axes.transpose());
  };
  const Eigen::Matrix3d  stretchAtT = power(t);
  const Eigen::Matrix3d  inverseStretchAtT = power(-t);
  const Eigen::Vector3d  from(m_StretchFrom[0], m_StretchFrom[1], m_StretchFrom[2]);
  const Eigen::Vector3d  target(y[0], y[1], y[2]);
  Eigen::Vector3d        q = target;
  Eigen::Vector3d        residual = Eigen::Vector3d::Zero();
  constexpr unsigned int maximumIterations = 20;
  const double           tolerance = 1e-4 * m_GridSpacing;
  for (unsigned int iteration = 0; iteration < maximumIterations; ++iteration)
  {
    const Eigen::Vector3d next = from + inverseStretchAtT * (target - shift - t * residual);
    const double          change = (next - q).cwiseAbs().maxCoeff();
    q = next;
    this->ResidualDisplacement(q.data(), residual.data());
    if (change < tolerance)
    {
      break;
    }
  }
  // B's point is y plus what is left of the way, S(q) + r(q) - Phi_t(q): exactly y at t = 1.
  double v[3];
  this->Displacement(q.data(), v);
  const Eigen::Vector3d atT = shift + stretchAtT * (q - from) + t * residual;
  double                origin[3];
  for (unsigned int d = 0; d < D; ++d)
  {
    inB[d] = y[d] + q[d] + v[d] - atT[d];
    origin[d] = q[d] - m_CenterB[d];
  }
  for (unsigned int i = 0; i < D; ++i)
  {
    inA[i] = m_CenterA[i];
    for (unsigned int j = 0; j < D; ++j)
    {
      inA[i] += m_Rotation[j * D + i] * origin[j] / m_Scale;
    }
  }
}

} // end namespace itk
