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
#ifndef itkUnionOfSpheresAssignment_h
#define itkUnionOfSpheresAssignment_h

#include "UnionOfSpheresExport.h"
#include "itkIntTypes.h"
#include <vector>

namespace itk
{

/** \brief An optimal assignment: the column of every row, and the total cost.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT Assignment
{
  /** The column assigned to each row. */
  std::vector<SizeValueType> ColumnOfRow{};
  /** Sum of the costs of the assigned entries. */
  double TotalCost{ 0.0 };
  /** Dual potentials v of the columns: cost(i, j) - u(i) - v(j) >= 0 on every edge, with
   * u(i) = cost(i, ColumnOfRow[i]) - v(ColumnOfRow[i]). */
  std::vector<double> ColumnPotentials{};
};

/** \brief Exact minimum-cost assignment of every row to a distinct column (rows <= columns).
 *
 * `cost` is row-major, rows x columns, finite. Shortest augmenting paths with dual potentials
 * (the Jonker-Volgenant family): a greedy start and augmenting row reduction, then one Dijkstra
 * search over the columns per free row. Square problems above 128 x 128 are solved by pricing
 * first: the sparse solver over each row's 64 cheapest columns, then every entry is priced with
 * the duals; rows with a negative reduced cost get those entries and are solved again from the
 * previous state, until no entry is negative, which proves the result optimal for the matrix. Ties are broken by the
 * lowest index, so the result is deterministic. Throws std::invalid_argument for rows > columns, a cost array of the
 * wrong size, or a non-finite cost. No ITK types are needed to call it.
 */
UnionOfSpheres_EXPORT Assignment
SolveDenseAssignment(SizeValueType rows, SizeValueType columns, const std::vector<double> & cost);

/** \brief Candidate edges of a sparse assignment problem, row by row.
 *
 * The edges of row i are Columns[Offsets[i] .. Offsets[i+1]) with the same range of Costs.
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheres_EXPORT SparseCosts
{
  /** Where each row's edges start in Columns and Costs; rows + 1 entries, the last the number of
   * edges. */
  std::vector<SizeValueType> Offsets{};
  /** The column of each edge. */
  std::vector<SizeValueType> Columns{};
  /** The cost of each edge (finite). */
  std::vector<double> Costs{};
};

/** \brief Exact minimum-cost assignment of every row to a distinct column over candidate edges.
 *
 * The optimum among assignments that use only the given edges (rows <= columns). Successive
 * shortest augmenting paths with column potentials, each a Dijkstra search with a binary heap over
 * the edges it reaches; rows start at their cheapest free column. Memory is linear in the number of
 * edges: 50,000 x 50,000 with 16 candidates each takes seconds and tens of MB. Ties are broken by
 * the lowest index, so the result is deterministic.
 *
 * Throws std::domain_error when the edges admit no assignment of every row (give more candidates,
 * for example twice as many nearest neighbours, and call again), and std::invalid_argument for
 * rows > columns, malformed offsets, a column index out of range or a non-finite cost.
 */
UnionOfSpheres_EXPORT Assignment
SolveSparseAssignment(SizeValueType rows, SizeValueType columns, const SparseCosts & costs);

} // end namespace itk

#endif
