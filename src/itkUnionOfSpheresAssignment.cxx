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
#include "itkUnionOfSpheresAssignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <string>
#include <stdexcept>

namespace itk
{

namespace
{
constexpr SizeValueType none = std::numeric_limits<SizeValueType>::max();
constexpr double        infinity = std::numeric_limits<double>::infinity();

/** Augmenting row reduction (Jonker & Volgenant, 1987), two passes, shared by both solvers: a free
 * row takes the column of its least reduced cost and lowers that column's potential by the gap to
 * its second least, displacing the row that held it. Reduced costs stay >= 0 (the row's own
 * potential becomes the second least), only assigned columns' potentials move, and most rows are
 * placed without a search. `forEachEdge(i, visit)` calls visit(column, cost) for row i's edges.
 * Returns the rows still free, in increasing order. */
template <typename TForEachEdge>
std::vector<SizeValueType>
ReduceRows(SizeValueType rows, TForEachEdge forEachEdge, std::vector<double> & v,
           std::vector<SizeValueType> & rowOfColumn, std::vector<SizeValueType> & columnOfRow,
           std::vector<double> & assignedCost)
{
  std::vector<SizeValueType> freeRows;
  for (SizeValueType i = 0; i < rows; ++i)
  {
    if (columnOfRow[i] == none)
    {
      freeRows.push_back(i);
    }
  }
  for (int pass = 0; pass < 2 && !freeRows.empty(); ++pass)
  {
    std::vector<SizeValueType> nextFree;
    SizeValueType              k = 0;
    SizeValueType              budget = 8 * (freeRows.size() + 16); // guards against float cycling
    while (k < freeRows.size() && budget-- > 0)
    {
      const SizeValueType i = freeRows[k++];
      // The least and second least reduced costs, on distinct columns (lowest index on ties).
      double        u1 = infinity;
      double        u2 = infinity;
      SizeValueType j1 = none;
      SizeValueType j2 = none;
      double        c1 = 0.0;
      double        c2 = 0.0;
      forEachEdge(i, [&](SizeValueType j, double c) {
        const double h = c - v[j];
        if (j == j1)
        {
          if (h < u1)
          {
            u1 = h;
            c1 = c;
          }
        }
        else if (h < u1 || (h == u1 && j < j1))
        {
          u2 = u1;
          j2 = j1;
          c2 = c1;
          u1 = h;
          j1 = j;
          c1 = c;
        }
        else if (h < u2 || (h == u2 && j < j2))
        {
          u2 = h;
          j2 = j;
          c2 = c;
        }
      });
      if (j2 == none)
      {
        nextFree.push_back(i); // one column only: leave it to the shortest-path search
        continue;
      }
      SizeValueType displaced = rowOfColumn[j1];
      if (u1 < u2)
      {
        v[j1] -= u2 - u1;
      }
      else if (displaced != none)
      {
        j1 = j2;
        c1 = c2;
        displaced = rowOfColumn[j1];
      }
      if (displaced != none)
      {
        columnOfRow[displaced] = none;
      }
      columnOfRow[i] = j1;
      rowOfColumn[j1] = i;
      assignedCost[i] = c1;
      if (displaced != none)
      {
        if (u1 < u2)
        {
          freeRows[--k] = displaced;
        }
        else
        {
          nextFree.push_back(displaced);
        }
      }
    }
    nextFree.insert(nextFree.end(), freeRows.begin() + k, freeRows.end());
    std::sort(nextFree.begin(), nextFree.end());
    freeRows = std::move(nextFree);
  }
  return freeRows;
}

/** The end of a shortest-path search from free row `start` that reached free column `freeColumn`:
 * potentials of the scanned columns move so reduced costs stay >= 0 and are 0 along the path, then
 * every row on the path moves to the next column (`onMove(row, column)` is told of each move). */
template <typename TOnMove>
void
AugmentAlongPath(SizeValueType start, SizeValueType freeColumn, const std::vector<double> & distance,
                 const std::vector<SizeValueType> & scannedColumns, const std::vector<SizeValueType> & predecessorRow,
                 std::vector<double> & v, std::vector<SizeValueType> & rowOfColumn,
                 std::vector<SizeValueType> & columnOfRow, TOnMove onMove)
{
  const double pathLength = distance[freeColumn];
  for (const SizeValueType j : scannedColumns)
  {
    v[j] += distance[j] - pathLength;
  }
  SizeValueType j = freeColumn;
  SizeValueType i = none;
  do
  {
    i = predecessorRow[j];
    rowOfColumn[j] = i;
    onMove(i, j);
    std::swap(j, columnOfRow[i]);
  } while (i != start);
}


/** Dense shortest augmenting paths (see SolveDenseAssignment()). */
Assignment
SolveDenseByShortestPaths(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost)
{
  // Column potentials v; a row's potential is implicit: cost to its column minus that column's v.
  // Reduced costs cost(i, j) - u(i) - v(j) stay >= 0, so each search is a Dijkstra.
  std::vector<double>        v(columns, 0.0);
  std::vector<SizeValueType> rowOfColumn(columns, none);
  std::vector<SizeValueType> columnOfRow(rows, none);
  std::vector<double>        assignedCost(rows, 0.0);
  std::vector<double>        distance(columns);
  std::vector<SizeValueType> predecessorRow(columns);
  std::vector<SizeValueType> scannedColumns;
  scannedColumns.reserve(columns);

  // A start that places most rows before any search, keeping reduced costs >= 0 and 0 on the
  // placed pairs. Square problems: column reduction (v = column minima), each column to its
  // minimising row where that row is free. With rows < columns an unassigned column's potential
  // must stay 0, so instead each row takes its cheapest column where that is free (v = 0).
  if (rows < columns)
  {
    for (SizeValueType i = 0; i < rows; ++i)
    {
      const auto          first = cost.begin() + i * columns;
      const SizeValueType j = std::min_element(first, first + columns) - first;
      if (rowOfColumn[j] == none)
      {
        columnOfRow[i] = j;
        rowOfColumn[j] = i;
      }
    }
  }
  else
  {
    for (SizeValueType j = 0; j < columns; ++j)
    {
      SizeValueType best = 0;
      for (SizeValueType i = 1; i < rows; ++i)
      {
        if (cost[i * columns + j] < cost[best * columns + j])
        {
          best = i;
        }
      }
      v[j] = cost[best * columns + j];
      if (columnOfRow[best] == none)
      {
        columnOfRow[best] = j;
        rowOfColumn[j] = best;
      }
    }
  }

  for (SizeValueType i = 0; i < rows; ++i)
  {
    if (columnOfRow[i] != none)
    {
      assignedCost[i] = cost[i * columns + columnOfRow[i]];
    }
  }
  const std::vector<SizeValueType> freeRows = ReduceRows(
    rows,
    [&cost, columns](SizeValueType i, auto visit) {
      const double * c = cost.data() + i * columns;
      for (SizeValueType j = 0; j < columns; ++j)
      {
        visit(j, c[j]);
      }
    },
    v,
    rowOfColumn,
    columnOfRow,
    assignedCost);

  std::vector<char> scanned(columns);
  for (const SizeValueType start : freeRows)
  {
    scannedColumns.clear();
    // One sequential pass per step both relaxes through the last row reached and finds the
    // nearest unscanned column (lowest index on ties).
    const double * c = cost.data() + start * columns;
    SizeValueType  nearest = 0;
    for (SizeValueType j = 0; j < columns; ++j)
    {
      distance[j] = c[j] - v[j];
      predecessorRow[j] = start;
      scanned[j] = 0;
      if (distance[j] < distance[nearest])
      {
        nearest = j;
      }
    }
    SizeValueType freeColumn = none;
    while (freeColumn == none)
    {
      scanned[nearest] = 1;
      scannedColumns.push_back(nearest);
      if (rowOfColumn[nearest] == none)
      {
        freeColumn = nearest;
        break;
      }
      // Continue through the row assigned to it.
      const SizeValueType i = rowOfColumn[nearest];
      const double *      ci = cost.data() + i * columns;
      const double        base = distance[nearest] - (ci[nearest] - v[nearest]);
      double              best = infinity;
      for (SizeValueType j = 0; j < columns; ++j)
      {
        if (scanned[j])
        {
          continue;
        }
        const double d = base + ci[j] - v[j];
        if (d < distance[j])
        {
          distance[j] = d;
          predecessorRow[j] = i;
        }
        if (distance[j] < best)
        {
          best = distance[j];
          nearest = j;
        }
      }
    }
    AugmentAlongPath(start,
                     freeColumn,
                     distance,
                     scannedColumns,
                     predecessorRow,
                     v,
                     rowOfColumn,
                     columnOfRow,
                     [](SizeValueType, SizeValueType) {});
  }

  Assignment result;
  result.ColumnOfRow = std::move(columnOfRow);
  result.ColumnPotentials = std::move(v);
  for (SizeValueType i = 0; i < rows; ++i)
  {
    result.TotalCost += cost[i * columns + result.ColumnOfRow[i]];
  }
  return result;
}

/** The cheapest of row i's edges to column j (infinity if there is none). */
double
CheapestEdge(const SparseCosts & costs, SizeValueType i, SizeValueType j)
{
  double cheapest = infinity;
  for (SizeValueType e = costs.Offsets[i]; e < costs.Offsets[i + 1]; ++e)
  {
    if (costs.Columns[e] == j)
    {
      cheapest = std::min(cheapest, costs.Costs[e]);
    }
  }
  return cheapest;
}

Assignment
SolveSparse(SizeValueType rows, SizeValueType columns, const SparseCosts & costs, const Assignment * previous)
{
  if (rows > columns)
  {
    throw std::invalid_argument("SolveSparseAssignment: more rows than columns");
  }
  if (costs.Offsets.size() != rows + 1 || costs.Offsets.front() != 0 || costs.Offsets.back() != costs.Columns.size() ||
      costs.Columns.size() != costs.Costs.size() || !std::is_sorted(costs.Offsets.begin(), costs.Offsets.end()))
  {
    throw std::invalid_argument("SolveSparseAssignment: malformed edge lists");
  }
  for (SizeValueType e = 0; e < costs.Columns.size(); ++e)
  {
    if (costs.Columns[e] >= columns || !std::isfinite(costs.Costs[e]))
    {
      throw std::invalid_argument("SolveSparseAssignment: column index out of range or non-finite cost");
    }
  }
  std::vector<double>        v(columns, 0.0);
  std::vector<SizeValueType> rowOfColumn(columns, none);
  std::vector<SizeValueType> columnOfRow(rows, none);
  std::vector<double>        assignedCost(rows, 0.0);

  if (previous)
  {
    if (rows != columns || previous->ColumnOfRow.size() != rows || previous->ColumnPotentials.size() != columns)
    {
      throw std::invalid_argument("SolveSparseAssignment: the previous state does not fit this square problem");
    }
    v = previous->ColumnPotentials;
    for (SizeValueType i = 0; i < rows; ++i)
    {
      const SizeValueType j = previous->ColumnOfRow[i];
      if (j == none)
      {
        continue;
      }
      assignedCost[i] = CheapestEdge(costs, i, j);
      if (j >= columns || rowOfColumn[j] != none || assignedCost[i] == infinity)
      {
        throw std::invalid_argument("SolveSparseAssignment: the previous assignment is not one of these edges");
      }
      columnOfRow[i] = j;
      rowOfColumn[j] = i;
    }
  }
  else
  {
    // Rows take their cheapest column where it is free: with v = 0, row minima keep every reduced
    // cost >= 0, and most rows are placed before any search.
    for (SizeValueType i = 0; i < rows; ++i)
    {
      SizeValueType best = none;
      for (SizeValueType e = costs.Offsets[i]; e < costs.Offsets[i + 1]; ++e)
      {
        if (best == none || costs.Costs[e] < costs.Costs[best] ||
            (costs.Costs[e] == costs.Costs[best] && costs.Columns[e] < costs.Columns[best]))
        {
          best = e;
        }
      }
      if (best != none && rowOfColumn[costs.Columns[best]] == none)
      {
        columnOfRow[i] = costs.Columns[best];
        rowOfColumn[costs.Columns[best]] = i;
        assignedCost[i] = costs.Costs[best];
      }
    }
  }

  const std::vector<SizeValueType> freeRows = ReduceRows(
    rows,
    [&costs](SizeValueType i, auto visit) {
      for (SizeValueType e = costs.Offsets[i]; e < costs.Offsets[i + 1]; ++e)
      {
        visit(costs.Columns[e], costs.Costs[e]);
      }
    },
    v,
    rowOfColumn,
    columnOfRow,
    assignedCost);

  // Per-search state, reset only where a search touched it.
  std::vector<double>        distance(columns, infinity);
  std::vector<SizeValueType> predecessorRow(columns, none);
  std::vector<char>          done(columns, 0);
  std::vector<SizeValueType> touched;
  std::vector<SizeValueType> scannedColumns;
  using Entry = std::pair<double, SizeValueType>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;

  for (const SizeValueType start : freeRows)
  {
    const auto relax = [&](SizeValueType row, double base) {
      for (SizeValueType e = costs.Offsets[row]; e < costs.Offsets[row + 1]; ++e)
      {
        const SizeValueType j = costs.Columns[e];
        const double        d = base + costs.Costs[e] - v[j];
        if (!done[j] && d < distance[j])
        {
          if (distance[j] == infinity)
          {
            touched.push_back(j);
          }
          distance[j] = d;
          predecessorRow[j] = row;
          heap.emplace(d, j);
        }
      }
    };
    relax(start, 0.0);
    SizeValueType freeColumn = none;
    while (!heap.empty())
    {
      const auto [d, j] = heap.top();
      heap.pop();
      if (done[j] || d > distance[j])
      {
        continue;
      }
      done[j] = 1;
      scannedColumns.push_back(j);
      if (rowOfColumn[j] == none)
      {
        freeColumn = j;
        break;
      }
      const SizeValueType i = rowOfColumn[j];
      relax(i, d - (assignedCost[i] - v[j]));
    }
    if (freeColumn == none)
    {
      throw std::domain_error("SolveSparseAssignment: the candidate edges admit no assignment of row " +
                              std::to_string(start) + " (and every row before it)");
    }
    // Each moved row keeps the cost of its new column (the cheapest edge to it).
    AugmentAlongPath(start,
                     freeColumn,
                     distance,
                     scannedColumns,
                     predecessorRow,
                     v,
                     rowOfColumn,
                     columnOfRow,
                     [&](SizeValueType i, SizeValueType j) { assignedCost[i] = CheapestEdge(costs, i, j); });

    for (const SizeValueType t : touched)
    {
      distance[t] = infinity;
      predecessorRow[t] = none;
      done[t] = 0;
    }
    touched.clear();
    scannedColumns.clear();
    heap = {};
  }

  Assignment result;
  result.ColumnOfRow = std::move(columnOfRow);
  result.ColumnPotentials = std::move(v);
  for (SizeValueType r = 0; r < rows; ++r)
  {
    result.TotalCost += assignedCost[r];
  }
  return result;
}
} // namespace

Assignment
SolveSparseAssignment(SizeValueType rows, SizeValueType columns, const SparseCosts & costs)
{
  return SolveSparse(rows, columns, costs, nullptr);
}

Assignment
SolveSparseAssignment(SizeValueType rows, SizeValueType columns, const SparseCosts & costs, const Assignment & previous)
{
  return SolveSparse(rows, columns, costs, &previous);
}

Assignment
SolveDenseAssignment(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost)
{
  if (rows > columns)
  {
    throw std::invalid_argument("SolveDenseAssignment: more rows than columns");
  }
  if (cost.size() != rows * columns)
  {
    throw std::invalid_argument("SolveDenseAssignment: cost array is not rows x columns");
  }
  double largest = 0.0;
  for (const double c : cost)
  {
    if (!std::isfinite(c))
    {
      throw std::invalid_argument("SolveDenseAssignment: costs must be finite");
    }
    largest = std::max(largest, std::abs(c));
  }
  // 64 candidates leave almost no row to reprice on geometric costs (16 left 78% at n = 5000).
  constexpr SizeValueType candidatesPerRow = 64;
  if (rows != columns || columns <= 2 * candidatesPerRow)
  {
    return SolveDenseByShortestPaths(rows, columns, cost);
  }

  // Pricing: start from each row's cheapest columns and column i (so an assignment exists).
  std::vector<std::vector<SizeValueType>> candidates(rows);
  std::vector<SizeValueType>              order(columns);
  for (SizeValueType i = 0; i < rows; ++i)
  {
    const double * c = cost.data() + i * columns;
    std::iota(order.begin(), order.end(), SizeValueType{ 0 });
    std::nth_element(order.begin(),
                     order.begin() + candidatesPerRow,
                     order.end(),
                     [c](SizeValueType p, SizeValueType q) { return c[p] < c[q] || (c[p] == c[q] && p < q); });
    candidates[i].assign(order.begin(), order.begin() + candidatesPerRow);
    candidates[i].push_back(i);
  }
  // Reduced costs above -tolerance are rounding, not a better assignment.
  const double tolerance = 1e-12 * std::max(1.0, largest);
  Assignment   result;
  bool         solved = false;
  for (int round = 0; round < 16; ++round)
  {
    SparseCosts edges;
    edges.Offsets.push_back(0);
    for (SizeValueType i = 0; i < rows; ++i)
    {
      std::sort(candidates[i].begin(), candidates[i].end());
      candidates[i].erase(std::unique(candidates[i].begin(), candidates[i].end()), candidates[i].end());
      for (const SizeValueType j : candidates[i])
      {
        edges.Columns.push_back(j);
        edges.Costs.push_back(cost[i * columns + j]);
      }
      edges.Offsets.push_back(edges.Columns.size());
    }
    result = solved ? SolveSparse(rows, columns, edges, &result) : SolveSparse(rows, columns, edges, nullptr);
    solved = true;
    // Price every entry; a row with a negative reduced cost gets those entries and starts free.
    const auto & v = result.ColumnPotentials;
    bool         optimal = true;
    for (SizeValueType i = 0; i < rows; ++i)
    {
      const double * c = cost.data() + i * columns;
      const double   u = c[result.ColumnOfRow[i]] - v[result.ColumnOfRow[i]];
      bool           violated = false;
      for (SizeValueType j = 0; j < columns; ++j)
      {
        if (c[j] - u - v[j] < -tolerance)
        {
          candidates[i].push_back(j);
          violated = true;
        }
      }
      if (violated)
      {
        result.ColumnOfRow[i] = none;
        optimal = false;
      }
    }
    if (optimal)
    {
      result.TotalCost = 0.0;
      for (SizeValueType i = 0; i < rows; ++i)
      {
        result.TotalCost += cost[i * columns + result.ColumnOfRow[i]];
      }
      return result;
    }
  }
  return SolveDenseByShortestPaths(rows, columns, cost);
}

} // end namespace itk
