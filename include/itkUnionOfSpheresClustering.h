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
#ifndef itkUnionOfSpheresClustering_h
#define itkUnionOfSpheresClustering_h

#include "UnionOfSpheresExport.h"
#include "itkUnionOfSpheresIndexLists.h"
#include "itkUnionOfSpheresSphereArrays.h"
#include <functional>
#include <vector>

namespace itk
{

/** \brief The result of ClusterSpheres(): the enclosing spheres and their members.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT SphereClusters
{
  /** The enclosing sphere of each cluster. */
  SphereArrays Spheres{};
  /** Input spheres of each cluster, the seed (its largest) first. */
  UnionOfSpheresIndexLists Members{};
  /** Enclosing balls CGAL returned that missed a member and were enlarged. */
  SizeValueType NumberOfEnlargedBalls{ 0 };
};

/** \brief Simplifies spheres by clustering (Tam & Fournier).
 *
 * Spheres are taken in order of decreasing radius (ties by index). The largest unclustered sphere
 * seeds a cluster and gathers unclustered spheres, nearest centre first, while the cluster's
 * sphericity (its largest radius / the radius of the smallest ball enclosing all its members)
 * stays >= `sphericity`; the cluster becomes that ball. A candidate already inside the current
 * ball joins without recomputation; otherwise the smallest enclosing ball of the members and the
 * candidate is computed (CGAL Min_sphere_of_spheres_d) and checked to contain every member, and
 * enlarged if rounding made it miss one. Candidates come from a uniform grid over the centres,
 * within the distance a member of an admissible ball can have from the seed.
 *
 * `sphericity` must be in (0, 1]; throws std::invalid_argument otherwise or for bad arrays.
 * Deterministic and single-threaded.
 */
UnionOfSpheres_EXPORT SphereClusters
ClusterSpheres(const SphereArrays & spheres, double sphericity, const std::function<void(float)> & progress = {});

/** \brief For every sphere, the spheres it overlaps (centre distance < sum of radii), largest
 * first (ties by index). Linear in the number of overlapping pairs (a grid over the centres).
 * Throws std::invalid_argument for bad arrays. */
UnionOfSpheres_EXPORT UnionOfSpheresIndexLists
ComputeOverlappingNeighbors(const SphereArrays & spheres);

} // end namespace itk

#endif
