// `isph run` end to end: outputs, restart bit-identity, and clean failure (exit 3).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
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
  // The stage split covers the stepping's wall time: every stage and the rest are >= 0 and add up to it.
  double stages = 0.0;
  for (const char *stage : {"neighbours", "porous_state", "pair_loops", "ppe_assembly", "ppe_transfer", "amg_setup",
                            "krylov", "outputs_and_other"}) {
    ASSERT_TRUE(s["stage_seconds"].contains(stage)) << stage;
    EXPECT_GE(s["stage_seconds"][stage].get<double>(), 0.0) << stage;
    stages += s["stage_seconds"][stage].get<double>();
  }
  EXPECT_GT(s["stage_seconds"]["krylov"].get<double>(), 0.0);
  EXPECT_NEAR(stages, s["wall_time"].get<double>(), 1e-9 * s["wall_time"].get<double>() + 1e-12);
  EXPECT_GE(s["amg_rebuilds"].get<int>(), 1);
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

// A short flume with an inlet and an outlet 0.3 m apart: water enters every 0.05 s and leaves
// from t ≈ 0.1 s, so a restart meets conversions, spawns and removals on both sides of it.
fs::path open_channel_case(const std::string &extra = "") {
  const fs::path dir = fresh_directory("open_channel_case");
  fs::create_directories(dir);
  const fs::path file = dir / "case.yaml";
  std::ofstream(file) << "name: open_channel\n"
                         "domain: {min: [-0.2, -0.3], max: [0.6, 0.5]}\n"
                         "regions: {water: {kind: fluid, polygon: [[0, 0], [0.3, 0], [0.3, 0.1], [0, 0.1]]}}\n"
                         "walls: {floor: {polyline: [[-0.2, 0], [0.4, 0]]}, left: {polyline: [[0, 0.4], [0, 0.1]]}}\n"
                         "boundaries: {inflow: {segment: [[0, 0.1], [0, 0]], unit_discharge: 0.02}, outflow: {x: 0.3}}\n"
                         "probes: {points: {P: [0.15, 0]}}\n"
                         "isph: {particle_spacing: 0.02, end_time: 1}\n"
                      << extra;
  return file;
}

TEST(IsphRun, OpenBoundaryRestartIsBitIdenticalToAnUninterruptedRun) {
  expect_restart_bit_identical(open_channel_case().string(), 0.15, 0.3, "restart_open");
  // and the run did exchange particles on both sides of the restart
  const fs::path out = fresh_directory("open_counts");
  std::vector<std::string> a = run_args(out, 0.3);
  a[1] = open_channel_case().string();
  ASSERT_EQ(run_isph(a).code, exit_code::ok);
  const nlohmann::json s = read_json(out / "summary.json");
  EXPECT_GT(s["open_boundaries"]["particles_entered"].get<int>(), 10);
  EXPECT_GT(s["open_boundaries"]["particles_left"].get<int>(), 10);
  // in − out − change in the domain: round-off of Σ φ V over ~100 particles
  EXPECT_LT(std::abs(s["open_boundaries"]["volume_balance"].get<double>()), 1e-13);
  std::ifstream csv(out / "probes.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "time,P,Q_in,Q_out,V_in,V_out,fluid_volume");
  fs::remove_all(out);
}

/// The rockfill case with one line replaced, written to a file so errors point at its line.
fs::path edited_rockfill(const std::string &name, const std::string &from, const std::string &to) {
  std::ifstream in(std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  const fs::path dir = fresh_directory(name);
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml") << s;
  return dir / "case.yaml";
}

// A restart whose case has other probes than the checkpoint's records is refused (the discharge
// columns are read by position).
TEST(IsphRun, RestartWithOtherProbesIsRefused) {
  const fs::path first = fresh_directory("probes_first");
  std::vector<std::string> a = run_args(first, 0.05);
  a[1] = open_channel_case().string();
  ASSERT_EQ(run_isph(a).code, exit_code::ok);
  std::vector<std::string> b = run_args(fresh_directory("probes_second"), 0.1,
                                        {"--restart", (first / "checkpoint.h5").string(), "--set", "probes.points.Q=[0.2, 0]"});
  b[1] = open_channel_case().string();
  const CliResult r = run_isph(b);
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, testing::MatchesRegex(".*: probes: the checkpoint .* has 7 probe columns, this case 8; restart with "
                                           "the probes it was run with\n"));
}

// A checkpoint carries the case it belongs to (issue 12, class 4): a restart at another spacing or
// under another name is refused naming the key; one that only runs further is not.
TEST(IsphRun, RestartOfAnotherSpacingOrNameIsRefused) {
  const fs::path first = fresh_directory("identity_first"), second = fresh_directory("identity_second");
  ASSERT_EQ(run_isph(run_args(first, 0.03)).code, exit_code::ok);
  const std::string checkpoint = (first / "checkpoint.h5").string();
  const CliResult spacing = run_isph(run_args(second, 0.06, {"--restart", checkpoint, "--set", "isph.particle_spacing=0.01"}));
  EXPECT_EQ(spacing.code, exit_code::bad_input);
  EXPECT_THAT(spacing.err, testing::MatchesRegex(".*: isph.particle_spacing: the checkpoint .*checkpoint.h5 was written with "
                                                 "isph.particle_spacing = 0.0073.*, this case has 0.01; a restart continues "
                                                 "the same case \\(only .*isph.end_time.* may change\\)\n"));
  const CliResult renamed = run_isph(run_args(second, 0.06, {"--restart", checkpoint, "--set", "name=other"}));
  EXPECT_EQ(renamed.code, exit_code::bad_input);
  EXPECT_THAT(renamed.err, HasSubstr(": name: the checkpoint"));
  const CliResult further = run_isph(run_args(second, 0.06, {"--restart", checkpoint, "--set", "isph.steady_state.window=5"}));
  EXPECT_EQ(further.code, exit_code::ok) << further.err;
  for (const fs::path &d : {first, second}) fs::remove_all(d);
}

// Every dataset is checked before the solver sees it: a damaged checkpoint is one line naming the
// file and the dataset, exit 1, never a crash inside the solver or hypre.
TEST(IsphRun, DamagedCheckpointIsRefusedNamingTheDataset) {
  const fs::path out = fresh_directory("damaged_checkpoint");
  ASSERT_EQ(run_isph(run_args(out, 0.03)).code, exit_code::ok);
  const RunCheckpoint good = read_checkpoint(out / "checkpoint.h5");
  ASSERT_GT(good.linear_solver.setup_matrix.rows, 0);
  std::size_t fluid = 0;
  while (good.particles.kind[fluid] != ParticleKind::fluid) ++fluid;
  const fs::path damaged = out / "damaged.h5";
  const auto expect_refused = [&](const std::string &dataset, auto damage) {
    RunCheckpoint c = good;
    damage(c);
    write_checkpoint(damaged, c);
    try {
      read_checkpoint(damaged);
      ADD_FAILURE() << dataset << ": the damage was not found";
    } catch (const std::runtime_error &e) {
      EXPECT_THAT(std::string(e.what()), testing::StartsWith(damaged.string() + ": " + dataset + ": ")) << e.what();
    }
  };
  expect_refused("kind", [](RunCheckpoint &c) { c.particles.kind[0] = static_cast<ParticleKind>(200); });
  expect_refused("time", [](RunCheckpoint &c) { c.time = NAN; });
  expect_refused("stage_seconds_krylov", [](RunCheckpoint &c) { c.stages.krylov = -1.0; });
  expect_refused("volume", [&](RunCheckpoint &c) { c.particles.volume[fluid] = 0.0; });
  expect_refused("volume_fraction", [&](RunCheckpoint &c) { c.particles.volume_fraction[fluid] = 200.0; });
  expect_refused("position", [](RunCheckpoint &c) { c.particles.position[3].x() = INFINITY; });
  expect_refused("next_id", [](RunCheckpoint &c) { c.next_id = 0; });
  expect_refused("resorted_at_step", [](RunCheckpoint &c) { c.resorted_at_step = c.step + 1; });
  expect_refused("resorted_at_step", [](RunCheckpoint &c) { c.resorted_at_step = std::numeric_limits<long>::min(); });
  expect_refused("solver_columns", [](RunCheckpoint &c) { c.linear_solver.setup_matrix.columns[0] = 1 << 30; });
  expect_refused("solver_row_offsets", [](RunCheckpoint &c) { c.linear_solver.setup_matrix.row_offsets[1] = -5; });
  expect_refused("solver_values", [](RunCheckpoint &c) { c.linear_solver.setup_matrix.values[0] = NAN; });
  ASSERT_EQ(good.linear_solver.setup_row_ids.size(), static_cast<std::size_t>(good.linear_solver.setup_matrix.rows));
  expect_refused("solver_row_ids", [](RunCheckpoint &c) { c.linear_solver.setup_row_ids.pop_back(); });
  expect_refused("solver_row_ids", [](RunCheckpoint &c) { c.linear_solver.setup_row_ids[1] = c.linear_solver.setup_row_ids[0]; });
  expect_refused("next_probe", [](RunCheckpoint &c) { c.next_probe = -1.0; });
  expect_refused("id", [](RunCheckpoint &c) { c.particles.id[1] = c.particles.id[0]; });
  expect_refused("free_surface", [&](RunCheckpoint &c) { c.particles.free_surface[fluid] = 77; });
  expect_refused("material", [](RunCheckpoint &c) { c.particles.material[0] = -5; });
  expect_refused("wall_normal", [](RunCheckpoint &c) { c.particles.wall_normal[0].y() = NAN; });
  expect_refused("volume", [&](RunCheckpoint &c) { c.particles.volume[fluid == 0 ? 1 : 0] = NAN; });
  expect_refused("snapshot_files", [](RunCheckpoint &c) { c.snapshots.back().file = "../../elsewhere.h5"; });
  const CliResult r = run_isph(run_args(fresh_directory("damaged_restart"), 0.06, {"--restart", damaged.string()}));
  EXPECT_EQ(r.code, exit_code::failure);
  EXPECT_THAT(r.err, HasSubstr("damaged.h5: snapshot_files: record "));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);

  // A material this case does not have (the dam break has none), a particle outside its domain:
  // consistent files, refused at the restart against the case.
  RunCheckpoint foreign = good;
  foreign.particles.material[fluid] = 3;
  write_checkpoint(damaged, foreign);
  const CliResult m = run_isph(run_args(fresh_directory("damaged_restart"), 0.06, {"--restart", damaged.string()}));
  EXPECT_EQ(m.code, exit_code::failure);
  EXPECT_THAT(m.err, HasSubstr("damaged.h5: material: particle " + std::to_string(fluid) + " has material 3, the case has 0"));
  RunCheckpoint far = good;
  far.particles.position[fluid] = {1e20, 1e20};
  write_checkpoint(damaged, far);
  const CliResult outside = run_isph(run_args(fresh_directory("damaged_restart"), 0.06, {"--restart", damaged.string()}));
  EXPECT_EQ(outside.code, exit_code::failure);
  EXPECT_THAT(outside.err, HasSubstr("damaged.h5: position: particle " + std::to_string(fluid) + " at (1e+20, 1e+20) lies outside the case's domain"));

  // A value changed behind the file's back (below HDF5, or by a tool that does not know the
  // checksums): the dataset's CRC-32 no longer matches.
  write_checkpoint(damaged, good);
  {
    const hid_t file = H5Fopen(damaged.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t set = H5Dopen2(file, "pressure", H5P_DEFAULT);
    std::vector<double> pressure(good.particles.size());
    ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, pressure.data()), 0);
    pressure[fluid] += 1.0;
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, pressure.data()), 0);
    H5Dclose(set);
    H5Fclose(file);
  }
  const CliResult crc = run_isph(run_args(fresh_directory("damaged_restart"), 0.06, {"--restart", damaged.string()}));
  EXPECT_EQ(crc.code, exit_code::failure);
  EXPECT_THAT(crc.err, HasSubstr("damaged.h5: pressure: the data do not match their checksum (crc32)"));
  EXPECT_EQ(std::count(crc.err.begin(), crc.err.end(), '\n'), 1);
  fs::remove_all(out);
}

// A run killed while writing leaves NAME.tmp.PID behind; the next run into the folder removes
// those of dead processes and keeps a live writer's (pid 1 is always alive).
TEST(IsphRun, TemporariesOfKilledWritersAreRemoved) {
  const fs::path out = fresh_directory("stale_temporaries");
  fs::create_directories(out / "snapshots");
  for (const fs::path &f : {out / "probes.csv.tmp.999999999", out / "snapshots" / "particles_000001.h5.tmp.999999998", out / "summary.json.tmp.1"})
    std::ofstream(f) << "torn";
  ASSERT_EQ(run_isph(run_args(out, 0.02)).code, exit_code::ok);
  EXPECT_FALSE(fs::exists(out / "probes.csv.tmp.999999999"));
  EXPECT_FALSE(fs::exists(out / "snapshots" / "particles_000001.h5.tmp.999999998"));
  EXPECT_TRUE(fs::exists(out / "summary.json.tmp.1"));
  fs::remove_all(out);
}

// Restarted into a new folder, the index lists only the snapshots that folder holds.
TEST(IsphRun, RestartIntoAnotherFolderIndexesOnlyItsSnapshots) {
  const fs::path first = fresh_directory("restart_elsewhere_first"), second = fresh_directory("restart_elsewhere_second");
  ASSERT_EQ(run_isph(run_args(first, 0.03)).code, exit_code::ok);
  const std::size_t before = read_checkpoint(first / "checkpoint.h5").snapshots.size();
  ASSERT_EQ(run_isph(run_args(second, 0.06, {"--restart", (first / "checkpoint.h5").string()})).code, exit_code::ok);
  std::ifstream in(second / "particles.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(in)), {});
  const RunCheckpoint after = read_checkpoint(second / "checkpoint.h5");
  ASSERT_GT(after.snapshots.size(), before);
  std::size_t listed = 0;
  for (const SnapshotRecord &s : after.snapshots) {
    const bool present = fs::exists(second / s.file);
    EXPECT_EQ(xdmf.find(s.file) != std::string::npos, present) << s.file;
    listed += present;
  }
  EXPECT_EQ(listed, after.snapshots.size() - before);
  for (const fs::path &d : {first, second}) fs::remove_all(d);
}

// Respawned buffer particles start one buffer depth upstream: a domain that ends between the last
// laid-out column (3 columns for 2h = 0.048 m: x = −0.05 m) and that row (−0.06 m) is refused at the
// inlet, not found by the run.
TEST(IsphRun, BufferWhoseRespawnRowLeavesTheDomainIsRefused) {
  const fs::path dir = fresh_directory("short_buffer");
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml") << "name: short_buffer\n"
                                      "domain: {min: [-0.055, -0.3], max: [0.6, 0.5]}\n"
                                      "walls: {floor: {polyline: [[-0.054, 0], [0.4, 0]]}}\n"
                                      "boundaries:\n  inflow: {segment: [[0, 0.1], [0, 0]], unit_discharge: 0.02}\n"
                                      "isph: {particle_spacing: 0.02, end_time: 1}\n";
  const CliResult r = run_isph({"check", (dir / "case.yaml").string()});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, testing::MatchesRegex(".*case.yaml:5:[0-9]+: boundaries.inflow.segment: the inflow buffer .*"));
  EXPECT_THAT(r.err, HasSubstr("where respawned particles start) leaves the domain at (-0.06, 0.09)\n"));
}

TEST(IsphRun, BadOpenBoundariesExitTwoWithFileLineColumn) {
  auto check = [&](const fs::path &file, const std::vector<std::string> &sets, const std::string &pattern) {
    std::vector<std::string> a{"check", file.string()};
    for (const std::string &s : sets) a.insert(a.end(), {"--set", s});
    const CliResult r = run_isph(a);
    EXPECT_EQ(r.code, exit_code::bad_input) << r.out;
    EXPECT_THAT(r.err, testing::MatchesRegex(pattern)) << r.err;
  };
  // the inlet the wrong way round: its fluid side faces the left wall's solid side
  check(edited_rockfill("bad_inlet", "segment: [[0.0, 0.16], [0.0, 0.0]]", "segment: [[0.0, 0.0], [0.0, 0.16]]"), {},
        ".*case.yaml:[0-9]+:[0-9]+: boundaries.inflow.segment: the inlet's fluid side .* faces the solid side of wall "
        "'left'.*\n");
  // the outflow plane outside the domain
  check(edited_rockfill("bad_outflow", "x: 5.845", "x: 7.0"), {},
        ".*case.yaml:[0-9]+:[0-9]+: boundaries.outflow.x: expected an abscissa inside the domain.*\n");
  // a discharge that needs U_in = 0.2 / (8 · 0.02) = 1.25 m/s
  check(edited_rockfill("bad_q", "unit_discharge: 0.02546", "unit_discharge: 0.2"), {},
        ".*case.yaml:[0-9]+:[0-9]+: boundaries.inflow.unit_discharge: q = 0.2 .* needs U_in = 1.25 m/s, above the "
        "stable limit.*\n");
  // a seepage start on a case the reference cannot solve (the dam break has no porous body)
  const fs::path seepage_start = fresh_directory("bad_start");
  fs::create_directories(seepage_start);
  {
    std::ifstream in(dam_break);
    std::ofstream(seepage_start / "case.yaml") << in.rdbuf() << "\n";
  }
  {
    std::ifstream in(seepage_start / "case.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const std::size_t at = s.find("isph:\n");
    ASSERT_NE(at, std::string::npos);
    s.insert(at + 6, "  initial_state: seepage\n");
    std::ofstream(seepage_start / "case.yaml") << s;
  }
  check(seepage_start / "case.yaml", {},
        ".*case.yaml:[0-9]+:[0-9]+: isph.initial_state: seepage starts from the continuum reference, which refuses "
        "this case .*\n");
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

// A Courant number so small that Δt falls below the floor 1e-9 end_time once the water moves: the
// run stops with exit 3 and the diagnosis rather than freezing simulated time (issue 12, class 3).
TEST(IsphRun, TimeStepBelowTheFloorStopsWithDiagnosis) {
  const fs::path out = fresh_directory("run_dt_floor");
  const CliResult r = run_isph(run_args(out, 0.05, {"--set", "isph.cfl=1e-300"}));
  EXPECT_EQ(r.code, exit_code::diverged);
  EXPECT_THAT(r.err, HasSubstr("the time step Δt = "));
  EXPECT_THAT(r.err, HasSubstr("fell below the floor 1e-9 isph.end_time = 5e-11 s: the fastest fluid particle moves at"));
  EXPECT_EQ(read_json(out / "summary.json")["status"], "failed");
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
