// `isph run` end to end: outputs, restart bit-identity, and clean failure (exit 3).
#include <filesystem>
#include <fstream>
#include <type_traits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "isph/app/exit_codes.hpp"
#include "isph/io/checkpoint.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "tests/app/cli_driver.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;

const std::string dam_break = std::string(ISPH_SOURCE_DIR) + "/cases/dam_break/case.yaml";

using testing_support::CliResult;
using testing_support::fresh_directory;
using testing_support::read_json;
using testing_support::run_isph;

// The same intervals in every run, so only the end time differs.
const std::vector<std::string> intervals{"--set", "isph.output_interval=0.02", "--set", "isph.checkpoint_interval=0.03",
                                         "--set", "isph.probe_interval=0.01", "--progress", "0", "--threads", "2"};

std::vector<std::string> run_args(const fs::path &out, double end, const std::vector<std::string> &extra = {}) {
  std::vector<std::string> a{"run", dam_break, "-o", out.string(), "--set", "isph.end_time=" + std::to_string(end)};
  a.insert(a.end(), intervals.begin(), intervals.end());
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

TEST(IsphRun, WritesSnapshotsProbesCheckpointAndSummary) {
  const fs::path out = fresh_directory("run_outputs");
  const CliResult r = run_isph(run_args(out, 0.05));
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  EXPECT_TRUE(fs::exists(out / "particles.xdmf"));
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_GE(s["simulated_time"].get<double>(), 0.05);
  EXPECT_GT(s["particle_steps_per_second"].get<double>(), 0.0);
  EXPECT_GT(s["ppe_iterations_max"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(s["fluid_volume_start"].get<double>(), s["fluid_volume_end"].get<double>());
  EXPECT_EQ(s["probes"]["points"]["right_wall"][0].get<double>(), 0.584);
  std::ifstream csv(out / "probes.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "time,right_wall,column");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GE(rows, 6);  // t = 0, 0.01, …, 0.05
  EXPECT_THAT(r.out, HasSubstr("done: t = "));
  fs::remove_all(out);
}

/// Runs `case_file` to `end` straight and in two pieces (restarting from the checkpoint of a run
/// that stopped at `stop`, between checkpoints) and expects every field of the particle table in
/// the final checkpoints, and the probe records, to be bit-identical.
void expect_restart_bit_identical(const std::string &case_file, double stop, double end, const std::string &name) {
  const fs::path straight = fresh_directory(name + "_straight"), first = fresh_directory(name + "_first"),
                 second = fresh_directory(name + "_second");
  auto args = [&](const fs::path &out, double t, std::vector<std::string> extra) {
    std::vector<std::string> a = run_args(out, t, extra);
    a[1] = case_file;
    return a;
  };
  ASSERT_EQ(run_isph(args(straight, end, {})).code, exit_code::ok);
  ASSERT_EQ(run_isph(args(first, stop, {})).code, exit_code::ok);
  ASSERT_GT(read_checkpoint(first / "checkpoint.h5").step, 0);
  const CliResult r = run_isph(args(second, end, {"--restart", (first / "checkpoint.h5").string()}));
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  const RunCheckpoint a = read_checkpoint(straight / "checkpoint.h5"), b = read_checkpoint(second / "checkpoint.h5");
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  std::vector<std::string> compared;
  a.particles.for_each_field([&](const FieldInfo &info, const auto &field) {
    b.particles.for_each_field([&](const FieldInfo &other, const auto &field_b) {
      if constexpr (std::is_same_v<decltype(field), decltype(field_b)>)
        if (std::string(info.name) == other.name) {
          EXPECT_EQ(field, field_b) << info.name;
          compared.push_back(info.name);
        }
    });
  });
  EXPECT_EQ(compared.size(), 14u);  // every field of the table
  EXPECT_EQ(a.probe_rows, b.probe_rows);
  for (const fs::path &d : {straight, first, second}) fs::remove_all(d);
}

TEST(IsphRun, RestartIsBitIdenticalToAnUninterruptedRun) { expect_restart_bit_identical(dam_break, 0.05, 0.12, "restart_dam"); }

// A porous case restarts bit-identically too: the acceleration of the last step (read by the offset
// surface pressure) is checkpointed with every other field, and the porous state the step
// recomputes from the positions comes out the same.
TEST(IsphRun, PorousRestartIsBitIdenticalToAnUninterruptedRun) {
  expect_restart_bit_identical(std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml", 0.05, 0.12,
                               "restart_layers");
}

// The fluid volume Σ φ_i V_i = N V_0 holds exactly once the solver has evaluated φ; the start value
// is taken after that evaluation (before issue 9 it was taken from the layout's zone porosities,
// and a still two-layer column reported 0.442 m² at the start and 0.440 m² = N V_0 at the end).
TEST(IsphRun, FluidVolumeAtTheStartIsTheConservedOne) {
  const fs::path out = fresh_directory("run_volume");
  std::vector<std::string> a = run_args(out, 0.02);
  a[1] = std::string(ISPH_SOURCE_DIR) + "/cases/hydrostatic_two_layer/case.yaml";
  ASSERT_EQ(run_isph(a).code, exit_code::ok);
  const nlohmann::json s = read_json(out / "summary.json");
  const double start = s["fluid_volume_start"].get<double>(), end = s["fluid_volume_end"].get<double>();
  const double N_V0 = s["fluid_particles"].get<double>() * 0.02 * 0.02;  // d_0 = 0.02 m
  EXPECT_NEAR(start / N_V0, 1.0, 1e-12);
  EXPECT_NEAR(end / N_V0, 1.0, 1e-12);
  fs::remove_all(out);
}

// Until the open boundaries exist, a case that needs them is refused rather than run with the
// inflow buffer as a moving wall (before issue 9 it ran).
TEST(IsphRun, OpenBoundariesAreRefusedWithTheKey) {
  const CliResult r = run_isph({"run", std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml", "-o",
                                fresh_directory("run_open").string(), "--set", "isph.end_time=0.002"});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, testing::MatchesRegex(".*case.yaml:[0-9]+:[0-9]+: boundaries.inflow: open boundaries are not "
                                           "implemented in the particle solver yet.*\n"));
}

TEST(IsphRun, ParticleLeavingTheDomainStopsWithDiagnosisAndKeepsTheCheckpoint) {
  // A domain lid just above the column: the run-up at the far wall leaves it around t = 0.3 s.
  const fs::path out = fresh_directory("run_escape");
  const CliResult r = run_isph(run_args(out, 1.0, {"--set", "domain.max=[0.7, 0.35]", "--set",
                                            "walls.tank.polyline=[[0, 0.34], [0, 0], [0.584, 0], [0.584, 0.34]]"}));
  EXPECT_EQ(r.code, exit_code::diverged);
  EXPECT_THAT(r.err, testing::MatchesRegex("isph: run stopped at step [0-9]+, t = [0-9.e-]+ s: particle [0-9]+: left "
                                           "the domain at \\(.*\\); last good checkpoint: .*checkpoint.h5, failed state: "
                                           ".*failure.h5\n"));
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  ASSERT_TRUE(fs::exists(out / "failure.h5"));
  const RunCheckpoint kept = read_checkpoint(out / "checkpoint.h5");
  SnapshotMetadata failed;
  read_particle_snapshot(out / "failure.h5", &failed);
  EXPECT_LT(kept.time, failed.time);
  EXPECT_EQ(read_json(out / "summary.json")["status"], "failed");
  fs::remove_all(out);
}

TEST(IsphRun, UnconvergedPressureSolveStopsWithDiagnosis) {
  const fs::path out = fresh_directory("run_ppe");
  const CliResult r = run_isph(run_args(out, 0.05, {"--set", "isph.ppe.max_iterations=1", "--set", "isph.ppe.tolerance=1e-14"}));
  EXPECT_EQ(r.code, exit_code::diverged);
  EXPECT_THAT(r.err, HasSubstr("the pressure Poisson equation did not converge: relative residual"));
  EXPECT_THAT(r.err, HasSubstr("after 1 iterations (tolerance 1e-14)"));
  fs::remove_all(out);
}

TEST(IsphRun, BadRunOptionsExitTwo) {
  EXPECT_EQ(run_isph({"run", dam_break}).code, exit_code::bad_input);  // no -o
  const CliResult r = run_isph({"run", dam_break, "-o", fresh_directory("run_bad").string(), "--set", "isph.cfl=3"});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, HasSubstr("isph.cfl"));
}

}  // namespace
}  // namespace isph
