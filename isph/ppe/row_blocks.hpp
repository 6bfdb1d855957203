#pragma once
// Rows split into one contiguous block per OpenMP thread, and sums over them formed block by block
// and added in block order: the same result for the same thread count, run after run (an OpenMP
// `reduction(+)` adds the threads' parts in whatever order they finish). Vectors shorter than
// `parallel_rows` stay on one thread: a fork costs more than their work.
#include <algorithm>
#include <array>
#include <omp.h>

namespace isph::row_blocks {

inline constexpr int parallel_rows = 2048;
inline constexpr int max_blocks = 64;

/// The number of blocks n rows are split into (1 below `parallel_rows`).
inline int blocks_for(int n) { return n < parallel_rows ? 1 : std::min(omp_get_max_threads(), max_blocks); }

inline int block_begin(int n, int block, int blocks) {
  return static_cast<int>(static_cast<long long>(n) * block / blocks);
}

/// Calls body(block, blocks) once per block of n rows, each on a thread of its own; the body may
/// hold `#pragma omp barrier`s (one block: a team of one, where they are no-ops). Call it outside
/// any parallel region: one block runs on the caller without a region of its own, so its barriers
/// would bind to an enclosing one and deadlock (docs/performance.md, "Stop 35").
template <class Body>
void in_blocks(int n, Body &&body) {
  const int blocks = blocks_for(n);
  if (blocks == 1) {
    body(0, 1);
    return;
  }
#pragma omp parallel num_threads(blocks)
  body(omp_get_thread_num(), omp_get_num_threads());
}

/// Calls body(begin, end) on each block of [0, n), the blocks on threads of their own.
template <class Body>
void for_each_block(int n, Body &&body) {
  in_blocks(n, [&](int t, int T) { body(block_begin(n, t, T), block_begin(n, t + 1, T)); });
}

/// K sums over [0, n): body(begin, end) returns a block's K partial sums, added in block order.
template <int K, class Body>
std::array<double, K> sum_blocks(int n, Body &&body) {
  const int blocks = blocks_for(n);
  if (blocks == 1) return body(0, n);
  struct alignas(64) Partial {
    std::array<double, K> sums{};
  };
  std::array<Partial, max_blocks> partial{};
  int used = 1;
#pragma omp parallel num_threads(blocks)
  {
    const int t = omp_get_thread_num(), T = omp_get_num_threads();
#pragma omp single nowait
    used = T;
    partial[t].sums = body(block_begin(n, t, T), block_begin(n, t + 1, T));
  }
  std::array<double, K> total = partial[0].sums;
  for (int t = 1; t < used; ++t)
    for (int k = 0; k < K; ++k) total[k] += partial[t].sums[k];
  return total;
}

}  // namespace isph::row_blocks
