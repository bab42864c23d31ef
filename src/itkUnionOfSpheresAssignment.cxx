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

/** What both solvers keep: column potentials V (a row's potential is implicit: the cost to its
 * column minus that column's V; reduced costs cost(i, j) - u(i) - V(j) stay >= 0, so each search is
 * a Dijkstra), the assignment both ways, and each row's assigned cost. */
struct DualState
{
  DualState(SizeValueType rows, SizeValueType columns)
    : V(columns, 0.0)
    , RowOfColumn(columns, none)
    , ColumnOfRow(rows, none)
    , AssignedCost(rows, 0.0)
  {}

  void
  Assign(SizeValueType row, SizeValueType column, double cost)
  {
    ColumnOfRow[row] = column;
    RowOfColumn[column] = row;
    AssignedCost[row] = cost;
  }

  std::vector<double>        V;
  std::vector<SizeValueType> RowOfColumn;
  std::vector<SizeValueType> ColumnOfRow;
  std::vector<double>        AssignedCost;
};

/** A row's least and second least reduced costs, on distinct columns (lowest index on ties), with
 * their costs. */
struct LeastTwoColumns
{
  double        Least{ infinity };
  double        Second{ infinity };
  SizeValueType LeastColumn{ none };
  SizeValueType SecondColumn{ none };
  double        LeastCost{ 0.0 };
  double        SecondCost{ 0.0 };

  /** Takes column j, of cost c and reduced cost h, into account. */
  void
  Offer(SizeValueType j, double c, double h)
  {
    if (j == LeastColumn)
    {
      if (h < Least)
      {
        Least = h;
        LeastCost = c;
      }
    }
    else if (h < Least || (h == Least && j < LeastColumn))
    {
      Second = Least;
      SecondColumn = LeastColumn;
      SecondCost = LeastCost;
      Least = h;
      LeastColumn = j;
      LeastCost = c;
    }
    else if (h < Second || (h == Second && j < SecondColumn))
    {
      Second = h;
      SecondColumn = j;
      SecondCost = c;
    }
  }
};

/** Augmenting row reduction (Jonker & Volgenant, 1987), two passes, shared by both solvers: a free
 * row takes the column of its least reduced cost and lowers that column's potential by the gap to
 * its second least, displacing the row that held it. Reduced costs stay >= 0 (the row's own
 * potential becomes the second least), only assigned columns' potentials move, and most rows are
 * placed without a search. `forEachEdge(i, visit)` calls visit(column, cost) for row i's edges.
 * Returns the rows still free, in increasing order. */
template <typename TForEachEdge>
std::vector<SizeValueType>
ReduceRows(TForEachEdge forEachEdge, DualState & state)
{
  std::vector<SizeValueType> freeRows;
  for (SizeValueType i = 0; i < state.ColumnOfRow.size(); ++i)
  {
    if (state.ColumnOfRow[i] == none)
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
      LeastTwoColumns     least;
      forEachEdge(i, [&](SizeValueType j, double c) { least.Offer(j, c, c - state.V[j]); });
      if (least.SecondColumn == none)
      {
        nextFree.push_back(i); // one column only: leave it to the shortest-path search
        continue;
      }
      const bool    gap = least.Least < least.Second;
      SizeValueType column = least.LeastColumn;
      double        cost = least.LeastCost;
      SizeValueType displaced = state.RowOfColumn[column];
      if (gap)
      {
        state.V[column] -= least.Second - least.Least;
      }
      else if (displaced != none)
      {
        column = least.SecondColumn;
        cost = least.SecondCost;
        displaced = state.RowOfColumn[column];
      }
      if (displaced != none)
      {
        state.ColumnOfRow[displaced] = none;
      }
      state.Assign(i, column, cost);
      if (displaced != none)
      {
        if (gap)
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
                 DualState & state, TOnMove onMove)
{
  const double pathLength = distance[freeColumn];
  for (const SizeValueType j : scannedColumns)
  {
    state.V[j] += distance[j] - pathLength;
  }
  SizeValueType j = freeColumn;
  SizeValueType i = none;
  do
  {
    i = predecessorRow[j];
    state.RowOfColumn[j] = i;
    onMove(i, j);
    std::swap(j, state.ColumnOfRow[i]);
  } while (i != start);
}

/** A start that places most rows before any search, keeping reduced costs >= 0 and 0 on the placed
 * pairs. Square problems: column reduction (V = column minima), each column to its minimising row
 * where that row is free. With rows < columns an unassigned column's potential must stay 0, so
 * instead each row takes its cheapest column where that is free (V = 0). */
void
StartDense(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost, DualState & state)
{
  if (rows < columns)
  {
    for (SizeValueType i = 0; i < rows; ++i)
    {
      const auto          first = cost.begin() + i * columns;
      const SizeValueType j = std::min_element(first, first + columns) - first;
      if (state.RowOfColumn[j] == none)
      {
        state.Assign(i, j, cost[i * columns + j]);
      }
    }
    return;
  }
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
    state.V[j] = cost[best * columns + j];
    if (state.ColumnOfRow[best] == none)
    {
      state.Assign(best, j, cost[best * columns + j]);
    }
  }
}

/** One dense shortest-path search from free row `start`: returns the free column it reaches, with
 * the distances, predecessors and scanned columns AugmentAlongPath() takes. One sequential pass per
 * step both relaxes through the last row reached and finds the nearest unscanned column (lowest
 * index on ties). */
SizeValueType
DenseShortestPath(SizeValueType start, SizeValueType columns, const std::vector<double> & cost, const DualState & state,
                  std::vector<double> & distance, std::vector<SizeValueType> & predecessorRow,
                  std::vector<char> & scanned, std::vector<SizeValueType> & scannedColumns)
{
  scannedColumns.clear();
  const double * c = cost.data() + start * columns;
  SizeValueType  nearest = 0;
  for (SizeValueType j = 0; j < columns; ++j)
  {
    distance[j] = c[j] - state.V[j];
    predecessorRow[j] = start;
    scanned[j] = 0;
    if (distance[j] < distance[nearest])
    {
      nearest = j;
    }
  }
  while (true)
  {
    scanned[nearest] = 1;
    scannedColumns.push_back(nearest);
    if (state.RowOfColumn[nearest] == none)
    {
      return nearest;
    }
    // Continue through the row assigned to it.
    const SizeValueType i = state.RowOfColumn[nearest];
    const double *      ci = cost.data() + i * columns;
    const double        base = distance[nearest] - (ci[nearest] - state.V[nearest]);
    double              best = infinity;
    for (SizeValueType j = 0; j < columns; ++j)
    {
      if (scanned[j])
      {
        continue;
      }
      const double d = base + ci[j] - state.V[j];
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
}

/** Dense shortest augmenting paths (see SolveDenseAssignment()). */
Assignment
SolveDenseByShortestPaths(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost)
{
  DualState state(rows, columns);
  StartDense(rows, columns, cost, state);
  const std::vector<SizeValueType> freeRows = ReduceRows(
    [&cost, columns](SizeValueType i, auto visit) {
      const double * c = cost.data() + i * columns;
      for (SizeValueType j = 0; j < columns; ++j)
      {
        visit(j, c[j]);
      }
    },
    state);

  std::vector<double>        distance(columns);
  std::vector<SizeValueType> predecessorRow(columns);
  std::vector<char>          scanned(columns);
  std::vector<SizeValueType> scannedColumns;
  scannedColumns.reserve(columns);
  for (const SizeValueType start : freeRows)
  {
    const SizeValueType freeColumn =
      DenseShortestPath(start, columns, cost, state, distance, predecessorRow, scanned, scannedColumns);
    AugmentAlongPath(
      start, freeColumn, distance, scannedColumns, predecessorRow, state, [](SizeValueType, SizeValueType) {});
  }

  Assignment result;
  result.ColumnOfRow = std::move(state.ColumnOfRow);
  result.ColumnPotentials = std::move(state.V);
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

void
CheckSparseCosts(SizeValueType rows, SizeValueType columns, const SparseCosts & costs)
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
}

/** Resumes from a previous assignment and its potentials (a square problem whose edges include
 * the previous pairs), or, without one, lets rows take their cheapest column where it is free:
 * with V = 0, row minima keep every reduced cost >= 0, and most rows are placed before any search. */
void
StartSparse(SizeValueType rows, SizeValueType columns, const SparseCosts & costs, const Assignment * previous,
            DualState & state)
{
  if (previous)
  {
    if (rows != columns || previous->ColumnOfRow.size() != rows || previous->ColumnPotentials.size() != columns)
    {
      throw std::invalid_argument("SolveSparseAssignment: the previous state does not fit this square problem");
    }
    state.V = previous->ColumnPotentials;
    for (SizeValueType i = 0; i < rows; ++i)
    {
      const SizeValueType j = previous->ColumnOfRow[i];
      if (j == none)
      {
        continue;
      }
      const double cost = CheapestEdge(costs, i, j);
      if (j >= columns || state.RowOfColumn[j] != none || cost == infinity)
      {
        throw std::invalid_argument("SolveSparseAssignment: the previous assignment is not one of these edges");
      }
      state.Assign(i, j, cost);
    }
    return;
  }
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
    if (best != none && state.RowOfColumn[costs.Columns[best]] == none)
    {
      state.Assign(i, costs.Columns[best], costs.Costs[best]);
    }
  }
}

/** Sparse shortest augmenting paths with a heap; its per-search state is reset only where a search
 * touched it, so a search costs what it visits. */
class SparsePathSearch
{
public:
  SparsePathSearch(const SparseCosts & costs, SizeValueType columns)
    : m_Costs(costs)
    , m_Distance(columns, infinity)
    , m_PredecessorRow(columns, none)
    , m_Done(columns, 0)
  {}

  /** Moves free row `start` into the assignment along a shortest path to a free column. Each moved
   * row keeps the cost of its new column (the cheapest edge to it). Throws std::domain_error if the
   * edges leave no free column reachable. */
  void
  Augment(SizeValueType start, DualState & state)
  {
    Relax(start, 0.0, state);
    SizeValueType freeColumn = none;
    while (!m_Heap.empty())
    {
      const auto [d, j] = m_Heap.top();
      m_Heap.pop();
      if (m_Done[j] || d > m_Distance[j])
      {
        continue;
      }
      m_Done[j] = 1;
      m_ScannedColumns.push_back(j);
      if (state.RowOfColumn[j] == none)
      {
        freeColumn = j;
        break;
      }
      const SizeValueType i = state.RowOfColumn[j];
      Relax(i, d - (state.AssignedCost[i] - state.V[j]), state);
    }
    if (freeColumn == none)
    {
      throw std::domain_error("SolveSparseAssignment: the candidate edges admit no assignment of row " +
                              std::to_string(start) + " (and every row before it)");
    }
    AugmentAlongPath(
      start, freeColumn, m_Distance, m_ScannedColumns, m_PredecessorRow, state, [&](SizeValueType i, SizeValueType j) {
        state.AssignedCost[i] = CheapestEdge(m_Costs, i, j);
      });
    Reset();
  }

private:
  void
  Relax(SizeValueType row, double base, const DualState & state)
  {
    for (SizeValueType e = m_Costs.Offsets[row]; e < m_Costs.Offsets[row + 1]; ++e)
    {
      const SizeValueType j = m_Costs.Columns[e];
      const double        d = base + m_Costs.Costs[e] - state.V[j];
      if (!m_Done[j] && d < m_Distance[j])
      {
        if (m_Distance[j] == infinity)
        {
          m_Touched.push_back(j);
        }
        m_Distance[j] = d;
        m_PredecessorRow[j] = row;
        m_Heap.emplace(d, j);
      }
    }
  }

  void
  Reset()
  {
    for (const SizeValueType t : m_Touched)
    {
      m_Distance[t] = infinity;
      m_PredecessorRow[t] = none;
      m_Done[t] = 0;
    }
    m_Touched.clear();
    m_ScannedColumns.clear();
    m_Heap = {};
  }

  using Entry = std::pair<double, SizeValueType>;
  const SparseCosts &                                                 m_Costs;
  std::vector<double>                                                 m_Distance;
  std::vector<SizeValueType>                                          m_PredecessorRow;
  std::vector<char>                                                   m_Done;
  std::vector<SizeValueType>                                          m_Touched{};
  std::vector<SizeValueType>                                          m_ScannedColumns{};
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> m_Heap{};
};

Assignment
SolveSparse(SizeValueType rows, SizeValueType columns, const SparseCosts & costs, const Assignment * previous)
{
  CheckSparseCosts(rows, columns, costs);
  DualState state(rows, columns);
  StartSparse(rows, columns, costs, previous, state);
  const std::vector<SizeValueType> freeRows = ReduceRows(
    [&costs](SizeValueType i, auto visit) {
      for (SizeValueType e = costs.Offsets[i]; e < costs.Offsets[i + 1]; ++e)
      {
        visit(costs.Columns[e], costs.Costs[e]);
      }
    },
    state);
  SparsePathSearch search(costs, columns);
  for (const SizeValueType start : freeRows)
  {
    search.Augment(start, state);
  }

  Assignment result;
  result.ColumnOfRow = std::move(state.ColumnOfRow);
  result.ColumnPotentials = std::move(state.V);
  for (SizeValueType r = 0; r < rows; ++r)
  {
    result.TotalCost += state.AssignedCost[r];
  }
  return result;
}

/** The largest magnitude of the dense costs; throws unless they are rows x columns, finite, and
 * rows <= columns. */
double
CheckDenseCosts(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost)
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
  return largest;
}

/** Each row's `count` cheapest columns (lowest index on ties) and its own column i, so that an
 * assignment exists among them. */
std::vector<std::vector<SizeValueType>>
CheapestColumns(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost, SizeValueType count)
{
  std::vector<std::vector<SizeValueType>> candidates(rows);
  std::vector<SizeValueType>              order(columns);
  for (SizeValueType i = 0; i < rows; ++i)
  {
    const double * c = cost.data() + i * columns;
    std::iota(order.begin(), order.end(), SizeValueType{ 0 });
    std::nth_element(order.begin(), order.begin() + count, order.end(), [c](SizeValueType p, SizeValueType q) {
      return c[p] < c[q] || (c[p] == c[q] && p < q);
    });
    candidates[i].assign(order.begin(), order.begin() + count);
    candidates[i].push_back(i);
  }
  return candidates;
}

/** The candidates as sparse edges, each row's sorted and without repeats. */
SparseCosts
CandidateEdges(std::vector<std::vector<SizeValueType>> & candidates, SizeValueType columns,
               const std::vector<double> & cost)
{
  SparseCosts edges;
  edges.Offsets.push_back(0);
  for (SizeValueType i = 0; i < candidates.size(); ++i)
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
  return edges;
}

/** Prices every entry against the potentials of `result`: a row with a reduced cost below
 * -tolerance gets those entries as candidates and is set free. Returns whether none had one (the
 * assignment is then optimal over all entries). */
bool
PriceAllEntries(SizeValueType columns, const std::vector<double> & cost, double tolerance, Assignment & result,
                std::vector<std::vector<SizeValueType>> & candidates)
{
  const auto & v = result.ColumnPotentials;
  bool         optimal = true;
  for (SizeValueType i = 0; i < candidates.size(); ++i)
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
  return optimal;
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
  const double largest = CheckDenseCosts(rows, columns, cost);
  // 64 candidates leave almost no row to reprice on geometric costs (16 left 78% at n = 5000).
  constexpr SizeValueType candidatesPerRow = 64;
  if (rows != columns || columns <= 2 * candidatesPerRow)
  {
    return SolveDenseByShortestPaths(rows, columns, cost);
  }
  // Pricing: solve over each row's cheapest columns, then add the entries that would do better,
  // resuming from the last solution, until there are none.
  std::vector<std::vector<SizeValueType>> candidates = CheapestColumns(rows, columns, cost, candidatesPerRow);
  // Reduced costs above -tolerance are rounding, not a better assignment.
  const double tolerance = 1e-12 * std::max(1.0, largest);
  Assignment   result;
  for (int round = 0; round < 16; ++round)
  {
    const SparseCosts edges = CandidateEdges(candidates, columns, cost);
    result = SolveSparse(rows, columns, edges, round > 0 ? &result : nullptr);
    if (PriceAllEntries(columns, cost, tolerance, result, candidates))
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
