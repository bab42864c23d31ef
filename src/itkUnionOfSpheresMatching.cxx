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
#include "itkUnionOfSpheresMatching.h"
#include "itkMath.h"

#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace itk
{
namespace
{
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

Eigen::Map<const Vector>
CenterOf(const SphereArrays & s, SizeValueType i)
{
  return Eigen::Map<const Vector>(s.Centers.data() + i * s.Dimension, s.Dimension);
}

void
CheckSpheres(const SphereArrays & s, const char * name)
{
  if (s.Dimension != 2 && s.Dimension != 3)
  {
    throw std::invalid_argument(std::string(name) + ": dimension must be 2 or 3");
  }
  if (s.Centers.size() != s.Radii.size() * s.Dimension)
  {
    throw std::invalid_argument(std::string(name) + ": centre and radius counts do not match");
  }
  if (s.Radii.empty())
  {
    throw std::invalid_argument(std::string(name) + ": the union of spheres is empty");
  }
  for (const double c : s.Centers)
  {
    if (!std::isfinite(c))
    {
      throw std::invalid_argument(std::string(name) + ": a centre is not finite");
    }
  }
  for (const double r : s.Radii)
  {
    if (!(r >= 0.0) || !std::isfinite(r))
    {
      throw std::invalid_argument(std::string(name) + ": a radius is negative or not finite");
    }
  }
}

/** Z-order key of a point quantised to 20 bits per axis (16 in 4D) over [lower, lower + extent]. */
std::uint64_t
MortonKey(unsigned int dimension, const double * p, const double * lower, const double * extent)
{
  const unsigned int bits = dimension == 4 ? 16 : 20;
  const double       levels = static_cast<double>(std::uint64_t{ 1 } << bits);
  std::uint64_t      key = 0;
  for (unsigned int d = 0; d < dimension; ++d)
  {
    const double u = extent[d] > 0.0 ? (p[d] - lower[d]) / extent[d] : 0.0;
    const auto   q = static_cast<std::uint64_t>(std::min(levels - 1.0, std::max(0.0, u * levels)));
    for (unsigned int bit = 0; bit < bits; ++bit)
    {
      key |= ((q >> bit) & 1u) << (dimension * bit + d);
    }
  }
  return key;
}

std::vector<SizeValueType>
MortonOrder(unsigned int dimension, const std::vector<double> & p, const double * lower, const double * extent)
{
  const SizeValueType                                  n = p.size() / dimension;
  std::vector<std::pair<std::uint64_t, SizeValueType>> keyed(n);
  for (SizeValueType i = 0; i < n; ++i)
  {
    keyed[i] = { MortonKey(dimension, &p[i * dimension], lower, extent), i };
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<SizeValueType> order(n);
  for (SizeValueType r = 0; r < n; ++r)
  {
    order[r] = keyed[r].second;
  }
  return order;
}

/** A k-d tree over points of 1 to 4 coordinates: exact k nearest neighbours, ordered by squared
 * distance and then by index, so ties always resolve the same way. Unlike a uniform grid it adapts
 * to points that fill only a thin part of their box (the spheres of a height field in the space of
 * centres and radii), where a grid's cells are mostly empty and searches visit thousands. */
class PointTree
{
public:
  PointTree(unsigned int dimension, const std::vector<double> & points)
    : m_Dimension(dimension)
    , m_Points(points)
    , m_Order(points.size() / dimension)
  {
    std::iota(m_Order.begin(), m_Order.end(), SizeValueType{ 0 });
    if (!m_Order.empty())
    {
      Build(0, m_Order.size());
    }
  }

  /** The k nearest points of q (fewer if there are fewer points), nearest first. */
  void
  FindNearest(const double * q, SizeValueType k, std::vector<std::pair<double, SizeValueType>> & found) const
  {
    found.clear();
    if (!m_Nodes.empty() && k > 0)
    {
      Search(0, q, k, found);
    }
    std::sort_heap(found.begin(), found.end());
  }

  /** Squared distance from q to point j. */
  double
  SquaredDistance(const double * q, SizeValueType j) const
  {
    double d2 = 0.0;
    for (unsigned int d = 0; d < m_Dimension; ++d)
    {
      const double diff = q[d] - Coordinate(j, d);
      d2 += diff * diff;
    }
    return d2;
  }

private:
  static constexpr SizeValueType LeafSize = 8;
  static constexpr SizeValueType NoChild = ~SizeValueType{ 0 };
  struct Node
  {
    SizeValueType Begin;
    SizeValueType End;
    unsigned int  Axis;
    double        Split;
    SizeValueType Low;
    SizeValueType High;
  };

  double
  Coordinate(SizeValueType point, unsigned int axis) const
  {
    return m_Points[point * m_Dimension + axis];
  }

  /** Splits [begin, end) of m_Order at the median of its widest axis; returns the node's index. */
  SizeValueType
  Build(SizeValueType begin, SizeValueType end)
  {
    const SizeValueType index = m_Nodes.size();
    m_Nodes.push_back({ begin, end, 0, 0.0, NoChild, NoChild });
    if (end - begin <= LeafSize)
    {
      return index;
    }
    unsigned int axis = 0;
    double       widest = -1.0;
    for (unsigned int d = 0; d < m_Dimension; ++d)
    {
      double lo = std::numeric_limits<double>::infinity();
      double hi = -lo;
      for (SizeValueType e = begin; e < end; ++e)
      {
        lo = std::min(lo, Coordinate(m_Order[e], d));
        hi = std::max(hi, Coordinate(m_Order[e], d));
      }
      if (hi - lo > widest)
      {
        widest = hi - lo;
        axis = d;
      }
    }
    const SizeValueType middle = begin + (end - begin) / 2;
    std::nth_element(m_Order.begin() + begin,
                     m_Order.begin() + middle,
                     m_Order.begin() + end,
                     [this, axis](SizeValueType a, SizeValueType b) {
                       const double ca = Coordinate(a, axis);
                       const double cb = Coordinate(b, axis);
                       return ca < cb || (ca == cb && a < b);
                     });
    const double split = Coordinate(m_Order[middle], axis);
    const auto   low = Build(begin, middle);
    const auto   high = Build(middle, end);
    m_Nodes[index].Axis = axis;
    m_Nodes[index].Split = split;
    m_Nodes[index].Low = low;
    m_Nodes[index].High = high;
    return index;
  }

  /** `found` is a max-heap of the best k so far. Points on the splitting plane may lie on either
   * side, so the far side is searched unless it is strictly farther than the k-th best. */
  void
  Search(SizeValueType index, const double * q, SizeValueType k,
         std::vector<std::pair<double, SizeValueType>> & found) const
  {
    const Node & node = m_Nodes[index];
    if (node.Low == NoChild)
    {
      for (SizeValueType e = node.Begin; e < node.End; ++e)
      {
        const SizeValueType                    j = m_Order[e];
        const std::pair<double, SizeValueType> candidate(SquaredDistance(q, j), j);
        if (found.size() < k)
        {
          found.push_back(candidate);
          std::push_heap(found.begin(), found.end());
        }
        else if (candidate < found.front())
        {
          std::pop_heap(found.begin(), found.end());
          found.back() = candidate;
          std::push_heap(found.begin(), found.end());
        }
      }
      return;
    }
    const double offset = q[node.Axis] - node.Split;
    Search(offset < 0.0 ? node.Low : node.High, q, k, found);
    if (found.size() < k || offset * offset <= found.front().first)
    {
      Search(offset < 0.0 ? node.High : node.Low, q, k, found);
    }
  }

  unsigned int                m_Dimension;
  const std::vector<double> & m_Points;
  std::vector<SizeValueType>  m_Order;
  std::vector<Node>           m_Nodes;
};

} // namespace

std::vector<double>
ComputeSphereFeatures(const SphereArrays & spheres, const UnionOfSpheresIndexLists & neighbors)
{
  const unsigned int  D = spheres.Dimension;
  const SizeValueType n = spheres.GetNumberOfSpheres();
  if (neighbors.GetNumberOfLists() != n)
  {
    throw std::invalid_argument("ComputeSphereFeatures: one neighbour list per sphere is needed");
  }
  constexpr unsigned int     B = UnionOfSpheresFeatureBranches;
  std::vector<double>        tips(n * B * D, 0.0);
  std::vector<SizeValueType> largest;
  const double               twoOverPi = 2.0 / Math::pi;
  for (SizeValueType s = 0; s < n; ++s)
  {
    largest.assign(neighbors[s].begin(), neighbors[s].end());
    const auto count = std::min<SizeValueType>(B, largest.size());
    std::partial_sort(largest.begin(), largest.begin() + count, largest.end(), [&](SizeValueType p, SizeValueType q) {
      return spheres.Radii[p] > spheres.Radii[q] || (spheres.Radii[p] == spheres.Radii[q] && p < q);
    });
    for (SizeValueType k = 0; k < count; ++k)
    {
      const SizeValueType t = largest[k];
      const Vector        direction = CenterOf(spheres, t) - CenterOf(spheres, s);
      const double        distance = direction.norm();
      if (distance == 0.0)
      {
        continue; // concentric: no direction, a branch of length 0
      }
      const double gradient = (spheres.Radii[t] - spheres.Radii[s]) / distance;
      const double length = 1.0 + twoOverPi * std::atan(gradient);
      for (unsigned int d = 0; d < D; ++d)
      {
        tips[(s * B + k) * D + d] = length * direction[d] / distance;
      }
    }
  }
  return tips;
}

double
FeatureDistance(unsigned int dimension, const double * tipsA, const double * tipsB, double * rotation)
{
  constexpr unsigned int B = UnionOfSpheresFeatureBranches;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> a(tipsA, B, dimension);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> b(tipsB, B, dimension);
  // Kabsch: R minimises sum |R a_k - b_k|^2 over proper rotations.
  const Matrix             h = a.transpose() * b;
  Eigen::JacobiSVD<Matrix> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix                   correction = Matrix::Identity(dimension, dimension);
  correction(dimension - 1, dimension - 1) =
    (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Matrix r = svd.matrixV() * correction * svd.matrixU().transpose();
  double       distance = 0.0;
  for (unsigned int k = 0; k < B; ++k)
  {
    distance += (r * a.row(k).transpose() - b.row(k).transpose()).norm();
  }
  if (rotation)
  {
    for (unsigned int i = 0; i < dimension; ++i)
    {
      for (unsigned int j = 0; j < dimension; ++j)
      {
        rotation[i * dimension + j] = r(i, j);
      }
    }
  }
  return distance;
}

SparseCosts
NearestCandidates(unsigned int dimension, const std::vector<double> & queries, const std::vector<double> & points,
                  SizeValueType k, bool guaranteeAssignment)
{
  constexpr unsigned int MaximumDimension = 4;
  const unsigned int     D = dimension;
  if (D < 1 || D > MaximumDimension || queries.size() % D != 0 || points.size() % D != 0 || points.empty() || k == 0)
  {
    throw std::invalid_argument("NearestCandidates: bad dimension, arrays or k");
  }
  const auto finite = [](double x) { return std::isfinite(x); };
  if (!std::all_of(queries.begin(), queries.end(), finite) || !std::all_of(points.begin(), points.end(), finite))
  {
    throw std::invalid_argument("NearestCandidates: coordinates must be finite");
  }
  const SizeValueType nq = queries.size() / D;
  const SizeValueType np = points.size() / D;
  if (guaranteeAssignment && nq > np)
  {
    throw std::invalid_argument("NearestCandidates: more queries than points cannot all be assigned");
  }
  k = std::min(k, np);
  std::vector<SizeValueType> partner;
  if (guaranteeAssignment)
  {
    double lower[MaximumDimension];
    double extent[MaximumDimension];
    for (unsigned int d = 0; d < D; ++d)
    {
      lower[d] = std::numeric_limits<double>::infinity();
      double upper = -lower[d];
      for (const auto * set : { &queries, &points })
      {
        for (SizeValueType i = 0; i < set->size() / D; ++i)
        {
          lower[d] = std::min(lower[d], (*set)[i * D + d]);
          upper = std::max(upper, (*set)[i * D + d]);
        }
      }
      extent[d] = upper - lower[d];
    }
    const auto queryOrder = MortonOrder(D, queries, lower, extent);
    const auto pointOrder = MortonOrder(D, points, lower, extent);
    partner.resize(nq);
    for (SizeValueType r = 0; r < nq; ++r)
    {
      partner[queryOrder[r]] = pointOrder[r * np / nq];
    }
  }

  const PointTree tree(D, points);
  SparseCosts     result;
  result.Offsets.push_back(0);
  std::vector<std::pair<double, SizeValueType>> found;
  for (SizeValueType i = 0; i < nq; ++i)
  {
    const double * q = &queries[i * D];
    tree.FindNearest(q, k, found);
    for (const auto & neighbor : found)
    {
      result.Columns.push_back(neighbor.second);
      result.Costs.push_back(neighbor.first);
    }
    if (guaranteeAssignment)
    {
      result.Columns.push_back(partner[i]);
      result.Costs.push_back(tree.SquaredDistance(q, partner[i]));
    }
    result.Offsets.push_back(result.Columns.size());
  }
  return result;
}

namespace
{
/** The volume-weighted moments of a union of spheres (each sphere weighs r^D). */
struct PrincipalMoments
{
  double Mass{ 0.0 };
  Vector Center{};
  /** The principal axes, largest spread first, each pointing where the third moment is positive;
   * right-handed. */
  Matrix Axes{};
  /** Whether the third moment signs axis k clearly (it does not for a symmetric shape). */
  std::vector<bool> Signed{};
  /** Whether the spreads along axes k and k + 1 are so close that their directions are arbitrary
   * (a disc, a ball, a cylinder). */
  std::vector<bool> Tied{};
};

PrincipalMoments
ComputePrincipalMoments(const SphereArrays & s)
{
  const unsigned int D = s.Dimension;
  PrincipalMoments   m;
  m.Center = Vector::Zero(D);
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    const double w = std::pow(s.Radii[i], D);
    m.Mass += w;
    m.Center += w * CenterOf(s, i);
  }
  if (!(m.Mass > 0.0))
  {
    throw std::invalid_argument("AlignByMoments: the spheres have no volume");
  }
  m.Center /= m.Mass;
  Matrix covariance = Matrix::Zero(D, D);
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    const Vector x = CenterOf(s, i) - m.Center;
    covariance += std::pow(s.Radii[i], D) * x * x.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Matrix> eigen(covariance / m.Mass);
  m.Axes = Matrix(D, D);
  for (unsigned int k = 0; k < D; ++k)
  {
    m.Axes.col(k) = eigen.eigenvectors().col(D - 1 - k); // largest eigenvalue first
  }
  m.Signed.assign(D, false);
  m.Tied.assign(D, false);
  for (unsigned int k = 0; k + 1 < D; ++k)
  {
    const double larger = eigen.eigenvalues()[D - 1 - k];
    m.Tied[k] = larger - eigen.eigenvalues()[D - 2 - k] <= 0.05 * larger;
  }
  for (unsigned int k = 0; k < D; ++k)
  {
    double third = 0.0;
    for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
    {
      third += std::pow(s.Radii[i], D) * std::pow((CenterOf(s, i) - m.Center).dot(m.Axes.col(k)), 3);
    }
    const double spread = std::sqrt(std::max(0.0, eigen.eigenvalues()[D - 1 - k]));
    m.Signed[k] = std::abs(third) > 0.05 * m.Mass * spread * spread * spread;
    if (third < 0.0)
    {
      m.Axes.col(k) *= -1.0;
    }
  }
  if (m.Axes.determinant() < 0.0)
  {
    m.Axes.col(D - 1) *= -1.0;
  }
  return m;
}

/** B's axes with the signs that turn A's least (the largest trace of the rotation), over the axes
 * that either shape's third moment does not sign (a symmetric shape), so that a symmetric shape is
 * not turned by 180 degrees for nothing. The last axis follows from right-handedness. */
Matrix
LeastTurningAxes(const PrincipalMoments & ma, const PrincipalMoments & mb)
{
  const auto D = static_cast<unsigned int>(mb.Axes.cols());
  Matrix     leastTurn = mb.Axes;
  double     largestTrace = (mb.Axes * ma.Axes.transpose()).trace();
  for (unsigned int flips = 1; flips < (1u << (D - 1)); ++flips)
  {
    Matrix axes = mb.Axes;
    bool   free = true;
    for (unsigned int k = 0; k + 1 < D; ++k)
    {
      if ((flips >> k) & 1u)
      {
        free = free && !(ma.Signed[k] && mb.Signed[k]);
        axes.col(k) *= -1.0;
      }
    }
    if (axes.determinant() < 0.0)
    {
      axes.col(D - 1) *= -1.0;
    }
    const double trace = (axes * ma.Axes.transpose()).trace();
    if (free && trace > largestTrace + 1e-12)
    {
      largestTrace = trace;
      leastTurn = axes;
    }
  }
  return leastTurn;
}

/** `rotation` (B's axes times A's, transposed) without the turns that arbitrary principal
 * directions make: a disc or a ball leaves the rotation to nothing (the identity); a shape round
 * about one axis leaves the turn about that axis free, and the least one is taken. */
Matrix
WithoutArbitraryTurns(const Matrix & rotation, const PrincipalMoments & ma, const PrincipalMoments & mb,
                      const Matrix & axesB)
{
  const auto D = static_cast<unsigned int>(rotation.cols());
  const auto tiedAt = [&](unsigned int k) { return ma.Tied[k] || mb.Tied[k]; };
  if (D == 2 ? tiedAt(0) : tiedAt(0) && tiedAt(1))
  {
    return Matrix::Identity(D, D);
  }
  if (D == 2 || !(tiedAt(0) || tiedAt(1)))
  {
    return rotation;
  }
  // The free turn is about the distinct axis; trace(Q(theta) R) = trace(R) + sin(theta) trace(K R)
  // + (1 - cos(theta)) trace(K^2 R) for the turn Q about the unit axis u (K its cross-product
  // matrix) is largest at theta = atan2(trace(K R), -trace(K^2 R)).
  const Vector u = axesB.col(tiedAt(0) ? 2 : 0);
  Matrix       k = Matrix::Zero(3, 3);
  k(0, 1) = -u[2];
  k(0, 2) = u[1];
  k(1, 0) = u[2];
  k(1, 2) = -u[0];
  k(2, 0) = -u[1];
  k(2, 1) = u[0];
  const double theta = std::atan2((k * rotation).trace(), -(k * k * rotation).trace());
  return (Matrix::Identity(3, 3) + std::sin(theta) * k + (1.0 - std::cos(theta)) * k * k) * rotation;
}
} // namespace

SphereAlignment
AlignByMoments(const SphereArrays & a, const SphereArrays & b)
{
  CheckSpheres(a, "AlignByMoments");
  CheckSpheres(b, "AlignByMoments");
  if (a.Dimension != b.Dimension)
  {
    throw std::invalid_argument("AlignByMoments: the models have different dimensions");
  }
  const unsigned int     D = a.Dimension;
  const PrincipalMoments ma = ComputePrincipalMoments(a);
  const PrincipalMoments mb = ComputePrincipalMoments(b);
  const Matrix           axesB = LeastTurningAxes(ma, mb);
  const Matrix           rotation = WithoutArbitraryTurns(axesB * ma.Axes.transpose(), ma, mb, axesB);
  SphereAlignment        t;
  t.Dimension = D;
  t.Scale = std::pow(mb.Mass / ma.Mass, 1.0 / D); // volumes scale as s^D
  const Matrix m = t.Scale * rotation;
  const Vector o = mb.Center - m * ma.Center;
  for (unsigned int r = 0; r < D; ++r)
  {
    for (unsigned int c = 0; c < D; ++c)
    {
      t.Matrix[r * D + c] = m(r, c);
    }
    t.Offset[r] = o[r];
  }
  return t;
}

SphereArrays
TransformSpheres(const SphereArrays & spheres, const SphereAlignment & alignment)
{
  const unsigned int D = spheres.Dimension;
  SphereArrays       out = spheres;
  for (SizeValueType i = 0; i < spheres.GetNumberOfSpheres(); ++i)
  {
    for (unsigned int r = 0; r < D; ++r)
    {
      double x = alignment.Offset[r];
      for (unsigned int c = 0; c < D; ++c)
      {
        x += alignment.Matrix[r * D + c] * spheres.Centers[i * D + c];
      }
      out.Centers[i * D + r] = x;
    }
    out.Radii[i] = spheres.Radii[i] * alignment.Scale;
  }
  return out;
}

std::vector<double>
EmbedSpheres(const SphereArrays & spheres, const MatchingOptions & options)
{
  const unsigned int  D = spheres.Dimension;
  const double        position = std::sqrt(options.PositionWeight);
  const double        height = position * std::sqrt(options.HeightWeight);
  const double        radius = std::sqrt(options.RadiusWeight);
  std::vector<double> points;
  points.reserve(spheres.GetNumberOfSpheres() * (D + 1));
  for (SizeValueType i = 0; i < spheres.GetNumberOfSpheres(); ++i)
  {
    for (unsigned int d = 0; d < D; ++d)
    {
      points.push_back((D == 3 && d == 2 ? height : position) * spheres.Centers[i * D + d]);
    }
    points.push_back(radius * spheres.Radii[i]);
  }
  return points;
}

namespace
{
/** The re-pairs of RepairCrossFades(): per row its new column, per column its new row, None where
 * the one-to-one pair stays (everywhere when there is nothing to repair). */
struct CrossFadeRepairs
{
  std::vector<SizeValueType> ColumnOfRow{};
  std::vector<SizeValueType> RowOfColumn{};
};

/** A height-field sphere's top: its last coordinate plus its radius, the intensity it stands for. */
double
TopOf(const SphereArrays & s, SizeValueType i)
{
  return s.Centers[i * s.Dimension + s.Dimension - 1] + s.Radii[i];
}

/** Of the candidates `edges` lists for query e, the one of `others` whose top is within
 * `tolerance` of `ownTop` at the lowest cost below `bound`; None if there is none. */
template <typename TCostWith>
SizeValueType
CheapestOfLikeTop(const SparseCosts & edges, SizeValueType e, double ownTop, const SphereArrays & others,
                  double tolerance, double bound, const TCostWith & costWith)
{
  SizeValueType best = SpherePair::None;
  for (SizeValueType k = edges.Offsets[e]; k < edges.Offsets[e + 1]; ++k)
  {
    const SizeValueType other = edges.Columns[k];
    if (std::abs(TopOf(others, other) - ownTop) <= tolerance)
    {
      const double cost = costWith(other);
      if (cost < bound)
      {
        bound = cost;
        best = other;
      }
    }
  }
  return best;
}

/** Height fields (`limit` > 0; other models are left as they are): a one-to-one pair whose tops
 * (last coordinate plus radius: the intensity) differ by more than `limit` times the range of all
 * tops would cross-fade a bright sphere into a dark one. Where the assignment had to make such
 * pairs (a blob that grows has too few spheres of its own for its new rim, which takes the dark
 * ground that was there), each side takes instead its cheapest partner of like top (within half the
 * limit) among its nearest by the position, height and radius terms, shared with that partner's own
 * pair, when both sides find one cheaper than the pair. So the rim grows out of the blob. */
template <typename TPairCost>
CrossFadeRepairs
RepairCrossFades(const SphereArrays & rowSpheres, const SphereArrays & columnSpheres,
                 const std::vector<double> & embeddedRows, const std::vector<double> & embeddedColumns,
                 const std::vector<SizeValueType> & columnOfRow, double limit, const TPairCost & pairCost)
{
  constexpr SizeValueType candidates = 32;
  const unsigned int      D = rowSpheres.Dimension;
  const SizeValueType     rows = rowSpheres.GetNumberOfSpheres();
  CrossFadeRepairs        repairs;
  repairs.ColumnOfRow.assign(rows, SpherePair::None);
  repairs.RowOfColumn.assign(columnSpheres.GetNumberOfSpheres(), SpherePair::None);
  if (!(limit > 0.0 && D == 3))
  {
    return repairs;
  }
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  for (const SphereArrays * s : { &rowSpheres, &columnSpheres })
  {
    for (SizeValueType i = 0; i < s->GetNumberOfSpheres(); ++i)
    {
      lowest = std::min(lowest, TopOf(*s, i));
      highest = std::max(highest, TopOf(*s, i));
    }
  }
  const double               crossFade = limit * (highest - lowest);
  std::vector<SizeValueType> crossRows;
  std::vector<double>        rowQueries;
  std::vector<double>        columnQueries;
  for (SizeValueType i = 0; i < rows; ++i)
  {
    const SizeValueType j = columnOfRow[i];
    if (std::abs(TopOf(rowSpheres, i) - TopOf(columnSpheres, j)) > crossFade)
    {
      crossRows.push_back(i);
      rowQueries.insert(rowQueries.end(), &embeddedRows[i * (D + 1)], &embeddedRows[(i + 1) * (D + 1)]);
      columnQueries.insert(columnQueries.end(), &embeddedColumns[j * (D + 1)], &embeddedColumns[(j + 1) * (D + 1)]);
    }
  }
  if (crossRows.empty())
  {
    return repairs;
  }
  const SparseCosts forRows = NearestCandidates(D + 1, rowQueries, embeddedColumns, candidates, false);
  const SparseCosts forColumns = NearestCandidates(D + 1, columnQueries, embeddedRows, candidates, false);
  for (SizeValueType e = 0; e < crossRows.size(); ++e)
  {
    const SizeValueType i = crossRows[e];
    const SizeValueType j = columnOfRow[i];
    const double        pair = pairCost(i, j, nullptr);
    const SizeValueType column =
      CheapestOfLikeTop(forRows, e, TopOf(rowSpheres, i), columnSpheres, 0.5 * crossFade, pair, [&](SizeValueType c) {
        return pairCost(i, c, nullptr);
      });
    const SizeValueType row = CheapestOfLikeTop(
      forColumns, e, TopOf(columnSpheres, j), rowSpheres, 0.5 * crossFade, pair, [&](SizeValueType r) {
        return pairCost(r, j, nullptr);
      });
    if (column != SpherePair::None && row != SpherePair::None)
    {
      repairs.ColumnOfRow[i] = column;
      repairs.RowOfColumn[j] = row;
    }
  }
  return repairs;
}

void
CheckMatchingInput(const SphereArrays & a, const SphereArrays & b, const SphereAlignment & alignment,
                   const MatchingOptions & options)
{
  CheckSpheres(a, "MatchSpheres");
  CheckSpheres(b, "MatchSpheres");
  if (a.Dimension != b.Dimension || alignment.Dimension != a.Dimension)
  {
    throw std::invalid_argument("MatchSpheres: the models (and the alignment) have different dimensions");
  }
  const double weights[] = {
    options.PositionWeight, options.RadiusWeight, options.FeatureWeight, options.HeightWeight
  };
  bool anyWeight = false;
  for (const double w : weights)
  {
    if (!(w >= 0.0) || !std::isfinite(w))
    {
      throw std::invalid_argument("MatchSpheres: weights must be finite and >= 0");
    }
    anyWeight = anyWeight || w > 0.0;
  }
  if (!anyWeight)
  {
    throw std::invalid_argument("MatchSpheres: all weights are 0");
  }
  if (!(options.CrossFadeLimit >= 0.0 && options.CrossFadeLimit <= 1.0))
  {
    throw std::invalid_argument("MatchSpheres: CrossFadeLimit must be in [0, 1]");
  }
}

/** The costs of pairing the spheres of the aligned A with those of B (see MatchingOptions), indexed
 * as the assignment sees them: rows are the smaller model. */
class PairCosts
{
public:
  PairCosts(const SphereArrays & aligned, const UnionOfSpheresIndexLists & neighborsA, const SphereArrays & b,
            const UnionOfSpheresIndexLists & neighborsB, const MatchingOptions & options)
    : m_Aligned(aligned)
    , m_B(b)
    , m_Options(options)
    , m_FeaturesA(ComputeSphereFeatures(aligned, neighborsA))
    , m_FeaturesB(ComputeSphereFeatures(b, neighborsB))
    , m_AIsRows(aligned.GetNumberOfSpheres() <= b.GetNumberOfSpheres())
  {
    double unit = 1.0;
    if (options.NormalizeLengths)
    {
      const double sum = std::accumulate(aligned.Radii.begin(), aligned.Radii.end(), 0.0) +
                         std::accumulate(b.Radii.begin(), b.Radii.end(), 0.0);
      unit = sum > 0.0 ? sum / static_cast<double>(aligned.Radii.size() + b.Radii.size()) : 1.0;
    }
    m_InverseUnit2 = 1.0 / (unit * unit);
  }

  /** The cost of pairing row sphere `row` with column sphere `column`; with `rotation` set, the
   * features' best rotation is written there too. */
  double
  operator()(SizeValueType row, SizeValueType column, double * rotation) const
  {
    return m_AIsRows ? Cost(row, column, rotation) : Cost(column, row, rotation);
  }

  /** The pair of row sphere `row` and column sphere `column`, with its cost and rotation. */
  SpherePair
  MakePair(SizeValueType row, SizeValueType column, bool extra) const
  {
    SpherePair pair;
    pair.A = m_AIsRows ? row : column;
    pair.B = m_AIsRows ? column : row;
    pair.Extra = extra;
    pair.Cost = (*this)(row, column, pair.Rotation.data());
    return pair;
  }

  bool
  AIsRows() const
  {
    return m_AIsRows;
  }
  const SphereArrays &
  RowSpheres() const
  {
    return m_AIsRows ? m_Aligned : m_B;
  }
  const SphereArrays &
  ColumnSpheres() const
  {
    return m_AIsRows ? m_B : m_Aligned;
  }

private:
  /** The cost of A's sphere i (aligned) with B's sphere j. */
  double
  Cost(SizeValueType i, SizeValueType j, double * rotation) const
  {
    constexpr unsigned int F = UnionOfSpheresFeatureBranches;
    const unsigned int     D = m_B.Dimension;
    double                 position = 0.0;
    for (unsigned int d = 0; d < D; ++d)
    {
      const double diff = m_Aligned.Centers[i * D + d] - m_B.Centers[j * D + d];
      position += (D == 3 && d == 2 ? m_Options.HeightWeight : 1.0) * diff * diff;
    }
    const double dr = m_Aligned.Radii[i] - m_B.Radii[j];
    const double feature = m_Options.FeatureWeight > 0.0 || rotation
                             ? FeatureDistance(D, &m_FeaturesA[i * F * D], &m_FeaturesB[j * F * D], rotation)
                             : 0.0;
    return m_Options.PositionWeight * position * m_InverseUnit2 + m_Options.RadiusWeight * dr * dr * m_InverseUnit2 +
           m_Options.FeatureWeight * feature;
  }

  const SphereArrays &      m_Aligned;
  const SphereArrays &      m_B;
  const MatchingOptions &   m_Options;
  const std::vector<double> m_FeaturesA;
  const std::vector<double> m_FeaturesB;
  const bool                m_AIsRows;
  double                    m_InverseUnit2{ 1.0 };
};

/** The optimal one-to-one assignment of the rows: over all pairs (CandidatesPerSphere 0) or over
 * the nearest in the embedded space. */
Assignment
AssignRows(const PairCosts & pairCost, const std::vector<double> & embeddedRows,
           const std::vector<double> & embeddedColumns, const MatchingOptions & options)
{
  const SizeValueType rows = pairCost.RowSpheres().GetNumberOfSpheres();
  const SizeValueType columns = pairCost.ColumnSpheres().GetNumberOfSpheres();
  if (options.CandidatesPerSphere == 0)
  {
    std::vector<double> dense(rows * columns);
    for (SizeValueType i = 0; i < rows; ++i)
    {
      for (SizeValueType j = 0; j < columns; ++j)
      {
        dense[i * columns + j] = pairCost(i, j, nullptr);
      }
    }
    return SolveDenseAssignment(rows, columns, dense);
  }
  // d without the feature term is a squared distance in the embedded space (up to the unit, the
  // same for all): the nearest there are the cheapest partners, however far the centres lie apart.
  SparseCosts edges = NearestCandidates(
    pairCost.RowSpheres().Dimension + 1, embeddedRows, embeddedColumns, options.CandidatesPerSphere, true);
  for (SizeValueType i = 0; i < rows; ++i)
  {
    for (SizeValueType e = edges.Offsets[i]; e < edges.Offsets[i + 1]; ++e)
    {
      edges.Costs[e] = pairCost(i, edges.Columns[e], nullptr);
    }
  }
  return SolveSparseAssignment(rows, columns, edges);
}

/** Adds the assigned pairs to `result`, one-to-one first (with the total cost and the mean
 * displacement of A's centres) and then those the cross-fade repair made; returns each column's
 * row, or SpherePair::None. */
std::vector<SizeValueType>
AddAssignedPairs(const SphereArrays & a, const SphereArrays & b, const PairCosts & pairCost,
                 const std::vector<SizeValueType> & columnOfRow, const CrossFadeRepairs & repairs,
                 SphereMatching & result)
{
  std::vector<SizeValueType> rowOfColumn(pairCost.ColumnSpheres().GetNumberOfSpheres(), SpherePair::None);
  for (SizeValueType i = 0; i < columnOfRow.size(); ++i)
  {
    rowOfColumn[columnOfRow[i]] = i;
  }
  std::vector<SpherePair> repairedPairs;
  SizeValueType           oneToOne = 0;
  for (SizeValueType i = 0; i < columnOfRow.size(); ++i)
  {
    const SizeValueType j = columnOfRow[i];
    if (repairs.ColumnOfRow[i] != SpherePair::None)
    {
      repairedPairs.push_back(pairCost.MakePair(i, repairs.ColumnOfRow[i], true));
      repairedPairs.push_back(pairCost.MakePair(repairs.RowOfColumn[j], j, true));
      rowOfColumn[j] = repairs.RowOfColumn[j];
      continue;
    }
    result.Pairs.push_back(pairCost.MakePair(i, j, false));
    result.TotalCost += result.Pairs.back().Cost;
    result.MeanDisplacement += (CenterOf(a, result.Pairs.back().A) - CenterOf(b, result.Pairs.back().B)).norm();
    ++oneToOne;
  }
  result.MeanDisplacement /= static_cast<double>(std::max<SizeValueType>(oneToOne, 1));
  result.Pairs.insert(result.Pairs.end(), repairedPairs.begin(), repairedPairs.end());
  return rowOfColumn;
}

/** Adds a pair for each extra sphere of the larger model (the columns left without a row): with
 * the partner of its nearest matched neighbour if ExtraSpheresGrow, or with none. */
void
AddExtraPairs(const PairCosts & pairCost, const std::vector<SizeValueType> & rowOfColumn, bool extraSpheresGrow,
              SphereMatching & result)
{
  const SphereArrays &       larger = pairCost.ColumnSpheres();
  const unsigned int         D = larger.Dimension;
  std::vector<double>        extraCenters;
  std::vector<double>        matchedCenters;
  std::vector<SizeValueType> extraColumns;
  std::vector<SizeValueType> matchedColumns;
  for (SizeValueType j = 0; j < rowOfColumn.size(); ++j)
  {
    const bool matched = rowOfColumn[j] != SpherePair::None;
    auto &     centers = matched ? matchedCenters : extraCenters;
    (matched ? matchedColumns : extraColumns).push_back(j);
    centers.insert(centers.end(), &larger.Centers[j * D], &larger.Centers[j * D] + D);
  }
  if (extraColumns.empty())
  {
    return;
  }
  const SparseCosts nearest = NearestCandidates(D, extraCenters, matchedCenters, 1, false);
  for (SizeValueType e = 0; e < extraColumns.size(); ++e)
  {
    const SizeValueType column = extraColumns[e];
    if (extraSpheresGrow)
    {
      result.Pairs.push_back(pairCost.MakePair(rowOfColumn[matchedColumns[nearest.Columns[e]]], column, true));
    }
    else
    {
      SpherePair pair;
      (pairCost.AIsRows() ? pair.B : pair.A) = column;
      pair.Extra = true;
      result.Pairs.push_back(pair);
    }
  }
}
} // namespace

SphereMatching
MatchSpheres(const SphereArrays & a, const UnionOfSpheresIndexLists & neighborsA, const SphereArrays & b,
             const UnionOfSpheresIndexLists & neighborsB, const SphereAlignment & alignment,
             const MatchingOptions & options)
{
  CheckMatchingInput(a, b, alignment, options);
  const SphereArrays aligned = TransformSpheres(a, alignment);
  const PairCosts    pairCost(aligned, neighborsA, b, neighborsB, options);
  // The sparse candidates and the repair of cross-fades search here (linear, beside the solver).
  const std::vector<double> embeddedRows = EmbedSpheres(pairCost.RowSpheres(), options);
  const std::vector<double> embeddedColumns = EmbedSpheres(pairCost.ColumnSpheres(), options);
  const Assignment          assignment = AssignRows(pairCost, embeddedRows, embeddedColumns, options);
  const CrossFadeRepairs    repairs = RepairCrossFades(pairCost.RowSpheres(),
                                                    pairCost.ColumnSpheres(),
                                                    embeddedRows,
                                                    embeddedColumns,
                                                    assignment.ColumnOfRow,
                                                    options.CrossFadeLimit,
                                                    pairCost);
  SphereMatching            result;
  result.Alignment = alignment;
  const std::vector<SizeValueType> rowOfColumn =
    AddAssignedPairs(a, b, pairCost, assignment.ColumnOfRow, repairs, result);
  AddExtraPairs(pairCost, rowOfColumn, options.ExtraSpheresGrow, result);
  return result;
}

} // end namespace itk
