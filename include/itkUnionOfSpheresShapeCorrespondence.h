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
#ifndef itkUnionOfSpheresShapeCorrespondence_h
#define itkUnionOfSpheresShapeCorrespondence_h

#include "UnionOfSpheresExport.h"
#include "itkUnionOfSpheresMatching.h"
#include <array>
#include <vector>

namespace itk
{

/** \brief Where each point of the shape at t comes from in shape A and goes to in shape B: the
 * alignment interpolated as a pose, the stretch between the shapes' moments and, optionally, the
 * residual moves of matched unions of circles (2D) or spheres (3D).
 *
 * The alignment M (a similarity: the moments alignment T_r of Ranjan & Fournier, a given map, or
 * the identity) is interpolated as a pose about a pivot cA of A (its centre of mass): centre
 * (1 - t) cA + t M(cA), scale s^t, rotation slerped from the identity. What is left, the intrinsic
 * change T_i, lives in the aligned frame: the stretch S(q) = mB + L (q - m) (m and mB the centres
 * of the aligned A and of B) that maps the aligned second moments of A onto those of B (L the
 * optimal-transport map between their Gaussians, symmetric positive definite), plus, after
 * AddSphereResidual(), a residual field r to which every matched pair adds the rest of its move,
 * spread by a Gaussian of width Sigma and weighted by the pair's volume. The residual is
 * precomputed on a grid of spacing Sigma / 2 and interpolated (multilinear), so queries cost the
 * same for any number of spheres.
 *
 * At t, the aligned frame moves by Phi_t(q) = m + t (mB - m) + L^t (q - m) + t r(q): the stretch
 * goes by powers of L, so the volume changes by det(L)^t. A point x at t is brought into the
 * aligned frame (y) and Phi_t(q) = y is solved for q (fixed-point iteration); q's origin in A is
 * M^-1(q) and its image in B is y + S(q) + r(q) - Phi_t(q). At t = 0 the origin is x itself and at
 * t = 1 the image is x itself, exactly, so a renderer that samples A and B there gives back both
 * inputs.
 *
 * Thread-safe after construction; deterministic.
 * \ingroup UnionOfSpheres
 */
class UnionOfSpheres_EXPORT ShapeCorrespondence
{
public:
  /** `alignment` maps A onto B and must be a similarity (orthogonal Matrix / Scale, positive
   * determinant); `samplesA` and `samplesB` are points that sample each shape evenly (its pixel
   * centres; radii unused), for the shapes' moments. Throws std::invalid_argument for dimensions
   * other than 2 and 3 or that differ, empty samples, or an alignment that is not a similarity. */
  ShapeCorrespondence(const SphereAlignment & alignment, const SphereArrays & samplesA, const SphereArrays & samplesB);

  /** Adds the residual field of two matched models (A in its own frame; `matching` from
   * MatchSpheres() with this alignment). `sigma` > 0 in physical units; 0 picks the sum of the
   * models' volume-weighted mean sphere radii (A's scaled by the alignment). Throws
   * std::invalid_argument for empty models or of another dimension, a matching without pairs or
   * not of these models, or a negative or non-finite sigma. */
  void
  AddSphereResidual(const SphereArrays & a, const SphereArrays & b, const SphereMatching & matching, double sigma);

  /** The point x of the shape at t (clamped to [0, 1]): its origin in A and its image in B, each
   * Dimension coordinates. */
  void
  Track(const double * x, double t, double * inA, double * inB) const;

  /** The intrinsic displacement field at a point q of the aligned frame (Dimension coordinates):
   * the stretch's move plus the residual field's. */
  void
  Displacement(const double * q, double * v) const;

  /** Dimension of the shapes, 2 or 3. */
  unsigned int
  GetDimension() const
  {
    return m_Dimension;
  }
  /** The residual field's sigma; 0 without a residual. */
  double
  GetSigma() const
  {
    return m_Sigma;
  }

private:
  void
  ToAlignedFrame(const double * x, double t, double * y) const;
  void
  StretchDisplacement(const double * q, double * v) const;
  void
  ResidualDisplacement(const double * q, double * v) const;

  unsigned int          m_Dimension{ 3 };
  double                m_Sigma{ 0.0 };
  bool                  m_HasResidual{ false };
  double                m_Scale{ 1.0 };
  std::array<double, 9> m_Rotation{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  std::array<double, 3> m_CenterA{ { 0, 0, 0 } };
  std::array<double, 3> m_CenterB{ { 0, 0, 0 } };
  /** The stretch S(q) = StretchTo + L (q - StretchFrom), L row-major. */
  std::array<double, 9> m_Stretch{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  std::array<double, 3> m_StretchFrom{ { 0, 0, 0 } };
  std::array<double, 3> m_StretchTo{ { 0, 0, 0 } };
  /** L's eigenvectors (columns, row-major) and eigenvalues, for its powers L^t. */
  std::array<double, 9> m_StretchAxes{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  std::array<double, 3> m_StretchValues{ { 1, 1, 1 } };
  /** The field grid: origin, spacing, node counts, and Dimension values per node, x fastest. */
  std::array<double, 3>        m_GridOrigin{ { 0, 0, 0 } };
  double                       m_GridSpacing{ 1.0 };
  std::array<SizeValueType, 3> m_GridSize{ { 1, 1, 1 } };
  std::vector<double>          m_Field{};
};

} // end namespace itk

#endif
