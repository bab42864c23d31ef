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
#ifndef itkUnionOfSpheresDelaunay_h
#define itkUnionOfSpheresDelaunay_h

#include "UnionOfSpheresExport.h"
#include "itkUnionOfSpheresIndexLists.h"
#include "itkUnionOfSpheresSphereArrays.h"
#include <functional>
#include <vector>

namespace itk
{
class MultiThreaderBase;

/** \brief The spheres of a Delaunay triangulation, as plain arrays (see ComputeDelaunaySpheres()).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT DelaunaySpheres
{
  /** The spheres: circles of triangles in 2D, spheres of tetrahedra in 3D. */
  SphereArrays Spheres{};
  /** Spheres whose cells share a face (edge in 2D), after merging. */
  UnionOfSpheresIndexLists Neighbors{};
  /** Delaunay cells whose centre the predicate kept (before merging). */
  SizeValueType NumberOfKeptCells{ 0 };
  /** Seconds spent triangulating the tiles and extracting their spheres. */
  double TriangulationSeconds{ 0.0 };
  /** Seconds spent joining the tiles, merging and linking the spheres. */
  double SphereSeconds{ 0.0 };
};

/** \brief How ComputeDelaunaySpheres() may split the points into tiles triangulated apart.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT DelaunayTiling
{
  /** A bound on the radius of every sphere the predicate keeps (0: unknown, no tiles). The points
   * are cut into slabs along their longest axis, each triangulated with a margin of this much of
   * its neighbours' points; a cell whose sphere lies inside its tile's points is a cell of the
   * whole triangulation, so the spheres are exactly the untiled ones. A sphere found larger than
   * the bound makes the whole set be triangulated untiled, still exactly. */
  double LargestRadius{ 0.0 };
  /** Runs the tiles in parallel when set (the predicate is then called from several threads); the
   * tiles, and so the result, do not depend on it or on its number of work units. */
  MultiThreaderBase * Threader{ nullptr };
};

/** Decides from a circumcentre (Dimension coordinates) whether its sphere is kept. */
using DelaunayCenterPredicate = std::function<bool(const double * center)>;

/** \brief Circumspheres of the Delaunay triangulation of points in 2D or 3D.
 *
 * `points` holds `dimension` coordinates per point. The triangulation uses exact predicates with
 * symbolic perturbation, so grids and co-spherical points (flat image regions) are handled
 * without jitter. The circumsphere of every finite cell whose centre passes `keep` is kept; the
 * co-spherical cells of a degenerate configuration all have the same sphere, so face-adjacent
 * cells whose spheres agree to rounding (1e-9 of the point cloud's extent) are merged into one
 * sphere. Neighbours are the merged spheres of face-adjacent kept cells. Deterministic: the same
 * points in the same order give the same spheres in the same order, for any number of threads.
 * With `tiling.LargestRadius` set, the points are triangulated in tiles (see DelaunayTiling): the
 * same spheres, in tile order. `progress`, if set, is called
 * with a fraction in [0, 1]. Throws std::invalid_argument for a dimension other than 2 or 3 or a
 * coordinate count that is not a multiple of it. This is the only place CGAL is used for it.
 */
UnionOfSpheres_EXPORT DelaunaySpheres
ComputeDelaunaySpheres(unsigned int dimension, const std::vector<double> & points, const DelaunayCenterPredicate & keep,
                       const std::function<void(float)> & progress = {}, const DelaunayTiling & tiling = {});

/** \brief A triangle mesh as plain arrays: three coordinates per point, three point indices per
 * triangle.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT TriangleMeshArrays
{
  /** Three coordinates per point. */
  std::vector<double> Points{};
  /** Three point indices per triangle. */
  std::vector<SizeValueType> Triangles{};
};

/** \brief The spheres inside a closed triangle mesh (3D).
 *
 * The surface is sampled at most `spacing` apart (every vertex a triangle uses, points along every
 * edge, a lattice inside every triangle), the samples are triangulated (ComputeDelaunaySpheres())
 * and the circumspheres whose centres lie inside the mesh are kept: the maximal empty spheres of
 * the samples, whose union approximates the solid and whose centres trace its medial axis. Inside
 * is decided by the parity of a ray's crossings with the triangles (an AABB tree, exact
 * predicates; a ray that grazes an edge or a vertex is cast again in another direction), so the
 * triangles' orientation does not matter. `numberOfSamples` receives the sample count. Throws
 * std::invalid_argument for fewer than four triangles, a point index out of range or repeated in
 * a triangle, non-finite coordinates, a spacing that is not positive and finite, an open or
 * non-manifold mesh (an edge not shared by exactly two triangles) or more than `maximumSamples`
 * samples.
 */
UnionOfSpheres_EXPORT DelaunaySpheres
ComputeMeshSpheres(const TriangleMeshArrays & mesh, double spacing, SizeValueType maximumSamples,
                   SizeValueType & numberOfSamples, const std::function<void(float)> & progress = {});

} // end namespace itk

#endif
