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
#ifndef itkUnionOfSpheresIndexLists_h
#define itkUnionOfSpheresIndexLists_h

#include "itkIntTypes.h"
#include <utility>
#include <vector>

namespace itk
{

/** \class UnionOfSpheresIndexLists
 * \brief One list of indices per sphere, stored compactly (offsets into one array).
 *
 * List i is Items[Offsets[i] .. Offsets[i+1]). Used for sphere neighbours and provenance; a
 * million spheres with four neighbours each take 40 MB instead of a million small vectors.
 *
 * \ingroup UnionOfSpheres
 */
struct UnionOfSpheresIndexLists
{
  /** Type of the items (sphere indices). */
  using IndexType = SizeValueType;

  /** Offsets.size() is the number of lists + 1 (or 0 when there are none). */
  std::vector<IndexType> Offsets{};
  /** The items of all lists, list after list. */
  std::vector<IndexType> Items{};

  /** A view of one list, usable in range-for. */
  struct Range
  {
    /**@{*/
    /** The list's first item and one past its last. */
    const IndexType * first;
    const IndexType * last;
    /**@}*/
    /** The list's first item, for range-for. */
    const IndexType *
    begin() const
    {
      return first;
    }
    /** One past the list's last item, for range-for. */
    const IndexType *
    end() const
    {
      return last;
    }
    /** Number of items of the list. */
    SizeValueType
    size() const
    {
      return static_cast<SizeValueType>(last - first);
    }
  };

  /** Number of lists. */
  SizeValueType
  GetNumberOfLists() const
  {
    return Offsets.empty() ? 0 : Offsets.size() - 1;
  }

  /** List i, [0, GetNumberOfLists()). */
  Range
  operator[](SizeValueType i) const
  {
    return Range{ Items.data() + Offsets[i], Items.data() + Offsets[i + 1] };
  }

  /** Start a new (empty) list; items pushed with Append() go to the last list started. */
  void
  StartList()
  {
    if (Offsets.empty())
    {
      Offsets.push_back(0);
    }
    Offsets.push_back(Items.size());
  }
  /** Adds an item to the list last started with StartList(). */
  void
  Append(IndexType item)
  {
    Items.push_back(item);
    ++Offsets.back();
  }

  /** Lists from (list, item) pairs sorted by list; within a list, items keep their order. */
  static UnionOfSpheresIndexLists
  FromSortedPairs(SizeValueType numberOfLists, const std::vector<std::pair<IndexType, IndexType>> & pairs)
  {
    UnionOfSpheresIndexLists lists;
    lists.Offsets.assign(numberOfLists + 1, 0);
    lists.Items.reserve(pairs.size());
    for (const auto & p : pairs)
    {
      ++lists.Offsets[p.first + 1];
      lists.Items.push_back(p.second);
    }
    for (SizeValueType i = 0; i < numberOfLists; ++i)
    {
      lists.Offsets[i + 1] += lists.Offsets[i];
    }
    return lists;
  }

  /** Removes every list. */
  void
  Clear()
  {
    Offsets.clear();
    Items.clear();
  }
};

} // end namespace itk

#endif
