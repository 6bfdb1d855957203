// The shipped rockfill dam (benchmarks.md §1) end to end at the coarse CI spacing: `isph compare`
// runs the FE reference and the particle solver from the FE state to steady state and compares them
// (docs/validation.md §6). Acceptance of issue 10: P1–P4 within 5 % of H1 of the FE heads (the
// tolerance of benchmarks.md §7), the inflow within 1 % of q over the steady window and the outflow
// balancing it within 2 % (each up to the resolution of counting whole particles in the window),
// the fluid-volume bookkeeping closed to round-off.
#include <cmath>

#include <gtest/gtest.h>

#include "isph/app/exit_codes.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/setup/seepage_start.hpp"
#include "tests/app/cli_driver.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {
namespace {

namespace fs = std::filesystem;
using testing_support::fresh_directory;
using testing_support::read_json;
using testing_support::run_isph;

TEST(RockfillDam, CoarseRunFromTheSeepageStateAgreesWithTheReference) {
  const fs::path out = fresh_directory("rockfill_compare");
  // d_0 = 0.04 m; a 5 s steady window with 3 mm tolerance: the coarse run's heads scatter by ±1–4 cm
  // between records, and 5 s windows of them settle to a few mm (measured: steady at t = 24 s).
  const auto r = run_isph({"compare", std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml", "-o", out.string(),
                           "--set", "isph.particle_spacing=0.04", "--set", "isph.initial_state=seepage", "--set",
                           "isph.steady_state.window=5", "--set", "isph.steady_state.tolerance=0.003", "--set",
                           "isph.end_time=60", "--set", "isph.output_interval=1", "--progress", "0"});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  const nlohmann::json c = read_json(out / "comparison.json");
  ASSERT_TRUE(c["steady"].get<bool>()) << c.dump(2);
  EXPECT_LE(c["max_probe_difference_relative_to_H1"].get<double>(), 0.05) << c.dump(2);
  // The discharges count whole particles over the 5 s window: the inflow arrives in columns of
  // m = 4 particles of V_0 = 0.0016 m² (one every 0.25 s), so counting resolves it to m V_0 / W =
  // 1.3e-3 m²/s (5 % of q) on top of the 1 % asked; the outflow leaves particle by particle (V_0 / W).
  const double q = c["q"].get<double>(), V0 = 0.04 * 0.04, W = 5.0, column = 4 * V0 / W;
  const double in = c["isph_discharge_in"].get<double>(), out_q = c["isph_discharge_out"].get<double>();
  EXPECT_NEAR(in, q, 0.01 * q + column);
  EXPECT_NEAR(out_q, in, 0.02 * in + column + V0 / W);
  const nlohmann::json s = read_json(out / "isph" / "summary.json");
  EXPECT_EQ(s["status"], "steady");
  // in − out − change in the domain: the round-off of Σ φ V over ~2 000 particles of O(1e-3) m²
  EXPECT_LT(std::abs(s["open_boundaries"]["volume_balance"].get<double>()), 1e-11);
  for (const char *f : {"report.md", "compare.csv", "base_profile.png", "phreatic_line.png", "probes_time_series.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  fs::remove_all(out);
}

}  // namespace
}  // namespace isph

namespace isph {
namespace {

// The protection layer runs 3 s from the FE state at d_0 = 0.04 m (every shipped case is a
// regression test). The water keeps entering and leaving, the bookkeeping closes, and the heads at
// the transducers stay within 10 % of H1 of the FE state they started from (a start that blew up
// or drained would leave that band within a second; measured 6.0 % at P4 with the case's density
// relaxation).
void expect_short_run_holds_the_seepage_state(const std::string &name, const std::vector<std::string> &extra) {
  const fs::path out = fresh_directory("short_" + name);
  std::vector<std::string> a{"compare", std::string(ISPH_SOURCE_DIR) + "/cases/" + name + "/case.yaml", "-o", out.string(),
                             "--set", "isph.particle_spacing=0.04", "--set", "isph.initial_state=seepage", "--set",
                             "isph.end_time=3", "--set", "isph.output_interval=0.5", "--set",
                             "isph.steady_state.window=1", "--progress", "0", "--tolerance", "0.1"};
  a.insert(a.end(), extra.begin(), extra.end());
  const auto r = run_isph(a);
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  const nlohmann::json s = read_json(out / "isph" / "summary.json");
  EXPECT_GT(s["open_boundaries"]["particles_entered"].get<int>(), 0);
  EXPECT_GT(s["open_boundaries"]["particles_left"].get<int>(), 0);
  EXPECT_LT(std::abs(s["open_boundaries"]["volume_balance"].get<double>()), 1e-11);
  const nlohmann::json c = read_json(out / "comparison.json");
  EXPECT_LE(c["max_probe_difference_relative_to_H1"].get<double>(), 0.1) << c.dump(2);
  fs::remove_all(out);
}

// The drain case (n_w2 = 0.8) runs to steady state and agrees within the 5 % of H1 of benchmarks.md
// §7. A 3 s run no longer tells whether the FE state holds: with the density relaxation of the
// case, P1 first rises by up to 11 % of H1 (t = 2–4 s) and is back within 1 % by t ≈ 30 s
// (docs/validation.md §6.5). Measured: steady (5 s / 3 mm) at t = 13.1 s, P1–P4 within 3.5 %.
TEST(RockfillDamDrain, CoarseRunFromTheSeepageStateAgreesWithTheReference) {
  const fs::path out = fresh_directory("rockfill_drain_compare");
  const auto r = run_isph({"compare", std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam_drain/case.yaml", "-o",
                           out.string(), "--set", "isph.particle_spacing=0.04", "--set", "isph.initial_state=seepage",
                           "--set", "isph.steady_state.window=5", "--set", "isph.steady_state.tolerance=0.003", "--set",
                           "isph.end_time=90", "--set", "isph.output_interval=1", "--progress", "0"});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  const nlohmann::json c = read_json(out / "comparison.json");
  ASSERT_TRUE(c["steady"].get<bool>()) << c.dump(2);
  EXPECT_LE(c["max_probe_difference_relative_to_H1"].get<double>(), 0.05) << c.dump(2);
  const nlohmann::json s = read_json(out / "isph" / "summary.json");
  EXPECT_LT(std::abs(s["open_boundaries"]["volume_balance"].get<double>()), 1e-11);
  fs::remove_all(out);
}

TEST(RockfillProtectionLayer, ShortRunFromTheSeepageStateHoldsIt) {
  expect_short_run_holds_the_seepage_state("rockfill_protection_layer", {});
}

// The FE solve of a seepage start used to leave the OpenMP team at one thread, so a caller that set
// the team size before it (isph_bench) stepped on one thread whatever it had asked for.
TEST(SeepageStart, LeavesTheOpenMpTeamSizeAsItFoundIt) {
#ifdef _OPENMP
  const Case c = load_case(std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml",
                           {"isph.particle_spacing=0.04", "isph.initial_state=seepage"});
  const int before = omp_get_max_threads();
  omp_set_num_threads(3);
  (void)make_seepage_start(c, nullptr);
  EXPECT_EQ(omp_get_max_threads(), 3);
  omp_set_num_threads(before);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

}  // namespace
}  // namespace isph
