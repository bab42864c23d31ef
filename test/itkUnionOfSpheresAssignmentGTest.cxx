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
// Exact assignment: brute force on small problems, ITK's vnl_hungarian_algorithm on larger ones.

#include "itkUnionOfSpheresAssignment.h"
#include "vnl/vnl_hungarian_algorithm.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <limits>
#include <numeric>
#include <cmath>
#include <random>
#include <stdexcept>

namespace
{
std::vector<double>
RandomCosts(std::size_t rows, std::size_t columns, unsigned seed)
{
  std::mt19937                           random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 100.0);
  std::vector<double>                    cost(rows * columns);
  for (auto & c : cost)
  {
    c = uniform(random);
  }
  return cost;
}

/** Least total cost over all injective row-to-column maps. */
double
BruteForce(std::size_t rows, std::size_t columns, const std::vector<double> & cost)
{
  std::vector<std::size_t> order(columns);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do
  {
    double total = 0.0;
    for (std::size_t i = 0; i < rows; ++i)
    {
      total += cost[i * columns + order[i]];
    }
    best = std::min(best, total);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

void
ExpectValid(const itk::Assignment & a, std::size_t rows, std::size_t columns, const std::vector<double> & cost)
{
  ASSERT_EQ(a.ColumnOfRow.size(), rows);
  std::vector<bool> used(columns, false);
  double            total = 0.0;
  for (std::size_t i = 0; i < rows; ++i)
  {
    ASSERT_LT(a.ColumnOfRow[i], columns);
    ASSERT_FALSE(used[a.ColumnOfRow[i]]) << "column used twice";
    used[a.ColumnOfRow[i]] = true;
    total += cost[i * columns + a.ColumnOfRow[i]];
  }
  EXPECT_NEAR(total, a.TotalCost, 1e-9 * std::max(1.0, total));
}
} // namespace

TEST(DenseAssignment, EqualsBruteForceOnSmallProblems)
{
  for (unsigned seed = 0; seed < 60; ++seed)
  {
    const std::size_t rows = 1 + seed % 6;
    const std::size_t columns = rows + seed % 3;
    auto              cost = RandomCosts(rows, columns, seed);
    if (seed % 4 == 0)
    {
      for (auto & c : cost)
      {
        c = std::floor(c / 25.0); // many ties
      }
    }
    const auto a = itk::SolveDenseAssignment(rows, columns, cost);
    ExpectValid(a, rows, columns, cost);
    EXPECT_NEAR(a.TotalCost, BruteForce(rows, columns, cost), 1e-9) << "seed " << seed;
  }
}

TEST(DenseAssignment, EqualsVnlHungarianOn200x200)
{
  for (unsigned seed = 100; seed < 103; ++seed)
  {
    const std::size_t  n = 200;
    const auto         cost = RandomCosts(n, n, seed);
    vnl_matrix<double> matrix(n, n);
    for (std::size_t i = 0; i < n; ++i)
    {
      for (std::size_t j = 0; j < n; ++j)
      {
        matrix(i, j) = cost[i * n + j];
      }
    }
    vnl_hungarian_algorithm<double> hungarian;
    hungarian.SetCostMatrix(matrix);
    hungarian.StartAssignment();
    const auto a = itk::SolveDenseAssignment(n, n, cost);
    ExpectValid(a, n, n, cost);
    EXPECT_NEAR(a.TotalCost, hungarian.GetTotalCost(), 1e-7);
  }
}

TEST(DenseAssignment, KnownPermutationIsRecovered)
{
  // Zero cost on a shuffled diagonal, positive elsewhere: the shuffle is the only optimum.
  const std::size_t        n = 50;
  std::vector<std::size_t> shuffle(n);
  std::iota(shuffle.begin(), shuffle.end(), 0);
  std::shuffle(shuffle.begin(), shuffle.end(), std::mt19937(7));
  auto cost = RandomCosts(n, n + 5, 3);
  for (std::size_t i = 0; i < n; ++i)
  {
    cost[i * (n + 5) + shuffle[i]] = -1.0;
  }
  const auto a = itk::SolveDenseAssignment(n, n + 5, cost);
  for (std::size_t i = 0; i < n; ++i)
  {
    EXPECT_EQ(a.ColumnOfRow[i], shuffle[i]);
  }
}

TEST(DenseAssignment, BadInput)
{
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SolveDenseAssignment(3, 2, std::vector<double>(6, 1.0))); },
    "SolveDenseAssignment: more rows than columns");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SolveDenseAssignment(2, 2, std::vector<double>(3, 1.0))); },
    "SolveDenseAssignment: cost array is not rows x columns");
  std::vector<double> nan(4, 1.0);
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SolveDenseAssignment(2, 2, nan)); }, "SolveDenseAssignment: costs must be finite");
  EXPECT_EQ(itk::SolveDenseAssignment(0, 3, {}).ColumnOfRow.size(), 0u);
}

namespace
{
/** All rows x columns edges as sparse candidates. */
itk::SparseCosts
AllEdges(std::size_t rows, std::size_t columns, const std::vector<double> & cost)
{
  itk::SparseCosts sparse;
  sparse.Offsets.push_back(0);
  for (std::size_t i = 0; i < rows; ++i)
  {
    for (std::size_t j = 0; j < columns; ++j)
    {
      sparse.Columns.push_back(j);
      sparse.Costs.push_back(cost[i * columns + j]);
    }
    sparse.Offsets.push_back(sparse.Columns.size());
  }
  return sparse;
}
} // namespace

TEST(SparseAssignment, EqualsDenseWithAllEdges)
{
  for (unsigned seed = 0; seed < 40; ++seed)
  {
    const std::size_t rows = 1 + seed % 6;
    const std::size_t columns = rows + seed % 3;
    auto              cost = RandomCosts(rows, columns, seed + 1000);
    if (seed % 3 == 0)
    {
      for (auto & c : cost)
      {
        c = std::floor(c / 30.0);
      }
    }
    const auto sparse = itk::SolveSparseAssignment(rows, columns, AllEdges(rows, columns, cost));
    ExpectValid(sparse, rows, columns, cost);
    EXPECT_NEAR(sparse.TotalCost, BruteForce(rows, columns, cost), 1e-9) << "seed " << seed;
  }
  // Rectangular (dense shortest paths) and square (dense by pricing) problems.
  for (const std::size_t columns : { 320u, 300u })
  {
    const auto cost = RandomCosts(300, columns, 5);
    const auto dense = itk::SolveDenseAssignment(300, columns, cost);
    ExpectValid(dense, 300, columns, cost);
    EXPECT_NEAR(
      itk::SolveSparseAssignment(300, columns, AllEdges(300, columns, cost)).TotalCost, dense.TotalCost, 1e-7);
  }
}

TEST(SparseAssignment, OptimalOverCandidateEdges)
{
  // Geometric costs restricted to the 8 nearest columns and column i (so that an assignment of
  // every row exists): the optimum equals the dense optimum of the same matrix with every other
  // edge priced out.
  const std::size_t                      n = 400;
  std::mt19937                           random(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double>                    a(2 * n), b(2 * n);
  for (auto & x : a)
  {
    x = uniform(random);
  }
  for (auto & x : b)
  {
    x = uniform(random);
  }
  std::vector<double> full(n * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t j = 0; j < n; ++j)
    {
      full[i * n + j] = std::pow(a[2 * i] - b[2 * j], 2) + std::pow(a[2 * i + 1] - b[2 * j + 1], 2);
    }
  }
  itk::SparseCosts    sparse;
  std::vector<double> priced(n * n, 1e6);
  sparse.Offsets.push_back(0);
  for (std::size_t i = 0; i < n; ++i)
  {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + 8, order.end(), [&](std::size_t p, std::size_t q) {
      return full[i * n + p] < full[i * n + q];
    });
    order[8] = i;
    for (std::size_t k = 0; k < 9; ++k)
    {
      sparse.Columns.push_back(order[k]);
      sparse.Costs.push_back(full[i * n + order[k]]);
      priced[i * n + order[k]] = full[i * n + order[k]];
    }
    sparse.Offsets.push_back(sparse.Columns.size());
  }
  const auto s = itk::SolveSparseAssignment(n, n, sparse);
  ExpectValid(s, n, n, full);
  EXPECT_NEAR(s.TotalCost, itk::SolveDenseAssignment(n, n, priced).TotalCost, 1e-9);
  EXPECT_GE(s.TotalCost, itk::SolveDenseAssignment(n, n, full).TotalCost - 1e-12);
}

TEST(SparseAssignment, BadInput)
{
  itk::SparseCosts blocked; // two rows that both only reach column 0
  blocked.Offsets = { 0, 1, 2 };
  blocked.Columns = { 0, 0 };
  blocked.Costs = { 1.0, 2.0 };
  UnionOfSpheresTest::ExpectThrowNaming<std::domain_error>(
    [&] { static_cast<void>(itk::SolveSparseAssignment(2, 3, blocked)); },
    "SolveSparseAssignment: the candidate edges admit no assignment of row");
  itk::SparseCosts outOfRange;
  outOfRange.Offsets = { 0, 1 };
  outOfRange.Columns = { 5 };
  outOfRange.Costs = { 1.0 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SolveSparseAssignment(1, 2, outOfRange)); },
    "SolveSparseAssignment: column index out of range or non-finite cost");
  itk::SparseCosts malformed;
  malformed.Offsets = { 0, 2 };
  malformed.Columns = { 0 };
  malformed.Costs = { 1.0 };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SolveSparseAssignment(1, 2, malformed)); },
    "SolveSparseAssignment: malformed edge lists");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SolveSparseAssignment(3, 2, malformed)); },
    "SolveSparseAssignment: more rows than columns");
}
