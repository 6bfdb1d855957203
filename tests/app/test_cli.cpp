// The `isph` command driven in-process: exit codes, help, version, `check` outputs.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "isph/app/exit_codes.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "tests/app/cli_driver.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::MatchesRegex;

const fs::path source_dir(ISPH_SOURCE_DIR);

using testing_support::CliResult;
using testing_support::fresh_directory;
using testing_support::read_json;
using testing_support::run_isph;

TEST(Cli, VersionAndHelp) {
  const CliResult v = run_isph({"--version"});
  EXPECT_EQ(v.code, exit_code::ok);
  EXPECT_THAT(v.out, HasSubstr("isph 0.1.0 (commit "));
  const CliResult h = run_isph({"--help"});
  EXPECT_EQ(h.code, exit_code::ok);
  EXPECT_THAT(h.out, HasSubstr("check"));
  const CliResult ch = run_isph({"check", "--help"});
  EXPECT_EQ(ch.code, exit_code::ok);
  EXPECT_THAT(ch.out, HasSubstr("--set"));
  EXPECT_THAT(ch.out, HasSubstr("--output"));
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_isph({}).code, exit_code::bad_input);
  EXPECT_EQ(run_isph({"check"}).code, exit_code::bad_input);
  EXPECT_EQ(run_isph({"frobnicate"}).code, exit_code::bad_input);
}

TEST(Cli, CheckWritesInitialParticlesAndSetup) {
  const fs::path out = fresh_directory("cli_rockfill");
  const CliResult r = run_isph({"check", (source_dir / "cases/rockfill_dam/case.yaml").string(), "-o", out.string()});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  EXPECT_THAT(r.out, HasSubstr("h          0.0374817 m"));
  EXPECT_THAT(r.out, HasSubstr("K_p 1.6206e-06 m^2"));
  ASSERT_TRUE(fs::exists(out / "initial.xdmf"));
  const ParticleSet<2> p = read_particle_snapshot(out / "initial.h5");
  const nlohmann::json setup = read_json(out / "setup.json");
  EXPECT_EQ(p.size(), setup["particles"]["total"].get<std::size_t>());
  EXPECT_EQ(p.count(ParticleKind::skeleton), setup["particles"]["skeleton"].get<std::size_t>());
  EXPECT_NEAR(setup["smoothing_length"].get<double>(), 0.0374817, 1e-7);
  fs::remove_all(out);
}

// `isph check` prints the stages of the step as the case configures them, with their citations;
// switching a scheme off replaces it by the stage's default form.
TEST(Cli, CheckPrintsTheActiveStagesOfTheStepWithCitations) {
  const std::string file = (source_dir / "cases/hydrostatic_porous_layer/case.yaml").string();
  const CliResult r = run_isph({"check", file});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  EXPECT_THAT(r.out, HasSubstr("PPE source (formulation §8.2)"));
  EXPECT_THAT(r.out, HasSubstr("HS: higher-order source — Khayyer & Gotoh (2009), Coastal Eng. 56:419-440"));
  EXPECT_THAT(r.out, HasSubstr("ECS: error-compensating source — Khayyer & Gotoh (2011)"));
  EXPECT_THAT(r.out, HasSubstr("(1/φ) Dφ/Dt — the method paper, Eq. 12"));
  EXPECT_THAT(r.out, HasSubstr("DS: dynamic stabilisation — Tsuruta, Khayyer & Gotoh (2013)"));
  EXPECT_THAT(r.out, testing::Not(HasSubstr("density_relaxation:")));  // off by default
  const CliResult off = run_isph({"check", file, "--set", "isph.schemes.HL=false", "--set", "isph.schemes.HS=false"});
  ASSERT_EQ(off.code, exit_code::ok) << off.err;
  EXPECT_THAT(off.out, HasSubstr("Laplacian of Morris, Fox & Zhu (1997)"));
  EXPECT_THAT(off.out, HasSubstr("density invariance — Shao & Lo (2003)"));
  EXPECT_THAT(off.out, testing::Not(HasSubstr("HL: higher-order Laplacian")));
}

TEST(Cli, SchemesListsTheRegistry) {
  const CliResult r = run_isph({"schemes"});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  for (const char *name : {"HS", "HL", "ECS", "GC", "DS", "density_relaxation"})
    EXPECT_THAT("\n" + r.out, HasSubstr(std::string("\n") + name + "  ")) << name;
  EXPECT_THAT(r.out, HasSubstr("isph.ds.alpha = 0.85"));
}

TEST(Cli, CoarserSpacingOverrideReportsAboutAQuarterOfTheAreaFill) {
  const std::string file = (source_dir / "cases/rockfill_dam/case.yaml").string();
  const fs::path fine = fresh_directory("cli_fine"), coarse = fresh_directory("cli_coarse");
  ASSERT_EQ(run_isph({"check", file, "-o", fine.string()}).code, exit_code::ok);
  ASSERT_EQ(run_isph({"check", file, "--set", "isph.particle_spacing=0.04", "-o", coarse.string()}).code, exit_code::ok);
  const nlohmann::json f = read_json(fine / "setup.json"), c = read_json(coarse / "setup.json");
  EXPECT_DOUBLE_EQ(c["particle_spacing"].get<double>(), 0.04);
  // The dam's skeleton fills an area (∝ 1/d²) plus its continuation under the floor, whose depth
  // scales with d (∝ 1/d): 0.25–0.3 of the fine count. Walls are lines of a fixed layer count (∝ 1/d).
  const double skeleton = c["particles"]["skeleton"].get<double>() / f["particles"]["skeleton"].get<double>();
  EXPECT_GT(skeleton, 0.25);
  EXPECT_LT(skeleton, 0.30);
  const double walls = c["particles"]["wall"].get<double>() / f["particles"]["wall"].get<double>();
  EXPECT_NEAR(walls, 0.5, 0.02);
  fs::remove_all(fine);
  fs::remove_all(coarse);
}

TEST(Cli, PorosityAboveOneExitsTwoWithFileLineColumn) {
  const fs::path dir = fresh_directory("cli_bad");
  fs::create_directories(dir);
  std::ifstream in(source_dir / "cases/rockfill_dam/case.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string from = "porosity: 0.41";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "porosity: 1.7");
  std::ofstream(dir / "case.yaml") << text;
  const CliResult r = run_isph({"check", (dir / "case.yaml").string()});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, MatchesRegex(".*case\\.yaml:[0-9]+:[0-9]+: materials\\.gravel\\.porosity: "
                                  "expected a porosity in \\(0, 1\\], found '1\\.7'\n"));
  EXPECT_TRUE(r.out.empty());
  fs::remove_all(dir);
}

TEST(Cli, MissingCaseFileExitsTwo) {
  const CliResult r = run_isph({"check", "/nonexistent/case.yaml"});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, HasSubstr("/nonexistent/case.yaml: cannot read the case file"));
}

TEST(Cli, BadOverrideExitsTwo) {
  const CliResult r = run_isph({"check", (source_dir / "cases/dam_break/case.yaml").string(), "--set", "isph.cfl=2"});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, HasSubstr("--set isph.cfl=2: isph.cfl: expected a Courant number in (0, 1], found '2'"));
}


// ------------------------------------------------------------------------------------------------
// isph seepage (the continuum reference, seepage-reference.md)
// ------------------------------------------------------------------------------------------------

/// A Darcy rectangular dam on a coarse mesh (fast), written to `dir`/case.yaml.
fs::path write_small_dam(const fs::path &dir, const std::string &boundaries) {
  fs::create_directories(dir);
  std::ofstream(dir / "case.yaml")
      << "name: small_dam\n"
      << "domain: {min: [-0.6, -0.2], max: [1.6, 1.4]}\n"
      << "materials: {soil: {porosity: 0.41, d50: 0.035, resistance: {alpha: 237931.88, beta: 0}}}\n"
      << "regions:\n"
      << "  reservoir: {kind: fluid, polygon: [[-0.5, 0], [0, 0], [0, 1], [-0.5, 1]]}\n"
      << "  dam: {kind: porous, material: soil, polygon: [[0, 0], [1, 0], [1, 1.2], [0, 1.2]]}\n"
      << "walls: {floor: {polyline: [[-0.5, 0], [1.5, 0]]}}\n"
      << "boundaries: " << boundaries << "\n"
      << "probes: {points: {base: [0.5, 0.0], outside: [-0.3, 0.5]}, stations: {up: -0.2, mid: 0.5}}\n"
      << "isph: {particle_spacing: 0.02, end_time: 1}\n"
      << "reference: {mesh_size: 0.1, adaptive_cycles: 0}\n";
  return dir / "case.yaml";
}

TEST(Cli, SeepageHelpAndUsage) {
  const CliResult h = run_isph({"seepage", "--help"});
  EXPECT_EQ(h.code, exit_code::ok);
  EXPECT_THAT(h.out, HasSubstr("--output"));
  EXPECT_THAT(h.out, HasSubstr("--set"));
  EXPECT_EQ(run_isph({"seepage", (source_dir / "cases/rockfill_dam/case.yaml").string()}).code, exit_code::bad_input);
}

TEST(Cli, SeepageOfTheRockfillDamWritesItsResults) {
  // The shipped case end to end: the upstream level is found for q = 0.02546 m²/s.
  const fs::path out = fresh_directory("cli_seepage_rockfill");
  const CliResult r = run_isph({"seepage", (source_dir / "cases/rockfill_dam/case.yaml").string(), "-o", out.string()});
  ASSERT_EQ(r.code, exit_code::ok) << r.err;
  EXPECT_THAT(r.out, HasSubstr("seepage: cycle 0"));  // progress per nonlinear iteration
  const nlohmann::json s = read_json(out / "summary.json");
  const double q = 0.02546;
  // The search stops at |Q_in − q| ≤ 1e-4 q (reference.discharge_tolerance); the reactions balance
  // to the solver tolerance.
  EXPECT_NEAR(s["discharge_in"].get<double>(), q, 1e-4 * q);
  EXPECT_LT(s["mass_balance_error"].get<double>(), 1e-9);
  // H1 lies between the 1-D Forchheimer–Dupuit levels for the dam's width at mid-height (1.42 m:
  // 0.49 m) and at its base (2.64 m: 0.61 m), benchmarks.md §1.3.
  EXPECT_GT(s["upstream_level"].get<double>(), 0.49);
  EXPECT_LT(s["upstream_level"].get<double>(), 0.61);
  EXPECT_GT(s["history"].size(), 0u);
  EXPECT_EQ(s["cycles"].size(), 3u);
  // probes.csv: the particle solver's columns, one steady row.
  std::ifstream probes(out / "probes.csv");
  std::string header, row, extra;
  std::getline(probes, header);
  std::getline(probes, row);
  EXPECT_EQ(header, "time,P1,P2,P3,P4,reservoir,crest");
  EXPECT_FALSE(std::getline(probes, extra) && !extra.empty());
  std::vector<double> v;
  std::stringstream cells(row);
  for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_EQ(v.size(), 7u);
  EXPECT_EQ(v[0], 0.0);
  // Floor transducers: the pressure head falls downstream and stays below H1; the reservoir
  // station reads H1.
  EXPECT_LT(v[1], s["upstream_level"].get<double>());
  EXPECT_GT(v[1], v[2]);
  EXPECT_GT(v[2], v[3]);
  EXPECT_GT(v[3], v[4]);
  EXPECT_GT(v[4], 0.0);
  EXPECT_NEAR(v[5], s["upstream_level"].get<double>(), 1e-9);  // CSV: 10 significant digits
  std::ifstream line(out / "phreatic_line.csv");
  std::getline(line, header);
  EXPECT_EQ(header, "x,z");
  int points = 0;
  while (std::getline(line, row)) ++points;
  EXPECT_GT(points, 50);
  std::ifstream vtu(out / "seepage.vtu");
  const std::string text((std::istreambuf_iterator<char>(vtu)), {});
  for (const char *field : {"head", "pressure_head", "darcy_velocity", "relative_conductivity", "material"})
    EXPECT_THAT(text, HasSubstr("Name=\"" + std::string(field) + "\"")) << field;
  for (const auto &entry : fs::directory_iterator(out))  // no temporaries left behind
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  fs::remove_all(out);
}

TEST(Cli, SeepageProbeOutsideTheBodyIsNan) {
  const fs::path dir = fresh_directory("cli_seepage_small");
  const fs::path file = write_small_dam(dir, "{reservoir_level: 1.0, tailwater_level: 0.2}");
  ASSERT_EQ(run_isph({"seepage", file.string(), "-o", (dir / "out").string()}).code, exit_code::ok);
  std::ifstream probes(dir / "out/probes.csv");
  std::string header, row;
  std::getline(probes, header);
  std::getline(probes, row);
  EXPECT_EQ(header, "time,base,outside,up,mid");
  EXPECT_THAT(row, MatchesRegex("0,[0-9.]+,nan,1,[0-9.]+"));
  fs::remove_all(dir);
}

TEST(Cli, SeepageResultsAreDeterministic) {
  // DEVELOPERS.md: the same input gives the same result; every output file is identical byte for
  // byte except the wall time in summary.json.
  const fs::path dir = fresh_directory("cli_seepage_twice");
  const fs::path file = write_small_dam(dir, "{reservoir_level: 1.0, tailwater_level: 0.2}");
  ASSERT_EQ(run_isph({"seepage", file.string(), "-o", (dir / "a").string()}).code, exit_code::ok);
  ASSERT_EQ(run_isph({"seepage", file.string(), "-o", (dir / "b").string()}).code, exit_code::ok);
  auto text = [](const fs::path &f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  for (const char *name : {"seepage.vtu", "probes.csv", "phreatic_line.csv"})
    EXPECT_EQ(text(dir / "a" / name), text(dir / "b" / name)) << name;
  nlohmann::json a = read_json(dir / "a/summary.json"), b = read_json(dir / "b/summary.json");
  a.erase("wall_time");
  b.erase("wall_time");
  EXPECT_EQ(a, b);
  fs::remove_all(dir);
}

TEST(Cli, SeepageThatDoesNotConvergeExitsThreeWithADiagnosis) {
  const fs::path dir = fresh_directory("cli_seepage_diverge");
  const fs::path file = write_small_dam(dir, "{reservoir_level: 1.0, tailwater_level: 0.2}");
  const CliResult r = run_isph({"seepage", file.string(), "-o", (dir / "out").string(), "--set", "reference.max_iterations=1"});
  EXPECT_EQ(r.code, exit_code::diverged);
  EXPECT_THAT(r.err, MatchesRegex("isph seepage: .*case\\.yaml: did not converge: Newton did not reach .*\n"));
  EXPECT_FALSE(fs::exists(dir / "out/summary.json"));  // no result rather than a wrong one
  fs::remove_all(dir);
}

TEST(Cli, SeepageWithoutLevelsExitsTwo) {
  const fs::path dir = fresh_directory("cli_seepage_levels");
  const fs::path file = write_small_dam(dir, "{tailwater_level: 0.2}");
  const CliResult r = run_isph({"seepage", file.string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, HasSubstr("boundaries.reservoir_level: the continuum reference needs boundaries.reservoir_level "
                               "or boundaries.inflow.unit_discharge"));
  fs::remove_all(dir);
}

// A case with neither the FE reference's levels nor measured data has nothing to compare with.
TEST(Cli, CompareWithNothingToCompareWithExitsTwo) {
  const fs::path dir = fresh_directory("cli_compare_nothing");
  const CliResult r = run_isph({"compare", (source_dir / "cases/dam_break/case.yaml").string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.code, exit_code::bad_input);
  EXPECT_THAT(r.err, HasSubstr(": boundaries: nothing to compare with: isph compare needs the FE reference"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace isph
