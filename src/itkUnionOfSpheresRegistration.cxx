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

namespace itk
{
namespace
{
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

/** A map x -> M x + o of the fit dimension. */
struct Affine
{
  Matrix M;
  Vector o;
};

SphereAlignment
ToAlignment(const Affine & map, UnionOfSpheresTransformKind kind, unsigned int modelDimension)
{
  const auto      fd = static_cast<unsigned int>(map.o.size());
  SphereAlignment alignment;
  alignment.Dimension = modelDimension;
  alignment.Matrix.fill(0.0);
  alignment.Offset.fill(0.0);
  for (unsigned int r = 0; r < modelDimension; ++r)
  {
    for (unsigned int c = 0; c < modelDimension; ++c)
    {
      // A planar map leaves the height (the last model coordinate) as it is.
      alignment.Matrix[r * modelDimension + c] = r < fd && c < fd ? map.M(r, c) : (r == c ? 1.0 : 0.0);
    }
    alignment.Offset[r] = r < fd ? map.o[r] : 0.0;
  }
  const double determinant = std::abs(map.M.determinant());
  alignment.Scale = kind == UnionOfSpheresTransformKind::Rigid ? 1.0 : std::pow(determinant, 1.0 / fd);
  return alignment;
}

Affine
FromAlignment(const SphereAlignment & alignment)
{
  const unsigned int D = alignment.Dimension;
  Affine             map{ Matrix(D, D), Vector(D) };
  for (unsigned int r = 0; r < D; ++r)
  {
    for (unsigned int c = 0; c < D; ++c)
    {
      map.M(r, c) = alignment.Matrix[r * D + c];
    }
    map.o[r] = alignment.Offset[r];
  }
  return map;
}

struct Moments
{
  Vector center;
  Matrix covariance;
  Matrix axes; // eigenvectors by decreasing eigenvalue, right-handed
};

/** The lower and upper corners of the box around the spheres' centres, in their first `fd`
 * coordinates. */
std::pair<Vector, Vector>
CenterBounds(const SphereArrays & s, unsigned int fd)
{
  Vector lower = Vector::Constant(fd, std::numeric_limits<double>::infinity());
  Vector upper = -lower;
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    lower = lower.cwiseMin(Eigen::Map<const Vector>(&s.Centers[i * s.Dimension], fd));
    upper = upper.cwiseMax(Eigen::Map<const Vector>(&s.Centers[i * s.Dimension], fd));
  }
  return { lower, upper };
}

/** Weight of each sphere in the moments: its volume; for height-field models (fit dimension below
 * the models') also its top's rise above the lowest top, so the flat background counts for nothing
 * and the moments are those of the image's intensity. */
std::vector<double>
MomentWeights(const SphereArrays & s, unsigned int fd)
{
  const unsigned int  D = s.Dimension;
  std::vector<double> weights(s.GetNumberOfSpheres());
  double              lowestTop = std::numeric_limits<double>::infinity();
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    lowestTop = std::min(lowestTop, s.Centers[i * D + D - 1] + s.Radii[i]);
  }
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    weights[i] = std::pow(s.Radii[i], D) * (fd < D ? s.Centers[i * D + D - 1] + s.Radii[i] - lowestTop : 1.0);
  }
  return weights;
}

Moments
ComputeMoments(const SphereArrays & s, unsigned int fd)
{
  const unsigned int        D = s.Dimension;
  const std::vector<double> weights = MomentWeights(s, fd);
  Moments                   m;
  m.center = Vector::Zero(fd);
  m.covariance = Matrix::Zero(fd, fd);
  const double mass = std::accumulate(weights.begin(), weights.end(), 0.0);
  if (!(mass > 0.0))
  {
    throw std::invalid_argument("RegisterSpheres: a model has no volume (or, as a height field, no relief)");
  }
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    m.center += weights[i] / mass * Eigen::Map<const Vector>(&s.Centers[i * D], fd);
  }
  for (SizeValueType i = 0; i < s.GetNumberOfSpheres(); ++i)
  {
    const Vector d = Eigen::Map<const Vector>(&s.Centers[i * D], fd) - m.center;
    m.covariance += weights[i] / mass * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(m.covariance);
  m.axes = eigen.eigenvectors().rowwise().reverse();
  if (m.axes.determinant() < 0.0)
  {
    m.axes.col(fd - 1) *= -1.0;
  }
  return m;
}

/** The proper rotations between the principal frames of 3D models that the axes' signs leave
 * open: the four sign flips that keep the frame right-handed, or with `all` off only the identity. */
std::vector<Matrix>
AxisAmbiguities3D(bool all)
{
  const double        signs[4][3] = { { 1, 1, 1 }, { 1, -1, -1 }, { -1, 1, -1 }, { -1, -1, 1 } };
  std::vector<Matrix> result;
  for (int k = 0; k < (all ? 4 : 1); ++k)
  {
    result.push_back(Eigen::Vector3d(signs[k][0], signs[k][1], signs[k][2]).asDiagonal());
  }
  return result;
}

/** The indices of the `count` lowest local minima of a cyclic sequence (a value no higher than the
 * one before it and lower than the one after it), lowest first, ties by index. */
std::vector<SizeValueType>
LowestCyclicMinima(const std::vector<double> & values, SizeValueType count)
{
  const SizeValueType                           n = values.size();
  std::vector<std::pair<double, SizeValueType>> minima;
  for (SizeValueType k = 0; k < n; ++k)
  {
    if (values[k] <= values[(k + n - 1) % n] && values[k] < values[(k + 1) % n])
    {
      minima.emplace_back(values[k], k);
    }
  }
  std::sort(minima.begin(), minima.end());
  std::vector<SizeValueType> result;
  for (SizeValueType i = 0; i < std::min(count, static_cast<SizeValueType>(minima.size())); ++i)
  {
    result.push_back(minima[i].second);
  }
  return result;
}

/** Largest displacement between two maps over the corners of a box, relative to its diagonal. */
double
Change(const Affine & a, const Affine & b, const Vector & lower, const Vector & upper)
{
  const auto fd = static_cast<unsigned int>(lower.size());
  double     largest = 0.0;
  for (unsigned int corner = 0; corner < (1u << fd); ++corner)
  {
    Vector x(fd);
    for (unsigned int d = 0; d < fd; ++d)
    {
      x[d] = (corner >> d) & 1u ? upper[d] : lower[d];
    }
    largest = std::max(largest, (a.M * x + a.o - b.M * x - b.o).norm());
  }
  return largest / std::max((upper - lower).norm(), std::numeric_limits<double>::min());
}

} // namespace

SphereAlignment
FitTransform(unsigned int dimension, UnionOfSpheresTransformKind kind, const double * fixed, const double * moving,
             const double * weights, SizeValueType n)
{
  const unsigned int D = dimension;
  if (D != 2 && D != 3)
  {
    throw std::invalid_argument("FitTransform: dimension must be 2 or 3");
  }
  const SizeValueType needed = kind == UnionOfSpheresTransformKind::Affine ? D + 1 : D;
  if (n < needed)
  {
    throw std::invalid_argument("FitTransform: " + std::to_string(n) + " pairs are too few for this transform (" +
                                std::to_string(needed) + " needed)");
  }
  double total = 0.0;
  Vector cf = Vector::Zero(D);
  Vector cm = Vector::Zero(D);
  for (SizeValueType i = 0; i < n; ++i)
  {
    const double w = weights ? weights[i] : 1.0;
    if (!(w >= 0.0) || !std::isfinite(w))
    {
      throw std::invalid_argument("FitTransform: weights must be finite and >= 0");
    }
    total += w;
    cf += w * Eigen::Map<const Vector>(fixed + i * D, D);
    cm += w * Eigen::Map<const Vector>(moving + i * D, D);
  }
  if (!(total > 0.0))
  {
    throw std::invalid_argument("FitTransform: all weights are 0");
  }
  cf /= total;
  cm /= total;
  Matrix covariance = Matrix::Zero(D, D); // of the fixed points
  Matrix cross = Matrix::Zero(D, D);      // moving x fixed
  for (SizeValueType i = 0; i < n; ++i)
  {
    const double w = (weights ? weights[i] : 1.0) / total;
    const Vector f = Eigen::Map<const Vector>(fixed + i * D, D) - cf;
    const Vector m = Eigen::Map<const Vector>(moving + i * D, D) - cm;
    covariance += w * f * f.transpose();
    cross += w * m * f.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> spread(covariance);
  const double                                largest = spread.eigenvalues().maxCoeff();
  const unsigned int                          neededRank = kind == UnionOfSpheresTransformKind::Affine ? D : D - 1;
  unsigned int                                rank = 0;
  for (unsigned int d = 0; d < D; ++d)
  {
    rank += spread.eigenvalues()[d] > 1e-10 * largest && largest > 0.0;
  }
  if (rank < neededRank)
  {
    throw std::invalid_argument(std::string("FitTransform: the fixed points are degenerate (all ") +
                                (rank == 0   ? "at one point"
                                 : rank == 1 ? "on one line"
                                             : "on one plane") +
                                "): the transform is not determined");
  }
  Matrix M;
  if (kind == UnionOfSpheresTransformKind::Affine)
  {
    M = cross * covariance.inverse();
  }
  else
  {
    const Eigen::JacobiSVD<Matrix> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Vector                         sign = Vector::Ones(D);
    sign[D - 1] = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    M = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
    if (kind == UnionOfSpheresTransformKind::Similarity)
    {
      M *= svd.singularValues().dot(sign) / covariance.trace();
    }
  }
  Affine map{ M, cm - M * cf };
  return ToAlignment(map, kind, D);
}

namespace
{
/** The translation that a planar linear map (a swept rotation) needs, by vote: each of the fixed
 * spheres with the most fit weight (relief, or volume), mapped, against each of the moving spheres
 * nearest to it by the height and radius terms of the matching cost (wherever they lie: the
 * coordinates of EmbedSpheres() after the planar ones), votes for
 * the translation that would put it there; the densest 3 x 3 bins of the votes give the
 * translation (the mean of their votes). A generalised Hough transform: unlike the centres of
 * mass, it does not move with content that only one image shows, and unlike nearest-partner
 * iterations, it finds a shift of any size. Deterministic (ties: the first vote). */
class TranslationVotes
{
public:
  TranslationVotes(const SphereArrays & fixed, const std::vector<double> & embeddedFixed,
                   const std::vector<double> & fixedWeights, const SphereArrays & moving,
                   const std::vector<double> & embeddedMoving, double scale)
    : m_Fixed(fixed)
    , m_Moving(moving)
  {
    constexpr unsigned int  fd = 2;
    constexpr SizeValueType voters = 400;
    constexpr SizeValueType candidatesPerVoter = 16;
    constexpr double        maximumBinsPerAxis = 512;
    const unsigned int      D = fixed.Dimension;
    const unsigned int      E = D + 1; // embedded coordinates per sphere
    m_Voters.resize(fixed.GetNumberOfSpheres());
    std::iota(m_Voters.begin(), m_Voters.end(), SizeValueType{ 0 });
    std::stable_sort(m_Voters.begin(), m_Voters.end(), [&fixedWeights](SizeValueType a, SizeValueType b) {
      return fixedWeights[a] > fixedWeights[b];
    });
    // Spheres of no weight (the flat background) vote for nothing in particular.
    const auto weighted = std::count_if(fixedWeights.begin(), fixedWeights.end(), [](double w) { return w > 0.0; });
    m_Voters.resize(std::min<SizeValueType>(voters, static_cast<SizeValueType>(weighted)));
    // The features: the embedded coordinates after the planar ones (height, for height fields, and
    // radius), scaled as the matching cost scales them.
    const auto features = [fd, E](const std::vector<double> & embedded, SizeValueType i, std::vector<double> & out) {
      out.insert(out.end(), &embedded[i * E + fd], &embedded[i * E + E]);
    };
    std::vector<double> voterFeatures;
    std::vector<double> movingFeatures;
    for (const SizeValueType i : m_Voters)
    {
      features(embeddedFixed, i, voterFeatures);
    }
    for (SizeValueType j = 0; j < moving.GetNumberOfSpheres(); ++j)
    {
      features(embeddedMoving, j, movingFeatures);
    }
    m_Candidates = NearestCandidates(
      E - fd, voterFeatures, movingFeatures, std::min(candidatesPerVoter, moving.GetNumberOfSpheres()), false);
    // Bins of the fixed spheres' mean radius, but no more than maximumBinsPerAxis across the
    // translations there can be (the moving extent plus the scaled fixed diagonal).
    const auto   fixedBounds = CenterBounds(fixed, fd);
    const auto   movingBounds = CenterBounds(moving, fd);
    const double span =
      (movingBounds.second - movingBounds.first).maxCoeff() + scale * (fixedBounds.second - fixedBounds.first).norm();
    const double meanRadius =
      std::accumulate(fixed.Radii.begin(), fixed.Radii.end(), 0.0) / static_cast<double>(fixed.GetNumberOfSpheres());
    m_Bin = std::max(meanRadius, span / maximumBinsPerAxis);
  }

  /** The voted translation for the linear part `linear` (2 x 2). */
  Vector
  Translation(const Matrix & linear) const
  {
    const unsigned int           D = m_Fixed.Dimension;
    const Eigen::Matrix2d        M = linear;
    std::vector<Eigen::Vector2d> votes;
    votes.reserve(m_Candidates.Columns.size());
    for (SizeValueType v = 0; v < m_Voters.size(); ++v)
    {
      const Eigen::Vector2d mapped = M * Eigen::Map<const Eigen::Vector2d>(&m_Fixed.Centers[m_Voters[v] * D]);
      for (SizeValueType e = m_Candidates.Offsets[v]; e < m_Candidates.Offsets[v + 1]; ++e)
      {
        votes.push_back(Eigen::Map<const Eigen::Vector2d>(&m_Moving.Centers[m_Candidates.Columns[e] * D]) - mapped);
      }
    }
    // A dense grid over the votes' bins, with a bin of margin around them.
    using Bin = std::array<long, 2>;
    Bin              first{ { std::numeric_limits<long>::max(), std::numeric_limits<long>::max() } };
    Bin              last{ { std::numeric_limits<long>::min(), std::numeric_limits<long>::min() } };
    std::vector<Bin> bins(votes.size());
    for (SizeValueType k = 0; k < votes.size(); ++k)
    {
      for (unsigned int d = 0; d < 2; ++d)
      {
        bins[k][d] = static_cast<long>(std::floor(votes[k][d] / m_Bin));
        first[d] = std::min(first[d], bins[k][d] - 1);
        last[d] = std::max(last[d], bins[k][d] + 1);
      }
    }
    const long width = last[0] - first[0] + 1;
    const auto cell = [&](long x, long y) { return static_cast<std::size_t>((y - first[1]) * width + (x - first[0])); };
    std::vector<unsigned> counts(static_cast<std::size_t>(width * (last[1] - first[1] + 1)), 0);
    for (const Bin & bin : bins)
    {
      ++counts[cell(bin[0], bin[1])];
    }
    SizeValueType peak = 0;
    unsigned      peakCount = 0;
    for (SizeValueType k = 0; k < bins.size(); ++k)
    {
      unsigned count = 0;
      for (long dy = -1; dy <= 1; ++dy)
      {
        for (long dx = -1; dx <= 1; ++dx)
        {
          count += counts[cell(bins[k][0] + dx, bins[k][1] + dy)];
        }
      }
      if (count > peakCount)
      {
        peakCount = count;
        peak = k;
      }
    }
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (SizeValueType k = 0; k < bins.size(); ++k)
    {
      if (std::abs(bins[k][0] - bins[peak][0]) <= 1 && std::abs(bins[k][1] - bins[peak][1]) <= 1)
      {
        sum += votes[k];
      }
    }
    return sum / static_cast<double>(peakCount);
  }

private:
  const SphereArrays &       m_Fixed;
  const SphereArrays &       m_Moving;
  std::vector<SizeValueType> m_Voters;
  SparseCosts                m_Candidates;
  double                     m_Bin{ 1.0 };
};

/** One matching of a registration: every fixed sphere's partner, the pairs kept for the fit, and
 * their mean cost. */
struct TrimmedMatches
{
  std::vector<SizeValueType> Partners;
  std::vector<SizeValueType> Kept;
  double                     MeanCost{ 0.0 };
};

/** Checks the inputs and options of RegisterSpheres(); returns the fit dimension. */
unsigned int
CheckRegistration(const SphereArrays & fixed, const SphereArrays & moving, const RegistrationOptions & options)
{
  const unsigned int dimension = fixed.Dimension;
  if (moving.Dimension != dimension || (dimension != 2 && dimension != 3))
  {
    throw std::invalid_argument("RegisterSpheres: the models must have the same dimension, 2 or 3");
  }
  if (fixed.GetNumberOfSpheres() == 0 || moving.GetNumberOfSpheres() == 0)
  {
    throw std::invalid_argument("RegisterSpheres: a model is empty");
  }
  const unsigned int fitDimension = options.FitDimension == 0 ? dimension : options.FitDimension;
  if (fitDimension != dimension && !(fitDimension == 2 && dimension == 3))
  {
    throw std::invalid_argument("RegisterSpheres: the fit dimension must be the models' (or 2 for 3D height-field "
                                "models)");
  }
  if (options.MaximumNumberOfIterations < 1 || !(options.Tolerance > 0.0) ||
      !(options.TrimFraction >= 0.0 && options.TrimFraction <= 0.9) ||
      !(options.OutlierFactor == 0.0 || (options.OutlierFactor >= 1.0 && std::isfinite(options.OutlierFactor))) ||
      (options.RefineBySurfaces && options.NumberOfSurfaceSamples == 0))
  {
    throw std::invalid_argument("RegisterSpheres: bad options (iterations >= 1, tolerance > 0, trim in [0, 0.9], "
                                "outlier factor 0 or >= 1, surface samples >= 1)");
  }
  const SizeValueType needed = options.Kind == UnionOfSpheresTransformKind::Affine ? fitDimension + 1 : fitDimension;
  if (std::min(fixed.GetNumberOfSpheres(), moving.GetNumberOfSpheres()) < needed)
  {
    throw std::invalid_argument("RegisterSpheres: too few spheres for the transform's degrees of freedom (fixed " +
                                std::to_string(fixed.GetNumberOfSpheres()) + ", moving " +
                                std::to_string(moving.GetNumberOfSpheres()) + "; " + std::to_string(needed) +
                                " each are needed: simplify less)");
  }
  return fitDimension;
}

/** Each fixed sphere, mapped, with its cheapest moving sphere by the matching cost's position,
 * height and radius terms; the pairs with the largest residuals under the map are trimmed, and the
 * kept ones' mean cost ranks maps (a trimmed mean, so that what one image shows and the other does
 * not, such as content cut off by the field of view, does not decide). */
class TrimmedMatcher
{
public:
  TrimmedMatcher(const SphereArrays & fixed, const SphereArrays & moving, const RegistrationOptions & options,
                 unsigned int fitDimension)
    : m_Fixed(fixed)
    , m_Moving(moving)
    , m_Options(options)
    , m_FitDimension(fitDimension)
    , m_Needed(options.Kind == UnionOfSpheresTransformKind::Affine ? fitDimension + 1 : fitDimension)
    // The fit weighs the matches as the moments weigh the spheres: by volume, and for height fields
    // by relief, so the flat background, which matches itself under any transform, does not hold the
    // transform where it is.
    , m_FitWeights(MomentWeights(fixed, fitDimension))
  {
    m_Weights.PositionWeight = options.PositionWeight;
    m_Weights.RadiusWeight = options.RadiusWeight;
    m_Weights.HeightWeight = options.HeightWeight;
    m_EmbeddedMoving = EmbedSpheres(moving, m_Weights);
  }

  TrimmedMatches
  Match(const Affine & map) const
  {
    const unsigned int dimension = m_Fixed.Dimension;
    const SparseCosts  nearest =
      NearestCandidates(dimension + 1,
                        EmbedSpheres(TransformSpheres(m_Fixed, ToAlignment(map, m_Options.Kind, dimension)), m_Weights),
                        m_EmbeddedMoving,
                        1,
                        false);
    std::vector<std::pair<double, SizeValueType>> residuals;
    for (SizeValueType i = 0; i < m_Fixed.GetNumberOfSpheres(); ++i)
    {
      const Vector fixedCenter = Eigen::Map<const Vector>(&m_Fixed.Centers[i * dimension], m_FitDimension);
      const Vector movingCenter =
        Eigen::Map<const Vector>(&m_Moving.Centers[nearest.Columns[i] * dimension], m_FitDimension);
      residuals.emplace_back((map.M * fixedCenter + map.o - movingCenter).squaredNorm(), i);
    }
    auto kept = std::max<SizeValueType>(
      m_Needed, static_cast<SizeValueType>(std::ceil((1.0 - m_Options.TrimFraction) * residuals.size())));
    if (kept > residuals.size())
    {
      throw std::invalid_argument("RegisterSpheres: too few matched spheres for the transform");
    }
    std::sort(residuals.begin(), residuals.end());
    if (m_Options.OutlierFactor > 0.0)
    {
      // Residuals are squared distances, so the limit is the factor squared times their median.
      const double limit = m_Options.OutlierFactor * m_Options.OutlierFactor * residuals[residuals.size() / 2].first;
      const SizeValueType fewest = std::max<SizeValueType>(m_Needed, (residuals.size() + 1) / 2);
      while (kept > fewest && residuals[kept - 1].first > limit)
      {
        --kept;
      }
    }
    TrimmedMatches matches;
    matches.Partners = nearest.Columns;
    double cost = 0.0;
    double weight = 0.0;
    for (SizeValueType r = 0; r < kept; ++r)
    {
      const SizeValueType i = residuals[r].second;
      matches.Kept.push_back(i);
      cost += m_FitWeights[i] * nearest.Costs[i];
      weight += m_FitWeights[i];
    }
    matches.MeanCost = weight > 0.0 ? cost / weight : 0.0;
    return matches;
  }

  const std::vector<double> &
  FitWeights() const
  {
    return m_FitWeights;
  }
  const MatchingOptions &
  Weights() const
  {
    return m_Weights;
  }
  const std::vector<double> &
  EmbeddedMoving() const
  {
    return m_EmbeddedMoving;
  }

private:
  const SphereArrays &        m_Fixed;
  const SphereArrays &        m_Moving;
  const RegistrationOptions & m_Options;
  unsigned int                m_FitDimension;
  SizeValueType               m_Needed;
  std::vector<double>         m_FitWeights;
  MatchingOptions             m_Weights;
  std::vector<double>         m_EmbeddedMoving;
};

/** Where the iterations start: the initial transform alone, or the moments' alignment (in 3D with
 * its other sign flips) and, in 2D, the lowest local minima of a sweep of rotations every 10
 * degrees, each with its voted translation. The principal axes' quarter turns would be four of
 * them, but near-isotropic models (a round organ) have ill-defined axes, and content that one image
 * shows and the other does not moves them and the centres of mass. */
std::vector<Affine>
RegistrationStarts(const SphereArrays & fixed, const SphereArrays & moving, const RegistrationOptions & options,
                   unsigned int fitDimension, const TrimmedMatcher & matcher)
{
  std::vector<Affine> starts;
  if (options.UseInitialTransform)
  {
    if (options.InitialTransform.Dimension != fitDimension)
    {
      throw std::invalid_argument("RegisterSpheres: the initial transform has the wrong dimension");
    }
    starts.push_back(FromAlignment(options.InitialTransform));
    return starts;
  }
  const Moments fixedMoments = ComputeMoments(fixed, fitDimension);
  const Moments movingMoments = ComputeMoments(moving, fitDimension);
  const double  startScale = options.Kind == UnionOfSpheresTransformKind::Rigid
                               ? 1.0
                               : std::sqrt(movingMoments.covariance.trace() / fixedMoments.covariance.trace());
  for (const Matrix & ambiguity : fitDimension == 3 ? AxisAmbiguities3D(options.TryAxisAmbiguities)
                                                    : std::vector<Matrix>{ Matrix::Identity(2, 2) })
  {
    Affine map;
    map.M = startScale * movingMoments.axes * ambiguity * fixedMoments.axes.transpose();
    map.o = movingMoments.center - map.M * fixedMoments.center;
    starts.push_back(map);
  }
  if (fitDimension == 2 && options.TryAxisAmbiguities)
  {
    constexpr SizeValueType steps = 36;
    constexpr SizeValueType sweptStarts = 4;
    const TranslationVotes  votes(fixed,
                                 EmbedSpheres(fixed, matcher.Weights()),
                                 matcher.FitWeights(),
                                 moving,
                                 matcher.EmbeddedMoving(),
                                 startScale);
    std::vector<Affine>     swept(steps);
    std::vector<double>     costs(steps);
    for (SizeValueType k = 0; k < steps; ++k)
    {
      const double angle = 2.0 * Math::pi * static_cast<double>(k) / static_cast<double>(steps);
      swept[k].M = Matrix(2, 2);
      swept[k].M << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
      swept[k].M *= startScale;
      swept[k].o = votes.Translation(swept[k].M);
      costs[k] = matcher.Match(swept[k]).MeanCost;
    }
    for (const SizeValueType k : LowestCyclicMinima(costs, sweptStarts))
    {
      starts.push_back(swept[k]);
    }
  }
  return starts;
}

/** One start's iterations (match, fit to the kept pairs, until the map moves less than Tolerance);
 * the kept pairs' centres of the last fit go to `keptFixed` and `keptMoving`. */
RegistrationResult
IterateFrom(Affine map, const SphereArrays & fixed, const SphereArrays & moving, const RegistrationOptions & options,
            unsigned int fitDimension, const TrimmedMatcher & matcher, std::vector<double> & keptFixed,
            std::vector<double> & keptMoving)
{
  const unsigned int dimension = fixed.Dimension;
  const auto [lower, upper] = CenterBounds(fixed, fitDimension);
  RegistrationResult  result;
  std::vector<double> keptWeights;
  for (result.Iterations = 1; result.Iterations <= options.MaximumNumberOfIterations; ++result.Iterations)
  {
    const TrimmedMatches matches = matcher.Match(map);
    keptFixed.clear();
    keptMoving.clear();
    keptWeights.clear();
    for (const SizeValueType i : matches.Kept)
    {
      const SizeValueType j = matches.Partners[i];
      keptFixed.insert(keptFixed.end(), &fixed.Centers[i * dimension], &fixed.Centers[i * dimension] + fitDimension);
      keptMoving.insert(
        keptMoving.end(), &moving.Centers[j * dimension], &moving.Centers[j * dimension] + fitDimension);
      keptWeights.push_back(matcher.FitWeights()[i]);
    }
    const SizeValueType   kept = matches.Kept.size();
    const SphereAlignment fitted =
      FitTransform(fitDimension, options.Kind, keptFixed.data(), keptMoving.data(), keptWeights.data(), kept);
    const Affine next = FromAlignment(fitted);
    const double change = Change(map, next, lower, upper);
    map = next;
    result.MeanCost = matches.MeanCost;
    result.PairsKept = kept;
    if (change < options.Tolerance)
    {
      break;
    }
  }
  result.Iterations = std::min(result.Iterations, options.MaximumNumberOfIterations);
  result.Transform = ToAlignment(map, options.Kind, fitDimension);
  return result;
}
} // namespace

RegistrationResult
RegisterSpheres(const SphereArrays & fixed, const SphereArrays & moving, const RegistrationOptions & options)
{
  const unsigned int        fitDimension = CheckRegistration(fixed, moving, options);
  const unsigned int        dimension = fixed.Dimension;
  const TrimmedMatcher      matcher(fixed, moving, options, fitDimension);
  const std::vector<Affine> starts = RegistrationStarts(fixed, moving, options, fitDimension, matcher);

  // Every start iterates; the lowest mean cost of the kept matches wins.
  RegistrationResult best;
  best.MeanCost = std::numeric_limits<double>::infinity();
  std::vector<double> bestFixed; // the kept pairs of the best start
  std::vector<double> bestMoving;
  for (const Affine & start : starts)
  {
    std::vector<double>      keptFixed;
    std::vector<double>      keptMoving;
    const RegistrationResult result =
      IterateFrom(start, fixed, moving, options, fitDimension, matcher, keptFixed, keptMoving);
    if (result.MeanCost < best.MeanCost)
    {
      best = result;
      bestFixed.swap(keptFixed);
      bestMoving.swap(keptMoving);
    }
  }
  best.Starts = static_cast<unsigned int>(starts.size());
  if (options.RefineBySurfaces && fitDimension == dimension)
  {
    const std::vector<double>        surfaceFixed = SampleUnionBoundary(fixed, options.NumberOfSurfaceSamples);
    const std::vector<double>        surfaceMoving = SampleUnionBoundary(moving, options.NumberOfSurfaceSamples);
    const std::vector<SizeValueType> oneLabelFixed(surfaceFixed.size() / dimension, 0);
    const std::vector<SizeValueType> oneLabelMoving(surfaceMoving.size() / dimension, 0);
    best.Transform = RefineAlignmentByClosestPoints(best.Transform,
                                                    surfaceFixed,
                                                    oneLabelFixed,
                                                    surfaceMoving,
                                                    oneLabelMoving,
                                                    50,
                                                    options.TrimFraction,
                                                    options.Kind);
  }
  const Affine map = FromAlignment(best.Transform);
  double       sum = 0.0;
  for (SizeValueType i = 0; i < best.PairsKept; ++i)
  {
    sum += (map.M * Eigen::Map<const Vector>(&bestFixed[i * fitDimension], fitDimension) + map.o -
            Eigen::Map<const Vector>(&bestMoving[i * fitDimension], fitDimension))
             .squaredNorm();
  }
  best.RMS = std::sqrt(sum / static_cast<double>(best.PairsKept));
  return best;
}

} // end namespace itk
