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
#ifndef itkUnionOfSpheresMatching_h
#define itkUnionOfSpheresMatching_h

#include "UnionOfSpheresExport.h"
#include "itkUnionOfSpheresAssignment.h"
#include "itkUnionOfSpheresIndexLists.h"
#include "itkUnionOfSpheresSphereArrays.h"
#include <array>
#include <ostream>
#include <tuple>
#include <vector>

namespace itk
{

/** Branches per sphere feature: its four largest neighbours. */
constexpr unsigned int UnionOfSpheresFeatureBranches = 4;

/** \brief The feature of every sphere: UnionOfSpheresFeatureBranches branch tips (Dimension
 * coordinates each, relative to the centre) per sphere.
 *
 * Branch k points at the sphere's k-th largest neighbour, with length m(dR/dD) in [0, 2]: the
 * signed radius difference over the centre distance mapped by m(g) = 1 + (2 / pi) atan(g), so
 * -inf -> 0, 0 -> 1, +inf -> 2. A missing neighbour counts as -inf: a branch of length 0.
 * (Tam & Fournier; Ranjan & Fournier.)
 * \ingroup UnionOfSpheres
 */
UnionOfSpheres_EXPORT std::vector<double>
                      ComputeSphereFeatures(const SphereArrays & spheres, const UnionOfSpheresIndexLists & neighbors);

/** \brief Distance between two features: the rotation about the common centre that minimises the
 * spring energy between paired tips (Kabsch, a proper rotation), then the sum of the remaining tip
 * distances. `rotation` (Dimension x Dimension, row-major), if not null, receives R with
 * R * tipA ~ tipB. */
UnionOfSpheres_EXPORT double
FeatureDistance(unsigned int dimension, const double * tipsA, const double * tipsB, double * rotation);

/** \brief Candidate edges from `queries` to `points` (`dimension` coordinates each, 1 to 4): the
 * `k` nearest points of every query (squared distances as costs, nearest first). With
 * `guaranteeAssignment` (queries <= points), one more edge per query goes to the point of the same
 * rank in Z order (ranks spread evenly when there are more points), so the edges always admit an
 * assignment of every query. Exact, ties ordered by index (a k-d tree). Deterministic. Throws
 * std::invalid_argument for bad arrays and non-finite coordinates. */
UnionOfSpheres_EXPORT SparseCosts
NearestCandidates(unsigned int dimension, const std::vector<double> & queries, const std::vector<double> & points,
                  SizeValueType k, bool guaranteeAssignment);

/** \brief A similarity or affine map x -> Matrix * x + Offset (Dimension x Dimension, row-major). */
struct UnionOfSpheres_EXPORT SphereAlignment
{
  /** Dimension of the map, 2 or 3. */
  unsigned int Dimension{ 3 };
  /** The linear part, Dimension x Dimension, row-major. */
  std::array<double, 9> Matrix{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  /** The translation (its first Dimension entries). */
  std::array<double, 3> Offset{ { 0, 0, 0 } };
  /** Uniform scale of the map (the radii are multiplied by it). */
  double Scale{ 1.0 };

  /**@{*/
  /** Equal when every entry is. */
  bool
  operator==(const SphereAlignment & other) const
  {
    return std::tie(Dimension, Matrix, Offset, Scale) ==
           std::tie(other.Dimension, other.Matrix, other.Offset, other.Scale);
  }
  bool
  operator!=(const SphereAlignment & other) const
  {
    return !(*this == other);
  }
  /**@}*/
};

/** \brief The spheres mapped by an alignment: centres by the map, radii times its scale. */
UnionOfSpheres_EXPORT SphereArrays
TransformSpheres(const SphereArrays & spheres, const SphereAlignment & alignment);

/** \brief Alignment by central moments (Ranjan & Fournier, Step I): maps A's centre of mass,
 * volume and principal axes (ordered by eigenvalue, signed by the third moment, right-handed) onto
 * B's. Where a third moment is too small to sign an axis (a symmetric shape), the signs that turn A
 * least are taken. Spheres are weighted by r^Dimension. Throws std::invalid_argument for an empty model. */
UnionOfSpheres_EXPORT SphereAlignment
AlignByMoments(const SphereArrays & a, const SphereArrays & b);

/** \brief Options of MatchSpheres(). */
struct UnionOfSpheres_EXPORT MatchingOptions
{
  /**@{*/
  /** Weights of d(a,b) = wp * (|dx|^2 + wz * dz^2) + ws * (ra - rb)^2 + wf * df(a,b); dz is the
   * last coordinate in 3D (height for grey images), unused in 2D. All >= 0, not all 0. */
  double PositionWeight{ 1.0 };
  double RadiusWeight{ 1.0 };
  double FeatureWeight{ 0.5 };
  double HeightWeight{ 1.0 };
  /**@}*/
  /** When on (default), lengths are measured in units of the mean radius of both models, so the
   * weights mean the same on any image; when off, in physical units (df is unitless, in [0, 8]). */
  bool NormalizeLengths{ true };
  /** Candidate partners per sphere for the sparse exact solver (plus the guarantee edge): the
   * cheapest by the position, height and radius terms of d (the nearest in the space of centres and
   * radii scaled by the weights); 0 means all, solved dense (fine up to a few thousand spheres). */
  SizeValueType CandidatesPerSphere{ 16 };
  /** Extra spheres of the larger model go to the partner of their nearest matched neighbour
   * (true, default: they grow out of it) or get no partner (false: they fade in place). */
  bool ExtraSpheresGrow{ true };
  /** Height fields (3D unions whose last coordinate is height): a one-to-one pair whose tops (height
   * plus radius, the intensity) differ by more than this share of the range of all tops would
   * cross-fade a bright sphere into a dark one; each of its spheres is paired instead with its
   * cheapest partner of like top (within half this share) among its 32 nearest by the position,
   * height and radius terms, when both find one cheaper than the pair (extra pairs: a blob that
   * grows takes its new rim from the blob, not from the dark ground that lay there). Default 0:
   * off, as for shapes, whose last coordinate is not an intensity. Range [0, 1]. */
  double CrossFadeLimit{ 0.0 };

  /** Every option, in order: what comparison and printing go through. */
  auto
  Tied() const
  {
    return std::tie(PositionWeight,
                    RadiusWeight,
                    FeatureWeight,
                    HeightWeight,
                    NormalizeLengths,
                    CandidatesPerSphere,
                    ExtraSpheresGrow,
                    CrossFadeLimit);
  }
  /**@{*/
  /** Equal when every option is. */
  bool
  operator==(const MatchingOptions & other) const
  {
    return Tied() == other.Tied();
  }
  bool
  operator!=(const MatchingOptions & other) const
  {
    return !(*this == other);
  }
  /**@}*/
};

/** Prints the options as `PositionWeight 1, RadiusWeight 1, ...` (for PrintSelf). */
inline std::ostream &
operator<<(std::ostream & os, const MatchingOptions & options)
{
  return os << "PositionWeight " << options.PositionWeight << ", RadiusWeight " << options.RadiusWeight
            << ", FeatureWeight " << options.FeatureWeight << ", HeightWeight " << options.HeightWeight
            << ", NormalizeLengths " << options.NormalizeLengths << ", CandidatesPerSphere "
            << options.CandidatesPerSphere << " (0 = all, dense), ExtraSpheresGrow " << options.ExtraSpheresGrow
            << ", CrossFadeLimit " << options.CrossFadeLimit << " (0 = off)";
}

/** \brief The spheres as points of the space in which the position, height and radius terms of the
 * matching cost are a squared distance: per sphere (Dimension + 1) coordinates, the centre scaled by
 * sqrt(wp) (the height, last coordinate in 3D, by sqrt(wp * wz)) and the radius by sqrt(ws). Nearest
 * neighbours there are the cheapest partners by those terms. */
UnionOfSpheres_EXPORT std::vector<double>
                      EmbedSpheres(const SphereArrays & spheres, const MatchingOptions & options);

/** \brief One pair of the correspondence: sphere A of model A and sphere B of model B. */
struct UnionOfSpheres_EXPORT SpherePair
{
  /** The index of no sphere: the partner of a sphere that fades or grows from a point. */
  static constexpr SizeValueType None = ~SizeValueType{ 0 };
  /** Index of the sphere in model A, or None. */
  SizeValueType A{ None };
  /** Index of the sphere in model B, or None. */
  SizeValueType B{ None };
  /** False for the optimal one-to-one pairs; true for an extra sphere of the larger model (its
   * partner may be None when extra spheres fade) and for the re-pairs of a cross-fade (see
   * MatchingOptions::CrossFadeLimit). */
  bool Extra{ false };
  /** The pair's matching cost (0 for a pair with None). */
  double Cost{ 0.0 };
  /** Feature rotation (row-major, Dimension x Dimension) carrying A's feature onto B's. */
  std::array<double, 9> Rotation{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
};

/** \brief The result of MatchSpheres(). */
struct UnionOfSpheres_EXPORT SphereMatching
{
  /** Every pair: first the one-to-one pairs, then the re-pairs of cross-fades, then the extra
   * spheres'. */
  std::vector<SpherePair> Pairs{};
  /** Sum of the costs of the one-to-one pairs. */
  double TotalCost{ 0.0 };
  /** Mean distance between the centres of the one-to-one pairs, physical units, unaligned. */
  double MeanDisplacement{ 0.0 };
  /** The alignment of A onto B used for the costs. */
  SphereAlignment Alignment{};
};

/** \brief Optimal matching of two unions of spheres.
 *
 * A is first mapped by `alignment` (identity, AlignByMoments(), or a user's map); then every
 * sphere of the smaller model is assigned to a distinct sphere of the larger one at minimum total
 * d(a, b), exactly (dense or sparse solver, see MatchingOptions). Deterministic. Throws
 * std::invalid_argument for an empty model, mismatched dimensions, bad weights or non-finite
 * spheres.
 */
UnionOfSpheres_EXPORT SphereMatching
MatchSpheres(const SphereArrays & a, const UnionOfSpheresIndexLists & neighborsA, const SphereArrays & b,
             const UnionOfSpheresIndexLists & neighborsB, const SphereAlignment & alignment,
             const MatchingOptions & options);

} // end namespace itk

#endif
