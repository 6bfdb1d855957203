// Hostile input at the command line (issue 12): every refusal is one line, names the key (or the
// option) and the limit, exits 2, and runs nothing. One row per input; the classes of the issue:
// 1 integers cut to 32 bits, 3 loops that never end, 6 messages that break the one-line promise,
// 7 output paths.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "isph/app/exit_codes.hpp"
#include "tests/app/cli_driver.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing_support::fresh_directory;
using testing_support::run_isph;

const std::string dam_break = std::string(ISPH_SOURCE_DIR) + "/cases/dam_break/case.yaml";

struct Hostile {
  const char *name;
  std::vector<std::string> args;  ///< after `isph`; OUT stands for a fresh output directory
  std::string message;            ///< a substring of the one line on stderr
};

class HostileInput : public testing::TestWithParam<Hostile> {};

TEST_P(HostileInput, IsOneLineExitTwoAndRunsNothing) {
  const Hostile &h = GetParam();
  const fs::path out = fresh_directory(std::string("hostile_") + h.name);
  std::vector<std::string> args = h.args;
  for (std::string &a : args)
    if (a == "OUT") a = out.string();
  const auto r = run_isph(args);
  EXPECT_EQ(r.code, exit_code::bad_input) << r.err;
  EXPECT_THAT(r.err, HasSubstr(h.message));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty() || r.out.find("isph run") == std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  fs::remove_all(out);
}

std::vector<std::string> check(const std::string &set) { return {"check", dam_break, "--set", set}; }
std::vector<std::string> run(const std::string &set) { return {"run", dam_break, "-o", "OUT", "--set", set}; }

INSTANTIATE_TEST_SUITE_P(
    Classes, HostileInput,
    testing::Values(
        // 1. Integers are range-checked, never cut.
        Hostile{"reorder_hex", run("isph.reorder_interval=0x100000000"), "isph.reorder_interval: expected an integer in [1, 1000000], found '0x100000000'"},
        Hostile{"reorder_huge", check("isph.reorder_interval=99999999999999999999999"), "isph.reorder_interval: expected an integer in [1, 1000000]"},
        Hostile{"reorder_negative", check("isph.reorder_interval=-1"), "isph.reorder_interval: expected an integer in [1, 1000000], found '-1'"},
        Hostile{"layers_2_32", check("walls.tank.layers=4294967300"), "walls.tank.layers: expected an integer in [1, 64], found '4294967300'"},
        Hostile{"ppe_iterations", check("isph.ppe.max_iterations=4294967295"), "isph.ppe.max_iterations: expected an integer in [1, 100000]"},
        Hostile{"refinements", check("reference.global_refinements=40"), "reference.global_refinements: expected an integer in [0, 12], found '40'"},
        Hostile{"cycles", check("reference.adaptive_cycles=1000"), "reference.adaptive_cycles: expected an integer in [0, 20]"},
        Hostile{"degree", check("reference.degree=4294967297"), "reference.degree: expected an integer in [1, 4]"},
        Hostile{"dimension", check("dimension=4294967298"), "dimension: expected an integer in [2, 3]"},
        // 2. A case the machine cannot hold is refused from its estimate, before any allocation.
        Hostile{"spacing_too_fine", check("isph.particle_spacing=1e-5"), "isph.particle_spacing: the particle solver needs about"},
        Hostile{"skeleton_too_fine", {"check", std::string(ISPH_SOURCE_DIR) + "/cases/liu1999_porous_dam_break/case.yaml", "--set", "isph.skeleton_spacing=1e-5"},
                "isph.skeleton_spacing: the particle solver needs about"},
        Hostile{"refinements_too_many", {"seepage", std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml", "-o", "OUT", "--set", "reference.global_refinements=12"},
                "reference.global_refinements: the FE reference needs about"},
        Hostile{"memory_limit", {"run", dam_break, "-o", "OUT", "--max-memory", "1MB"}, "exceeds the memory limit of 1 MB (--max-memory"},
        Hostile{"memory_limit_garbage", {"check", dam_break, "--max-memory", "lots"}, "--max-memory"},
        // 3. Nothing below the time-step floor 1e-9 end_time.
        Hostile{"output_interval", run("isph.output_interval=1e-20"), "isph.output_interval: an interval of 1e-20 s is below the time-step floor"},
        Hostile{"probe_interval", run("isph.probe_interval=1e-20"), "isph.probe_interval: an interval of 1e-20 s is below the time-step floor"},
        Hostile{"checkpoint_interval", run("isph.checkpoint_interval=1e-20"), "isph.checkpoint_interval: an interval of 1e-20 s is below"},
        Hostile{"dt_max", run("isph.dt_max=1e-300"), "isph.dt_max: Δt_max = '1e-300' s is below the time-step floor"},
        Hostile{"gravity", run("gravity=[0, -1e300]"), "gravity: |g| = 1e+300 m/s² limits Δt to 0.25 (h/|g|)^(1/2)"},
        Hostile{"viscosity", run("fluid.kinematic_viscosity=1e300"), "fluid.kinematic_viscosity: ν limits Δt to 0.125 h²/ν"},
        // 5. Cases that discretise to nothing or to garbage.
        Hostile{"spacing_above_the_water", check("isph.particle_spacing=0.5"), "regions.column.polygon: fluid region 'column' holds no particle at d_0 = 0.5 m"},
        Hostile{"lattice_origin_far", check("isph.lattice_origin=[1e15, 0]"), "isph.lattice_origin: the lattice origin (1e+15, 0) lies more than 10^6 particle spacings from the domain"},
        Hostile{"lattice_origin_huge", check("isph.lattice_origin=[1e300, 1e300]"), "isph.lattice_origin: the lattice origin"},
        Hostile{"porosity_tiny", {"check", std::string(ISPH_SOURCE_DIR) + "/cases/liu1999_porous_dam_break/case.yaml", "--set", "materials.crushed_rock.porosity=1e-300"},
                "materials.crushed_rock.porosity: a porosity of '1e-300' is below 0.05"},
        // 6. Command-line errors in one line.
        Hostile{"no_command", {}, "isph: a command is required: check, run, seepage, compare or schemes"},
        Hostile{"unknown_command", {"chekc", dam_break}, "isph: unknown command 'chekc' (did you mean 'check'?)"},
        Hostile{"control_characters", {"ru\nn"}, "isph: unknown command 'ru\\x0an' (did you mean 'run'?)"},
        Hostile{"missing_case", {"run"}, "isph: CASE is required (isph run --help)"},
        Hostile{"unknown_option", {"check", dam_break, "--bogus"}, "The following argument was not expected: --bogus"},
        Hostile{"threads_zero", {"run", dam_break, "-o", "OUT", "--threads", "0"}, "--threads: Value 0 not in range 1 to 1024"},
        Hostile{"huge_list_index", check("walls.tank.polyline.99999999999999999999=[0, 0]"), "walls.tank.polyline.99999999999999999999: expected an index below 4"},
        Hostile{"set_created_section", check("regions.new.kind=fluid"), "--set regions.new.kind=fluid: regions.new.polygon: missing required key"},
        Hostile{"set_created_unknown_key", check("reference.foo.bar=1"), "--set reference.foo.bar=1: reference.foo: unknown key 'foo'"},
        Hostile{"directory_as_case", {"check", std::string(ISPH_SOURCE_DIR) + "/cases/dam_break"}, "cases/dam_break: is a directory, not a case file"},
        Hostile{"device_as_case", {"check", "/dev/zero"}, "/dev/zero: is not a regular file; a case is a YAML file"},
        // 7. Output paths, and levels outside the domain.
        Hostile{"reservoir_above_domain", {"seepage", std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml", "-o", "OUT", "--set", "boundaries.reservoir_level=5"},
                "boundaries.reservoir_level: the level 5 m lies above the top of the domain"},
        Hostile{"tailwater_above_domain", check("boundaries.tailwater_level=1e300"), "boundaries.tailwater_level: the level 1e+300 m lies above the top of the domain (y = 1.2 m)"},
        Hostile{"empty_output_run", {"run", dam_break, "-o", ""}, "isph run: -o: expected an output directory, found ''"},
        Hostile{"empty_output_check", {"check", dam_break, "-o", ""}, "isph check: -o: expected an output directory, found ''"},
        Hostile{"output_is_a_file", {"seepage", std::string(ISPH_SOURCE_DIR) + "/cases/rockfill_dam/case.yaml", "-o", dam_break},
                "isph seepage: -o: '" + dam_break + "' exists and is not a directory"}),
    [](const testing::TestParamInfo<Hostile> &i) { return std::string(i.param.name); });

// Case files that are not one clean document: a second YAML document, a stray ',', a name that is not UTF-8,
// control characters in an override — each one line naming where.
TEST(HostileCaseFiles, AreOneLineExitTwo) {
  const fs::path dir = fresh_directory("hostile_files");
  fs::create_directories(dir);
  std::ifstream in(dam_break);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir / "two.yaml") << text << "---\nname: second\n";
  std::ofstream(dir / "latin1.yaml") << "name: caf\xe9\n" << text.substr(text.find('\n', text.find("name:")) + 1);
  std::ofstream(dir / "latin1_key.yaml") << text << "\xff: 1\n";
  // yaml-cpp 0.7 repeats an empty document forever at a ',' it cannot place (found by the fuzzer in
  // a binary file beginning " ,"): refused at the comma.
  std::ofstream(dir / "comma.yaml") << " ,\xb9\x8c\n";
  std::ofstream(dir / "comma_second.yaml") << text << "---\n,\n";
  const auto expect = [&](const std::vector<std::string> &args, const std::string &message) {
    const auto r = run_isph(args);
    EXPECT_EQ(r.code, exit_code::bad_input) << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  expect({"check", (dir / "two.yaml").string()}, "a second YAML document; a case file holds one");
  expect({"check", (dir / "comma.yaml").string()}, "comma.yaml:1:2: invalid YAML: unexpected ','");
  expect({"check", (dir / "comma_second.yaml").string()}, "a second YAML document; a case file holds one");
  expect({"check", (dir / "latin1.yaml").string()}, "latin1.yaml:1:7: name: expected UTF-8 text without control characters");
  // A key that is not UTF-8 is echoed as \xNN (found by the mutation fuzzer): the line stays text.
  expect({"check", (dir / "latin1_key.yaml").string()}, ": \\xff: unknown key '\\xff'");
  expect({"check", dam_break, "--set", std::string("name=a\x01" "b")}, "\\x01");
  expect({"check", dam_break, "--set", "name=\"two\\nlines\""}, "name: expected UTF-8 text without control characters");
  fs::remove_all(dir);
}

// YAML a case file may not use, and sizes it may not reach (class 2: validation is quadratic in
// a polygon's vertices and in the regions, so both are bounded): refused where they are written.
TEST(HostileCaseFiles, YamlFeaturesAndSizesAreRefusedWhereWritten) {
  const fs::path dir = fresh_directory("hostile_yaml");
  fs::create_directories(dir);
  std::ifstream in(dam_break);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto expect = [&](const std::string &name, const std::string &content, const std::string &message) {
    std::ofstream(dir / name) << content;
    const auto r = run_isph({"check", (dir / name).string()});
    EXPECT_EQ(r.code, exit_code::bad_input) << name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  // An unclosed quote swallows the keys below it; the error is at the quote, not at line 1 or the end.
  expect("quote.yaml", "name: dam\ndescription: \"an open quote\n" + text.substr(text.find("fluid:")),
         "quote.yaml:2:14: unclosed quote: a quoted value must end on its line");
  expect("quote_at_end.yaml", text + "description: 'never closed", "unclosed quote: a quoted value must end on its line");
  // An alias would report errors at its anchor.
  expect("alias.yaml", "name: &n dam\n" + text.substr(text.find('\n', text.find("name:")) + 1),
         "alias.yaml:1:7: anchors (&n) are not supported in a case file");
  // An alias of no anchor: the parser's own error, at the alias.
  const auto lines = std::count(text.begin(), text.end(), '\n');
  expect("bad_alias.yaml", text + "description: *nowhere\n",
         "bad_alias.yaml:" + std::to_string(lines + 1) + ":14: invalid YAML: the referenced anchor is not defined");
  expect("alias_of_anchor.yaml", "name: &n dam\ndescription: *n\n", "alias_of_anchor.yaml:1:7: anchors (&n) are not supported");
  // A polygon of max_points + 1 = 4097 vertices (a circle) and 257 regions.
  const std::string polygon_line = text.substr(text.find("    polygon:"), text.find('\n', text.find("    polygon:")) - text.find("    polygon:"));
  std::string circle = "    polygon: [";
  for (int k = 0; k <= 4096; ++k)
    circle += (k ? ", [" : "[") + std::to_string(0.07 + 0.07 * std::cos(k * 2 * M_PI / 4097)) + ", " +
              std::to_string(0.15 + 0.07 * std::sin(k * 2 * M_PI / 4097)) + "]";
  std::string with_circle = text;
  with_circle.replace(with_circle.find(polygon_line), polygon_line.size(), circle + "]");
  expect("points.yaml", with_circle, "regions.column.polygon: expected at most 4096 points, found 4097");
  std::string regions = "regions:\n";
  for (int k = 0; k < 257; ++k)
    regions += "  r" + std::to_string(k) + ": {kind: fluid, polygon: [[" + std::to_string(0.001 * k) + ", 0], [" +
               std::to_string(0.001 * k + 0.0005) + ", 0], [" + std::to_string(0.001 * k + 0.0005) + ", 0.1], [" +
               std::to_string(0.001 * k) + ", 0.1]]}\n";
  std::string with_regions = text;
  with_regions.replace(with_regions.find("regions:"), with_regions.find("walls:") - with_regions.find("regions:"), regions + "\n");
  expect("regions.yaml", with_regions, "regions: expected at most 256 entries, found 257");
  expect("huge.yaml", text + "# " + std::string(5 << 20, 'x') + "\n", "huge.yaml: is larger than 4 MiB");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace isph
