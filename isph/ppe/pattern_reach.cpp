#include "isph/ppe/pattern_reach.hpp"

namespace isph {

namespace {

// A row's mark: not reached, reached with its columns still to follow, or followed.
constexpr std::uint8_t unreached = 0, to_follow = 1, followed = 2;

/// Follows, in one direction of the row order, every row marked to follow: rows it marks ahead of
/// the sweep are followed in the same sweep. Returns whether it followed any.
template <bool forward>
bool sweep(const CsrMatrix &A, std::uint8_t *mark) {
  const int *offsets = A.row_offsets.data(), *columns = A.columns.data();
  bool any = false;
  for (int n = 0; n < A.rows; ++n) {
    const int r = forward ? n : A.rows - 1 - n;
    if (mark[r] != to_follow) continue;
    mark[r] = followed;
    any = true;
    for (int k = offsets[r]; k < offsets[r + 1]; ++k)
      if (mark[columns[k]] == unreached) mark[columns[k]] = to_follow;
  }
  return any;
}

}  // namespace

void follow_from(const CsrMatrix &A, std::vector<std::uint8_t> &reached, std::vector<int> &stack) {
  const int *offsets = A.row_offsets.data(), *columns = A.columns.data();
  std::uint8_t *mark = reached.data();
  while (!stack.empty()) {
    const int r = stack.back();
    stack.pop_back();
    for (int k = offsets[r]; k < offsets[r + 1]; ++k) {
      const int c = columns[k];
      if (!mark[c]) mark[c] = 1, stack.push_back(c);
    }
  }
}

// Sweeps alternate in direction until one follows nothing: a path from an anchor needs one sweep
// per reversal of its direction in the row order, which the spatial order keeps few. The rows
// still to follow after a few sweeps (an unusual order) are followed from the stack.
void close_reached(const CsrMatrix &A, std::vector<std::uint8_t> &reached, std::vector<int> &stack) {
  constexpr int max_sweeps = 6;
  std::uint8_t *mark = reached.data();
  bool pending = true;
  for (int s = 0; pending && s < max_sweeps; ++s) pending = s % 2 == 0 ? sweep<true>(A, mark) : sweep<false>(A, mark);
  stack.clear();
  for (int r = 0; r < A.rows; ++r) {
    if (pending && mark[r] == to_follow) stack.push_back(r);
    mark[r] = mark[r] != unreached;
  }
  follow_from(A, reached, stack);
}

}  // namespace isph
