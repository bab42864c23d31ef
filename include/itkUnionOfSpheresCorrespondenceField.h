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
#ifndef itkUnionOfSpheresCorrespondenceField_h
#define itkUnionOfSpheresCorrespondenceField_h

#include "UnionOfSpheresExport.h"
#include "itkIntTypes.h"
#include <ostream>
#include <tuple>
#include <vector>

namespace itk
{

/** \brief A 2D grey image as plain floats in buffer coordinates: pixel (x, y) is
 * Pixels[x + Width * y], and positions are in pixels from pixel (0, 0).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT PlaneImage
{
  /** Pixels along x. */
  SizeValueType Width{ 0 };
  /** Pixels along y. */
  SizeValueType Height{ 0 };
  /** Width * Height values, row by row. */
  std::vector<float> Pixels{};
};

/** \brief A displacement field over a plane grid, in pixels: (X[p], Y[p]) at pixel p (buffer order
 * as PlaneImage).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT PlaneField
{
  /** Pixels along x. */
  SizeValueType Width{ 0 };
  /** Pixels along y. */
  SizeValueType Height{ 0 };
  /** The x component of every pixel's displacement. */
  std::vector<float> X{};
  /** The y component of every pixel's displacement. */
  std::vector<float> Y{};
};

/** \brief One sparse sample of a correspondence: at Position (pixels, the midpoint of a matched pair)
 * the move Displacement from image A to image B, with a confidence Weight (> 0).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT FieldSample
{
  /** Where the sample lies, pixels. */
  double Position[2]{ 0.0, 0.0 };
  /** The move from A to B, pixels. */
  double Displacement[2]{ 0.0, 0.0 };
  /** Confidence, > 0. */
  double Weight{ 1.0 };
};

/** \brief Parameters of the correspondence field: its fit to sparse samples and its refinement by the
 * images (see FitCorrespondenceField() and RefineCorrespondenceField()).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT CorrespondenceFieldOptions
{
  /** Fit: the finest Gaussian scale of the multi-level fit, pixels (> 0; default 4). The coarsest is a
   * quarter of the larger image side; each level halves it. */
  double FitSigma{ 4.0 };
  /** Fit: rounds of robust reweighting (default 3, >= 0): samples far off the fitted field lose their
   * pull (Tukey's biweight, zero beyond 2.5 times the weighted median residual, at least a pixel). */
  unsigned int RobustIterations{ 3 };
  /** Refinement: pyramid levels (default 3, >= 1; fewer where the image is small), coarse to fine. */
  unsigned int Levels{ 3 };
  /** Refinement: symmetric demons iterations per level (default 20, >= 0; 0: the fit alone). */
  unsigned int Iterations{ 20 };
  /** Refinement: Gaussian smoothing of the field after each iteration, pixels of the level (default
   * 1.5, >= 0): the regularisation (diffusion-like). */
  double FieldSigma{ 1.5 };
  /** Refinement: the most Gaussian smoothing at the finest level, pixels (default 0: FieldSigma there
   * as on the coarser levels; > 0: at most this). The coarse levels carry the large smooth motion;
   * the finest only the last pixel, which a wide kernel would wash out of small structures. */
  double FinestFieldSigma{ 0.0 };
  /** Refinement: also refine the coarsest level from no motion, and go on from the given field only
   * if it leaves at least a fifth less mean squared difference between the images there than no
   * motion does (default off). A given field that explains the images no better than no motion
   * before refinement is dropped unrefined. Where the images differ by a small motion, a start
   * fitted to sparse matches can be further off than no motion at all; where they differ by more
   * than the pyramid captures (a thin structure moving farther than its width), it explains them
   * far better. */
  bool TryStillStart{ false };
  /** Rendering: sample the images by Keys' cubic convolution (sharper between pixels) instead of
   * bilinearly (default off). */
  bool CubicSampling{ false };

  /** Every option, in order: what comparison goes through. */
  auto
  Tied() const
  {
    return std::tie(
      FitSigma, RobustIterations, Levels, Iterations, FieldSigma, FinestFieldSigma, TryStillStart, CubicSampling);
  }
  /**@{*/
  /** Equal when every option is. */
  bool
  operator==(const CorrespondenceFieldOptions & other) const
  {
    return Tied() == other.Tied();
  }
  bool
  operator!=(const CorrespondenceFieldOptions & other) const
  {
    return !(*this == other);
  }
  /**@}*/
};

/** \brief How a grey in-between image is rendered from two matched unions of spheres.
 * \ingroup UnionOfSpheres
 */
enum class UnionOfSpheresRenderMode
{
  /** The matched spheres' moves fitted by a smooth field, refined by the images, and both images
   * warped along it (FitCorrespondenceField(), RefineCorrespondenceField(), RenderAlongField()). */
  CorrespondenceField,
  /** Tam & Fournier's pixel tracking: every pixel moves with the sphere on top of it. */
  PixelTracking
};

/** Prints the options as `FitSigma 4, RobustIterations 3, ...` (for PrintSelf). */
inline std::ostream &
operator<<(std::ostream & os, const CorrespondenceFieldOptions & options)
{
  return os << "FitSigma " << options.FitSigma << ", RobustIterations " << options.RobustIterations << ", Levels "
            << options.Levels << ", Iterations " << options.Iterations << ", FieldSigma " << options.FieldSigma
            << ", FinestFieldSigma " << options.FinestFieldSigma << ", TryStillStart " << options.TryStillStart
            << ", CubicSampling " << options.CubicSampling;
}

/** Prints the mode's name. */
inline std::ostream &
operator<<(std::ostream & os, UnionOfSpheresRenderMode mode)
{
  return os << (mode == UnionOfSpheresRenderMode::CorrespondenceField ? "CorrespondenceField" : "PixelTracking");
}

/** \brief The smooth displacement field over a Width x Height grid that best fits weighted sparse
 * samples: a multi-level normalised Gaussian convolution (each level fits what the coarser ones left,
 * at half their scale), with robust reweighting of the samples by their residuals. No samples give a
 * zero field. Deterministic. Throws std::invalid_argument for an empty grid, a non-positive
 * FitSigma, or a non-finite or non-positive sample weight. */
UnionOfSpheres_EXPORT PlaneField
FitCorrespondenceField(const std::vector<FieldSample> & samples, SizeValueType width, SizeValueType height,
                       const CorrespondenceFieldOptions & options);

/** \brief Refines a midpoint field u between A and B by their intensities: symmetric demons
 * iterations, coarse to fine, that move A(p - u/2) and B(p + u/2) towards each other, with Gaussian
 * regularisation of u. The field's start (for example the fit of matched spheres) gives the large
 * motion; the iterations give the last pixel. A, B and the field share one grid. Deterministic.
 * Throws std::invalid_argument for mismatched grids. */
UnionOfSpheres_EXPORT void
RefineCorrespondenceField(const PlaneImage & a, const PlaneImage & b, const CorrespondenceFieldOptions & options,
                          PlaneField & field);

/** \brief Weighs samples by the structure both images show at their ends: each weight is multiplied
 * by 0.01 + min(S_A(p - d/2), S_B(p + d/2)) / (the largest such value), S the gradient magnitude
 * smoothed at `sigma` pixels. A pair in a flat region says nothing of the motion (any move fits
 * it); a pair on an edge in both images does. */
UnionOfSpheres_EXPORT void
WeighSamplesByStructure(const PlaneImage & a, const PlaneImage & b, double sigma, std::vector<FieldSample> & samples);

/** \brief An affine map of buffer positions, x -> Matrix x + Offset (Matrix row-major, 2 x 2).
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT PlaneAffine
{
  /** The linear part, row-major. */
  double Matrix[4]{ 1.0, 0.0, 0.0, 1.0 };
  /** The translation, pixels. */
  double Offset[2]{ 0.0, 0.0 };

  /** Whether the map is the identity. */
  bool
  IsIdentity() const
  {
    return Matrix[0] == 1.0 && Matrix[1] == 0.0 && Matrix[2] == 0.0 && Matrix[3] == 1.0 && Offset[0] == 0.0 &&
           Offset[1] == 0.0;
  }
};

/** \brief The motion from image A to image B: a global affine part (A's positions to B's), the point
 * of A whose path is straight, and a residual midpoint field in B's frame between A mapped by the
 * affine part and B.
 *
 * Along the path a point x of A is at G_t(x) = M_t (x - c) + c + t (G(c) - c), where M_t turns by t
 * times the angle of M's rotation and blends its stretch linearly (the polar decomposition; a linear
 * blend of the matrices where M reflects), so a turn of tens of degrees goes round an arc instead
 * of shrinking along the chords.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT PlaneMotion
{
  /** G: A's buffer positions to B's. */
  PlaneAffine Global{};
  /** c: the point of A that moves straight: G's fixed point where it has one within four image
   * diagonals, else the weighted centre of the samples' ends in A. */
  double Centre[2]{ 0.0, 0.0 };
  /** The midpoint field between A mapped by G and B, on B's grid. */
  PlaneField Residual{};
};

/** \brief The mean squared difference between B and A mapped by `global` onto B's frame
 * (A(G^-1(y)) against B(y), bilinear, clamped at the border): how well a global motion explains B. */
UnionOfSpheres_EXPORT double
MeanSquaredDifferenceAligned(const PlaneImage & a, const PlaneImage & b, const PlaneAffine & global);

/** \brief The shift that carries the centroid of A's intensities above its minimum onto B's. */
UnionOfSpheres_EXPORT PlaneAffine
CentroidShift(const PlaneImage & a, const PlaneImage & b);

/** \brief The motion from `a` to `b` from sparse samples (moves in buffer pixels, unaligned) and a
 * global affine part `global` (for example a registration's): A is resampled by the affine part onto
 * the grid, the samples are expressed in that frame, WeighSamplesByStructure() (at half the
 * FitSigma), FitCorrespondenceField() and RefineCorrespondenceField() give the residual. With the
 * identity the residual is the whole midpoint field. Throws std::invalid_argument for mismatched
 * grids or a singular affine part. */
UnionOfSpheres_EXPORT PlaneMotion
ComputeCorrespondenceMotion(const PlaneImage & a, const PlaneImage & b, std::vector<FieldSample> samples,
                            const PlaneAffine & global, const CorrespondenceFieldOptions & options);

/** \brief The midpoint field between `a` and `b` from sparse samples:
 * ComputeCorrespondenceMotion() with no global part. */
UnionOfSpheres_EXPORT PlaneField
ComputeCorrespondenceField(const PlaneImage & a, const PlaneImage & b, std::vector<FieldSample> samples,
                           const CorrespondenceFieldOptions & options);

/** \brief The frame at t in [0, 1] along a motion: a point p at t comes from q = G(G_t^-1(p)) in B's
 * frame, and the frame is (1 - t) A(G^-1(q - t r(q))) + t B(q + (1 - t) r(q)), r the residual (the
 * images sampled as RenderAlongField() does).
 * t = 0 gives A and t = 1 gives B exactly. With the identity as global part it is RenderAlongField()
 * of the residual. Throws std::invalid_argument for mismatched grids. */
UnionOfSpheres_EXPORT PlaneImage
RenderAlongMotion(const PlaneImage & a, const PlaneImage & b, const PlaneMotion & motion, double t,
                  bool cubicSampling = false);

/** \brief The frame at t in [0, 1] of the midpoint field u between `a` and `b`:
 * (1 - t) A(p - t u(p)) + t B(p + (1 - t) u(p)), the images sampled bilinearly or, with
 * `cubicSampling`, by Keys' cubic convolution (the fields bilinearly; clamped at the border). t = 0
 * gives A and t = 1 gives B exactly.
 *
 * With `before` (the image before A) and `fieldBefore` (its midpoint field to A) and `after` and
 * `fieldAfter` (B to the image after B) given, the four samples along the trajectory through the four
 * images are blended by a Catmull-Rom cubic instead (clamped to the range of the four samples), so a
 * change that accelerates across slices is followed; either may be null, then the blend is linear.
 * Throws std::invalid_argument for mismatched grids. */
UnionOfSpheres_EXPORT PlaneImage
RenderAlongField(const PlaneImage & a, const PlaneImage & b, const PlaneField & field, double t,
                 bool cubicSampling = false, const PlaneImage * before = nullptr,
                 const PlaneField * fieldBefore = nullptr, const PlaneImage * after = nullptr,
                 const PlaneField * fieldAfter = nullptr);

} // end namespace itk

#endif
