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
#include "itkMultiThreaderBase.h"

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <tuple>
#include <utility>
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
constexpr std::uint32_t NoNeighbor = std::numeric_limits<std::uint32_t>::max();

/** The index of a cell's (a face's in 2D) kept circumsphere among its tile's; NotKept until set,
 * so infinite cells are never kept and need no test of their own. */
struct CellSphere
{
  SizeValueType Index{ NotKept };
};

using Tds2 = CGAL::Triangulation_data_structure_2<CGAL::Triangulation_vertex_base_with_info_2<SizeValueType, Kernel>,
                                                  CGAL::Triangulation_face_base_with_info_2<CellSphere, Kernel>>;
using Delaunay2 = CGAL::Delaunay_triangulation_2<Kernel, Tds2>;
using Tds3 = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<SizeValueType, Kernel>,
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

/** A cell's vertices in the order of their point indices, so that a cell found by two tiles gets
 * the same circumcentre to the last bit from both. */
template <typename TCellHandle, typename TPoint, std::size_t VCount>
std::array<TPoint, VCount>
SortedVertices(const TCellHandle & cell)
{
  std::array<std::pair<SizeValueType, int>, VCount> order;
  for (std::size_t i = 0; i < VCount; ++i)
  {
    order[i] = { cell->vertex(static_cast<int>(i))->info(), static_cast<int>(i) };
  }
  std::sort(order.begin(), order.end());
  std::array<TPoint, VCount> points;
  for (std::size_t i = 0; i < VCount; ++i)
  {
    points[i] = cell->vertex(order[i].second)->point();
  }
  return points;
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
  /** The circumcentre and a point on the circle. */
  static std::pair<Point, Point>
  Circumcircle(const CellHandle & c)
  {
    const auto p = SortedVertices<CellHandle, Point, 3>(c);
    return { RobustCircumcenter(2.0 * CGAL::area(p[0], p[1], p[2]), LongestSquaredEdge(p), p[0], p[1], p[2]), p[0] };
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
  /** The circumcentre and a point on the sphere. */
  static std::pair<Point, Point>
  Circumcircle(const CellHandle & c)
  {
    const auto p = SortedVertices<CellHandle, Point, 4>(c);
    return { RobustCircumcenter(
               6.0 * CGAL::volume(p[0], p[1], p[2], p[3]), LongestSquaredEdge(p), p[0], p[1], p[2], p[3]),
             p[0] };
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

/** A slab of the points along one axis: the tile keeps the cells whose centres lie in
 * [OwnLow, OwnHigh) and triangulates the points in [PointLow, PointHigh], which holds the former
 * with a margin of the largest radius on both sides. */
struct Tile
{
  double OwnLow{ 0.0 };
  double OwnHigh{ 0.0 };
  double PointLow{ 0.0 };
  double PointHigh{ 0.0 };
};

/** A face (an edge in 2D) of a kept cell whose sphere reaches into another tile's points, by its
 * sorted point indices: where two tiles' cells meet, they are matched by these. */
struct TileFace
{
  std::array<SizeValueType, 3> Points{ { NotKept, NotKept, NotKept } };
  SizeValueType                Cell{ 0 };

  bool
  operator<(const TileFace & other) const
  {
    return std::tie(Points, Cell) < std::tie(other.Points, other.Cell);
  }
};

/** The kept cells a tile owns, in the triangulation's order. */
struct TileCells
{
  std::vector<double> Centers{};
  std::vector<double> Radii{};
  /** Per cell and face, the kept cell of this tile across it, or NoNeighbor (32 bits: these are
   * the bulk of the memory that outlives the triangulation). */
  std::vector<std::uint32_t> Neighbors{};
  std::vector<TileFace>      Faces{};
  /** False when a kept cell's sphere is not inside the tile's points: the radius bound was wrong. */
  bool Verified{ true };
};

/** Keeps the cells of `dt` whose centres the tile owns and `keep` accepts, numbering them in the
 * triangulation's order (CellSphere::Index); Verified turns false, and the rest is left, at the
 * first whose sphere reaches beyond the tile's points. */
template <unsigned int VDimension>
void
KeepOwnedCells(const typename DelaunayTraits<VDimension>::Triangulation & dt, const Tile & tile, unsigned int axis,
               const DelaunayCenterPredicate & keep, double tolerance, TileCells & cells)
{
  using Traits = DelaunayTraits<VDimension>;
  for (auto cell : Traits::Cells(dt))
  {
    const auto circle = Traits::Circumcircle(cell);
    double     center[VDimension];
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      center[d] = circle.first[d];
    }
    if (!(center[axis] >= tile.OwnLow && center[axis] < tile.OwnHigh) || !keep(center))
    {
      continue;
    }
    const double radius = std::sqrt(CGAL::to_double(CGAL::squared_distance(circle.first, circle.second)));
    if (center[axis] - radius - tolerance < tile.PointLow || center[axis] + radius + tolerance > tile.PointHigh)
    {
      cells.Verified = false;
      return;
    }
    if (cells.Radii.size() >= NoNeighbor)
    {
      throw std::length_error("ComputeDelaunaySpheres: more kept cells than a tile can index");
    }
    cell->info().Index = cells.Radii.size();
    cells.Centers.insert(cells.Centers.end(), center, center + VDimension);
    cells.Radii.push_back(radius);
  }
}

/** Records, for each kept cell of tile `t` and each of its faces, the kept cell across the face
 * and, where the face's points lie in another tile's points too, the face itself: where two tiles'
 * cells share a face, its points lie in both tiles' points (each cell's sphere is inside its own
 * tile's), so only such faces are matched between tiles. */
template <unsigned int VDimension>
void
RecordFaces(const typename DelaunayTraits<VDimension>::Triangulation & dt, const std::vector<Tile> & tiles,
            SizeValueType t, unsigned int axis, TileCells & cells)
{
  using Traits = DelaunayTraits<VDimension>;
  cells.Neighbors.reserve(cells.Radii.size() * Traits::FacesPerCell);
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
      cells.Neighbors.push_back(b == NotKept ? NoNeighbor : static_cast<std::uint32_t>(b));
    }
    for (int f = 0; f < Traits::FacesPerCell; ++f)
    {
      TileFace face;
      face.Cell = a;
      double low = std::numeric_limits<double>::infinity();
      double high = -low;
      for (int v = 0, k = 0; v < Traits::FacesPerCell; ++v)
      {
        if (v != f)
        {
          face.Points[k++] = cell->vertex(v)->info();
          low = std::min(low, cell->vertex(v)->point()[axis]);
          high = std::max(high, cell->vertex(v)->point()[axis]);
        }
      }
      bool inAnotherTile = false;
      for (SizeValueType other = 0; other < tiles.size(); ++other)
      {
        inAnotherTile |= other != t && low >= tiles[other].PointLow && high <= tiles[other].PointHigh;
      }
      if (inAnotherTile)
      {
        std::sort(face.Points.begin(), face.Points.begin() + VDimension);
        cells.Faces.push_back(face);
      }
    }
  }
}

/** Triangulates one tile's points and keeps the cells it owns. A cell whose sphere lies inside the
 * tile's points is a cell of the whole triangulation: the points it would have to be empty of are
 * all there. Its circumcentre is computed from its vertices in index order, so a cell two tiles
 * both hold lands in exactly one of them. */
template <unsigned int VDimension>
TileCells
TriangulateTile(const std::vector<double> & points, const std::vector<SizeValueType> & byAxis, unsigned int axis,
                const std::vector<Tile> & tiles, SizeValueType t, const DelaunayCenterPredicate & keep,
                double tolerance)
{
  using Traits = DelaunayTraits<VDimension>;
  const Tile & tile = tiles[t];
  const auto   coordinate = [&points, axis](SizeValueType i) { return points[i * VDimension + axis]; };
  const auto   first = std::lower_bound(
    byAxis.begin(), byAxis.end(), tile.PointLow, [&](SizeValueType i, double v) { return coordinate(i) < v; });
  const auto last =
    std::upper_bound(first, byAxis.end(), tile.PointHigh, [&](double v, SizeValueType i) { return v < coordinate(i); });
  std::vector<std::pair<typename Traits::Point, SizeValueType>> tilePoints;
  tilePoints.reserve(last - first);
  for (auto i = first; i != last; ++i)
  {
    tilePoints.emplace_back(Traits::MakePoint(&points[*i * VDimension]), *i);
  }
  // Range insertion sorts the points spatially first (Hilbert order), which is what makes
  // a 500k-point triangulation take seconds rather than minutes.
  const typename Traits::Triangulation dt(tilePoints.begin(), tilePoints.end());
  tilePoints = {};

  TileCells cells;
  KeepOwnedCells<VDimension>(dt, tile, axis, keep, tolerance, cells);
  if (cells.Verified)
  {
    RecordFaces<VDimension>(dt, tiles, t, axis, cells);
  }
  return cells;
}

/** Splits the points into slabs along their longest axis, so that the tiles can be triangulated
 * apart; one tile when no radius bound is given or the points are few. The split depends on the
 * points alone, never on the number of threads. */
std::vector<Tile>
MakeTiles(double low, double high, double largestRadius, SizeValueType numberOfPoints, double tolerance)
{
  constexpr double infinity = std::numeric_limits<double>::infinity();
  // Two tiles as soon as the points are enough to gain from two threads, then an even number of
  // tiles of at most maximumPointsPerTile, which keeps two threads equally busy; a tile is at least
  // minimumWidthInMargins margins wide, so that the overlap stays small.
  constexpr SizeValueType minimumPointsToSplit = 20000;
  constexpr SizeValueType maximumPointsPerTile = 300000;
  constexpr double        minimumWidthInMargins = 8.0;
  // TriangulateTile accepts a sphere whose reach, plus `tolerance` for rounding, stays inside the
  // tile's points: a sphere of exactly the bound, with its centre rounded across the seam, passes.
  const double  margin = largestRadius + 2.0 * tolerance;
  const double  width = high - low;
  SizeValueType numberOfTiles = 1;
  if (largestRadius > 0.0 && std::isfinite(largestRadius) && numberOfPoints >= minimumPointsToSplit)
  {
    numberOfTiles = 2 * ((numberOfPoints + 2 * maximumPointsPerTile - 1) / (2 * maximumPointsPerTile));
    const double widest = std::floor(width / (minimumWidthInMargins * margin));
    numberOfTiles = static_cast<SizeValueType>(std::max(1.0, std::min<double>(numberOfTiles, widest)));
  }
  std::vector<Tile> tiles(numberOfTiles);
  for (SizeValueType t = 0; t < numberOfTiles; ++t)
  {
    tiles[t].OwnLow = t == 0 ? -infinity : low + width * t / numberOfTiles;
    tiles[t].OwnHigh = t + 1 == numberOfTiles ? infinity : low + width * (t + 1) / numberOfTiles;
    tiles[t].PointLow = t == 0 ? -infinity : tiles[t].OwnLow - margin;
    tiles[t].PointHigh = t + 1 == numberOfTiles ? infinity : tiles[t].OwnHigh + margin;
  }
  return tiles;
}

/** The axis along which the points spread most, and their range on it. */
struct LongestAxis
{
  unsigned int Axis{ 0 };
  double       Low{ 0.0 };
  double       High{ 0.0 };
};

template <unsigned int VDimension>
LongestAxis
FindLongestAxis(const std::vector<double> & points)
{
  const SizeValueType numberOfPoints = points.size() / VDimension;
  LongestAxis         longest;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (SizeValueType i = 0; i < numberOfPoints; ++i)
    {
      lo = std::min(lo, points[i * VDimension + d]);
      hi = std::max(hi, points[i * VDimension + d]);
    }
    if (hi - lo > longest.High - longest.Low)
    {
      longest = { d, lo, hi };
    }
  }
  return longest;
}

/** Every tile's kept cells, the tiles triangulated in parallel when a threader is given. */
template <unsigned int VDimension>
std::vector<TileCells>
TriangulateTiles(const std::vector<double> & points, const std::vector<Tile> & tiles, unsigned int axis,
                 const DelaunayCenterPredicate & keep, double tolerance, MultiThreaderBase * threader)
{
  std::vector<SizeValueType> byAxis(points.size() / VDimension);
  std::iota(byAxis.begin(), byAxis.end(), SizeValueType{ 0 });
  if (tiles.size() > 1)
  {
    // Stable, so that a tile's points keep their given order whatever the split.
    std::stable_sort(byAxis.begin(), byAxis.end(), [&points, axis](SizeValueType a, SizeValueType b) {
      return points[a * VDimension + axis] < points[b * VDimension + axis];
    });
  }
  std::vector<TileCells>          tileCells(tiles.size());
  std::vector<std::exception_ptr> errors(tiles.size());
  const auto                      triangulate = [&](SizeValueType t) {
    try
    {
      tileCells[t] = TriangulateTile<VDimension>(points, byAxis, axis, tiles, t, keep, tolerance);
    }
    catch (...)
    {
      errors[t] = std::current_exception();
    }
  };
  if (threader && tiles.size() > 1)
  {
    threader->ParallelizeArray(0, tiles.size(), triangulate, nullptr);
  }
  else
  {
    for (SizeValueType t = 0; t < tiles.size(); ++t)
    {
      triangulate(t);
    }
  }
  for (const auto & error : errors)
  {
    if (error)
    {
      std::rethrow_exception(error);
    }
  }
  return tileCells;
}

/** The kept cells of all tiles as one list, in tile order, and which of them share a face. */
struct JoinedCells
{
  std::vector<double> Centers{};
  std::vector<double> Radii{};
  /** Each tile's TileCells::Neighbors, and the index its cells start at in the joined list (one
   * more offset, the end of the last tile's). */
  std::vector<std::vector<std::uint32_t>> TileNeighbors{};
  std::vector<SizeValueType>              TileOffsets{};
  /** Both orders of each pair of cells of different tiles that share a face. */
  std::vector<std::pair<SizeValueType, SizeValueType>> CrossTilePairs{};

  /** Calls visit(a, b) for every ordered pair of kept cells that share a face. */
  template <typename TVisit>
  void
  ForEachAdjacentPair(int facesPerCell, TVisit visit) const
  {
    for (SizeValueType t = 0; t < TileNeighbors.size(); ++t)
    {
      const auto & neighbors = TileNeighbors[t];
      for (SizeValueType i = 0; i < neighbors.size(); ++i)
      {
        if (neighbors[i] != NoNeighbor)
        {
          visit(TileOffsets[t] + i / facesPerCell, TileOffsets[t] + neighbors[i]);
        }
      }
    }
    for (const auto & pair : CrossTilePairs)
    {
      visit(pair.first, pair.second);
    }
  }
};

/** Joins the tiles' cells, emptying `tileCells`: cells of different tiles are neighbours where
 * they share a face, found by sorting the faces each tile kept; a face has two cells. */
template <unsigned int VDimension>
JoinedCells
JoinTiles(std::vector<TileCells> & tileCells)
{
  JoinedCells joined;
  joined.TileOffsets.assign(1, 0);
  SizeValueType numberOfFaces = 0;
  for (const auto & cells : tileCells)
  {
    joined.TileOffsets.push_back(joined.TileOffsets.back() + cells.Radii.size());
    numberOfFaces += cells.Faces.size();
  }
  std::vector<TileFace> tileFaces;
  joined.Centers.reserve(joined.TileOffsets.back() * VDimension);
  joined.Radii.reserve(joined.TileOffsets.back());
  tileFaces.reserve(numberOfFaces);
  for (SizeValueType t = 0; t < tileCells.size(); ++t)
  {
    TileCells & cells = tileCells[t];
    joined.Centers.insert(joined.Centers.end(), cells.Centers.begin(), cells.Centers.end());
    joined.Radii.insert(joined.Radii.end(), cells.Radii.begin(), cells.Radii.end());
    for (TileFace face : cells.Faces)
    {
      face.Cell += joined.TileOffsets[t];
      tileFaces.push_back(face);
    }
    joined.TileNeighbors.push_back(std::move(cells.Neighbors));
    cells = {};
  }

  std::sort(tileFaces.begin(), tileFaces.end());
  for (SizeValueType i = 0; i + 1 < tileFaces.size(); ++i)
  {
    if (tileFaces[i].Points == tileFaces[i + 1].Points && tileFaces[i].Cell != tileFaces[i + 1].Cell)
    {
      joined.CrossTilePairs.emplace_back(tileFaces[i].Cell, tileFaces[i + 1].Cell);
      joined.CrossTilePairs.emplace_back(tileFaces[i + 1].Cell, tileFaces[i].Cell);
    }
  }
  return joined;
}

/** Merges adjacent cells with the same sphere: co-spherical points (every flat image region) make
 * many cells of one sphere, and these always connect through shared faces. The merged spheres are
 * numbered in order of their first cell; returns each cell's sphere. */
template <unsigned int VDimension>
std::vector<SizeValueType>
MergeCoSphericalCells(const JoinedCells & cells, double tolerance, SphereArrays & spheres)
{
  const std::vector<double> & centers = cells.Centers;
  const std::vector<double> & radii = cells.Radii;
  DisjointSets                sets(radii.size());
  cells.ForEachAdjacentPair(DelaunayTraits<VDimension>::FacesPerCell, [&](SizeValueType a, SizeValueType b) {
    double d2 = 0.0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      const double diff = centers[a * VDimension + d] - centers[b * VDimension + d];
      d2 += diff * diff;
    }
    if (d2 <= tolerance * tolerance && std::abs(radii[a] - radii[b]) <= tolerance)
    {
      sets.Unite(a, b);
    }
  });

  std::vector<SizeValueType> sphereOfCell(radii.size());
  spheres.Dimension = VDimension;
  spheres.Radii.reserve(radii.size());
  spheres.Centers.reserve(centers.size());
  for (SizeValueType i = 0; i < radii.size(); ++i)
  {
    const SizeValueType root = sets.Find(i);
    if (root == i)
    {
      sphereOfCell[i] = spheres.Radii.size();
      spheres.Radii.push_back(radii[i]);
      spheres.Centers.insert(
        spheres.Centers.end(), centers.begin() + i * VDimension, centers.begin() + (i + 1) * VDimension);
    }
    else
    {
      sphereOfCell[i] = sphereOfCell[root];
    }
  }
  return sphereOfCell;
}

/** The neighbours of each sphere: the spheres of adjacent cells. Count, fill, then sort and
 * deduplicate each (short) list in place, packing the lists to the front of the one array: linear
 * in the number of faces, unlike sorting all pairs, and no second copy of the pairs. */
UnionOfSpheresIndexLists
SphereNeighbors(const JoinedCells & cells, int facesPerCell, const std::vector<SizeValueType> & sphereOfCell,
                SizeValueType numberOfSpheres)
{
  const auto forEachNeighborPair = [&](auto visit) {
    cells.ForEachAdjacentPair(facesPerCell, [&](SizeValueType a, SizeValueType b) {
      if (sphereOfCell[a] != sphereOfCell[b])
      {
        visit(sphereOfCell[a], sphereOfCell[b]);
      }
    });
  };
  std::vector<SizeValueType> fill(numberOfSpheres + 1, 0);
  forEachNeighborPair([&fill](SizeValueType a, SizeValueType) { ++fill[a + 1]; });
  std::partial_sum(fill.begin(), fill.end(), fill.begin());
  std::vector<SizeValueType> items(fill.back());
  forEachNeighborPair([&](SizeValueType a, SizeValueType b) { items[fill[a]++] = b; });
  // Filled, fill[s] is where list s ends.
  UnionOfSpheresIndexLists neighbors;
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
  return neighbors;
}

template <unsigned int VDimension>
DelaunaySpheres
ComputeSpheres(const std::vector<double> & points, const DelaunayCenterPredicate & keep,
               const std::function<void(float)> & progress, const DelaunayTiling & tiling)
{
  const auto report = [&progress](float f) {
    if (progress)
    {
      progress(f);
    }
  };
  using Clock = std::chrono::steady_clock;
  const auto              start = Clock::now();
  const LongestAxis       longest = FindLongestAxis<VDimension>(points);
  const double            tolerance = 1e-9 * (longest.High - longest.Low);
  const SizeValueType     numberOfPoints = points.size() / VDimension;
  const std::vector<Tile> tiles =
    MakeTiles(longest.Low, longest.High, tiling.LargestRadius, numberOfPoints, 1e3 * tolerance);
  std::vector<TileCells> tileCells =
    TriangulateTiles<VDimension>(points, tiles, longest.Axis, keep, 1e3 * tolerance, tiling.Threader);
  if (std::any_of(tileCells.begin(), tileCells.end(), [](const TileCells & cells) { return !cells.Verified; }))
  {
    // A sphere larger than the promised bound: the whole triangulation, untiled, is still exact.
    return ComputeSpheres<VDimension>(points, keep, progress, DelaunayTiling{});
  }
  report(0.8f);

  DelaunaySpheres result;
  const auto      triangulated = Clock::now();
  result.TriangulationSeconds = std::chrono::duration<double>(triangulated - start).count();
  JoinedCells cells = JoinTiles<VDimension>(tileCells);
  result.NumberOfKeptCells = cells.Radii.size();
  const std::vector<SizeValueType> sphereOfCell = MergeCoSphericalCells<VDimension>(cells, tolerance, result.Spheres);
  cells.Centers = {}; // before the neighbour lists, which are the peak of memory
  result.Neighbors =
    SphereNeighbors(cells, DelaunayTraits<VDimension>::FacesPerCell, sphereOfCell, result.Spheres.Radii.size());
  result.SphereSeconds = std::chrono::duration<double>(Clock::now() - triangulated).count();
  report(1.0f);
  return result;
}

} // namespace

DelaunaySpheres
ComputeDelaunaySpheres(unsigned int dimension, const std::vector<double> & points, const DelaunayCenterPredicate & keep,
                       const std::function<void(float)> & progress, const DelaunayTiling & tiling)
{
  if (dimension != 2 && dimension != 3)
  {
    throw std::invalid_argument("ComputeDelaunaySpheres: dimension must be 2 or 3");
  }
  if (points.size() % dimension != 0)
  {
    throw std::invalid_argument("ComputeDelaunaySpheres: coordinate count is not a multiple of the dimension");
  }
  return dimension == 2 ? ComputeSpheres<2>(points, keep, progress, tiling)
                        : ComputeSpheres<3>(points, keep, progress, tiling);
}

} // end namespace itk
