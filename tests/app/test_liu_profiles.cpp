// Scoring a transient run against measured free-surface profiles (coupling/comparison/
// profile_comparison.hpp, benchmarks.md §3.6) on a short coarse run of the Liu case (d_0 = 0.01 m,
// snapshots every 0.2 s to t = 0.4 s): at t = 0 the run's surface is the laid-out column, 0.24 m
// exactly (24 rows of 0.01 m, the top particle plus half its spacing), so a profile on it scores
// 0 and one 5 mm above it 5 mm; the dam faces are left out within 2h; the digitised t = 0 file
// (0.237 m upstream, 0.025 m downstream against the set-up's 0.24 / 0.022 m, 0.020 m on this
// lattice) scores between 2 and 6 mm; a data time without a snapshot is an error naming it.
#include <algorithm>
#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coupling/comparison/profile_comparison.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/diagnostics/volumes.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/setup/case_schema.hpp"
#include "tests/app/cli_driver.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
using testing_support::fresh_directory;
using testing_support::read_json;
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

// The constant-volume contrast in CI (issue 11; docs/validation.md §7): `isph compare` on the Liu
// case at d_0 = 0.01 m, both formulations in one command. Measured on this build: RMS over
// t = 0.4–2.2 s 6.9 mm with the volume variation, 30.3 mm without (4.4×). Asserted: the first within
// the 10 mm target of benchmarks.md §3.6, the second at least twice as far from the data (the
// acceptance ratio at d_0 = 5 mm). Both runs keep every fluid particle in the tank; with the volume
// variation the water volume Σ φ_i V_i of every snapshot equals the first's to round-off (1e-12
// relative), at constant volume it does not.
TEST(LiuComparison, BothFormulationsAgainstTheDataInOneReport) {
  const fs::path out = fresh_directory("liu_compare");
  const auto r = run_isph({"compare", liu_case, "-o", out.string(), "--study", "isph.volume_variation=true,false", "--set",
                           "isph.particle_spacing=0.01", "--progress", "0"});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  for (const char *file : {"report.md", "scores.csv", "gauge.csv", "profiles.png", "gauge.png"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const auto with = read_json(out / "volume_variation=true/comparison.json");
  const auto without = read_json(out / "volume_variation=false/comparison.json");
  const double rms_with = with["rms"], rms_without = without["rms"];
  EXPECT_LE(rms_with, 0.010);
  EXPECT_GE(rms_without, 2.0 * rms_with);
  EXPECT_EQ(with["points"], without["points"]);
  EXPECT_GT(with["points"].get<int>(), 250);  // 10 data times, the faces left out

  // Every snapshot of each run, in time order: the fluid count, the fluid in the tank, and the water
  // volume Σ φ_i V_i with the particle volume Σ V_i.
  struct Totals {
    std::size_t fluid = 0;
    double water = 0.0, volume = 0.0;
  };
  const auto totals_of = [&](const char *variant) {
    std::vector<fs::path> files;
    for (const auto &entry : fs::directory_iterator(out / variant / "isph/snapshots")) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::vector<Totals> totals;
    for (const fs::path &file : files) {
      const ParticleSet<2> p = read_particle_snapshot(file);
      Totals t;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.kind[i] == ParticleKind::fluid) {
          ++t.fluid;
          t.volume += p.volume[i];
          EXPECT_TRUE(p.position[i].x() > 0.0 && p.position[i].x() < 0.892 && p.position[i].y() > 0.0)
              << variant << " " << file.filename() << ": fluid particle " << p.id[i] << " left the tank";
        }
      t.water = fluid_volume(p);
      totals.push_back(t);
    }
    EXPECT_EQ(totals.size(), 23u) << variant;  // t = 0, 0.1, …, 2.2
    return totals;
  };
  // With the volume variation V_i = V_0/φ_i: the water volume is N V_0 whatever the porosity.
  const std::vector<Totals> varying = totals_of("volume_variation=true");
  for (const Totals &t : varying) {
    EXPECT_EQ(t.fluid, varying.front().fluid);
    EXPECT_NEAR(t.water, varying.front().water, 1e-12 * varying.front().water);
  }
  // At constant volume V_i = V_0 the particles keep their volume, so the water they carry into the
  // pores, Σ φ_i V_i, shrinks: measured −16.6 % by t = 0.8 s, which is why its surface sits low.
  const std::vector<Totals> constant = totals_of("volume_variation=false");
  double least_water = constant.front().water;
  for (const Totals &t : constant) {
    EXPECT_EQ(t.fluid, constant.front().fluid);
    EXPECT_NEAR(t.volume, constant.front().volume, 1e-12 * constant.front().volume);
    least_water = std::min(least_water, t.water);
  }
  EXPECT_LT(least_water, 0.9 * constant.front().water);
  fs::remove_all(out);
}

// Whatever is wrong with the data is refused before anything runs: one line naming the file (and
// the line), exit 2, no run folder.
TEST(LiuComparison, DefectiveDataIsRefusedBeforeTheRun) {
  const fs::path out = fresh_directory("liu_bad_data");
  fs::create_directories(out);
  const fs::path bad = out / "bad.dat";
  std::ofstream(bad) << "# x eta\n0.05 0.18\n0.15 zero\n";
  const auto run = [&](const std::string &set) {
    return run_isph({"compare", liu_case, "-o", (out / "cmp").string(), "--set", set, "--set", "isph.particle_spacing=0.02",
                     "--progress", "0"});
  };
  const auto bad_line = run("measured.profiles.t06.file=" + bad.string());
  EXPECT_EQ(bad_line.code, exit_code::bad_input);
  EXPECT_EQ(bad_line.err, bad.string() + ":3: expected two finite numbers \"x eta\" [m], found \"0.15 zero\"\n");
  const auto missing = run("measured.profiles.t06.file=no_such.dat");
  EXPECT_EQ(missing.code, exit_code::bad_input);
  EXPECT_THAT(missing.err, testing::EndsWith("cases/liu1999_porous_dam_break/no_such.dat: no such data file\n"));
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1);
  const auto schedule = run("isph.output_interval=0.15");
  EXPECT_EQ(schedule.code, exit_code::bad_input);
  EXPECT_THAT(schedule.err, testing::HasSubstr(": isph.output_interval: the snapshots every 0.15 s miss the measured "
                                               "profile 't02' at t = 0.2 s"));
  EXPECT_FALSE(fs::exists(out / "cmp" / "isph"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace isph
