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
#include "itkUnionOfSpheresClustering.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Min_sphere_of_spheres_d.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_2.h>
#include <CGAL/Min_sphere_of_spheres_d_traits_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace itk
{
namespace
{
// Plain values (CGAL::Cartesian points are reference-counted handles, copied for every trial ball).
using Kernel = CGAL::Simple_cartesian<double>;

template <unsigned int VDimension>
struct MinSphereTraits;
template <>
struct MinSphereTraits<2>
{
  using Type = CGAL::Min_sphere_of_spheres_d_traits_2<Kernel, double, CGAL::Tag_true>;
  static Type::Point
  MakePoint(const double * c)
  {
    return Type::Point(c[0], c[1]);
  }
};
template <>
struct MinSphereTraits<3>
{
  using Type = CGAL::Min_sphere_of_spheres_d_traits_3<Kernel, double, CGAL::Tag_true>;
  static Type::Point
  MakePoint(const double * c)
  {
    return Type::Point(c[0], c[1], c[2]);
  }
};

/** Centres bucketed in a uniform grid, each cell's members in increasing index order. The cells
 * are at least `cellSize` wide, and wider where needed to keep their number within a few per
 * centre (memory stays linear in the number of spheres). */
template <unsigned int VDimension>
class CenterGrid
{
public:
  CenterGrid(const std::vector<double> & centers, double cellSize)
    : m_CellSize(cellSize)
  {
    const SizeValueType n = centers.size() / VDimension;
    double              extent[VDimension];
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      m_Lower[d] = std::numeric_limits<double>::infinity();
      double upper = -m_Lower[d];
      for (SizeValueType i = 0; i < n; ++i)
      {
        m_Lower[d] = std::min(m_Lower[d], centers[i * VDimension + d]);
        upper = std::max(upper, centers[i * VDimension + d]);
      }
      extent[d] = upper - m_Lower[d];
    }
    SizeValueType numberOfCells = 0;
    while (true)
    {
      double cells = 1.0;
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        cells *= std::floor(extent[d] / m_CellSize) + 1.0;
      }
      if (cells <= 4.0 * static_cast<double>(n) + 64.0)
      {
        numberOfCells = static_cast<SizeValueType>(cells);
        break;
      }
      m_CellSize *= 1.5;
    }
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      m_Cells[d] = static_cast<SizeValueType>(extent[d] / m_CellSize) + 1;
    }
    m_Offsets.assign(numberOfCells + 1, 0);
    std::vector<SizeValueType> cellOf(n);
    for (SizeValueType i = 0; i < n; ++i)
    {
      cellOf[i] = CellOf(&centers[i * VDimension]);
      ++m_Offsets[cellOf[i] + 1];
    }
    std::partial_sum(m_Offsets.begin(), m_Offsets.end(), m_Offsets.begin());
    m_Items.resize(n);
    std::vector<SizeValueType> fill(m_Offsets.begin(), m_Offsets.end() - 1);
    for (SizeValueType i = 0; i < n; ++i)
    {
      m_Items[fill[cellOf[i]]++] = i;
    }
  }

  /** Calls visit(i) for every centre within `radius` of `c` (and possibly a few more). */
  template <typename TVisitor>
  void
  VisitNear(const double * c, double radius, TVisitor visit) const
  {
    SizeValueType lo[VDimension];
    SizeValueType hi[VDimension];
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      lo[d] = Clamp((c[d] - radius - m_Lower[d]) / m_CellSize, d);
      hi[d] = Clamp((c[d] + radius - m_Lower[d]) / m_CellSize, d);
    }
    SizeValueType cell[VDimension];
    std::copy(lo, lo + VDimension, cell);
    while (true)
    {
      SizeValueType index = 0;
      SizeValueType stride = 1;
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        index += cell[d] * stride;
        stride *= m_Cells[d];
      }
      for (SizeValueType k = m_Offsets[index]; k < m_Offsets[index + 1]; ++k)
      {
        visit(m_Items[k]);
      }
      unsigned int d = 0;
      while (d < VDimension && cell[d] == hi[d])
      {
        cell[d] = lo[d];
        ++d;
      }
      if (d == VDimension)
      {
        return;
      }
      ++cell[d];
    }
  }

private:
  SizeValueType
  Clamp(double u, unsigned int d) const
  {
    if (!(u > 0.0))
    {
      return 0;
    }
    return std::min(static_cast<SizeValueType>(u), m_Cells[d] - 1);
  }
  SizeValueType
  CellOf(const double * c) const
  {
    SizeValueType index = 0;
    SizeValueType stride = 1;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      index += Clamp((c[d] - m_Lower[d]) / m_CellSize, d) * stride;
      stride *= m_Cells[d];
    }
    return index;
  }

  double                     m_CellSize;
  double                     m_Lower[VDimension];
  SizeValueType              m_Cells[VDimension];
  std::vector<SizeValueType> m_Offsets;
  std::vector<SizeValueType> m_Items;
};

template <unsigned int VDimension>
double
Distance(const double * a, const double * b)
{
  double d2 = 0.0;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    d2 += (a[d] - b[d]) * (a[d] - b[d]);
  }
  return std::sqrt(d2);
}

/** The greedy clustering of ClusterSpheres(), one seed at a time: a seed (the largest sphere not
 * yet clustered) grows the smallest ball of its members, taking the unclustered spheres nearest
 * first, while the ball stays within the sphericity of the seed. */
template <unsigned int VDimension>
class BallGrower
{
public:
  BallGrower(const SphereArrays & input, double sphericity, double cellSize)
    : m_Centers(input.Centers.data())
    , m_Radii(input.Radii.data())
    , m_Sphericity(sphericity)
    , m_Grid(input.Centers, cellSize)
    , m_Clustered(input.GetNumberOfSpheres(), false)
  {}

  bool
  IsClustered(SizeValueType s) const
  {
    return m_Clustered[s];
  }

  /** Grows the ball of `seed`, marks its members clustered and returns them, the seed first. */
  const std::vector<SizeValueType> &
  Grow(SizeValueType seed)
  {
    const double * seedCenter = m_Centers + seed * VDimension;
    m_SeedRadius = m_Radii[seed];
    m_Clustered[seed] = true;
    m_Members.assign(1, seed);
    m_Support.assign(1, CgalSphere(Traits::MakePoint(seedCenter), m_SeedRadius));
    m_SupportIds.assign(1, seed);
    std::copy(seedCenter, seedCenter + VDimension, m_BallCenter);
    m_BallRadius = m_SeedRadius;
    CollectCandidates(seedCenter);
    for (const auto & candidate : m_Candidates)
    {
      TryAdd(candidate.second, candidate.first);
    }
    for (const SizeValueType s : m_Members)
    {
      m_Clustered[s] = true;
    }
    return m_Members;
  }

  const double *
  GetBallCenter() const
  {
    return m_BallCenter;
  }
  double
  GetBallRadius() const
  {
    return m_BallRadius;
  }
  /** Balls enlarged past CGAL's radius to cover a member its rounding left outside. */
  SizeValueType
  GetNumberOfEnlargedBalls() const
  {
    return m_NumberOfEnlargedBalls;
  }

private:
  using Traits = MinSphereTraits<VDimension>;
  using MinSphere = CGAL::Min_sphere_of_spheres_d<typename Traits::Type>;
  using CgalSphere = typename Traits::Type::Sphere;

  /** The unclustered spheres that an admissible ball of the seed can hold, by distance. A member
   * s of a ball of radius R <= r_seed / sphericity that contains the seed has
   * |c_s - c_seed| <= 2R - r_seed - r_s. */
  void
  CollectCandidates(const double * seedCenter)
  {
    const double reach = 2.0 * m_SeedRadius / m_Sphericity - m_SeedRadius;
    m_Candidates.clear();
    m_Grid.VisitNear(seedCenter, reach, [&](SizeValueType s) {
      if (!m_Clustered[s])
      {
        const double d = Distance<VDimension>(m_Centers + s * VDimension, seedCenter);
        if (d + m_Radii[s] <= reach)
        {
          m_Candidates.emplace_back(d, s);
        }
      }
    });
    std::sort(m_Candidates.begin(), m_Candidates.end());
  }

  /** Adds candidate s, at `distanceToSeed`, if the smallest ball of the members and s stays
   * admissible. */
  void
  TryAdd(SizeValueType s, double distanceToSeed)
  {
    const double * c = m_Centers + s * VDimension;
    if (Distance<VDimension>(c, m_BallCenter) + m_Radii[s] <= m_BallRadius)
    {
      m_Members.push_back(s);
      return;
    }
    // Any ball holding the seed and s is at least this large.
    const double maximumRadius = m_SeedRadius / m_Sphericity;
    if (0.5 * (distanceToSeed + m_SeedRadius + m_Radii[s]) > maximumRadius)
    {
      return;
    }
    m_Basis.assign(m_Support.begin(), m_Support.end());
    m_Basis.emplace_back(Traits::MakePoint(c), m_Radii[s]);
    m_BasisIds.assign(m_SupportIds.begin(), m_SupportIds.end());
    m_BasisIds.push_back(s);
    m_Members.push_back(s);
    double       trialCenter[VDimension];
    bool         enlarged = false;
    const double trialRadius = FitBall(maximumRadius, trialCenter, enlarged);
    if (m_SeedRadius / trialRadius >= m_Sphericity)
    {
      std::copy(trialCenter, trialCenter + VDimension, m_BallCenter);
      m_BallRadius = trialRadius;
      m_NumberOfEnlargedBalls += enlarged;
    }
    else
    {
      m_Members.pop_back();
    }
  }

  /** The smallest ball of the members, or one larger than `maximumRadius`. The smallest ball is
   * that of a few of them (at most D + 1 support spheres): start from the basis (the support and
   * the newest member), add the member that sticks out most until none does. Returns its radius,
   * with its centre in `center`. */
  double
  FitBall(double maximumRadius, double * center, bool & enlarged)
  {
    while (true)
    {
      MinSphere ball(m_Basis.begin(), m_Basis.end()); // CGAL computes it lazily: not const
      auto      it = ball.center_cartesian_begin();
      for (unsigned int d = 0; d < VDimension; ++d, ++it)
      {
        center[d] = *it;
      }
      const double radius = ball.radius();
      if (radius > maximumRadius)
      {
        return radius;
      }
      double        worstExcess = 0.0;
      SizeValueType worst = 0;
      for (const SizeValueType member : m_Members)
      {
        const double excess = Distance<VDimension>(m_Centers + member * VDimension, center) + m_Radii[member] - radius;
        if (excess > worstExcess)
        {
          worstExcess = excess;
          worst = member;
        }
      }
      // A basis member still outside means CGAL's doubles rounded (tied inputs): enlarge.
      const bool inBasis = std::find(m_BasisIds.begin(), m_BasisIds.end(), worst) != m_BasisIds.end();
      if (worstExcess <= 1e-9 * radius || inBasis)
      {
        enlarged = worstExcess > 0.0;
        KeepSupport(ball);
        return radius + worstExcess;
      }
      m_Basis.emplace_back(Traits::MakePoint(m_Centers + worst * VDimension), m_Radii[worst]);
      m_BasisIds.push_back(worst);
    }
  }

  /** Keeps the basis spheres CGAL names as the support (copies of them, so equal exactly). */
  void
  KeepSupport(MinSphere & ball)
  {
    m_Support.clear();
    m_SupportIds.clear();
    for (SizeValueType k = 0; k < m_Basis.size(); ++k)
    {
      for (auto sit = ball.support_begin(); sit != ball.support_end(); ++sit)
      {
        if ((*sit).first == m_Basis[k].first && (*sit).second == m_Basis[k].second)
        {
          m_Support.push_back(m_Basis[k]);
          m_SupportIds.push_back(m_BasisIds[k]);
          break;
        }
      }
    }
  }

  const double *               m_Centers;
  const double *               m_Radii;
  double                       m_Sphericity;
  const CenterGrid<VDimension> m_Grid;
  std::vector<bool>            m_Clustered;
  SizeValueType                m_NumberOfEnlargedBalls{ 0 };
  // The ball being grown.
  double                     m_SeedRadius{ 0.0 };
  double                     m_BallCenter[VDimension]{};
  double                     m_BallRadius{ 0.0 };
  std::vector<SizeValueType> m_Members{};
  std::vector<CgalSphere>    m_Support{};
  std::vector<SizeValueType> m_SupportIds{};
  // Scratch, kept to reuse its memory from seed to seed.
  std::vector<std::pair<double, SizeValueType>> m_Candidates{};
  std::vector<CgalSphere>                       m_Basis{};
  std::vector<SizeValueType>                    m_BasisIds{};
};

template <unsigned int VDimension>
SphereClusters
Cluster(const SphereArrays & input, double sphericity, const std::function<void(float)> & progress)
{
  const SizeValueType n = input.GetNumberOfSpheres();
  const double *      radii = input.Radii.data();
  SphereClusters      result;
  result.Spheres.Dimension = VDimension;
  if (n == 0)
  {
    return result;
  }
  std::vector<SizeValueType> order(n);
  std::iota(order.begin(), order.end(), SizeValueType{ 0 });
  std::stable_sort(
    order.begin(), order.end(), [radii](SizeValueType a, SizeValueType b) { return radii[a] > radii[b]; });

  // Grid cells of about the median diameter: small spheres are the many, large ones query wide.
  BallGrower<VDimension> grower(input, sphericity, std::max(2.0 * radii[order[n / 2]], 1e-12));
  SizeValueType          done = 0;
  for (const SizeValueType seed : order)
  {
    if (grower.IsClustered(seed))
    {
      continue;
    }
    const std::vector<SizeValueType> & members = grower.Grow(seed);
    done += members.size();
    result.Spheres.Centers.insert(
      result.Spheres.Centers.end(), grower.GetBallCenter(), grower.GetBallCenter() + VDimension);
    result.Spheres.Radii.push_back(grower.GetBallRadius());
    result.Members.StartList();
    for (const SizeValueType s : members)
    {
      result.Members.Append(s);
    }
    if (progress && (result.Spheres.Radii.size() % 4096) == 0)
    {
      progress(0.9f * static_cast<float>(done) / static_cast<float>(n));
    }
  }
  result.NumberOfEnlargedBalls = grower.GetNumberOfEnlargedBalls();
  if (progress)
  {
    progress(1.0f);
  }
  return result;
}

/** Overlapping spheres, largest first. Of an overlapping pair the larger sphere i (ties: the
 * smaller index) has the other within 2 r_i, so each sphere only looks that far, on a grid of
 * cells of the median diameter. */
template <unsigned int VDimension>
UnionOfSpheresIndexLists
OverlapNeighbors(const SphereArrays & out)
{
  const SizeValueType m = out.GetNumberOfSpheres();
  const double *      oc = out.Centers.data();
  const double *      orad = out.Radii.data();
  std::vector<double> sortedRadii(out.Radii);
  std::nth_element(sortedRadii.begin(), sortedRadii.begin() + m / 2, sortedRadii.end());
  const CenterGrid<VDimension> outGrid(out.Centers, std::max(2.0 * sortedRadii[m / 2], 1e-12));
  const auto                   larger = [orad](SizeValueType a, SizeValueType b) {
    return orad[a] > orad[b] || (orad[a] == orad[b] && a < b);
  };
  std::vector<std::pair<SizeValueType, SizeValueType>> pairs;
  for (SizeValueType i = 0; i < m; ++i)
  {
    outGrid.VisitNear(oc + i * VDimension, 2.0 * orad[i], [&](SizeValueType j) {
      if (j != i && larger(i, j) && Distance<VDimension>(oc + i * VDimension, oc + j * VDimension) < orad[i] + orad[j])
      {
        pairs.emplace_back(i, j);
        pairs.emplace_back(j, i);
      }
    });
  }
  std::sort(pairs.begin(), pairs.end(), [&larger](const auto & p, const auto & q) {
    return p.first < q.first || (p.first == q.first && larger(p.second, q.second));
  });
  return UnionOfSpheresIndexLists::FromSortedPairs(m, pairs);
}

} // namespace

SphereClusters
ClusterSpheres(const SphereArrays & spheres, double sphericity, const std::function<void(float)> & progress)
{
  if (!(sphericity > 0.0 && sphericity <= 1.0))
  {
    throw std::invalid_argument("ClusterSpheres: sphericity must be in (0, 1]");
  }
  if (spheres.Centers.size() != spheres.Radii.size() * spheres.Dimension)
  {
    throw std::invalid_argument("ClusterSpheres: centre and radius counts do not match");
  }
  switch (spheres.Dimension)
  {
    case 2:
      return Cluster<2>(spheres, sphericity, progress);
    case 3:
      return Cluster<3>(spheres, sphericity, progress);
    default:
      throw std::invalid_argument("ClusterSpheres: dimension must be 2 or 3");
  }
}

UnionOfSpheresIndexLists
ComputeOverlappingNeighbors(const SphereArrays & spheres)
{
  if (spheres.Centers.size() != spheres.Radii.size() * spheres.Dimension)
  {
    throw std::invalid_argument("ComputeOverlappingNeighbors: centre and radius counts do not match");
  }
  if (spheres.GetNumberOfSpheres() == 0)
  {
    return {};
  }
  switch (spheres.Dimension)
  {
    case 2:
      return OverlapNeighbors<2>(spheres);
    case 3:
      return OverlapNeighbors<3>(spheres);
    default:
      throw std::invalid_argument("ComputeOverlappingNeighbors: dimension must be 2 or 3");
  }
}

} // end namespace itk
