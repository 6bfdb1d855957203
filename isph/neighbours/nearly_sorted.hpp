#pragma once
// Sorting what arrives nearly sorted: a neighbour list gathered cell by cell in key order after a
// re-sort by key, a PPE row gathered from such a list. An insertion sort does that in about one
// pass; a range with many descents (many inversions) goes to std::sort.
#include <algorithm>
#include <iterator>

namespace isph {

/// Sorts [first, last) ascending: by insertion if it has at most `max_descents` adjacent descents,
/// by std::sort otherwise (the same result where the elements are distinct).
template <typename It>
void sort_nearly_sorted(It first, It last, int max_descents) {
  int descents = 0;
  for (It k = first; k != last && std::next(k) != last && descents <= max_descents; ++k) descents += *std::next(k) < *k;
  if (descents == 0) return;
  if (descents > max_descents) return std::sort(first, last);
  for (It k = first; k != last; ++k) {
    auto e = std::move(*k);
    It m = k;
    for (; m != first && e < *std::prev(m); --m) *m = std::move(*std::prev(m));
    *m = std::move(e);
  }
}

}  // namespace isph
