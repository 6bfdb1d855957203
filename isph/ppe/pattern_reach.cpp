#include "isph/ppe/pattern_reach.hpp"

#include <algorithm>
#include <array>

#include "isph/ppe/row_blocks.hpp"

namespace isph {

namespace {

// A row's mark: not reached, reached with its columns still to follow, or followed.
constexpr std::uint8_t unreached = 0, to_follow = 1, followed = 2;

// On several threads a sweep may mark a row of another thread's block while that thread reads or
// follows it: marks only ever rise (unreached → to_follow → followed, or a followed row marked to
// follow again, which follows it once more), so no reach is lost and the closure is the same.
// Relaxed atomic byte accesses make that sharing defined; on x86 they are plain moves.
std::uint8_t load(const std::uint8_t *mark, int r) { return __atomic_load_n(mark + r, __ATOMIC_RELAXED); }
void store(std::uint8_t *mark, int r, std::uint8_t m) { __atomic_store_n(mark + r, m, __ATOMIC_RELAXED); }

/// Follows, in one direction of the row order, every row of [begin, end) marked to follow: rows it
/// marks ahead of the sweep are followed in the same sweep. Returns whether it followed any.
template <bool forward>
bool sweep(const CsrMatrix &A, std::uint8_t *mark, int begin, int end) {
  const int *offsets = A.row_offsets.data(), *columns = A.columns.data();
  bool any = false;
  for (int n = 0; n < end - begin; ++n) {
    const int r = forward ? begin + n : end - 1 - n;
    if (load(mark, r) != to_follow) continue;
    store(mark, r, followed);
    any = true;
    for (int k = offsets[r]; k < offsets[r + 1]; ++k)
      if (load(mark, columns[k]) == unreached) store(mark, columns[k], to_follow);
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
// per reversal of its direction in the row order, which the spatial order keeps few. On several
// threads each sweeps its own block of rows, and a sweep ends when no block followed anything. The
// rows still to follow after a few sweeps (an unusual order) are followed from the stack.
void close_reached(const CsrMatrix &A, std::vector<std::uint8_t> &reached, std::vector<int> &stack) {
  constexpr int max_sweeps = 6;
  std::uint8_t *mark = reached.data();
  bool pending = true;
  std::array<bool, row_blocks::max_blocks> followed_any{};
  row_blocks::in_blocks(A.rows, [&](int t, int T) {
    const int begin = row_blocks::block_begin(A.rows, t, T), end = row_blocks::block_begin(A.rows, t + 1, T);
    for (int s = 0; s < max_sweeps; ++s) {
      followed_any[t] = s % 2 == 0 ? sweep<true>(A, mark, begin, end) : sweep<false>(A, mark, begin, end);
#pragma omp barrier
      const bool any = std::any_of(followed_any.begin(), followed_any.begin() + T, [](bool b) { return b; });
#pragma omp barrier
      if (!any) {
        if (t == 0) pending = false;
        break;
      }
    }
  });
  stack.clear();
  for (int r = 0; r < A.rows; ++r) {
    if (pending && mark[r] == to_follow) stack.push_back(r);
    mark[r] = mark[r] != unreached;
  }
  follow_from(A, reached, stack);
}

}  // namespace isph
