// Scoring a transient run against measured free-surface profiles (coupling/comparison/
// profile_comparison.hpp, benchmarks.md §3.6) on a short coarse run of the Liu case (d_0 = 0.01 m,
// snapshots every 0.2 s to t = 0.4 s): at t = 0 the run's surface is the laid-out column, 0.24 m
// exactly (24 rows of 0.01 m, the top particle plus half its spacing), so a profile on it scores
// 0 and one 5 mm above it 5 mm; the dam faces are left out within 2h; the digitised t = 0 file
// (0.237 m upstream, 0.025 m downstream against the set-up's 0.24 / 0.022 m, 0.020 m on this
// lattice) scores between 2 and 6 mm; a data time without a snapshot is an error naming it.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "isph/setup/case_schema.hpp"
#include "coupling/comparison/profile_comparison.hpp"
#include "isph/app/exit_codes.hpp"
#include "tests/app/cli_driver.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
using testing_support::fresh_directory;
using testing_support::run_isph;

const std::string liu_case = std::string(ISPH_SOURCE_DIR) + "/cases/liu1999_porous_dam_break/case.yaml";
const std::vector<std::string> coarse = {"isph.particle_spacing=0.01", "isph.end_time=0.4", "isph.output_interval=0.2"};

TEST(ProfileComparison, ScoresTheRunsSurfaceAtTheDataPointsWithTheFacesLeftOut) {
  const fs::path out = fresh_directory("liu_profiles");
  std::vector<std::string> args{"run", liu_case, "-o", out.string(), "--progress", "0"};
  for (const std::string &s : coarse) args.insert(args.end(), {"--set", s});
  const auto r = run_isph(args);
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  const Case c = load_case(liu_case, coarse);
  const ProfileProtocol protocol = benchmark_protocol(c, 0.0, 0.4);
  ASSERT_EQ(protocol.faces.size(), 2u);
  EXPECT_DOUBLE_EQ(protocol.faces[0], 0.30);
  EXPECT_DOUBLE_EQ(protocol.faces[1], 0.59);

  const MeasuredProfile on_column{0.0, "synthetic", {{0.05, 0.24}, {0.15, 0.24}, {0.25, 0.24}, {0.30, 0.5}}};
  MeasuredProfile above = on_column;
  for (Vec2 &p : above.points) p.y() += 0.005;
  const ProfileComparison s = compare_with_profiles(c, out, {on_column, above}, protocol);
  ASSERT_EQ(s.scores.size(), 2u);
  EXPECT_EQ(s.scores[0].scored, 3);  // x = 0.30 is on the upstream face
  EXPECT_FALSE(s.scores[0].samples[3].scored);
  EXPECT_LT(s.scores[0].rms, 1e-12);
  EXPECT_NEAR(s.scores[1].rms, 0.005, 1e-12);
  EXPECT_EQ(s.points, 6);

  const fs::path data = fs::path(ISPH_SOURCE_DIR) / "cases/liu1999_porous_dam_break/data";
  const ProfileComparison liu = compare_with_profiles(
      c, out, {read_measured_profile(data / "liu1999_t0.0.dat", 0.0), read_measured_profile(data / "liu1999_t0.2.dat", 0.2)},
      protocol);
  EXPECT_GT(liu.scores[0].rms, 0.002);
  EXPECT_LT(liu.scores[0].rms, 0.006);
  EXPECT_NEAR(liu.scores[1].snapshot_time, 0.2, c.isph.dt_max);
  EXPECT_TRUE(std::isfinite(liu.scores[1].rms));

  try {
    compare_with_profiles(c, out, {MeasuredProfile{0.3, "at_0.3.dat", {{0.1, 0.1}}}}, protocol);
    ADD_FAILURE() << "a data time without a snapshot was scored";
  } catch (const std::runtime_error &e) {
    EXPECT_THAT(std::string(e.what()), testing::HasSubstr("no snapshot at t = 0.3 s, the time of at_0.3.dat"));
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace isph
