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
#ifndef itkUnionOfSpheresInterpolation_h
#define itkUnionOfSpheresInterpolation_h

#include "UnionOfSpheresExport.h"
#include "itkMultiThreaderBase.h"
#include "itkUnionOfSpheresMatching.h"
#include <array>
#include <limits>
#include <memory>
#include <vector>

namespace itk
{

/** How the radius of a sphere goes from its radius in A to its partner's in B. */
enum class UnionOfSpheresRadiusInterpolation
{
  /** r(t) = (1 - t) rA + t rB. */
  Linear,
  /** r(t)^D = (1 - t) rA^D + t rB^D: the sphere's volume (area in 2D) changes linearly. */
  Volume
};

/** \brief Options of InterpolateSpheres(). */
struct UnionOfSpheres_EXPORT InterpolationOptions
{
  /** How radii go from A to B: linearly (the default) or so that volumes do. */
  UnionOfSpheresRadiusInterpolation RadiusInterpolation{ UnionOfSpheresRadiusInterpolation::Linear };
  /** Turn each sphere from the identity (t = 0) to its pair's feature rotation (t = 1) by slerp;
   * off: spheres do not turn. */
  bool UseFeatureRotations{ true };
};

/** \brief The union of spheres at one t: sphere k comes from pair Pair[k] of the matching and has
 * turned by Rotations[k * D * D ...] (row-major) since t = 0. Spheres of radius 0 (a fading sphere
 * at t = 1, a growing one at t = 0) are left out.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT InterpolatedSpheres
{
  /** The time of this model, [0, 1]. */
  double T{ 0.0 };
  /** The spheres at T. */
  SphereArrays Spheres{};
  /** For each sphere, the index of its pair in the matching. */
  std::vector<SizeValueType> Pair{};
  /** For each sphere, its turn since t = 0 (Dimension x Dimension, row-major). */
  std::vector<double> Rotations{};
  /** Whether the rotations are the slerped feature rotations (else all identity). */
  bool UseFeatureRotations{ true };
};

/** \brief The model at t in [0, 1] from two matched models (Tam & Fournier):
 * centres linear, radii linear or volume-linear, rotations slerped from the identity to the feature
 * rotation. A pair without a B partner fades in place (its radius goes to 0), one without an A
 * partner grows from a point at its B centre. Throws std::invalid_argument for t outside [0, 1] or
 * a matching that does not belong to the two models. */
UnionOfSpheres_EXPORT InterpolatedSpheres
InterpolateSpheres(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching, double t,
                   const InterpolationOptions & options);

/** \brief Rendering by pixel tracking (Tam & Fournier, Fig. 12) for height-field models (3D
 * spheres over a 2D image plane, the last coordinate the height).
 *
 * For an image-plane point p, the sphere of the model at t whose upper surface is highest above p
 * is found through a grid over the spheres' footprints; the surface point, written in that sphere's
 * frame (centre, radius, rotation), is carried to its partners in A and B, whose image-plane
 * positions are where A and B are to be sampled. Thread-safe after construction; the cost of a
 * query does not grow with the number of spheres.
 * \ingroup UnionOfSpheres
 */
class UnionOfSpheres_EXPORT SurfaceTracker
{
public:
  /** `at` must come from InterpolateSpheres(a, b, matching, ...); all three-dimensional.
   * `occlusionMargin` (>= 0, in units of the partner sphere's radius; infinity, the default, turns
   * the test off): a carried point that lies deeper than this under its model's surface counts as
   * hidden there (see Track()). The seams between overlapping spheres lie a little under a union's
   * surface, so about 1 is right. Throws std::invalid_argument for a negative or NaN margin. */
  SurfaceTracker(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching,
                 const InterpolatedSpheres & at, double occlusionMargin = std::numeric_limits<double>::infinity());
  /** Releases the grid. */
  ~SurfaceTracker();
  /**@{*/
  /** Not copyable: it refers to the models it was made from. */
  SurfaceTracker(const SurfaceTracker &) = delete;
  SurfaceTracker &
  operator=(const SurfaceTracker &) = delete;
  /**@}*/

  /** Where the surface point above (x, y) comes from in A and goes to in B (image-plane
   * coordinates). A side whose partner is missing gets p itself; a side where the point is hidden
   * under that model's surface (deeper than the occlusion margin) gets NaN: that image does not
   * show it, so it has nothing to give it (the ground under an object that moves away). Returns
   * false, leaving the outputs alone, when no sphere covers p. */
  bool
  Track(const double p[2], double inA[2], double inB[2]) const;

private:
  struct Grid;
  const SphereArrays &        m_A;
  const SphereArrays &        m_B;
  const SphereMatching &      m_Matching;
  const InterpolatedSpheres & m_At;
  double                      m_OcclusionMargin;
  std::unique_ptr<Grid>       m_Grid;
  std::unique_ptr<Grid>       m_GridA;
  std::unique_ptr<Grid>       m_GridB;
};

/** \brief A 2D image grid in physical space: pixel (i, j) lies at Origin + Direction * (Spacing[0] i,
 * Spacing[1] j) (Direction row-major); the pixels that exist are those of the buffer region.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT TrackingGrid
{
  /** Physical position of pixel (0, 0). */
  std::array<double, 2> Origin{ { 0.0, 0.0 } };
  /** Pixel spacing along each axis. */
  std::array<double, 2> Spacing{ { 1.0, 1.0 } };
  /** Direction cosines, row-major. */
  std::array<double, 4> Direction{ { 1.0, 0.0, 0.0, 1.0 } };
  /** Index of the buffer region's first pixel. */
  std::array<IndexValueType, 2> BufferIndex{ { 0, 0 } };
  /** Size of the buffer region. */
  std::array<SizeValueType, 2> BufferSize{ { 0, 0 } };
};

/** \brief The tracked displacements of the pixels of a region (index `regionIndex`, size
 * `regionSize`, inside the buffer): four values per pixel, x fastest, the moves (dx, dy) from the
 * pixel to its point in A and then in B; NaN where no sphere covers the pixel, and on the side
 * where the point is hidden (SurfaceTracker::Track()). With `medianRadius` > 0, each component is
 * the median over the pixels of the (2 medianRadius + 1)^2 window around the pixel, clipped to the
 * buffer, that have that side, so one wrong match among good ones does not move the sample (a
 * rendering refinement, not in the paper). Rows are split over `threader` when not null; the
 * result does not depend on the number of threads. Throws std::invalid_argument for a region
 * outside the buffer. */
UnionOfSpheres_EXPORT std::vector<double>
TrackDisplacements(const SurfaceTracker & tracker, const TrackingGrid & grid, const IndexValueType regionIndex[2],
                   const SizeValueType regionSize[2], unsigned int medianRadius, MultiThreaderBase * threader);

} // end namespace itk

#endif
