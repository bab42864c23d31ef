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
#include <stdexcept>

namespace itk
{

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
  for (const double c : cost)
  {
    if (!std::isfinite(c))
    {
      throw std::invalid_argument("SolveDenseAssignment: costs must be finite");
    }
  }
  constexpr SizeValueType none = std::numeric_limits<SizeValueType>::max();
  constexpr double        infinity = std::numeric_limits<double>::infinity();

  // Column potentials v; a row's potential is implicit: cost to its column minus that column's v.
  // Reduced costs cost(i, j) - u(i) - v(j) stay >= 0, so each search is a Dijkstra.
  std::vector<double>        v(columns, 0.0);
  std::vector<SizeValueType> rowOfColumn(columns, none);
  std::vector<SizeValueType> columnOfRow(rows, none);
  std::vector<double>        distance(columns);
  std::vector<SizeValueType> predecessorRow(columns);
  std::vector<SizeValueType> scannedColumns;
  scannedColumns.reserve(columns);

  // Square problems: column reduction (v = column minima) and assignment of each column to its
  // minimising row where that row is still free; reduced costs stay >= 0 and are 0 on these
  // pairs. It assigns most rows before any search. (Not for rows < columns: an unassigned
  // column's potential must stay 0.)
  if (rows == columns)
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

  std::vector<SizeValueType> unscanned(columns);
  for (SizeValueType start = 0; start < rows; ++start)
  {
    if (columnOfRow[start] != none)
    {
      continue;
    }
    scannedColumns.clear();
    const double * c = cost.data() + start * columns;
    for (SizeValueType j = 0; j < columns; ++j)
    {
      distance[j] = c[j] - v[j];
      predecessorRow[j] = start;
    }
    std::iota(unscanned.begin(), unscanned.end(), SizeValueType{ 0 });
    SizeValueType numberOfUnscanned = columns;
    SizeValueType freeColumn = none;
    while (freeColumn == none)
    {
      // The nearest unscanned column (lowest index on ties), removed from the unscanned list.
      SizeValueType at = 0;
      for (SizeValueType k = 1; k < numberOfUnscanned; ++k)
      {
        const SizeValueType j = unscanned[k];
        const SizeValueType b = unscanned[at];
        if (distance[j] < distance[b] || (distance[j] == distance[b] && j < b))
        {
          at = k;
        }
      }
      const SizeValueType nearest = unscanned[at];
      unscanned[at] = unscanned[--numberOfUnscanned];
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
      for (SizeValueType k = 0; k < numberOfUnscanned; ++k)
      {
        const SizeValueType j = unscanned[k];
        const double        d = base + ci[j] - v[j];
        if (d < distance[j])
        {
          distance[j] = d;
          predecessorRow[j] = i;
        }
      }
    }
    // Keep reduced costs >= 0 and make them 0 along the path.
    const double pathLength = distance[freeColumn];
    for (const SizeValueType j : scannedColumns)
    {
      v[j] += distance[j] - pathLength;
    }
    // Augment: every row on the path moves to the next column.
    SizeValueType j = freeColumn;
    SizeValueType i = none;
    do
    {
      i = predecessorRow[j];
      rowOfColumn[j] = i;
      std::swap(j, columnOfRow[i]);
    } while (i != start);
  }

  Assignment result;
  result.ColumnOfRow = std::move(columnOfRow);
  for (SizeValueType i = 0; i < rows; ++i)
  {
    result.TotalCost += cost[i * columns + result.ColumnOfRow[i]];
  }
  return result;
}

} // end namespace itk
