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
#include "itkUnionOfSpheresDelaunay.h"

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace itk
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
constexpr SizeValueType NotKept = std::numeric_limits<SizeValueType>::max();

/** What a cell (a face in 2D) stands for: first the index of its kept circumsphere, then that of
 * its merged sphere; NotKept until set, so infinite cells are never kept and need no test of
 * their own. */
struct CellSphere
{
  SizeValueType Index{ NotKept };
};

using Tds2 = CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_2<Kernel>,
                                                  CGAL::Triangulation_face_base_with_info_2<CellSphere, Kernel>>;
using Delaunay2 = CGAL::Delaunay_triangulation_2<Kernel, Tds2>;
using Tds3 = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<Kernel>,
                                                  CGAL::Triangulation_cell_base_with_info_3<CellSphere, Kernel>>;
using Delaunay3 = CGAL::Delaunay_triangulation_3<Kernel, Tds3>;

/** A cell's circumcentre. The floating-point construction divides by the cell's volume, so for a
 * nearly flat cell (a sliver of four almost cocircular points, which rounding makes common among
 * samples of a mesh's flat faces) it can land anywhere along the axis of their circle; such cells
 * are constructed exactly. `size` is the cell's volume (area in 2D) times D!, `longest` its longest
 * squared edge. */
template <typename... TPoints>
auto
RobustCircumcenter(double size, double longest, const TPoints &... points)
{
  constexpr double flatness = 1e-9;
  constexpr int    dimension = sizeof...(TPoints) - 1;
  if (std::abs(size) > flatness * (dimension == 2 ? longest : longest * std::sqrt(longest)))
  {
    return CGAL::circumcenter(points...);
  }
  const CGAL::Cartesian_converter<Kernel, ExactKernel> toExact;
  const CGAL::Cartesian_converter<ExactKernel, Kernel> toInexact;
  return toInexact(CGAL::circumcenter(toExact(points)...));
}

/** The longest squared distance between any two of `points`. */
template <typename TPoint, std::size_t VCount>
double
LongestSquaredEdge(const std::array<TPoint, VCount> & points)
{
  double longest = 0.0;
  for (std::size_t i = 0; i < VCount; ++i)
  {
    for (std::size_t j = i + 1; j < VCount; ++j)
    {
      longest = std::max(longest, CGAL::to_double(CGAL::squared_distance(points[i], points[j])));
    }
  }
  return longest;
}

/** What differs between 2D and 3D; the rest of the algorithm is shared. */
template <unsigned int VDimension>
struct DelaunayTraits;

template <>
struct DelaunayTraits<2>
{
  using Triangulation = Delaunay2;
  using Point = Kernel::Point_2;
  using CellHandle = Triangulation::Face_handle;
  static constexpr int FacesPerCell = 3;

  static Point
  MakePoint(const double * p)
  {
    return Point(p[0], p[1]);
  }
  static auto
  Cells(const Triangulation & dt)
  {
    return dt.finite_face_handles();
  }
  static SizeValueType
  NumberOfCells(const Triangulation & dt)
  {
    return dt.dimension() == 2 ? dt.number_of_faces() : 0;
  }
  static Point
  Circumcenter(const CellHandle & c)
  {
    const std::array<Point, 3> p{ { c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point() } };
    return RobustCircumcenter(2.0 * CGAL::area(p[0], p[1], p[2]), LongestSquaredEdge(p), p[0], p[1], p[2]);
  }
};

template <>
struct DelaunayTraits<3>
{
  using Triangulation = Delaunay3;
  using Point = Kernel::Point_3;
  using CellHandle = Triangulation::Cell_handle;
  static constexpr int FacesPerCell = 4;

  static Point
  MakePoint(const double * p)
  {
    return Point(p[0], p[1], p[2]);
  }
  static auto
  Cells(const Triangulation & dt)
  {
    return dt.finite_cell_handles();
  }
  static SizeValueType
  NumberOfCells(const Triangulation & dt)
  {
    return dt.dimension() == 3 ? dt.number_of_finite_cells() : 0;
  }
  static Point
  Circumcenter(const CellHandle & c)
  {
    const std::array<Point, 4> p{
      { c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point() }
    };
    return RobustCircumcenter(
      6.0 * CGAL::volume(p[0], p[1], p[2], p[3]), LongestSquaredEdge(p), p[0], p[1], p[2], p[3]);
  }
};

/** Union-find with path halving; the smaller index becomes the root, so merging is deterministic. */
class DisjointSets
{
public:
  explicit DisjointSets(SizeValueType n)
    : m_Parent(n)
  {
    std::iota(m_Parent.begin(), m_Parent.end(), SizeValueType{ 0 });
  }
  SizeValueType
  Find(SizeValueType i)
  {
    while (m_Parent[i] != i)
    {
      m_Parent[i] = m_Parent[m_Parent[i]];
      i = m_Parent[i];
    }
    return i;
  }
  void
  Unite(SizeValueType a, SizeValueType b)
  {
    a = Find(a);
    b = Find(b);
    if (a != b)
    {
      m_Parent[std::max(a, b)] = std::min(a, b);
    }
  }

private:
  std::vector<SizeValueType> m_Parent;
};

template <unsigned int VDimension>
DelaunaySpheres
ComputeSpheres(const std::vector<double> & points, const DelaunayCenterPredicate & keep,
               const std::function<void(float)> & progress)
{
  using Traits = DelaunayTraits<VDimension>;
  const auto report = [&progress](float f) {
    if (progress)
    {
      progress(f);
    }
  };

  const SizeValueType                 numberOfPoints = points.size() / VDimension;
  std::vector<typename Traits::Point> cgalPoints;
  cgalPoints.reserve(numberOfPoints);
  double extent = 0.0;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (SizeValueType i = 0; i < numberOfPoints; ++i)
    {
      lo = std::min(lo, points[i * VDimension + d]);
      hi = std::max(hi, points[i * VDimension + d]);
    }
    extent = std::max(extent, hi - lo);
  }
  for (SizeValueType i = 0; i < numberOfPoints; ++i)
  {
    cgalPoints.push_back(Traits::MakePoint(&points[i * VDimension]));
  }

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  // Range insertion sorts the points spatially first (Hilbert order), which is what makes
  // a 500k-point triangulation take seconds rather than minutes.
  typename Traits::Triangulation dt(cgalPoints.begin(), cgalPoints.end());
  cgalPoints = {};
  report(0.6f);

  DelaunaySpheres result;
  result.Spheres.Dimension = VDimension;
  const auto triangulated = Clock::now();
  result.TriangulationSeconds = std::chrono::duration<double>(triangulated - start).count();
  result.NumberOfCells = Traits::NumberOfCells(dt);

  // Circumsphere of every finite cell; keep those whose centre the caller accepts.
  // Reserved up front: growing them cell by cell showed in the profile (a tenth of the extraction).
  std::vector<double> centers;
  std::vector<double> radii;
  centers.reserve(result.NumberOfCells * VDimension);
  radii.reserve(result.NumberOfCells);
  for (auto cell : Traits::Cells(dt))
  {
    const auto c = Traits::Circumcenter(cell);
    double     center[VDimension];
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      center[d] = c[d];
    }
    if (!keep(center))
    {
      continue;
    }
    cell->info().Index = radii.size();
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      centers.push_back(center[d]);
    }
    radii.push_back(std::sqrt(CGAL::to_double(CGAL::squared_distance(c, cell->vertex(0)->point()))));
  }
  result.NumberOfKeptCells = radii.size();
  report(0.8f);

  // Merge face-adjacent cells with the same sphere: co-spherical points (every flat image region)
  // make many cells of one sphere, and these always connect through shared faces.
  const double mergeTolerance = 1e-9 * extent;
  const auto   sameSphere = [&](SizeValueType a, SizeValueType b) {
    double d2 = 0.0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      const double diff = centers[a * VDimension + d] - centers[b * VDimension + d];
      d2 += diff * diff;
    }
    return d2 <= mergeTolerance * mergeTolerance && std::abs(radii[a] - radii[b]) <= mergeTolerance;
  };
  DisjointSets sets(radii.size());
  for (auto cell : Traits::Cells(dt))
  {
    const SizeValueType a = cell->info().Index;
    if (a == NotKept)
    {
      continue;
    }
    for (int f = 0; f < Traits::FacesPerCell; ++f)
    {
      const SizeValueType b = cell->neighbor(f)->info().Index;
      if (b != NotKept && sameSphere(a, b))
      {
        sets.Unite(a, b);
      }
    }
  }

  // Number the merged spheres in order of their first cell.
  std::vector<SizeValueType> sphereOfCell(radii.size());
  result.Spheres.Radii.reserve(radii.size());
  result.Spheres.Centers.reserve(centers.size());
  for (SizeValueType i = 0; i < radii.size(); ++i)
  {
    const SizeValueType root = sets.Find(i);
    if (root == i)
    {
      sphereOfCell[i] = result.Spheres.Radii.size();
      result.Spheres.Radii.push_back(radii[i]);
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        result.Spheres.Centers.push_back(centers[i * VDimension + d]);
      }
    }
    else
    {
      sphereOfCell[i] = sphereOfCell[root];
    }
  }
  // Each kept cell now stands for its merged sphere. Freed before the neighbour lists are made,
  // while the triangulation still holds its memory.
  for (auto cell : Traits::Cells(dt))
  {
    if (cell->info().Index != NotKept)
    {
      cell->info().Index = sphereOfCell[cell->info().Index];
    }
  }
  centers = {};
  radii = {};
  sets = DisjointSets(0);
  sphereOfCell = {};

  // Neighbours: the spheres of face-adjacent cells. Count, fill, then sort and deduplicate each
  // (short) list in place, packing the lists to the front of the one array: linear in the number of
  // faces, unlike sorting all pairs, and no second copy of the pairs.
  const SizeValueType numberOfSpheres = result.Spheres.Radii.size();
  const auto          forEachNeighborPair = [&](auto visit) {
    for (auto cell : Traits::Cells(dt))
    {
      const SizeValueType a = cell->info().Index;
      if (a == NotKept)
      {
        continue;
      }
      for (int f = 0; f < Traits::FacesPerCell; ++f)
      {
        const SizeValueType b = cell->neighbor(f)->info().Index;
        if (b != NotKept && b != a)
        {
          visit(a, b);
        }
      }
    }
  };
  std::vector<SizeValueType> fill(numberOfSpheres + 1, 0);
  forEachNeighborPair([&fill](SizeValueType a, SizeValueType) { ++fill[a + 1]; });
  std::partial_sum(fill.begin(), fill.end(), fill.begin());
  std::vector<SizeValueType> items(fill.back());
  forEachNeighborPair([&](SizeValueType a, SizeValueType b) { items[fill[a]++] = b; });
  // Filled, fill[s] is where list s ends.
  UnionOfSpheresIndexLists & neighbors = result.Neighbors;
  neighbors.Offsets.assign(1, 0);
  neighbors.Offsets.reserve(numberOfSpheres + 1);
  for (SizeValueType s = 0; s < numberOfSpheres; ++s)
  {
    const auto first = items.begin() + (s == 0 ? 0 : fill[s - 1]);
    const auto last = items.begin() + fill[s];
    std::sort(first, last);
    const auto uniqueEnd = std::unique(first, last);
    const auto packed = items.begin() + neighbors.Offsets.back(); // never after first
    neighbors.Offsets.push_back((packed == first ? uniqueEnd : std::move(first, uniqueEnd, packed)) - items.begin());
  }
  items.resize(neighbors.Offsets.back());
  neighbors.Items = std::move(items);
  result.SphereSeconds = std::chrono::duration<double>(Clock::now() - triangulated).count();
  report(1.0f);
  return result;
}

} // namespace

DelaunaySpheres
ComputeDelaunaySpheres(unsigned int dimension, const std::vector<double> & points, const DelaunayCenterPredicate & keep,
                       const std::function<void(float)> & progress)
{
  if (dimension != 2 && dimension != 3)
  {
    throw std::invalid_argument("ComputeDelaunaySpheres: dimension must be 2 or 3");
  }
  if (points.size() % dimension != 0)
  {
    throw std::invalid_argument("ComputeDelaunaySpheres: coordinate count is not a multiple of the dimension");
  }
  return dimension == 2 ? ComputeSpheres<2>(points, keep, progress) : ComputeSpheres<3>(points, keep, progress);
}

} // end namespace itk
