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
#include "itkUnionOfSpheresCorrespondenceField.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace itk
{
namespace
{

/** A scalar grid, row by row. */
struct Grid
{
  long               Width{ 0 };
  long               Height{ 0 };
  std::vector<float> Values{};

  Grid() = default;
  Grid(long width, long height, float value = 0.0f)
    : Width(width)
    , Height(height)
    , Values(static_cast<std::size_t>(width * height), value)
  {}

  float &
  At(long x, long y)
  {
    return Values[static_cast<std::size_t>(x + Width * y)];
  }
  float
  At(long x, long y) const
  {
    return Values[static_cast<std::size_t>(x + Width * y)];
  }

  /** Bilinear value at (x, y) in grid cells, clamped at the border. */
  double
  Sample(double x, double y) const;
};

/** Where a bilinear sample at (x, y) of a width x height array (row by row, clamped at the border)
 * reads, and with what weights: computed once for arrays that share the grid. */
struct BilinearSite
{
  std::size_t Corner00{ 0 };
  std::size_t Corner10{ 0 };
  std::size_t Corner01{ 0 };
  std::size_t Corner11{ 0 };
  double      FractionX{ 0.0 };
  double      FractionY{ 0.0 };

  BilinearSite(long width, long height, double x, double y)
  {
    x = std::min(std::max(x, 0.0), static_cast<double>(width - 1));
    y = std::min(std::max(y, 0.0), static_cast<double>(height - 1));
    const long x0 = std::min(static_cast<long>(x), std::max(0L, width - 2));
    const long y0 = std::min(static_cast<long>(y), std::max(0L, height - 2));
    const long x1 = std::min(x0 + 1, width - 1);
    const long y1 = std::min(y0 + 1, height - 1);
    FractionX = x - static_cast<double>(x0);
    FractionY = y - static_cast<double>(y0);
    Corner00 = static_cast<std::size_t>(x0 + width * y0);
    Corner10 = static_cast<std::size_t>(x1 + width * y0);
    Corner01 = static_cast<std::size_t>(x0 + width * y1);
    Corner11 = static_cast<std::size_t>(x1 + width * y1);
  }

  double
  Of(const float * values) const
  {
    const double top = (1.0 - FractionX) * values[Corner00] + FractionX * values[Corner10];
    const double bottom = (1.0 - FractionX) * values[Corner01] + FractionX * values[Corner11];
    return (1.0 - FractionY) * top + FractionY * bottom;
  }
};

/** Bilinear value at (x, y) of a width x height array (row by row), clamped at the border. */
double
BilinearAt(const float * values, long width, long height, double x, double y)
{
  return BilinearSite(width, height, x, y).Of(values);
}

/** Keys' cubic convolution (a = -1/2) at (x, y) of a width x height array, clamped at the border:
 * sharper than bilinear between pixels, exact at them. */
double
CubicConvolutionAt(const float * values, long width, long height, double x, double y)
{
  x = std::min(std::max(x, 0.0), static_cast<double>(width - 1));
  y = std::min(std::max(y, 0.0), static_cast<double>(height - 1));
  const long   x0 = static_cast<long>(x);
  const long   y0 = static_cast<long>(y);
  const double fx = x - static_cast<double>(x0);
  const double fy = y - static_cast<double>(y0);
  const auto   kernel = [](double d) {
    d = std::abs(d);
    return d <= 1.0 ? (1.5 * d - 2.5) * d * d + 1.0 : (d < 2.0 ? ((-0.5 * d + 2.5) * d - 4.0) * d + 2.0 : 0.0);
  };
  // The four column weights and columns serve all four rows.
  double weightsX[4];
  long   columns[4];
  for (long i = -1; i <= 2; ++i)
  {
    weightsX[i + 1] = kernel(static_cast<double>(i) - fx);
    columns[i + 1] = std::min(std::max(x0 + i, 0L), width - 1);
  }
  double sum = 0.0;
  for (long j = -1; j <= 2; ++j)
  {
    const float * row = values + width * std::min(std::max(y0 + j, 0L), height - 1);
    const double  weightY = kernel(static_cast<double>(j) - fy);
    for (long i = 0; i < 4; ++i)
    {
      sum += weightY * weightsX[i] * row[columns[i]];
    }
  }
  return sum;
}

/** How a render samples its images: bilinearly, or by cubic convolution. A plain object, not a
 * std::function, so that the render's inner loop calls it inline. */
struct ImageSampler
{
  long Width{ 0 };
  long Height{ 0 };
  bool Cubic{ false };

  double
  operator()(const std::vector<float> & values, double x, double y) const
  {
    return Cubic ? CubicConvolutionAt(values.data(), Width, Height, x, y)
                 : BilinearAt(values.data(), Width, Height, x, y);
  }
};

double
Grid::Sample(double x, double y) const
{
  return BilinearAt(Values.data(), Width, Height, x, y);
}

std::vector<float>
GaussianKernel(double sigma)
{
  const long         radius = std::max(1L, static_cast<long>(std::ceil(3.0 * sigma)));
  std::vector<float> kernel(static_cast<std::size_t>(2 * radius + 1));
  for (long k = -radius; k <= radius; ++k)
  {
    kernel[static_cast<std::size_t>(k + radius)] =
      static_cast<float>(std::exp(-0.5 * static_cast<double>(k * k) / (sigma * sigma)));
  }
  return kernel;
}

/** The weight sums of a kernel centred at each of `length` positions, over the positions inside. */
std::vector<float>
KernelWeightsInside(const std::vector<float> & kernel, long length)
{
  const long         radius = static_cast<long>(kernel.size() / 2);
  std::vector<float> weights(static_cast<std::size_t>(length));
  for (long i = 0; i < length; ++i)
  {
    float weight = 0.0f;
    for (long j = std::max(0L, i - radius); j <= std::min(length - 1, i + radius); ++j)
    {
      weight += kernel[static_cast<std::size_t>(j - i + radius)];
    }
    weights[static_cast<std::size_t>(i)] = weight;
  }
  return weights;
}

/** Convolves each row of `source` with a symmetric kernel into `target`, renormalised over the
 * pixels inside at the border. Each value is summed tap by tap in ascending order; away from the
 * border the loop runs over the taps outside, over the row inside, so that it vectorises. */
void
ConvolveRows(const Grid & source, const std::vector<float> & kernel, Grid & target)
{
  const long               width = source.Width;
  const long               radius = static_cast<long>(kernel.size() / 2);
  const std::vector<float> weights = KernelWeightsInside(kernel, width);
  std::vector<float>       sums(static_cast<std::size_t>(width));
  for (long y = 0; y < source.Height; ++y)
  {
    const float * row = source.Values.data() + y * width;
    float *       out = target.Values.data() + y * width;
    for (long i = 0; i < width; ++i)
    {
      if (i < radius || i + radius >= width)
      {
        float sum = 0.0f;
        for (long j = std::max(0L, i - radius); j <= std::min(width - 1, i + radius); ++j)
        {
          sum += kernel[static_cast<std::size_t>(j - i + radius)] * row[j];
        }
        out[i] = sum / weights[static_cast<std::size_t>(i)];
      }
    }
    std::fill(sums.begin(), sums.end(), 0.0f);
    for (long k = 0; k < static_cast<long>(kernel.size()); ++k)
    {
      const float w = kernel[static_cast<std::size_t>(k)];
      for (long i = radius; i + radius < width; ++i)
      {
        sums[static_cast<std::size_t>(i)] += w * row[i + k - radius];
      }
    }
    for (long i = radius; i + radius < width; ++i)
    {
      out[i] = sums[static_cast<std::size_t>(i)] / weights[static_cast<std::size_t>(i)];
    }
  }
}

/** Convolves each column of `source` with a symmetric kernel into `target`, as ConvolveRows() does
 * the rows: a whole row of sums at a time, the taps in ascending order. */
void
ConvolveColumns(const Grid & source, const std::vector<float> & kernel, Grid & target)
{
  const long               width = source.Width;
  const long               height = source.Height;
  const long               radius = static_cast<long>(kernel.size() / 2);
  const std::vector<float> weights = KernelWeightsInside(kernel, height);
  std::vector<float>       sums(static_cast<std::size_t>(width));
  for (long y = 0; y < height; ++y)
  {
    std::fill(sums.begin(), sums.end(), 0.0f);
    for (long j = std::max(0L, y - radius); j <= std::min(height - 1, y + radius); ++j)
    {
      const float   w = kernel[static_cast<std::size_t>(j - y + radius)];
      const float * row = source.Values.data() + j * width;
      for (long x = 0; x < width; ++x)
      {
        sums[static_cast<std::size_t>(x)] += w * row[x];
      }
    }
    float *     out = target.Values.data() + y * width;
    const float weight = weights[static_cast<std::size_t>(y)];
    for (long x = 0; x < width; ++x)
    {
      out[x] = sums[static_cast<std::size_t>(x)] / weight;
    }
  }
}

/** Separable Gaussian smoothing in place; at the border the kernel is renormalised over the pixels
 * inside, so a constant stays constant. */
void
Blur(Grid & grid, double sigma)
{
  if (!(sigma > 0.0))
  {
    return;
  }
  const std::vector<float> kernel = GaussianKernel(sigma);
  Grid                     rows(grid.Width, grid.Height);
  ConvolveRows(grid, kernel, rows);
  ConvolveColumns(rows, kernel, grid);
}

/** One level of the fit: the residuals of the samples, smoothed on a grid of `step` pixels. */
struct FitLevel
{
  double Step{ 1.0 };
  Grid   X{};
  Grid   Y{};

  double
  SampleX(double x, double y) const
  {
    return X.Sample(x / Step, y / Step);
  }
  double
  SampleY(double x, double y) const
  {
    return Y.Sample(x / Step, y / Step);
  }
};

/** Normalised convolution of weighted residuals at scale sigma: sum(w K r) / (sum(w K) + damping),
 * on a grid coarse enough for the scale. */
FitLevel
FitResiduals(const std::vector<FieldSample> & samples, const std::vector<double> & weights,
             const std::vector<double> & residuals, SizeValueType width, SizeValueType height, double sigma,
             double relativeDamping)
{
  FitLevel level;
  level.Step = std::max(1.0, std::floor(sigma / 2.0));
  const long cellsX = static_cast<long>(std::ceil(static_cast<double>(width - 1) / level.Step)) + 1;
  const long cellsY = static_cast<long>(std::ceil(static_cast<double>(height - 1) / level.Step)) + 1;
  Grid       mass(cellsX, cellsY);
  level.X = Grid(cellsX, cellsY);
  level.Y = Grid(cellsX, cellsY);
  double total = 0.0;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    const double x = std::min(std::max(samples[s].Position[0] / level.Step, 0.0), static_cast<double>(cellsX - 1));
    const double y = std::min(std::max(samples[s].Position[1] / level.Step, 0.0), static_cast<double>(cellsY - 1));
    const long   x0 = std::min(static_cast<long>(x), std::max(0L, cellsX - 2));
    const long   y0 = std::min(static_cast<long>(y), std::max(0L, cellsY - 2));
    const double fx = x - static_cast<double>(x0);
    const double fy = y - static_cast<double>(y0);
    for (int corner = 0; corner < 4; ++corner)
    {
      const long   cx = std::min(x0 + (corner & 1), cellsX - 1);
      const long   cy = std::min(y0 + (corner >> 1), cellsY - 1);
      const double share = ((corner & 1) ? fx : 1.0 - fx) * ((corner >> 1) ? fy : 1.0 - fy) * weights[s];
      mass.At(cx, cy) += static_cast<float>(share);
      level.X.At(cx, cy) += static_cast<float>(share * residuals[2 * s]);
      level.Y.At(cx, cy) += static_cast<float>(share * residuals[2 * s + 1]);
    }
    total += weights[s];
  }
  const double cellSigma = sigma / level.Step;
  Blur(mass, cellSigma);
  Blur(level.X, cellSigma);
  Blur(level.Y, cellSigma);
  // The damping shrinks the level's correction where samples are sparse, relative to their mean
  // density over the grid (the blur keeps the total mass per cell count).
  const double damping = relativeDamping * total / static_cast<double>(cellsX * cellsY) + 1e-30;
  for (std::size_t c = 0; c < mass.Values.size(); ++c)
  {
    const double denominator = static_cast<double>(mass.Values[c]) + damping;
    level.X.Values[c] = static_cast<float>(level.X.Values[c] / denominator);
    level.Y.Values[c] = static_cast<float>(level.Y.Values[c] / denominator);
  }
  return level;
}

/** The value below which half of the total weight lies. */
double
WeightedMedian(const std::vector<double> & values, const std::vector<double> & weights)
{
  std::vector<std::size_t> order(values.size());
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&values](std::size_t i, std::size_t j) { return values[i] < values[j]; });
  double total = 0.0;
  for (const double w : weights)
  {
    total += w;
  }
  double below = 0.0;
  for (const std::size_t i : order)
  {
    below += weights[i];
    if (below >= 0.5 * total)
    {
      return values[i];
    }
  }
  return order.empty() ? 0.0 : values[order.back()];
}

/** An affine displacement d(x, y) = (X[0] + X[1] x + X[2] y, Y[0] + Y[1] x + Y[2] y). */
struct AffineDisplacement
{
  double X[3]{ 0.0, 0.0, 0.0 };
  double Y[3]{ 0.0, 0.0, 0.0 };

  void
  At(double x, double y, double & dx, double & dy) const
  {
    dx = X[0] + X[1] * x + X[2] * y;
    dy = Y[0] + Y[1] * x + Y[2] * y;
  }
};

/** The weighted least-squares affine fit of the samples' moves (a turn, a shear, a scaling and a
 * shift are fitted exactly, which smoothing alone would shrink); a constant move where the samples
 * do not fix one. */
AffineDisplacement
FitAffine(const std::vector<FieldSample> & samples, const std::vector<double> & weights)
{
  double normal[3][3]{};
  double rightX[3]{};
  double rightY[3]{};
  double total = 0.0;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    const double basis[3] = { 1.0, samples[s].Position[0], samples[s].Position[1] };
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        normal[i][j] += weights[s] * basis[i] * basis[j];
      }
      rightX[i] += weights[s] * basis[i] * samples[s].Displacement[0];
      rightY[i] += weights[s] * basis[i] * samples[s].Displacement[1];
    }
    total += weights[s];
  }
  AffineDisplacement affine;
  const double       determinant = normal[0][0] * (normal[1][1] * normal[2][2] - normal[1][2] * normal[2][1]) -
                             normal[0][1] * (normal[1][0] * normal[2][2] - normal[1][2] * normal[2][0]) +
                             normal[0][2] * (normal[1][0] * normal[2][1] - normal[1][1] * normal[2][0]);
  // Positions spread over less than about a pixel fix no linear part.
  if (!(total > 0.0) || !(std::abs(determinant) > 1e-6 * total * total * total))
  {
    affine.X[0] = total > 0.0 ? rightX[0] / total : 0.0;
    affine.Y[0] = total > 0.0 ? rightY[0] / total : 0.0;
    return affine;
  }
  // Cramer's rule, column by column.
  for (int k = 0; k < 3; ++k)
  {
    double columnX[3][3];
    double columnY[3][3];
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        columnX[i][j] = j == k ? rightX[i] : normal[i][j];
        columnY[i][j] = j == k ? rightY[i] : normal[i][j];
      }
    }
    const auto det = [](const double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    affine.X[k] = det(columnX) / determinant;
    affine.Y[k] = det(columnY) / determinant;
  }
  return affine;
}

/** The fit: an affine part, then Gaussian levels coarse to fine over what it leaves. */
struct FieldFit
{
  AffineDisplacement    Affine{};
  std::vector<FitLevel> Levels{};

  void
  At(double x, double y, double & dx, double & dy) const
  {
    Affine.At(x, y, dx, dy);
    for (const FitLevel & level : Levels)
    {
      dx += level.SampleX(x, y);
      dy += level.SampleY(x, y);
    }
  }
};

/** The fit for the given sample weights. */
FieldFit
FitLevels(const std::vector<FieldSample> & samples, const std::vector<double> & weights, SizeValueType width,
          SizeValueType height, double finestSigma)
{
  FieldFit                fit;
  std::vector<FitLevel> & levels = fit.Levels;
  fit.Affine = FitAffine(samples, weights);
  std::vector<double> residuals(2 * samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    double dx = 0.0;
    double dy = 0.0;
    fit.Affine.At(samples[s].Position[0], samples[s].Position[1], dx, dy);
    residuals[2 * s] = samples[s].Displacement[0] - dx;
    residuals[2 * s + 1] = samples[s].Displacement[1] - dy;
  }
  const double coarsest = std::max(finestSigma, static_cast<double>(std::max(width, height)) / 4.0);
  for (double sigma = coarsest;; sigma /= 2.0)
  {
    sigma = std::max(sigma, finestSigma);
    // Each level corrects only where samples are; elsewhere the affine part holds.
    levels.push_back(FitResiduals(samples, weights, residuals, width, height, sigma, 0.1));
    const FitLevel & level = levels.back();
    for (std::size_t s = 0; s < samples.size(); ++s)
    {
      residuals[2 * s] -= level.SampleX(samples[s].Position[0], samples[s].Position[1]);
      residuals[2 * s + 1] -= level.SampleY(samples[s].Position[0], samples[s].Position[1]);
    }
    if (sigma <= finestSigma)
    {
      break;
    }
  }
  return fit;
}

void
CheckGrid(SizeValueType width, SizeValueType height, std::size_t values, const char * what)
{
  if (width == 0 || height == 0 || values != width * height)
  {
    throw std::invalid_argument(std::string(what) + " does not match its grid of " + std::to_string(width) + " x " +
                                std::to_string(height));
  }
}

Grid
ToGrid(const PlaneImage & image)
{
  Grid grid;
  grid.Width = static_cast<long>(image.Width);
  grid.Height = static_cast<long>(image.Height);
  grid.Values = image.Pixels;
  return grid;
}

/** 2 x 2 box average (an odd last row or column averaged with itself). */
Grid
HalfSize(const Grid & grid)
{
  Grid half((grid.Width + 1) / 2, (grid.Height + 1) / 2);
  for (long y = 0; y < half.Height; ++y)
  {
    for (long x = 0; x < half.Width; ++x)
    {
      const long x1 = std::min(2 * x + 1, grid.Width - 1);
      const long y1 = std::min(2 * y + 1, grid.Height - 1);
      half.At(x, y) = 0.25f * (grid.At(2 * x, 2 * y) + grid.At(x1, 2 * y) + grid.At(2 * x, y1) + grid.At(x1, y1));
    }
  }
  return half;
}

/** A displacement component resampled from one pyramid level to another `factor` times as fine
 * (pixel centres: fine x = factor * coarse x + (factor - 1) / 2). */
Grid
Rescale(const Grid & component, long width, long height, double factor)
{
  Grid         result(width, height);
  const double shift = (factor - 1.0) / 2.0;
  for (long y = 0; y < height; ++y)
  {
    for (long x = 0; x < width; ++x)
    {
      result.At(x, y) = static_cast<float>(factor * component.Sample((static_cast<double>(x) - shift) / factor,
                                                                     (static_cast<double>(y) - shift) / factor));
    }
  }
  return result;
}

/** Central differences, one-sided at the border. */
void
Gradient(const Grid & image, Grid & dx, Grid & dy)
{
  dx = Grid(image.Width, image.Height);
  dy = Grid(image.Width, image.Height);
  for (long y = 0; y < image.Height; ++y)
  {
    for (long x = 0; x < image.Width; ++x)
    {
      const long x0 = std::max(0L, x - 1);
      const long x1 = std::min(image.Width - 1, x + 1);
      const long y0 = std::max(0L, y - 1);
      const long y1 = std::min(image.Height - 1, y + 1);
      dx.At(x, y) = x1 > x0 ? (image.At(x1, y) - image.At(x0, y)) / static_cast<float>(x1 - x0) : 0.0f;
      dy.At(x, y) = y1 > y0 ? (image.At(x, y1) - image.At(x, y0)) / static_cast<float>(y1 - y0) : 0.0f;
    }
  }
}

/** An image's value and gradient at one pixel, side by side: the demons step reads all three at
 * the same four corners, so they share one cache line. */
struct alignas(16) Texel
{
  /** Value, d/dx, d/dy, and 0 (the padding that makes a texel one 4-float vector). */
  float Channels[4];
};

std::vector<Texel>
TexelsOf(const Grid & image)
{
  Grid dx;
  Grid dy;
  Gradient(image, dx, dy);
  std::vector<Texel> texels(image.Values.size());
  for (std::size_t p = 0; p < texels.size(); ++p)
  {
    texels[p] = { { image.Values[p], dx.Values[p], dy.Values[p], 0.0f } };
  }
  return texels;
}

/** The bilinear value and gradient at (x, y) (clamped at the border), in floats: the demons step's
 * inner loop, a tenth quicker than three BilinearSite::Of() in doubles. */
inline Texel
TexelAt(const Texel * texels, long width, long height, float x, float y)
{
  x = std::min(std::max(x, 0.0f), static_cast<float>(width - 1));
  y = std::min(std::max(y, 0.0f), static_cast<float>(height - 1));
  const long    x0 = std::min(static_cast<long>(x), std::max(0L, width - 2));
  const long    y0 = std::min(static_cast<long>(y), std::max(0L, height - 2));
  const long    stepX = x0 + 1 < width ? 1 : 0;
  const long    stepY = y0 + 1 < height ? width : 0;
  const float   fx = x - static_cast<float>(x0);
  const float   fy = y - static_cast<float>(y0);
  const Texel & t00 = texels[x0 + width * y0];
  const Texel & t10 = (&t00)[stepX];
  const Texel & t01 = (&t00)[stepY];
  const Texel & t11 = (&t00)[stepX + stepY];
  const float   w00 = (1.0f - fx) * (1.0f - fy);
  const float   w10 = fx * (1.0f - fy);
  const float   w01 = (1.0f - fx) * fy;
  const float   w11 = fx * fy;
  Texel         mixed;
  for (unsigned int c = 0; c < 4; ++c)
  {
    mixed.Channels[c] = w00 * t00.Channels[c] + w10 * t10.Channels[c] + w01 * t01.Channels[c] + w11 * t11.Channels[c];
  }
  return mixed;
}

/** Symmetric demons iterations on one pyramid level. */
void
RefineLevel(const Grid & a, const Grid & b, unsigned int iterations, double fieldSigma, Grid & ux, Grid & uy)
{
  const std::vector<Texel> texelsA = TexelsOf(a);
  const std::vector<Texel> texelsB = TexelsOf(b);
  const auto [aLow, aHigh] = std::minmax_element(a.Values.begin(), a.Values.end());
  const auto [bLow, bHigh] = std::minmax_element(b.Values.begin(), b.Values.end());
  const double range = std::max(*aHigh, *bHigh) - std::min(*aLow, *bLow);
  const double flat = 1e-12 * range * range;
  for (unsigned int iteration = 0; iteration < iterations; ++iteration)
  {
    for (long y = 0; y < a.Height; ++y)
    {
      float * rowX = &ux.At(0, y);
      float * rowY = &uy.At(0, y);
      for (long x = 0; x < a.Width; ++x)
      {
        const float halfX = 0.5f * rowX[x];
        const float halfY = 0.5f * rowY[x];
        const Texel inA =
          TexelAt(texelsA.data(), a.Width, a.Height, static_cast<float>(x) - halfX, static_cast<float>(y) - halfY);
        const Texel inB =
          TexelAt(texelsB.data(), a.Width, a.Height, static_cast<float>(x) + halfX, static_cast<float>(y) + halfY);
        // The step in doubles: a difference or gradient of floats near their limit stays finite.
        const double difference = static_cast<double>(inB.Channels[0]) - inA.Channels[0];
        const double gx = 0.5 * (static_cast<double>(inA.Channels[1]) + inB.Channels[1]);
        const double gy = 0.5 * (static_cast<double>(inA.Channels[2]) + inB.Channels[2]);
        // Gauss-Newton on (B(p + u/2) - A(p - u/2))^2, damped by the difference itself so that no
        // step exceeds half a pixel (the demons' normalisation).
        const double denominator = gx * gx + gy * gy + difference * difference;
        if (denominator > flat)
        {
          const double step = difference / denominator;
          rowX[x] -= static_cast<float>(step * gx);
          rowY[x] -= static_cast<float>(step * gy);
        }
      }
    }
    Blur(ux, fieldSigma);
    Blur(uy, fieldSigma);
  }
}

/** The mean squared difference between B(p + u/2) and A(p - u/2): how well a midpoint field u
 * explains the two images. */
double
MismatchAlong(const Grid & a, const Grid & b, const Grid & ux, const Grid & uy)
{
  double sum = 0.0;
  for (long y = 0; y < a.Height; ++y)
  {
    for (long x = 0; x < a.Width; ++x)
    {
      const double vx = ux.At(x, y);
      const double vy = uy.At(x, y);
      const double difference = b.Sample(static_cast<double>(x) + 0.5 * vx, static_cast<double>(y) + 0.5 * vy) -
                                a.Sample(static_cast<double>(x) - 0.5 * vx, static_cast<double>(y) - 0.5 * vy);
      sum += difference * difference;
    }
  }
  return sum / static_cast<double>(a.Values.size());
}

/** |gradient| smoothed at `sigma` pixels: how much structure lies about each pixel. */
Grid
StructureOf(const Grid & image, double sigma)
{
  Grid dx;
  Grid dy;
  Gradient(image, dx, dy);
  for (std::size_t p = 0; p < dx.Values.size(); ++p)
  {
    dx.Values[p] = std::hypot(dx.Values[p], dy.Values[p]);
  }
  Blur(dx, sigma);
  return dx;
}

void
MapAffine(const PlaneAffine & map, const double * x, double * y)
{
  y[0] = map.Matrix[0] * x[0] + map.Matrix[1] * x[1] + map.Offset[0];
  y[1] = map.Matrix[2] * x[0] + map.Matrix[3] * x[1] + map.Offset[1];
}

PlaneAffine
InvertAffine(const PlaneAffine & map)
{
  const double determinant = map.Matrix[0] * map.Matrix[3] - map.Matrix[1] * map.Matrix[2];
  if (!(std::abs(determinant) > 1e-12) || !std::isfinite(determinant))
  {
    throw std::invalid_argument("the global affine part of a correspondence is singular");
  }
  PlaneAffine inverse;
  inverse.Matrix[0] = map.Matrix[3] / determinant;
  inverse.Matrix[1] = -map.Matrix[1] / determinant;
  inverse.Matrix[2] = -map.Matrix[2] / determinant;
  inverse.Matrix[3] = map.Matrix[0] / determinant;
  inverse.Offset[0] = -(inverse.Matrix[0] * map.Offset[0] + inverse.Matrix[1] * map.Offset[1]);
  inverse.Offset[1] = -(inverse.Matrix[2] * map.Offset[0] + inverse.Matrix[3] * map.Offset[1]);
  return inverse;
}

/** G_t of PlaneMotion: the turn of M's polar decomposition by t times its angle and its stretch
 * blended linearly (a linear blend of I and M where M reflects), about `centre`, whose path is
 * straight. */
PlaneAffine
AffineAt(const PlaneAffine & map, const double * centre, double t)
{
  const double * m = map.Matrix;
  double         linear[4];
  if (m[0] * m[3] - m[1] * m[2] > 0.0)
  {
    // M = R(angle) S, S symmetric positive definite.
    const double angle = std::atan2(m[2] - m[1], m[0] + m[3]);
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    const double stretch[4] = { c * m[0] + s * m[2], c * m[1] + s * m[3], -s * m[0] + c * m[2], -s * m[1] + c * m[3] };
    const double blend[4] = { 1.0 - t + t * stretch[0], t * stretch[1], t * stretch[2], 1.0 - t + t * stretch[3] };
    const double ct = std::cos(t * angle);
    const double st = std::sin(t * angle);
    linear[0] = ct * blend[0] - st * blend[2];
    linear[1] = ct * blend[1] - st * blend[3];
    linear[2] = st * blend[0] + ct * blend[2];
    linear[3] = st * blend[1] + ct * blend[3];
  }
  else
  {
    for (int k = 0; k < 4; ++k)
    {
      linear[k] = (1.0 - t) * (k == 0 || k == 3 ? 1.0 : 0.0) + t * m[k];
    }
  }
  double mappedCentre[2];
  MapAffine(map, centre, mappedCentre);
  PlaneAffine at;
  for (int k = 0; k < 4; ++k)
  {
    at.Matrix[k] = linear[k];
  }
  // G_t(x) = L (x - c) + c + t (G(c) - c).
  for (int d = 0; d < 2; ++d)
  {
    at.Offset[d] =
      centre[d] + t * (mappedCentre[d] - centre[d]) - (linear[2 * d] * centre[0] + linear[2 * d + 1] * centre[1]);
  }
  return at;
}

/** A width x height image whose pixel (x, y) is valueAt(x, y, buffer offset). */
template <typename TValueAt>
PlaneImage
MakePlane(SizeValueType width, SizeValueType height, const TValueAt & valueAt)
{
  PlaneImage plane;
  plane.Width = width;
  plane.Height = height;
  plane.Pixels.resize(width * height);
  for (long y = 0; y < static_cast<long>(height); ++y)
  {
    for (long x = 0; x < static_cast<long>(width); ++x)
    {
      const auto p = static_cast<std::size_t>(x + static_cast<long>(width) * y);
      plane.Pixels[p] = static_cast<float>(valueAt(x, y, p));
    }
  }
  return plane;
}

/** A resampled onto its own grid in B's frame: A'(y) = A(G^-1(y)). */
PlaneImage
WarpByInverse(const PlaneImage & image, const PlaneAffine & map)
{
  const PlaneAffine inverse = InvertAffine(map);
  const long        width = static_cast<long>(image.Width);
  const long        height = static_cast<long>(image.Height);
  return MakePlane(image.Width, image.Height, [&](long x, long y, std::size_t) {
    const double at[2] = { static_cast<double>(x), static_cast<double>(y) };
    double       source[2];
    MapAffine(inverse, at, source);
    return BilinearAt(image.Pixels.data(), width, height, source[0], source[1]);
  });
}

} // namespace

double
MeanSquaredDifferenceAligned(const PlaneImage & a, const PlaneImage & b, const PlaneAffine & global)
{
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  const PlaneImage warped = WarpByInverse(a, global);
  double           sum = 0.0;
  for (std::size_t p = 0; p < b.Pixels.size(); ++p)
  {
    const double difference = static_cast<double>(warped.Pixels[p]) - b.Pixels[p];
    sum += difference * difference;
  }
  return sum / static_cast<double>(b.Pixels.size());
}

PlaneAffine
CentroidShift(const PlaneImage & a, const PlaneImage & b)
{
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  const auto centroid = [](const PlaneImage & image, double * at) {
    const float low = *std::min_element(image.Pixels.begin(), image.Pixels.end());
    double      total = 0.0;
    at[0] = 0.0;
    at[1] = 0.0;
    for (SizeValueType y = 0; y < image.Height; ++y)
    {
      for (SizeValueType x = 0; x < image.Width; ++x)
      {
        const double mass = image.Pixels[x + image.Width * y] - low;
        at[0] += mass * static_cast<double>(x);
        at[1] += mass * static_cast<double>(y);
        total += mass;
      }
    }
    at[0] = total > 0.0 ? at[0] / total : 0.0;
    at[1] = total > 0.0 ? at[1] / total : 0.0;
  };
  double      inA[2];
  double      inB[2];
  PlaneAffine shift;
  centroid(a, inA);
  centroid(b, inB);
  shift.Offset[0] = inB[0] - inA[0];
  shift.Offset[1] = inB[1] - inA[1];
  return shift;
}

void
WeighSamplesByStructure(const PlaneImage & a, const PlaneImage & b, double sigma, std::vector<FieldSample> & samples)
{
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  const Grid          structureA = StructureOf(ToGrid(a), sigma);
  const Grid          structureB = StructureOf(ToGrid(b), sigma);
  std::vector<double> shared(samples.size());
  double              most = 0.0;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    const FieldSample & sample = samples[s];
    const double        inA = structureA.Sample(sample.Position[0] - 0.5 * sample.Displacement[0],
                                         sample.Position[1] - 0.5 * sample.Displacement[1]);
    const double        inB = structureB.Sample(sample.Position[0] + 0.5 * sample.Displacement[0],
                                         sample.Position[1] + 0.5 * sample.Displacement[1]);
    shared[s] = std::min(inA, inB);
    most = std::max(most, shared[s]);
  }
  // A small floor keeps flat images' samples (no structure anywhere) in the fit.
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    samples[s].Weight *= most > 0.0 ? 0.01 + shared[s] / most : 1.0;
  }
}

PlaneField
ComputeCorrespondenceField(const PlaneImage & a, const PlaneImage & b, std::vector<FieldSample> samples,
                           const CorrespondenceFieldOptions & options)
{
  return ComputeCorrespondenceMotion(a, b, std::move(samples), PlaneAffine{}, options).Residual;
}

PlaneMotion
ComputeCorrespondenceMotion(const PlaneImage & a, const PlaneImage & b, std::vector<FieldSample> samples,
                            const PlaneAffine & global, const CorrespondenceFieldOptions & options)
{
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  PlaneMotion motion;
  motion.Global = global;
  // The samples' ends in A, kept for the centre of the path.
  std::vector<double> endsInA(2 * samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    FieldSample & sample = samples[s];
    for (unsigned int d = 0; d < 2; ++d)
    {
      endsInA[2 * s + d] = sample.Position[d] - 0.5 * sample.Displacement[d];
    }
    double mapped[2];
    MapAffine(global, &endsInA[2 * s], mapped);
    for (unsigned int d = 0; d < 2; ++d)
    {
      const double inB = sample.Position[d] + 0.5 * sample.Displacement[d];
      sample.Position[d] = 0.5 * (mapped[d] + inB);
      sample.Displacement[d] = inB - mapped[d];
    }
  }
  const PlaneImage   aligned = global.IsIdentity() ? PlaneImage{} : WarpByInverse(a, global);
  const PlaneImage & alignedA = global.IsIdentity() ? a : aligned;
  WeighSamplesByStructure(alignedA, b, 0.5 * options.FitSigma, samples);
  double total = 0.0;
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    motion.Centre[0] += samples[s].Weight * endsInA[2 * s];
    motion.Centre[1] += samples[s].Weight * endsInA[2 * s + 1];
    total += samples[s].Weight;
  }
  for (double & centre : motion.Centre)
  {
    centre = total > 0.0 ? centre / total : 0.0;
  }
  // A turn goes round its own fixed point (the constant-velocity path of a rigid motion), where it
  // has one near the image; a shift, or a turn too slight to place it, about the samples' centre.
  const double * m = global.Matrix;
  const double   determinant = (m[0] - 1.0) * (m[3] - 1.0) - m[1] * m[2];
  if (std::abs(determinant) > 1e-6)
  {
    const double fixed[2] = { (-(m[3] - 1.0) * global.Offset[0] + m[1] * global.Offset[1]) / determinant,
                              (m[2] * global.Offset[0] - (m[0] - 1.0) * global.Offset[1]) / determinant };
    const double reach = 4.0 * std::hypot(static_cast<double>(a.Width), static_cast<double>(a.Height));
    if (std::hypot(fixed[0] - 0.5 * static_cast<double>(a.Width), fixed[1] - 0.5 * static_cast<double>(a.Height)) <
        reach)
    {
      motion.Centre[0] = fixed[0];
      motion.Centre[1] = fixed[1];
    }
  }
  motion.Residual = FitCorrespondenceField(samples, a.Width, a.Height, options);
  RefineCorrespondenceField(alignedA, b, options, motion.Residual);
  return motion;
}

PlaneImage
RenderAlongMotion(const PlaneImage & a, const PlaneImage & b, const PlaneMotion & motion, double t, bool cubicSampling)
{
  if (motion.Global.IsIdentity())
  {
    return RenderAlongField(a, b, motion.Residual, t, cubicSampling);
  }
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  CheckGrid(a.Width, a.Height, motion.Residual.X.size(), "the residual field");
  CheckGrid(a.Width, a.Height, motion.Residual.Y.size(), "the residual field");
  if (t <= 0.0 || t >= 1.0)
  {
    return t <= 0.0 ? a : b;
  }
  const PlaneAffine  inverse = InvertAffine(motion.Global);
  const PlaneAffine  back = InvertAffine(AffineAt(motion.Global, motion.Centre, t));
  const long         width = static_cast<long>(a.Width);
  const long         height = static_cast<long>(a.Height);
  const PlaneField & residual = motion.Residual;
  const auto         sampleImage = ImageSampler{ width, height, cubicSampling };
  return MakePlane(a.Width, a.Height, [&](long x, long y, std::size_t) {
    // p at t came from G_t^-1(p) in A, which G carries to q in B's frame.
    const double p[2] = { static_cast<double>(x), static_cast<double>(y) };
    double       inA[2];
    double       q[2];
    MapAffine(back, p, inA);
    MapAffine(motion.Global, inA, q);
    const double rx = BilinearAt(residual.X.data(), width, height, q[0], q[1]);
    const double ry = BilinearAt(residual.Y.data(), width, height, q[0], q[1]);
    const double alignedA[2] = { q[0] - t * rx, q[1] - t * ry };
    double       pointA[2];
    MapAffine(inverse, alignedA, pointA);
    const double valueA = sampleImage(a.Pixels, pointA[0], pointA[1]);
    const double valueB = sampleImage(b.Pixels, q[0] + (1.0 - t) * rx, q[1] + (1.0 - t) * ry);
    return (1.0 - t) * valueA + t * valueB;
  });
}

PlaneField
FitCorrespondenceField(const std::vector<FieldSample> & samples, SizeValueType width, SizeValueType height,
                       const CorrespondenceFieldOptions & options)
{
  if (width == 0 || height == 0)
  {
    throw std::invalid_argument("the correspondence field needs a grid of at least one pixel");
  }
  if (!(options.FitSigma > 0.0) || !std::isfinite(options.FitSigma))
  {
    throw std::invalid_argument("FitSigma must be a positive number of pixels");
  }
  std::vector<double> prior(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s)
  {
    const FieldSample & sample = samples[s];
    if (!(sample.Weight > 0.0) || !std::isfinite(sample.Weight) || !std::isfinite(sample.Position[0]) ||
        !std::isfinite(sample.Position[1]) || !std::isfinite(sample.Displacement[0]) ||
        !std::isfinite(sample.Displacement[1]))
    {
      throw std::invalid_argument("correspondence samples need finite positions and moves and positive weights");
    }
    prior[s] = sample.Weight;
  }
  PlaneField field;
  field.Width = width;
  field.Height = height;
  field.X.assign(width * height, 0.0f);
  field.Y.assign(width * height, 0.0f);
  if (samples.empty())
  {
    return field;
  }
  std::vector<double> weights = prior;
  FieldFit            fit;
  const auto          evaluate = [&fit](double x, double y, double & dx, double & dy) { fit.At(x, y, dx, dy); };
  for (unsigned int round = 0;; ++round)
  {
    fit = FitLevels(samples, weights, width, height, options.FitSigma);
    if (round == options.RobustIterations)
    {
      break;
    }
    std::vector<double> residuals(samples.size());
    for (std::size_t s = 0; s < samples.size(); ++s)
    {
      double dx = 0.0;
      double dy = 0.0;
      evaluate(samples[s].Position[0], samples[s].Position[1], dx, dy);
      residuals[s] = std::hypot(samples[s].Displacement[0] - dx, samples[s].Displacement[1] - dy);
    }
    const double scale = std::max(1.0, 2.5 * WeightedMedian(residuals, weights));
    for (std::size_t s = 0; s < samples.size(); ++s)
    {
      // Tukey's biweight: a sample beyond the scale has no pull at all.
      const double r = residuals[s] / scale;
      weights[s] = r < 1.0 ? prior[s] * (1.0 - r * r) * (1.0 - r * r) : 0.0;
    }
  }
  for (SizeValueType y = 0; y < height; ++y)
  {
    for (SizeValueType x = 0; x < width; ++x)
    {
      double dx = 0.0;
      double dy = 0.0;
      evaluate(static_cast<double>(x), static_cast<double>(y), dx, dy);
      field.X[x + width * y] = static_cast<float>(dx);
      field.Y[x + width * y] = static_cast<float>(dy);
    }
  }
  return field;
}

void
RefineCorrespondenceField(const PlaneImage & a, const PlaneImage & b, const CorrespondenceFieldOptions & options,
                          PlaneField & field)
{
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  CheckGrid(a.Width, a.Height, field.X.size(), "the field");
  CheckGrid(a.Width, a.Height, field.Y.size(), "the field");
  if (field.Width != a.Width || field.Height != a.Height || b.Width != a.Width || b.Height != a.Height)
  {
    throw std::invalid_argument("images A and B and the field must share one grid");
  }
  if (options.Iterations == 0)
  {
    return;
  }
  // The pyramid, finest first; a level is halved while both sides stay at least 16 pixels.
  std::vector<std::pair<Grid, Grid>> pyramid{ { ToGrid(a), ToGrid(b) } };
  while (pyramid.size() < std::max(1u, options.Levels) && pyramid.back().first.Width >= 32 &&
         pyramid.back().first.Height >= 32)
  {
    pyramid.emplace_back(HalfSize(pyramid.back().first), HalfSize(pyramid.back().second));
  }
  Grid ux;
  ux.Width = static_cast<long>(field.Width);
  ux.Height = static_cast<long>(field.Height);
  ux.Values = field.X;
  Grid uy = ux;
  uy.Values = field.Y;
  const double coarsestFactor = std::pow(2.0, static_cast<double>(pyramid.size() - 1));
  const auto & coarsest = pyramid.back().first;
  Grid         vx = Rescale(ux, coarsest.Width, coarsest.Height, 1.0 / coarsestFactor);
  Grid         vy = Rescale(uy, coarsest.Width, coarsest.Height, 1.0 / coarsestFactor);
  // The given start (the sphere samples' fit) against no motion: both refined on the coarsest
  // level, and the finer levels go on from the one that explains the images there.
  const std::size_t coarsestLevel = pyramid.size() - 1;
  bool              coarsestRefined = false;
  const auto        sigmaOf = [&options](std::size_t level) {
    return level == 0 && options.FinestFieldSigma > 0.0 ? std::min(options.FieldSigma, options.FinestFieldSigma)
                                                               : options.FieldSigma;
  };
  if (options.TryStillStart && (std::any_of(field.X.begin(), field.X.end(), [](float v) { return v != 0.0f; }) ||
                                std::any_of(field.Y.begin(), field.Y.end(), [](float v) { return v != 0.0f; })))
  {
    const Grid & coarseB = pyramid[coarsestLevel].second;
    Grid         stillX(coarsest.Width, coarsest.Height);
    Grid         stillY(coarsest.Width, coarsest.Height);
    // A start that explains the images no better than no motion before refinement is not worth
    // refining as well (between neighbouring slices of a scan, most are so).
    if (MismatchAlong(coarsest, coarseB, vx, vy) >= MismatchAlong(coarsest, coarseB, stillX, stillY))
    {
      vx = std::move(stillX);
      vy = std::move(stillY);
    }
    else
    {
      RefineLevel(coarsest, coarseB, options.Iterations, sigmaOf(coarsestLevel), vx, vy);
      RefineLevel(coarsest, coarseB, options.Iterations, sigmaOf(coarsestLevel), stillX, stillY);
      // No motion is the simpler explanation: the given start is kept only where it explains the
      // images clearly better (a fifth less mismatch).
      if (0.8 * MismatchAlong(coarsest, coarseB, stillX, stillY) < MismatchAlong(coarsest, coarseB, vx, vy))
      {
        vx = std::move(stillX);
        vy = std::move(stillY);
      }
      coarsestRefined = true;
    }
  }
  for (std::size_t level = coarsestRefined ? coarsestLevel : pyramid.size(); level-- > 0;)
  {
    const Grid & levelA = pyramid[level].first;
    if (vx.Width != levelA.Width || vx.Height != levelA.Height)
    {
      vx = Rescale(vx, levelA.Width, levelA.Height, 2.0);
      vy = Rescale(vy, levelA.Width, levelA.Height, 2.0);
    }
    RefineLevel(levelA, pyramid[level].second, options.Iterations, sigmaOf(level), vx, vy);
  }
  field.X = std::move(vx.Values);
  field.Y = std::move(vy.Values);
}

PlaneImage
RenderAlongField(const PlaneImage & a, const PlaneImage & b, const PlaneField & field, double t, bool cubicSampling,
                 const PlaneImage * before, const PlaneField * fieldBefore, const PlaneImage * after,
                 const PlaneField * fieldAfter)
{
  CheckGrid(a.Width, a.Height, a.Pixels.size(), "image A");
  CheckGrid(a.Width, a.Height, b.Pixels.size(), "image B");
  CheckGrid(a.Width, a.Height, field.X.size(), "the field");
  CheckGrid(a.Width, a.Height, field.Y.size(), "the field");
  const bool cubic = before && fieldBefore && after && fieldAfter;
  if (cubic)
  {
    CheckGrid(a.Width, a.Height, before->Pixels.size(), "the image before A");
    CheckGrid(a.Width, a.Height, after->Pixels.size(), "the image after B");
    CheckGrid(a.Width, a.Height, fieldBefore->X.size(), "the field before A");
    CheckGrid(a.Width, a.Height, fieldBefore->Y.size(), "the field before A");
    CheckGrid(a.Width, a.Height, fieldAfter->X.size(), "the field after B");
    CheckGrid(a.Width, a.Height, fieldAfter->Y.size(), "the field after B");
  }
  const long width = static_cast<long>(a.Width);
  const long height = static_cast<long>(a.Height);
  const auto sample = [width, height](const std::vector<float> & values, double x, double y) {
    return BilinearAt(values.data(), width, height, x, y);
  };
  const auto sampleImage = ImageSampler{ width, height, cubicSampling };
  // Catmull-Rom weights of the four samples at t (before, A, B, after).
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double weights[4] = {
    0.5 * (-t3 + 2.0 * t2 - t), 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0), 0.5 * (-3.0 * t3 + 4.0 * t2 + t), 0.5 * (t3 - t2)
  };
  return MakePlane(a.Width, a.Height, [&](long x, long y, std::size_t p) {
    const double xa = static_cast<double>(x) - t * field.X[p];
    const double ya = static_cast<double>(y) - t * field.Y[p];
    const double xb = static_cast<double>(x) + (1.0 - t) * field.X[p];
    const double yb = static_cast<double>(y) + (1.0 - t) * field.Y[p];
    // Exact at the ends: A's and B's own pixels, not a resampling of them.
    const double valueA = t == 0.0 ? a.Pixels[p] : sampleImage(a.Pixels, xa, ya);
    const double valueB = t == 1.0 ? b.Pixels[p] : sampleImage(b.Pixels, xb, yb);
    double       value = (1.0 - t) * valueA + t * valueB;
    if (cubic && t > 0.0 && t < 1.0)
    {
      // The trajectory goes on from A's point by the field before A (its value there stands for
      // the value at that field's own midpoint) and from B's point by the field after B.
      const double valueBefore =
        sampleImage(before->Pixels, xa - sample(fieldBefore->X, xa, ya), ya - sample(fieldBefore->Y, xa, ya));
      const double valueAfter =
        sampleImage(after->Pixels, xb + sample(fieldAfter->X, xb, yb), yb + sample(fieldAfter->Y, xb, yb));
      const double cubicValue =
        weights[0] * valueBefore + weights[1] * valueA + weights[2] * valueB + weights[3] * valueAfter;
      const double low = std::min(std::min(valueBefore, valueAfter), std::min(valueA, valueB));
      const double high = std::max(std::max(valueBefore, valueAfter), std::max(valueA, valueB));
      value = std::min(high, std::max(low, cubicValue));
    }
    return value;
  });
}

} // end namespace itk
