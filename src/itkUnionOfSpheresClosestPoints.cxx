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
// RefineAlignmentByClosestPoints() and SymmetryFromMirrorRegistration(): the closest-point fit of
// two sets of boundary samples, and the mirror plane of a registration to a reflection.
#include "itkUnionOfSpheresRegistration.h"

#include "itkMath.h"

#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace itk
{
namespace
{
/** Sample points, and their indices among all, for each label. */
struct SamplesByLabel
{
  SamplesByLabel(unsigned int D, const std::vector<double> & points, const std::vector<SizeValueType> & labels)
  {
    for (SizeValueType j = 0; j < labels.size(); ++j)
    {
      Points[labels[j]].insert(Points[labels[j]].end(), &points[D * j], &points[D * j] + D);
      Indices[labels[j]].push_back(j);
    }
  }

  std::map<SizeValueType, std::vector<double>>        Points{};
  std::map<SizeValueType, std::vector<SizeValueType>> Indices{};
};

/** A pair of samples (of A, of B) and its squared distance. */
using ClosestPair = std::pair<double, std::pair<SizeValueType, SizeValueType>>;

/** Each sample of A that has a label of B, mapped (`mapped`), with the nearest sample of B of its
 * label. */
std::vector<ClosestPair>
ClosestPairs(unsigned int D, const std::vector<double> & mapped,
             const std::map<SizeValueType, std::vector<SizeValueType>> & labelIndicesA, const SamplesByLabel & b)
{
  std::vector<ClosestPair> pairs;
  for (const auto & [label, indices] : labelIndicesA)
  {
    std::vector<double> queries;
    queries.reserve(D * indices.size());
    for (const SizeValueType i : indices)
    {
      queries.insert(queries.end(), &mapped[D * i], &mapped[D * i] + D);
    }
    const SparseCosts nearest = NearestCandidates(D, queries, b.Points.at(label), 1, false);
    for (SizeValueType q = 0; q < indices.size(); ++q)
    {
      const SizeValueType edge = nearest.Offsets[q];
      pairs.push_back({ nearest.Costs[edge], { indices[q], b.Indices.at(label)[nearest.Columns[edge]] } });
    }
  }
  return pairs;
}

/** The transform of `kind` that fits the kept pairs best, A's samples scaled by `keptScale` before
 * the fit and the transform after. */
SphereAlignment
FitToPairs(unsigned int D, UnionOfSpheresTransformKind kind, double keptScale, const std::vector<ClosestPair> & pairs,
           const std::vector<double> & pointsA, const std::vector<double> & pointsB)
{
  std::vector<double> scaledA;
  std::vector<double> matchedB;
  for (const auto & pair : pairs)
  {
    for (unsigned int d = 0; d < D; ++d)
    {
      scaledA.push_back(keptScale * pointsA[D * pair.second.first + d]);
      matchedB.push_back(pointsB[D * pair.second.second + d]);
    }
  }
  const SphereAlignment fitted = FitTransform(D, kind, scaledA.data(), matchedB.data(), nullptr, pairs.size());
  SphereAlignment       alignment = fitted;
  for (unsigned int k = 0; k < D * D; ++k)
  {
    alignment.Matrix[k] = keptScale * fitted.Matrix[k];
  }
  alignment.Scale = keptScale * fitted.Scale;
  return alignment;
}

/** The largest extent of the points along an axis, times `scale`. */
double
ScaledExtent(unsigned int D, const std::vector<double> & points, double scale)
{
  double extent = 0.0;
  for (unsigned int d = 0; d < D; ++d)
  {
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (SizeValueType i = 0; i < points.size() / D; ++i)
    {
      low = std::min(low, points[D * i + d]);
      high = std::max(high, points[D * i + d]);
    }
    extent = std::max(extent, scale * (high - low));
  }
  return extent;
}

/** Maps the points by the alignment into `mapped`; returns the largest coordinate change. */
double
MapPoints(const SphereAlignment & alignment, const std::vector<double> & points, std::vector<double> & mapped)
{
  const unsigned int D = alignment.Dimension;
  double             moved = 0.0;
  for (SizeValueType i = 0; i < points.size() / D; ++i)
  {
    for (unsigned int r = 0; r < D; ++r)
    {
      double next = alignment.Offset[r];
      for (unsigned int c = 0; c < D; ++c)
      {
        next += alignment.Matrix[r * D + c] * points[D * i + c];
      }
      moved = std::max(moved, std::abs(next - mapped[D * i + r]));
      mapped[D * i + r] = next;
    }
  }
  return moved;
}
} // namespace

SphereAlignment
RefineAlignmentByClosestPoints(const SphereAlignment & start, const std::vector<double> & pointsA,
                               const std::vector<SizeValueType> & labelsA, const std::vector<double> & pointsB,
                               const std::vector<SizeValueType> & labelsB, unsigned int iterations, double trimFraction,
                               UnionOfSpheresTransformKind kind)
{
  const unsigned int D = start.Dimension;
  if ((D != 2 && D != 3) || pointsA.size() != D * labelsA.size() || pointsB.size() != D * labelsB.size() ||
      !(trimFraction >= 0.0 && trimFraction <= 0.9))
  {
    throw std::invalid_argument("RefineAlignmentByClosestPoints: bad dimension, arrays or trim fraction");
  }
  // The samples of B by label, for nearest-sample searches within a label.
  const SamplesByLabel                                b(D, pointsB, labelsB);
  std::map<SizeValueType, std::vector<SizeValueType>> labelIndicesA;
  for (SizeValueType i = 0; i < labelsA.size(); ++i)
  {
    if (b.Points.count(labelsA[i]))
    {
      labelIndicesA[labelsA[i]].push_back(i);
    }
  }
  if (labelIndicesA.empty())
  {
    throw std::invalid_argument("RefineAlignmentByClosestPoints: the shapes have no label in common");
  }
  const double extent = ScaledExtent(D, pointsA, start.Scale);
  // A rigid refinement keeps the start's scale: A is scaled by it before the fit.
  const double        keptScale = kind == UnionOfSpheresTransformKind::Rigid ? start.Scale : 1.0;
  SphereAlignment     alignment = start;
  std::vector<double> mapped(D * labelsA.size(), 0.0);
  MapPoints(alignment, pointsA, mapped);
  for (unsigned int iteration = 0; iteration < iterations; ++iteration)
  {
    std::vector<ClosestPair> pairs = ClosestPairs(D, mapped, labelIndicesA, b);
    // Leave out the farthest pairs (parts that have no counterpart); ties go by index.
    const auto kept = static_cast<SizeValueType>(std::ceil((1.0 - trimFraction) * static_cast<double>(pairs.size())));
    std::nth_element(pairs.begin(), pairs.begin() + (kept - 1), pairs.end());
    pairs.resize(kept);
    const SphereAlignment fitted = FitToPairs(D, kind, keptScale, pairs, pointsA, pointsB);
    std::copy_n(fitted.Matrix.begin(), D * D, alignment.Matrix.begin());
    alignment.Offset = fitted.Offset;
    alignment.Scale = fitted.Scale;
    if (MapPoints(alignment, pointsA, mapped) <= 1e-6 * extent)
    {
      break;
    }
  }
  return alignment;
}

SymmetryPlane
SymmetryFromMirrorRegistration(const SphereAlignment & registration, const std::array<double, 3> & center,
                               const std::array<double, 3> & normal)
{
  const unsigned int dimension = registration.Dimension;
  if (dimension != 2 && dimension != 3)
  {
    throw std::invalid_argument("SymmetryFromMirrorRegistration: the registration must be 2D or 3D");
  }
  const Eigen::Index D = dimension;
  Eigen::VectorXd    n = Eigen::Map<const Eigen::VectorXd>(normal.data(), D);
  if (!(n.norm() > 0.0))
  {
    throw std::invalid_argument("SymmetryFromMirrorRegistration: the normal must not be zero");
  }
  n.normalize();
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(D, D) - 2.0 * n * n.transpose();
  const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(center.data(), D);
  const Eigen::MatrixXd M = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
    registration.Matrix.data(), D, D);
  const Eigen::VectorXd o = Eigen::Map<const Eigen::VectorXd>(registration.Offset.data(), D);
  // S(p) = F(T(p)) = H (M p + o - c) + c. A reflection's linear part has the eigenvalue -1 along its
  // normal and +1 across it; the symmetric part keeps the -1 when a small turn is left over.
  const Eigen::MatrixXd                          A = H * M;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (A + A.transpose()));
  Eigen::VectorXd                                m = solver.eigenvectors().col(0);
  // The sign of the normal the reflection was made about.
  if (m.dot(n) < 0.0)
  {
    m = -m;
  }
  // The plane n'.p = d halves the way from c to S(c); its point is c's foot on it.
  const Eigen::VectorXd image = A * c + H * (o - c) + c;
  const double          d = 0.5 * m.dot(c + image);
  const Eigen::VectorXd point = c - (m.dot(c) - d) * m;
  SymmetryPlane         plane;
  plane.Dimension = dimension;
  for (Eigen::Index k = 0; k < D; ++k)
  {
    plane.Point[k] = point[k];
    plane.Normal[k] = m[k];
  }
  if (dimension == 2)
  {
    plane.Point[2] = 0.0;
    plane.Normal[2] = 0.0;
  }
  return plane;
}

} // end namespace itk
