// The cell-list neighbour search against brute force, with and without periodicity, and the
// Verlet upkeep (partial refreshes between full builds) against the pairs it must never miss.
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "isph/neighbours/nearly_sorted.hpp"
#include "isph/neighbours/neighbour_list.hpp"
#include "isph/neighbours/neighbour_search.hpp"
#include "solver_fixture.hpp"

namespace isph {
namespace {

std::vector<Vec2> random_points(std::size_t n, const Box<2> &box, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(box.min.x(), box.max.x()), uy(box.min.y(), box.max.y());
  std::vector<Vec2> p(n);
  for (auto &x : p) x = Vec2(ux(rng), uy(rng));
  return p;
}

void expect_matches_brute_force(bool periodic) {
  const Box<2> box{Vec2(-1.0, 0.0), Vec2(2.0, 1.5)};
  const double radius = 0.17;
  const CellGrid<2> grid(box, radius, {periodic, false});
  const std::vector<Vec2> x = random_points(1500, box, periodic ? 7 : 3);
  std::vector<std::uint8_t> wanted(x.size(), 1);
  for (std::size_t i = 0; i < x.size(); i += 5) wanted[i] = 0;
  NeighbourList<2> list;
  list.build(grid, x, wanted, radius);
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::set<std::uint32_t> expected;
    if (wanted[i])
      for (std::size_t j = 0; j < x.size(); ++j) {
        Vec2 r = x[j] - x[i];
        if (periodic) r.x() -= 3.0 * std::round(r.x() / 3.0);
        if (j != i && r.norm() < radius) expected.insert(static_cast<std::uint32_t>(j));
      }
    const std::vector<std::uint32_t> got(list.begin(i), list.end(i));
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
    EXPECT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected) << "particle " << i;
    EXPECT_EQ(got.size(), expected.size());
  }
}

TEST(NeighbourList, MatchesBruteForce) { expect_matches_brute_force(false); }
TEST(NeighbourList, MatchesBruteForceWhenPeriodic) { expect_matches_brute_force(true); }

// The order of a re-sort: by Morton key, the members first (then the others, by key too), a
// permutation; an index for queries only leaves the others out.
TEST(CellIndex, OrderFollowsTheMortonKeyMembersFirst) {
  const Box<2> box{Vec2(0, 0), Vec2(1, 1)};
  const CellGrid<2> grid(box, 0.1, {false, false});
  const std::vector<Vec2> x = random_points(400, box, 11);
  std::vector<std::uint8_t> member(x.size(), 1);
  for (std::size_t i = 0; i < x.size(); i += 3) member[i] = 0;
  CellIndex<2> cells;
  cells.build(grid, x, &member);
  std::vector<std::uint32_t> order = cells.order();
  const std::vector<std::uint32_t> resort = order;
  ASSERT_EQ(order.size(), x.size());
  const std::size_t members = static_cast<std::size_t>(std::count(member.begin(), member.end(), 1));
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(member[order[k]], k < members ? 1 : 0) << k;
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (k == members) continue;  // from the last member to the first other
    EXPECT_LE(grid.key(x[order[k - 1]]), grid.key(x[order[k]]));
  }
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], k);
  cells.build(grid, x, &member, false);
  ASSERT_EQ(cells.order().size(), members);
  for (std::size_t k = 0; k < members; ++k) EXPECT_EQ(cells.order()[k], resort[k]);
}

// Cells overlapping the box x ± r, for radii from below a cell to several cells, also where a
// periodic direction is only three cells long (the box then spans every cell once).
TEST(CellIndex, ForEachWithinFindsEveryParticleInTheRadiusOnce) {
  const Box<2> box{Vec2(-1.0, 0.0), Vec2(2.0, 1.5)};
  for (const bool periodic : {false, true}) {
    const CellGrid<2> grid(box, periodic ? 1.0 : 0.17, {periodic, false});
    const std::vector<Vec2> x = random_points(800, box, 5);
    CellIndex<2> cells;
    cells.build(grid, x);
    for (const double radius : {0.05, 0.17, 0.3, 1.2, 1.6}) {
      for (std::size_t i = 0; i < x.size(); i += 7) {
        std::vector<std::uint32_t> seen;
        cells.for_each_within(grid, x[i], radius, [&](std::uint32_t j) { seen.push_back(j); });
        std::sort(seen.begin(), seen.end());
        EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "a cell visited twice";
        for (std::size_t j = 0; j < x.size(); ++j) {
          if (grid.displacement(x[i], x[j]).norm() >= radius) continue;
          EXPECT_TRUE(std::binary_search(seen.begin(), seen.end(), static_cast<std::uint32_t>(j)))
              << "periodic " << periodic << " radius " << radius << ": " << j << " near " << i;
        }
      }
    }
  }
}

// The invariant of the Verlet upkeep (neighbour_search.hpp): after every update each list holds,
// in ascending order, every particle within the kernel support. The water shears (alternate
// columns slide up and down, so neighbours approach each other by up to a skin before a full build
// is due) while kicks of several times half the skin hit a few particles every few updates, as a
// free overfall's fast particles do: both kinds of update, partial refreshes and full builds, run.
/// Moves the fluid of a still case for 150 updates and calls check(update) after each: alternate
/// columns of spacing d slide up and down at 0.01–0.05 skins an update, and every third update two
/// particles are kicked 1.5 skins; positions stay in `box`. Returns the refreshes and full builds.
template <typename Check>
std::array<int, 2> shear_and_kick(const StepContext<2> &context, ParticleSet<2> &p, NeighbourSearch<2> &search,
                                  double d, const Box<2> &box, Check &&check) {
  search.update(context, p, false);
  const double skin = context.search_radius - context.kernel.support();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> slide(p.size());
  std::vector<std::size_t> fluid;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long column = std::lround(p.position[i].x() / d);
    const double speed = 0.01 + 0.04 * std::fmod(0.618 * static_cast<double>(column), 1.0);
    slide[i] = (column % 2 ? speed : -speed) * skin;
    if (p.kind[i] == ParticleKind::fluid) fluid.push_back(i);
  }
  std::array<int, 2> counts{0, 0};
  for (int update = 0; update < 150; ++update) {
    for (const std::size_t i : fluid) p.position[i].y() += slide[i];
    if (update % 3 == 1)
      for (int kick = 0; kick < 2; ++kick) p.position[fluid[rng() % fluid.size()]] += 1.5 * skin * Vec2(unit(rng), unit(rng));
    for (const std::size_t i : fluid) p.position[i] = p.position[i].cwiseMax(box.min).cwiseMin(box.max);
    const auto u = search.update(context, p, false);
    counts[0] += u.refreshed;
    counts[1] += u.rebuilt && !u.refreshed;
    check(update);
  }
  return counts;
}

/// Asserts that `list` holds for particle i, in strictly ascending order and without i, every
/// particle j with `candidate(j)` within the support.
template <typename Candidate>
void expect_lists_the_support(const StepContext<2> &context, const ParticleSet<2> &p, const NeighbourList<2> &list,
                              std::size_t i, Candidate &&candidate, int update) {
  const std::vector<std::uint32_t> got(list.begin(i), list.end(i));
  ASSERT_TRUE(std::adjacent_find(got.begin(), got.end(), std::greater_equal<>()) == got.end())
      << "not strictly ascending: particle " << i;
  ASSERT_FALSE(std::binary_search(got.begin(), got.end(), static_cast<std::uint32_t>(i))) << "lists itself: " << i;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j == i || !candidate(j)) continue;
    if (context.grid.displacement(p.position[i], p.position[j]).norm() >= context.kernel.support()) continue;
    ASSERT_TRUE(std::binary_search(got.begin(), got.end(), static_cast<std::uint32_t>(j)))
        << "update " << update << ": " << j << " within the support of " << i << " is not listed";
  }
}

TEST(NeighbourSearch, RefreshesKeepEveryPairWithinTheSupport) {
  const double d = 0.02;
  testing_support::SolverRun run(testing_support::tank_case(0.6, 0.3, d));
  const StepContext<2> context(run.c);
  ParticleSet<2> p = run.particles();
  NeighbourSearch<2> search;
  auto listed_by_all = [&](std::size_t j) { return p.kind[j] == ParticleKind::fluid || is_boundary(p.kind[j]); };
  const auto [refreshes, builds] =
      shear_and_kick(context, p, search, d, Box<2>{Vec2(0.0, 0.0), Vec2(0.6, 0.3)}, [&](int update) {
        for (std::size_t i = 0; i < p.size(); ++i)
          if (listed_by_all(i)) expect_lists_the_support(context, p, search.all(), i, listed_by_all, update);
      });
  EXPECT_GT(refreshes, 40);  // measured 122 refreshes, 13 full builds
  EXPECT_GT(builds, 3);
}

// With `isph.skeleton_sums: direct` the fluid particles also list the skeleton points, separately.
// The skeleton never moves, so a refresh renews only the moved particles' own skeleton lists.
TEST(NeighbourSearch, RefreshesKeepEverySkeletonPointWithinTheSupport) {
  const double d = 0.025;
  testing_support::SolverRun run(
      testing_support::read_text(std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml"),
      {"isph.skeleton_sums=direct", "isph.particle_spacing=" + std::to_string(d)});
  const StepContext<2> context(run.c);
  ParticleSet<2> p = run.particles();
  NeighbourSearch<2> search;
  auto skeleton_point = [&](std::size_t j) { return p.kind[j] == ParticleKind::skeleton; };
  std::size_t points = 0;
  for (std::size_t j = 0; j < p.size(); ++j) points += skeleton_point(j);
  ASSERT_GT(points, 300u);  // 3 816
  const auto [refreshes, builds] =
      shear_and_kick(context, p, search, d, Box<2>{Vec2(0.0, 0.0), Vec2(1.0, 0.6)}, [&](int update) {
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.kind[i] == ParticleKind::fluid)
            expect_lists_the_support(context, p, search.skeleton(), i, skeleton_point, update);
      });
  EXPECT_GT(refreshes, 40);  // measured 94 refreshes, 19 full builds
  EXPECT_GT(builds, 3);
}

/// Three fluid particles of a still tank, to be placed above its water, and the search over them.
struct ThreeAboveTheWater {
  testing_support::SolverRun run{testing_support::tank_case(0.6, 0.3, 0.02)};
  const StepContext<2> context{run.c};
  ParticleSet<2> p = run.particles();
  const double support = context.kernel.support(), skin = context.search_radius - support;
  std::array<std::size_t, 3> particle{};
  NeighbourSearch<2> search;

  ThreeAboveTheWater() {
    std::size_t found = 0;
    for (std::size_t n = 0; n < p.size() && found < 3; ++n)
      if (p.kind[n] == ParticleKind::fluid) particle[found++] = n;
  }
  bool update() { return search.update(context, p, false).refreshed; }
  bool listed(std::size_t a, std::size_t b) const {
    return std::binary_search(search.all().begin(a), search.all().end(a), static_cast<std::uint32_t>(b));
  }
};

// The case the renewal radius (support + 2 skins) is for: a list renewed because a moved particle
// came near, kept afterwards, must still hold a neighbour that was nearly two skins beyond the
// support at the renewal and then closed in while neither moved half a skin from where it was at
// the build. Three particles above the water: i, j just inside i's search radius, and k, which a
// kick marks as moved next to i and then takes far away.
TEST(NeighbourSearch, ARenewedListHoldsPairsClosingInByTwoSkins) {
  ThreeAboveTheWater t;
  auto &p = t.p;
  const double support = t.support, skin = t.skin;
  const std::size_t i = t.particle[0], j = t.particle[1], k = t.particle[2];
  const Vec2 at_i(0.3, 0.6), ex(1.0, 0.0);
  p.position[i] = at_i;
  p.position[j] = at_i + (support + 0.95 * skin) * ex;
  p.position[k] = at_i - 0.9 * support * ex;
  t.update();
  // Apart by 0.98 skin, each just under half a skin from the build; k kicked: i's list is renewed.
  p.position[i] -= 0.49 * skin * ex;
  p.position[j] += 0.49 * skin * ex;
  p.position[k] += 0.6 * skin * Vec2(0.0, -1.0);
  ASSERT_TRUE(t.update());
  // Together by 1.96 skin: within the support now, and nothing near i has moved.
  p.position[i] += 0.98 * skin * ex;
  p.position[j] -= 0.98 * skin * ex;
  p.position[k] = Vec2(0.05, 0.75);
  ASSERT_LT((p.position[j] - p.position[i]).norm(), support);
  ASSERT_TRUE(t.update());
  EXPECT_TRUE(t.listed(i, j));
  EXPECT_TRUE(t.listed(j, i));
}

// A mark lasts until the next full build, even after the particle has come back within half a
// skin of where it was: j, marked, goes out of reach while k's list is renewed (a kick next to k)
// and returns; k's renewed list has never seen it, and only j's mark gets k's list renewed again.
TEST(NeighbourSearch, AMarkLastsUntilTheNextBuild) {
  ThreeAboveTheWater t;
  auto &p = t.p;
  const double support = t.support, skin = t.skin;
  const std::size_t k = t.particle[0], j = t.particle[1], m = t.particle[2];
  const Vec2 at_k(0.3, 0.6), ex(1.0, 0.0), ey(0.0, 1.0);
  p.position[k] = at_k;
  p.position[j] = at_k + (support + 0.85 * skin) * ex;
  p.position[m] = at_k - 0.9 * support * ex;
  t.update();
  p.position[j] += 3.0 * skin * ex;  // j marked, beyond support + 2 skins of k
  p.position[m] += 0.6 * skin * ey;  // m marked next to k: k's list renewed without j
  ASSERT_TRUE(t.update());
  ASSERT_FALSE(t.listed(k, j));
  p.position[j] -= 3.45 * skin * ex;  // back, 0.45 skin from its build position; k 0.45 skin the other way
  p.position[k] += 0.45 * skin * ex;
  p.position[m] = Vec2(0.05, 0.75);
  ASSERT_LT((p.position[j] - p.position[k]).norm(), support);
  ASSERT_TRUE(t.update());
  EXPECT_TRUE(t.listed(k, j));
}

// The refresh on the threads (above the size at which its loops run in parallel) and across a
// periodic boundary, against brute force: random points, most drifting, a few jumping.
TEST(NeighbourList, RefreshOnThreadsAndAcrossAPeriodicBoundaryListsEveryPair) {
  const Box<2> box{Vec2(0.0, 0.0), Vec2(3.0, 1.5)};
  const double support = 0.05, skin = 0.005, radius = support + skin;
  const CellGrid<2> grid(box, radius, {true, false});
  std::vector<Vec2> x = random_points(9000, box, 23);
  const std::vector<std::uint8_t> wanted(x.size(), 1);
  NeighbourList<2> list;
  list.build(grid, x, wanted, radius);
  std::vector<std::uint8_t> moved(x.size(), 0);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int refreshes = 0;
  for (int update = 0; update < 6; ++update) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] += (i % 97 == 0 ? 1.2 : 0.06) * skin * Vec2(unit(rng), unit(rng));
      x[i] = grid.wrap(x[i]);
      x[i].y() = std::clamp(x[i].y(), 0.0, 1.5);
    }
    list.mark_moved(grid, x, 0.5 * skin, moved);
    refreshes += list.refresh(grid, x, wanted, support + 2.0 * skin, &wanted, moved, support, x.size() / 2);
    CellIndex<2> cells;
    cells.build(grid, x);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::vector<std::uint32_t> got(list.begin(i), list.end(i));
      ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
      cells.for_each_within(grid, x[i], support, [&](std::uint32_t j) {
        if (j == i || grid.displacement(x[i], x[j]).norm() >= support) return;
        ASSERT_TRUE(std::binary_search(got.begin(), got.end(), j)) << "update " << update << ": " << j << " near " << i;
      });
    }
  }
  EXPECT_EQ(refreshes, 6);
}

// Nearly sorted ranges (a few elements out of place) and shuffled ones: the same as std::sort,
// whichever way the descents send them.
TEST(NearlySorted, SortsAsStdSortDoes) {
  std::mt19937 rng(3);
  for (const int swaps : {0, 1, 3, 8, 40}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<std::uint32_t> v(1 + rng() % 80);
      for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<std::uint32_t>(3 * k);
      for (int s = 0; s < swaps; ++s) std::swap(v[rng() % v.size()], v[rng() % v.size()]);
      std::vector<std::uint32_t> expected = v;
      std::sort(expected.begin(), expected.end());
      sort_nearly_sorted(v.begin(), v.end(), 8);
      EXPECT_EQ(v, expected) << swaps << " swaps";
    }
  }
  std::vector<std::uint32_t> empty;
  sort_nearly_sorted(empty.begin(), empty.end(), 8);
  EXPECT_TRUE(empty.empty());
}

TEST(CellGrid, PeriodicDisplacementAndWrap) {
  const CellGrid<2> grid(Box<2>{Vec2(0, 0), Vec2(1, 1)}, 0.2, {true, false});
  EXPECT_NEAR(grid.displacement(Vec2(0.95, 0.5), Vec2(0.05, 0.5)).x(), 0.1, 1e-15);
  EXPECT_NEAR(grid.wrap(Vec2(1.25, 0.3)).x(), 0.25, 1e-15);
  EXPECT_NEAR(grid.wrap(Vec2(-0.25, 0.3)).x(), 0.75, 1e-15);
  EXPECT_NEAR(grid.wrap(Vec2(-0.25, 0.3)).y(), 0.3, 0.0);
}

// The minimum image rounds with round_half_away, a call-free std::round: it must be std::round to the
// bit, halves (away from zero), signed zeros, the last double below a half and the integers beyond
// 2^52 included, or the periodic pair loops would change.
TEST(CellGrid, RoundHalfAwayIsStdRoundToTheBit) {
  std::vector<double> t = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994,
                           std::nextafter(0.5, 1.0), std::nextafter(-0.5, -1.0), 1e-300, -1e-300, 0.3, -0.3,
                           0x1p52 - 0.5, -(0x1p52 - 0.5), 0x1p52, 0x1p53 + 2.0, -1e300,
                           std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 100000; ++k) t.push_back(u(rng));
  for (int k = -40; k <= 40; ++k) t.push_back(0.25 * k);
  for (const double x : t) {
    const double a = round_half_away(x), b = std::round(x);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << x;
  }
  EXPECT_TRUE(std::isnan(round_half_away(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace isph
