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
#ifndef itkUnionOfSpheresRegistration_h
#define itkUnionOfSpheresRegistration_h

#include "UnionOfSpheresExport.h"
#include "itkUnionOfSpheresMatching.h"

namespace itk
{

/** The family of transforms a registration fits. */
enum class UnionOfSpheresTransformKind
{
  /** Rotation and translation. */
  Rigid,
  /** Rotation, uniform scale and translation. */
  Similarity,
  /** Any linear map and translation. */
  Affine
};

/** \brief Weighted least-squares fit of x_moving ~ Matrix * x_fixed + Offset to n paired points
 * (`dimension` 2 or 3 coordinates each; `weights` may be null for equal weights), in closed form:
 * Umeyama's SVD solution for rigid and similarity maps (a proper rotation), the normal equations
 * for affine ones. Throws std::invalid_argument for too few pairs for the transform's degrees of
 * freedom (2 in 2D and 3 in 3D for rigid and similarity, dimension + 1 for affine) and for
 * degenerate configurations (all fixed points on one line, or on one plane for a 3D affine map). */
UnionOfSpheres_EXPORT SphereAlignment
FitTransform(unsigned int dimension, UnionOfSpheresTransformKind kind, const double * fixed, const double * moving,
             const double * weights, SizeValueType n);

/** \brief Options of RegisterSpheres(). */
struct UnionOfSpheres_EXPORT RegistrationOptions
{
  /** The family of transforms fitted. */
  UnionOfSpheresTransformKind Kind{ UnionOfSpheresTransformKind::Rigid };
  /** Dimension of the transform: 0 means the models' own; 2 with 3D models of 2D grey images fits
   * in the image plane, the heights guiding only the matching. */
  unsigned int FitDimension{ 0 };
  /** Iteration limit per start, >= 1. */
  unsigned int MaximumNumberOfIterations{ 30 };
  /** Stop when no corner of the fixed model's bounding box moves by more than this fraction of the
   * box's diagonal between two iterations. > 0. */
  double Tolerance{ 1e-5 };
  /** Fraction of the pairs with the largest residuals left out of each fit, [0, 0.9]. */
  double TrimFraction{ 0.2 };
  /** Pairs whose residual is more than this many times the median residual are left out too, but
   * never more than half of the pairs: what one image shows and the other does not (content
   * leaving the frame) finds no true partner, and its share varies with the pose. 0: off, else >= 1. */
  double OutlierFactor{ 2.0 };
  /** Start also from the other orientations and keep the best: in 3D the principal axes' sign
   * flips, in 2D the lowest local minima of the mean cost over rotations every 10 degrees (each
   * with the translation that the spheres vote for); off, only the moments alignment with the axes
   * as found. */
  bool TryAxisAmbiguities{ true };
  /**@{*/
  /** Start only from this map (fixed to moving, of the fit dimension), when set: to refine the result
   * of a coarser registration. */
  bool            UseInitialTransform{ false };
  SphereAlignment InitialTransform{};
  /**@}*/
  /**@{*/
  /** Weights of the matching cost's position, radius and height terms (UnionOfSpheresMatcher), by
   * which each mapped fixed sphere finds its partner; >= 0, position > 0. */
  double PositionWeight{ 1.0 };
  double RadiusWeight{ 1.0 };
  double HeightWeight{ 1.0 };
  /**@}*/
  /** After the spheres' fit, refine the map by iterative closest points between samples of the two
   * unions' boundaries (SampleUnionBoundary(), RefineAlignmentByClosestPoints() with the transform's
   * kind and TrimFraction): the spheres' centres, medial and uneven, pin a solid's pose to a few
   * degrees, its surface to a fraction of a degree. Models of the fit dimension only (a height
   * field's surface is not its image's shape). */
  bool RefineBySurfaces{ true };
  /** Samples of each union's boundary for RefineBySurfaces, >= 1. */
  SizeValueType NumberOfSurfaceSamples{ 20000 };

  /** Every option, in order: what comparison and printing go through. */
  auto
  Tied() const
  {
    return std::tie(Kind,
                    FitDimension,
                    MaximumNumberOfIterations,
                    Tolerance,
                    TrimFraction,
                    OutlierFactor,
                    TryAxisAmbiguities,
                    UseInitialTransform,
                    InitialTransform,
                    PositionWeight,
                    RadiusWeight,
                    HeightWeight,
                    RefineBySurfaces,
                    NumberOfSurfaceSamples);
  }
  /**@{*/
  /** Equal when every option is. */
  bool
  operator==(const RegistrationOptions & other) const
  {
    return Tied() == other.Tied();
  }
  bool
  operator!=(const RegistrationOptions & other) const
  {
    return !(*this == other);
  }
  /**@}*/
};

/** Prints the options a caller sets (not Kind, FitDimension or the initial transform) as
 * `MaximumNumberOfIterations 30, Tolerance 1e-05, ...` (for PrintSelf). */
inline std::ostream &
operator<<(std::ostream & os, const RegistrationOptions & options)
{
  return os << "MaximumNumberOfIterations " << options.MaximumNumberOfIterations << ", Tolerance " << options.Tolerance
            << ", TrimFraction " << options.TrimFraction << ", OutlierFactor " << options.OutlierFactor
            << " (0 = off), TryAxisAmbiguities " << options.TryAxisAmbiguities << ", PositionWeight "
            << options.PositionWeight << ", RadiusWeight " << options.RadiusWeight << ", HeightWeight "
            << options.HeightWeight << ", RefineBySurfaces " << options.RefineBySurfaces << ", NumberOfSurfaceSamples "
            << options.NumberOfSurfaceSamples;
}

/** \brief The result of RegisterSpheres(). */
struct UnionOfSpheres_EXPORT RegistrationResult
{
  /** The map of fixed points to moving points, x_moving = Matrix * x_fixed + Offset. */
  SphereAlignment Transform{};
  /** Iterations of the winning start. */
  unsigned int Iterations{ 0 };
  /** Pairs used in the last fit (after trimming). */
  SizeValueType PairsKept{ 0 };
  /** Root mean square distance between the mapped fixed and the moving centres of those pairs,
   * under the final (refined) map. */
  double RMS{ 0.0 };
  /** Mean cost of the kept pairs (position, radius and height terms, physical units squared) at the
   * last matching, weighted as the fit weighs them: what the starts are ranked by. */
  double MeanCost{ 0.0 };
  /** Number of starts tried. */
  unsigned int Starts{ 0 };
};

/** \brief Registration by matched spheres: alignment by central moments, then
 * repeated matching (each fixed sphere, mapped, with the moving sphere nearest by the position,
 * radius and height terms of the matching cost), weighted least-squares fit to the matched centres
 * (weights r^D, for height fields times the relief, so the flat background counts for nothing) and
 * trimming of the worst matches, until the map settles; from the moments' alignment and the other
 * orientations (3D: the principal axes' sign flips; 2D: a sweep of the rotation, each angle with
 * the translation most pairs of like spheres vote for), keeping the start whose kept matches have
 * the lowest mean cost, so rotations of any size are found without a starting guess. (The optimal
 * one-to-one assignment is not used here: it must also transport the background and the parts
 * that have no counterpart, which biases the fit; nearest partners do not.) Deterministic. Throws std::invalid_argument
 * for empty or mismatched models, bad options, or matches too few or degenerate for the transform. */
UnionOfSpheres_EXPORT RegistrationResult
RegisterSpheres(const SphereArrays & fixed, const SphereArrays & moving, const RegistrationOptions & options);

/** \brief Refines a map A -> B by iterative closest points between labelled samples of two
 * shapes (their boundary pixels, say): each sample of A, mapped, is paired with the nearest sample
 * of B of the same label, the `trimFraction` farthest pairs are left out, and the map of `kind` is
 * fitted again (FitTransform(); for Rigid the scale stays that of `start`, which moments give
 * well), until no sample moves by more than 1e-6 of the samples' extent or `iterations` are done.
 * Labels let a nearly round shape with inner structure (a head's tissues) be turned exactly, where
 * its moments cannot tell the turn. `pointsA`/`pointsB` hold `start.Dimension` coordinates per
 * sample, `labelsA`/`labelsB` one label per sample. Deterministic. Throws std::invalid_argument
 * for mismatched arrays, no label in common, or a trim fraction outside [0, 0.9]. */
UnionOfSpheres_EXPORT SphereAlignment
RefineAlignmentByClosestPoints(const SphereAlignment & start, const std::vector<double> & pointsA,
                               const std::vector<SizeValueType> & labelsA, const std::vector<double> & pointsB,
                               const std::vector<SizeValueType> & labelsB, unsigned int iterations, double trimFraction,
                               UnionOfSpheresTransformKind kind);

/** \brief Evenly spread points on the boundary of a union of spheres (circles in 2D): samples of
 * each sphere's surface, about equally far apart over the whole union, that lie strictly inside no
 * other sphere; at most `maximumNumberOfSamples` (evenly thinned), `spheres.Dimension` coordinates
 * each. Deterministic. Throws std::invalid_argument for bad arrays, a radius that is not positive
 * and finite, or no samples wanted. */
UnionOfSpheres_EXPORT std::vector<double>
                      SampleUnionBoundary(const SphereArrays & spheres, SizeValueType maximumNumberOfSamples);

/** \brief A mirror symmetry: the plane (in 2D the line) through Point with the unit normal Normal
 * (their first Dimension entries). */
struct UnionOfSpheres_EXPORT SymmetryPlane
{
  /** Dimension of the space, 2 or 3. */
  unsigned int Dimension{ 3 };
  /** A point on the plane: the foot of the reflection's centre on it. */
  std::array<double, 3> Point{ { 0, 0, 0 } };
  /** The plane's unit normal. */
  std::array<double, 3> Normal{ { 1, 0, 0 } };
};

/** \brief The mirror symmetry of an image or shape from the rigid registration of it (fixed) to its
 * reflection (moving) about the plane through `center` with the unit normal `normal` (first
 * `registration.Dimension` entries each): if T maps the image onto the reflection F, the symmetry
 * is F o T, a reflection about the returned plane. (If the registration leaves a small turn about
 * the normal, F o T is a reflection composed with it: the plane is that of its reflection part,
 * the eigenvector of the smallest eigenvalue of its linear part's symmetric part.) Throws
 * std::invalid_argument for a dimension other than 2 or 3, or a zero normal. */
UnionOfSpheres_EXPORT SymmetryPlane
SymmetryFromMirrorRegistration(const SphereAlignment & registration, const std::array<double, 3> & center,
                               const std::array<double, 3> & normal);

} // end namespace itk

#endif
