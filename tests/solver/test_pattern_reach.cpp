// close_reached (ppe/pattern_reach.hpp) must mark exactly the connected components of the marked
// rows, whatever the row order: compared with a breadth-first search on random symmetric patterns
// (points in clusters, linked within a radius as particles are) in spatial and in shuffled order,
// and on paths that run against the sweeps' order.
#include <algorithm>
#include <numeric>
#include <queue>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "isph/ppe/pattern_reach.hpp"
#include "isph/ppe/row_blocks.hpp"

namespace isph {
namespace {

CsrMatrix pattern_of(const std::vector<std::vector<int>> &adjacency) {
  CsrMatrix A;
  A.rows = static_cast<int>(adjacency.size());
  A.row_offsets.assign(1, 0);
  for (const auto &row : adjacency) {
    A.columns.insert(A.columns.end(), row.begin(), row.end());
    A.row_offsets.push_back(static_cast<int>(A.columns.size()));
  }
  A.values.assign(A.columns.size(), 1.0);
  return A;
}

std::vector<std::uint8_t> breadth_first(const std::vector<std::vector<int>> &adjacency, std::vector<std::uint8_t> mark) {
  std::queue<int> q;
  for (int r = 0; r < static_cast<int>(mark.size()); ++r)
    if (mark[r]) q.push(r);
  while (!q.empty()) {
    const int r = q.front();
    q.pop();
    for (const int c : adjacency[r])
      if (!mark[c]) mark[c] = 1, q.push(c);
  }
  return mark;
}

/// Points in `clusters` separated discs, linked (both ways, and to themselves) within `radius`;
/// numbered by x (a spatial order) or shuffled.
std::vector<std::vector<int>> clustered_pattern(int clusters, int per_cluster, bool shuffled, std::mt19937 &rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::pair<double, double>> x;
  for (int c = 0; c < clusters; ++c)
    for (int k = 0; k < per_cluster; ++k) x.emplace_back(3.0 * c + unit(rng), unit(rng));
  std::sort(x.begin(), x.end());
  if (shuffled) std::shuffle(x.begin(), x.end(), rng);
  const double radius = 0.12;
  std::vector<std::vector<int>> adjacency(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double dx = x[i].first - x[j].first, dy = x[i].second - x[j].second;
      if (dx * dx + dy * dy < radius * radius) adjacency[i].push_back(static_cast<int>(j));
    }
  return adjacency;
}

/// One trial: a clustered pattern with `marks` random rows marked, closed by close_reached. Success
/// when it marks what a breadth-first search marks and leaves the stack empty; `partly_reached`
/// counts the trials where some rows stay unreached.
::testing::AssertionResult closes_as_breadth_first(int clusters, int per_cluster, int marks, bool shuffled,
                                                   std::mt19937 &rng, int &partly_reached) {
  const auto adjacency = clustered_pattern(clusters, per_cluster, shuffled, rng);
  const CsrMatrix A = pattern_of(adjacency);
  std::vector<std::uint8_t> mark(A.rows, 0);
  std::uniform_int_distribution<int> row(0, A.rows - 1);
  for (int k = 0; k < marks; ++k) mark[row(rng)] = 1;
  const std::vector<std::uint8_t> expected = breadth_first(adjacency, mark);
  std::vector<int> stack;
  close_reached(A, mark, stack);
  partly_reached += std::count(expected.begin(), expected.end(), 0) > 0;
  if (mark != expected) return ::testing::AssertionFailure() << "not the breadth-first search's marks";
  if (!stack.empty()) return ::testing::AssertionFailure() << "the stack is not empty";
  return ::testing::AssertionSuccess();
}

TEST(PatternReach, MarksTheComponentsOfTheMarkedRowsInAnyRowOrder) {
  std::mt19937 rng(11);
  int partly_reached = 0;
  for (const bool shuffled : {false, true})
    for (int trial = 0; trial < 20; ++trial)
      ASSERT_TRUE(closes_as_breadth_first(4, 150, 3, shuffled, rng, partly_reached))
          << (shuffled ? "shuffled" : "spatial") << " trial " << trial;
  EXPECT_GT(partly_reached, 10);  // some rows stay unreached: the components matter
}

/// A path through n rows visiting them in `order`, each linked to itself and its path neighbours.
std::vector<std::vector<int>> path_through(const std::vector<int> &order) {
  const int n = static_cast<int>(order.size());
  std::vector<std::vector<int>> adjacency(n);
  for (int k = 0; k < n; ++k) {
    for (int m = std::max(0, k - 1); m <= std::min(n - 1, k + 1); ++m) adjacency[order[k]].push_back(order[m]);
    std::sort(adjacency[order[k]].begin(), adjacency[order[k]].end());
  }
  return adjacency;
}

TEST(PatternReach, FollowsPathsAgainstTheRowOrder) {
  const int n = 1000;
  std::vector<int> straight(n), zigzag;
  std::iota(straight.begin(), straight.end(), 0);
  for (int k = 0; k < n / 2; ++k) zigzag.push_back(k), zigzag.push_back(n - 1 - k);
  // The straight path marked at its last row is reached against the first sweep; the zigzag,
  // marked at its start, reverses direction at every step, beyond what the sweeps follow.
  for (const auto &[order, start] : {std::pair{straight, n - 1}, std::pair{zigzag, 0}}) {
    const CsrMatrix A = pattern_of(path_through(order));
    std::vector<std::uint8_t> mark(n, 0);
    mark[start] = 1;
    std::vector<int> stack;
    close_reached(A, mark, stack);
    EXPECT_EQ(mark, std::vector<std::uint8_t>(n, 1)) << "from row " << start;
  }

  const CsrMatrix A = pattern_of(path_through(straight));
  std::vector<std::uint8_t> from_middle(n, 0);
  from_middle[n / 2] = 1;
  std::vector<int> stack(1, n / 2);
  follow_from(A, from_middle, stack);
  EXPECT_EQ(std::count(from_middle.begin(), from_middle.end(), 1), n);
  EXPECT_TRUE(stack.empty());
}

// On two threads each sweeps its block, marking rows of the other's as it goes: the same components,
// on patterns large enough to be split (clusters across the blocks' boundary, spatial and
// shuffled), and on a path that crosses the boundary against the first sweep.
TEST(PatternReach, TwoThreadsMarkTheSameComponents) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  int team = 0;
#pragma omp parallel
#pragma omp single
  team = omp_get_num_threads();
  std::mt19937 rng(5);
  int partly_reached = 0;
  for (const bool shuffled : {false, true})
    for (int trial = 0; trial < 4; ++trial)  // 4 800 rows: two blocks of at least parallel_rows
      EXPECT_TRUE(closes_as_breadth_first(8, 600, 4, shuffled, rng, partly_reached))
          << (shuffled ? "shuffled" : "spatial") << " trial " << trial;
  std::vector<int> straight(6000);
  std::iota(straight.begin(), straight.end(), 0);
  const CsrMatrix path = pattern_of(path_through(straight));
  std::vector<std::uint8_t> mark(path.rows, 0);
  mark[path.rows - 1] = 1;
  std::vector<int> stack;
  close_reached(path, mark, stack);
  omp_set_num_threads(threads);
  ASSERT_EQ(team, 2) << "the runtime did not grant two threads";
  EXPECT_EQ(mark, std::vector<std::uint8_t>(path.rows, 1));
  EXPECT_GT(partly_reached, 2);
  static_assert(8 * 600 >= 2 * row_blocks::parallel_rows, "the pattern must make two blocks");
}

}  // namespace
}  // namespace isph
