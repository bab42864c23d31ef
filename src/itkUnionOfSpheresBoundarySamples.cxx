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
// SampleUnionBoundary(): points on the exposed surface of a union of spheres.
#include "itkUnionOfSpheresRegistration.h"

#include "itkMath.h"

#include "itk_eigen.h"
#include ITK_EIGEN(Dense)

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace itk
{
namespace
{
using Vector = Eigen::VectorXd;

/** A grid of cells over a union of spheres, each listing the spheres whose boxes reach it: for the
 * test whether a point lies inside another sphere. At most 64 cells along the longest side. */
class SphereBoxGrid
{
public:
  SphereBoxGrid(const SphereArrays & spheres, const Vector & lower, const Vector & upper, double meanRadius)
    : m_Dimension(spheres.Dimension)
    , m_Lower(lower)
    , m_Cell(std::max(meanRadius, (upper - lower).maxCoeff() / 64.0))
  {
    const unsigned int D = m_Dimension;
    for (unsigned int d = 0; d < D; ++d)
    {
      m_Cells[d] = static_cast<SizeValueType>((upper[d] - lower[d]) / m_Cell) + 1;
    }
    m_Lists.resize(m_Cells[0] * m_Cells[1] * m_Cells[2]);
    for (SizeValueType i = 0; i < spheres.GetNumberOfSpheres(); ++i)
    {
      std::array<SizeValueType, 3> low{ { 0, 0, 0 } };
      std::array<SizeValueType, 3> high{ { 0, 0, 0 } };
      for (unsigned int d = 0; d < D; ++d)
      {
        low[d] = CellOf(spheres.Centers[i * D + d] - spheres.Radii[i], d);
        high[d] = CellOf(spheres.Centers[i * D + d] + spheres.Radii[i], d);
      }
      for (SizeValueType z = low[2]; z <= high[2]; ++z)
      {
        for (SizeValueType y = low[1]; y <= high[1]; ++y)
        {
          for (SizeValueType x = low[0]; x <= high[0]; ++x)
          {
            m_Lists[(z * m_Cells[1] + y) * m_Cells[0] + x].push_back(i);
          }
        }
      }
    }
  }

  /** The spheres whose boxes reach the cell of point p. */
  const std::vector<SizeValueType> &
  SpheresNear(const double * p) const
  {
    std::array<SizeValueType, 3> at{ { 0, 0, 0 } };
    for (unsigned int d = 0; d < m_Dimension; ++d)
    {
      at[d] = CellOf(p[d], d);
    }
    return m_Lists[(at[2] * m_Cells[1] + at[1]) * m_Cells[0] + at[0]];
  }

private:
  SizeValueType
  CellOf(double x, unsigned int d) const
  {
    return std::min<SizeValueType>(m_Cells[d] - 1,
                                   static_cast<SizeValueType>(std::max(0.0, (x - m_Lower[d]) / m_Cell)));
  }

  unsigned int                            m_Dimension;
  Vector                                  m_Lower;
  double                                  m_Cell;
  std::array<SizeValueType, 3>            m_Cells{ { 1, 1, 1 } };
  std::vector<std::vector<SizeValueType>> m_Lists{};
};

/** Direction k of `count` evenly spread ones, scaled by r about c: equal angles on a circle, a
 * Fibonacci lattice on a sphere. */
std::array<double, 3>
SurfacePoint(unsigned int D, const double * c, double r, SizeValueType k, SizeValueType count)
{
  std::array<double, 3> p{ { 0, 0, 0 } };
  if (D == 2)
  {
    const double angle = 2.0 * Math::pi * (static_cast<double>(k) + 0.5) / static_cast<double>(count);
    p[0] = c[0] + r * std::cos(angle);
    p[1] = c[1] + r * std::sin(angle);
    return p;
  }
  const double z = 1.0 - 2.0 * (static_cast<double>(k) + 0.5) / static_cast<double>(count);
  const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double angle = 2.39996322972865332 * static_cast<double>(k); // the golden angle
  p[0] = c[0] + r * ring * std::cos(angle);
  p[1] = c[1] + r * ring * std::sin(angle);
  p[2] = c[2] + r * z;
  return p;
}

/** The exposed samples of every sphere, about `spacing` apart on its surface: those strictly
 * inside no other sphere (a relative margin, so that spheres meeting at a sample both keep it). */
std::vector<double>
ExposedSamples(const SphereArrays & spheres, const SphereBoxGrid & grid, double spacing)
{
  const unsigned int  D = spheres.Dimension;
  const double        unitMeasure = D == 3 ? 4.0 * Math::pi : 2.0 * Math::pi;
  std::vector<double> samples;
  for (SizeValueType i = 0; i < spheres.GetNumberOfSpheres(); ++i)
  {
    const double   r = spheres.Radii[i];
    const double * c = &spheres.Centers[i * D];
    const auto     count = std::max<SizeValueType>(
      D == 3 ? 8 : 6, static_cast<SizeValueType>(std::round(unitMeasure * std::pow(r / spacing, D - 1))));
    for (SizeValueType k = 0; k < count; ++k)
    {
      const std::array<double, 3> p = SurfacePoint(D, c, r, k, count);
      bool                        covered = false;
      for (const SizeValueType j : grid.SpheresNear(p.data()))
      {
        double squared = 0.0;
        for (unsigned int d = 0; d < D; ++d)
        {
          squared += (p[d] - spheres.Centers[j * D + d]) * (p[d] - spheres.Centers[j * D + d]);
        }
        if (j != i && squared < spheres.Radii[j] * spheres.Radii[j] * (1.0 - 1e-9))
        {
          covered = true;
          break;
        }
      }
      if (!covered)
      {
        samples.insert(samples.end(), p.begin(), p.begin() + D);
      }
    }
  }
  return samples;
}
} // namespace

std::vector<double>
SampleUnionBoundary(const SphereArrays & spheres, SizeValueType maximumNumberOfSamples)
{
  const unsigned int  D = spheres.Dimension;
  const SizeValueType n = spheres.GetNumberOfSpheres();
  if ((D != 2 && D != 3) || spheres.Centers.size() != D * n || maximumNumberOfSamples == 0)
  {
    throw std::invalid_argument("SampleUnionBoundary: bad dimension, arrays or number of samples");
  }
  double totalMeasure = 0.0; // the spheres' surface areas (or circumferences), up to a constant
  double meanRadius = 0.0;
  Vector lower = Vector::Constant(D, std::numeric_limits<double>::infinity());
  Vector upper = -lower;
  for (SizeValueType i = 0; i < n; ++i)
  {
    const double r = spheres.Radii[i];
    if (!(r > 0.0) || !std::isfinite(r))
    {
      throw std::invalid_argument("SampleUnionBoundary: radii must be positive and finite");
    }
    totalMeasure += std::pow(r, D - 1);
    meanRadius += r / static_cast<double>(n);
    const Eigen::Map<const Vector> c(&spheres.Centers[i * D], D);
    lower = lower.cwiseMin(c - Vector::Constant(D, r));
    upper = upper.cwiseMax(c + Vector::Constant(D, r));
  }
  const double        unitMeasure = D == 3 ? 4.0 * Math::pi : 2.0 * Math::pi;
  const SphereBoxGrid grid(spheres, lower, upper, meanRadius);

  // First about four raw samples for every one wanted; where most of the spheres' surfaces lie
  // inside others (a dense union), once more, finer, so that about as many as wanted are exposed
  // (at most 64 raw samples for each).
  const double initialSpacing =
    std::pow(unitMeasure * totalMeasure / (4.0 * static_cast<double>(maximumNumberOfSamples)), 1.0 / (D - 1));
  std::vector<double> samples = ExposedSamples(spheres, grid, initialSpacing);
  const SizeValueType exposed = samples.size() / D;
  if (exposed < maximumNumberOfSamples)
  {
    const double shortfall =
      std::max(1.0 / 16.0, static_cast<double>(std::max<SizeValueType>(exposed, 1)) / maximumNumberOfSamples);
    samples = ExposedSamples(spheres, grid, initialSpacing * std::pow(shortfall, 1.0 / (D - 1)));
  }
  // Evenly thinned to the number wanted.
  const SizeValueType found = samples.size() / D;
  if (found > maximumNumberOfSamples)
  {
    std::vector<double> thinned;
    thinned.reserve(D * maximumNumberOfSamples);
    for (SizeValueType k = 0; k < maximumNumberOfSamples; ++k)
    {
      const SizeValueType pick = k * found / maximumNumberOfSamples;
      thinned.insert(thinned.end(), &samples[pick * D], &samples[pick * D] + D);
    }
    samples.swap(thinned);
  }
  return samples;
}

} // end namespace itk
