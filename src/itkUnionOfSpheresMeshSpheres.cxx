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

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace itk
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

/** Whether points lie inside a closed triangle mesh, by the parity of a ray's crossings. */
class InsideTest
{
public:
  InsideTest(std::vector<Triangle> triangles, double extent)
    : m_Triangles(std::move(triangles))
    , m_Tree(m_Triangles.begin(), m_Triangles.end())
    , m_Extent(extent)
  {}

  /** Whether c is strictly inside. Consecutive queries are usually close (cells come in spatial
   * order), so a point the segment from the last one reaches without meeting the surface shares
   * its answer; only the others cast rays. */
  bool
  operator()(const double * c)
  {
    const Point p(c[0], c[1], c[2]);
    if (m_HasLast && !m_Tree.do_intersect(Kernel::Segment_3(m_Last, p)))
    {
      m_Last = p;
      return m_LastInside;
    }
    m_Last = p;
    m_HasLast = true;
    m_LastInside = this->CastRays(p);
    return m_LastInside;
  }

private:
  bool
  CastRays(const Point & p) const
  {
    // Directions with no simple ratio between their coordinates rarely meet an edge exactly; a
    // ray that does is cast again along the next.
    static constexpr std::array<std::array<double, 3>, 6> directions{ { { { 1.0, 0.371, 0.2315 } },
                                                                        { { -0.2718, 1.0, 0.1414 } },
                                                                        { { 0.1732, -0.2236, 1.0 } },
                                                                        { { -1.0, -0.4142, 0.3183 } },
                                                                        { { 0.5772, -1.0, -0.6931 } },
                                                                        { { -0.7071, 0.1618, -1.0 } } } };
    for (const auto & d : directions)
    {
      const Point                     q(p.x() + m_Extent * d[0], p.y() + m_Extent * d[1], p.z() + m_Extent * d[2]);
      const Kernel::Ray_3             ray(p, q);
      std::vector<Tree::Primitive_id> hits;
      m_Tree.all_intersected_primitives(ray, std::back_inserter(hits));
      bool grazes = false;
      for (const auto & hit : hits)
      {
        const Triangle & t = *hit;
        grazes = CGAL::orientation(t[0], t[1], t[2], p) == CGAL::COPLANAR ||
                 CGAL::orientation(p, q, t[0], t[1]) == CGAL::COPLANAR ||
                 CGAL::orientation(p, q, t[1], t[2]) == CGAL::COPLANAR ||
                 CGAL::orientation(p, q, t[2], t[0]) == CGAL::COPLANAR;
        if (grazes)
        {
          break;
        }
      }
      if (!grazes)
      {
        return hits.size() % 2 == 1;
      }
    }
    return false; // on the surface, or grazing in every direction: not strictly inside
  }

  std::vector<Triangle> m_Triangles;
  Tree                  m_Tree;
  double                m_Extent;
  Point                 m_Last{};
  bool                  m_HasLast{ false };
  bool                  m_LastInside{ false };
};

std::array<double, 3>
PointOf(const TriangleMeshArrays & mesh, SizeValueType index)
{
  return { { mesh.Points[3 * index], mesh.Points[3 * index + 1], mesh.Points[3 * index + 2] } };
}

double
Distance(const std::array<double, 3> & a, const std::array<double, 3> & b)
{
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/** Throws unless the mesh is a closed triangle mesh with finite points. */
void
CheckMesh(const TriangleMeshArrays & mesh)
{
  if (mesh.Points.size() % 3 != 0 || mesh.Triangles.size() % 3 != 0)
  {
    throw std::invalid_argument("a triangle mesh has three coordinates per point and three indices per triangle");
  }
  const SizeValueType numberOfPoints = mesh.Points.size() / 3;
  const SizeValueType numberOfTriangles = mesh.Triangles.size() / 3;
  if (numberOfTriangles < 4)
  {
    throw std::invalid_argument("a closed triangle mesh needs at least four triangles; this one has " +
                                std::to_string(numberOfTriangles));
  }
  if (!std::all_of(mesh.Points.begin(), mesh.Points.end(), [](double x) { return std::isfinite(x); }))
  {
    throw std::invalid_argument("a mesh point has a coordinate that is not finite");
  }
  std::map<std::pair<SizeValueType, SizeValueType>, SizeValueType> edgeUses;
  for (SizeValueType t = 0; t < numberOfTriangles; ++t)
  {
    const SizeValueType * v = &mesh.Triangles[3 * t];
    if (v[0] >= numberOfPoints || v[1] >= numberOfPoints || v[2] >= numberOfPoints)
    {
      throw std::invalid_argument("triangle " + std::to_string(t) + " refers to a point that does not exist");
    }
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0])
    {
      throw std::invalid_argument("triangle " + std::to_string(t) + " repeats a point");
    }
    for (unsigned int k = 0; k < 3; ++k)
    {
      ++edgeUses[std::minmax(v[k], v[(k + 1) % 3])];
    }
  }
  for (const auto & [edge, uses] : edgeUses)
  {
    if (uses != 2)
    {
      std::ostringstream message;
      message << "the mesh is not closed: edge (" << edge.first << ", " << edge.second << ") belongs to " << uses
              << (uses == 1 ? " triangle" : " triangles") << ", not 2";
      throw std::invalid_argument(message.str());
    }
  }
}
/** The mesh's edges (each once, with its length) and the points its triangles use. */
struct MeshEdges
{
  std::map<std::pair<SizeValueType, SizeValueType>, double> Lengths{};
  std::vector<bool>                                         Used{};
};

/** The number of parts an edge of `length` is cut into at `spacing`. */
double
Divisions(double length, double spacing)
{
  return std::max(1.0, std::ceil(length / spacing));
}

/** The edges of the mesh, and an estimate of its samples at `spacing` (the used points, the
 * edges' inner points and the triangles' inner points): counted before sampling, so that a spacing
 * far too fine is refused instead of exhausting memory. */
MeshEdges
CollectEdges(const TriangleMeshArrays & mesh, double spacing, double & estimate)
{
  MeshEdges edges;
  edges.Used.assign(mesh.Points.size() / 3, false);
  estimate = 0.0;
  for (SizeValueType t = 0; t < mesh.Triangles.size() / 3; ++t)
  {
    const SizeValueType * v = &mesh.Triangles[3 * t];
    double                longest = 0.0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      edges.Used[v[k]] = true;
      const double length = Distance(PointOf(mesh, v[k]), PointOf(mesh, v[(k + 1) % 3]));
      edges.Lengths[std::minmax(v[k], v[(k + 1) % 3])] = length;
      longest = std::max(longest, length);
    }
    const double n = Divisions(longest, spacing);
    estimate += (n - 1.0) * (n - 2.0) / 2.0;
  }
  for (const auto & edge : edges.Lengths)
  {
    estimate += Divisions(edge.second, spacing) - 1.0;
  }
  estimate += static_cast<double>(std::count(edges.Used.begin(), edges.Used.end(), true));
  return edges;
}

/** Appends the points a + u (b - a) + w (c - a) of the triangle's inner lattice of n divisions. */
void
AddTriangleInterior(const std::array<double, 3> & a, const std::array<double, 3> & b, const std::array<double, 3> & c,
                    double n, std::vector<double> & samples)
{
  for (double i = 1.0; i + 1.0 < n; ++i)
  {
    for (double j = 1.0; i + j < n; ++j)
    {
      const double u = i / n;
      const double w = j / n;
      for (unsigned int d = 0; d < 3; ++d)
      {
        samples.push_back(a[d] + u * (b[d] - a[d]) + w * (c[d] - a[d]));
      }
    }
  }
}

/** The samples of the mesh's surface at most `spacing` apart: its used points, the inner points of
 * its edges and of its triangles. */
std::vector<double>
SampleSurface(const TriangleMeshArrays & mesh, const MeshEdges & edges, double spacing, double estimate)
{
  std::vector<double> samples;
  samples.reserve(3 * static_cast<std::size_t>(estimate));
  for (SizeValueType i = 0; i < edges.Used.size(); ++i)
  {
    if (edges.Used[i])
    {
      const auto p = PointOf(mesh, i);
      samples.insert(samples.end(), p.begin(), p.end());
    }
  }
  for (const auto & [edge, length] : edges.Lengths)
  {
    const double n = Divisions(length, spacing);
    const auto   a = PointOf(mesh, edge.first);
    const auto   b = PointOf(mesh, edge.second);
    for (double k = 1.0; k < n; ++k)
    {
      const double u = k / n;
      for (unsigned int d = 0; d < 3; ++d)
      {
        samples.push_back(a[d] + u * (b[d] - a[d]));
      }
    }
  }
  for (SizeValueType t = 0; t < mesh.Triangles.size() / 3; ++t)
  {
    // Corners in index order, so that the samples do not depend on the triangle's orientation.
    std::array<SizeValueType, 3> corners{
      { mesh.Triangles[3 * t], mesh.Triangles[3 * t + 1], mesh.Triangles[3 * t + 2] }
    };
    std::sort(corners.begin(), corners.end());
    const auto a = PointOf(mesh, corners[0]);
    const auto b = PointOf(mesh, corners[1]);
    const auto c = PointOf(mesh, corners[2]);
    AddTriangleInterior(
      a, b, c, Divisions(std::max({ Distance(a, b), Distance(b, c), Distance(c, a) }), spacing), samples);
  }
  return samples;
}

/** The inside test of the mesh's triangles, its rays longer than the mesh's bounding box. */
InsideTest
MakeInsideTest(const TriangleMeshArrays & mesh)
{
  std::array<double, 3> min = PointOf(mesh, mesh.Triangles[0]);
  std::array<double, 3> max = min;
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.Triangles.size() / 3);
  for (SizeValueType t = 0; t < mesh.Triangles.size() / 3; ++t)
  {
    const auto a = PointOf(mesh, mesh.Triangles[3 * t]);
    const auto b = PointOf(mesh, mesh.Triangles[3 * t + 1]);
    const auto c = PointOf(mesh, mesh.Triangles[3 * t + 2]);
    for (const auto & p : { a, b, c })
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        min[d] = std::min(min[d], p[d]);
        max[d] = std::max(max[d], p[d]);
      }
    }
    triangles.emplace_back(Point(a[0], a[1], a[2]), Point(b[0], b[1], b[2]), Point(c[0], c[1], c[2]));
  }
  return InsideTest(std::move(triangles), 2.0 * Distance(min, max));
}
} // namespace

DelaunaySpheres
ComputeMeshSpheres(const TriangleMeshArrays & mesh, double spacing, SizeValueType maximumSamples,
                   SizeValueType & numberOfSamples, const std::function<void(float)> & progress)
{
  CheckMesh(mesh);
  if (!(spacing > 0.0 && std::isfinite(spacing)))
  {
    throw std::invalid_argument("the sampling spacing must be positive and finite");
  }
  double          estimate = 0.0;
  const MeshEdges edges = CollectEdges(mesh, spacing, estimate);
  if (estimate > static_cast<double>(maximumSamples))
  {
    std::ostringstream message;
    message << "sampling the mesh " << spacing << " apart takes " << estimate << " points, more than the "
            << maximumSamples << " allowed; use a larger spacing";
    throw std::invalid_argument(message.str());
  }
  const std::vector<double> samples = SampleSurface(mesh, edges, spacing, estimate);
  numberOfSamples = samples.size() / 3;
  InsideTest inside = MakeInsideTest(mesh);
  return ComputeDelaunaySpheres(
    3, samples, [&inside](const double * center) { return inside(center); }, progress);
}

} // end namespace itk
