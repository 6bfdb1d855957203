// Malformed case files: each gives exactly one error naming file, line, column, the full key path
// and what was expected versus found. The base case is valid; every test changes one line of it.
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coupling/case/case.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

// Line numbers are 1-based, as in the messages.
const std::vector<std::string> base_lines{
    /* 1 */ "name: t",
    /* 2 */ "domain: {min: [-0.5, -0.5], max: [2.5, 1.5]}",
    /* 3 */ "materials:",
    /* 4 */ "  sand:",
    /* 5 */ "    porosity: 0.4",
    /* 6 */ "    d50: 0.01",
    /* 7 */ "regions:",
    /* 8 */ "  water: {kind: fluid, polygon: [[0, 0], [1, 0], [1, 0.5], [0, 0.5]]}",
    /* 9 */ "  bed: {kind: porous, material: sand, polygon: [[1, 0], [2, 0], [2, 0.3], [1, 0.3]]}",
    /* 10 */ "walls:",
    /* 11 */ "  floor: {polyline: [[0, 0], [2, 0]]}",
    /* 12 */ "probes:",
    /* 13 */ "  points: {p1: [0.5, 0.1]}",
    /* 14 */ "isph: {particle_spacing: 0.05, end_time: 1.0}",
};

std::string join(const std::vector<std::string> &lines) {
  std::ostringstream s;
  for (const std::string &l : lines) s << l << "\n";
  return s.str();
}

/// The base case with line `n` replaced (an empty replacement deletes the line's content).
std::string with_line(int n, const std::string &text) {
  std::vector<std::string> lines = base_lines;
  lines.at(n - 1) = text;
  return join(lines);
}

/// The base case with `text` inserted after line `n`.
std::string with_inserted(int n, const std::string &text) {
  std::vector<std::string> lines = base_lines;
  lines.insert(lines.begin() + n, text);
  return join(lines);
}

struct Expected {
  int line;
  int column;  ///< 0: not checked
  std::string key_path;
  std::string message;  ///< substring of the message
};

void expect_case_error(const std::string &yaml, const Expected &x) {
  try {
    load_case_from_text(yaml, "case.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const CaseError &e) {
    EXPECT_EQ(e.where().line, x.line) << e.what();
    if (x.column) {
      EXPECT_EQ(e.where().column, x.column) << e.what();
    }
    EXPECT_EQ(e.key_path(), x.key_path) << e.what();
    EXPECT_THAT(e.message(), HasSubstr(x.message));
    // One line, in the documented format.
    const std::string prefix = x.line > 0 ? "case.yaml:" + std::to_string(x.line) + ":" : "case.yaml: ";
    EXPECT_THAT(std::string(e.what()), StartsWith(prefix));
    if (!x.key_path.empty()) {
      EXPECT_THAT(std::string(e.what()), HasSubstr(": " + x.key_path + ": "));
    }
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(MalformedCase, TheBaseCaseIsValid) { EXPECT_NO_THROW(load_case_from_text(join(base_lines), "case.yaml")); }

TEST(MalformedCase, PorosityAboveOne) {
  expect_case_error(with_line(5, "    porosity: 1.7"),
                    {5, 15, "materials.sand.porosity", "expected a porosity in (0, 1], found '1.7'"});
}

TEST(MalformedCase, PorosityZero) {
  expect_case_error(with_line(5, "    porosity: 0"), {5, 15, "materials.sand.porosity", "in (0, 1], found '0'"});
}

TEST(MalformedCase, NegativeGrainSize) {
  expect_case_error(with_line(6, "    d50: -0.01"), {6, 10, "materials.sand.d50", "expected a positive number, found '-0.01'"});
}

TEST(MalformedCase, UnknownTopLevelKeyWithSuggestion) {
  expect_case_error(with_line(3, "materails:"), {3, 1, "materails", "unknown key 'materails' (did you mean 'materials'?)"});
}

TEST(MalformedCase, UnknownNestedKeyWithSuggestion) {
  expect_case_error(with_line(14, "isph: {particle_spacng: 0.05, end_time: 1.0}"),
                    {14, 8, "isph.particle_spacng", "did you mean 'particle_spacing'?"});
}

TEST(MalformedCase, UnknownKeyWithoutCloseMatchListsTheOptions) {
  expect_case_error(with_inserted(6, "    colour: red"), {7, 5, "materials.sand.colour", "expected one of d50, porosity, resistance"});
}

TEST(MalformedCase, MissingRequiredKey) {
  expect_case_error(with_line(14, "isph: {end_time: 1.0}"),
                    {14, 1, "isph.particle_spacing", "missing required key (reference particle spacing"});
}

TEST(MalformedCase, NotANumber) {
  expect_case_error(with_line(14, "isph: {particle_spacing: fast, end_time: 1.0}"),
                    {14, 26, "isph.particle_spacing", "expected a number, found 'fast'"});
}

TEST(MalformedCase, SelfIntersectingPolygon) {
  expect_case_error(with_line(8, "  water: {kind: fluid, polygon: [[0, 0], [1, 0.5], [1, 0], [0, 0.5]]}"),
                    {8, 33, "regions.water.polygon", "the polygon is not simple: edge 0-1 intersects edge 2-3"});
}

TEST(MalformedCase, PolygonWithTwoVertices) {
  expect_case_error(with_line(8, "  water: {kind: fluid, polygon: [[0, 0], [1, 0]]}"),
                    {8, 33, "regions.water.polygon", "expected at least 3 points, found 2"});
}

TEST(MalformedCase, PointWithThreeCoordinates) {
  expect_case_error(with_line(13, "  points: {p1: [0.5, 0.1, 0.0]}"),
                    {13, 16, "probes.points.p1", "expected a point [x, y], found a list of 3"});
}

TEST(MalformedCase, ProbeOutsideTheDomain) {
  expect_case_error(with_line(13, "  points: {p1: [5.0, 0.1]}"),
                    {13, 16, "probes.points.p1", "probe (5, 0.1) lies outside the domain [(-0.5, -0.5), (2.5, 1.5)]"});
}

TEST(MalformedCase, UndefinedMaterialWithSuggestion) {
  expect_case_error(with_line(9, "  bed: {kind: porous, material: snad, polygon: [[1, 0], [2, 0], [2, 0.3], [1, 0.3]]}"),
                    {9, 33, "regions.bed.material", "no material named 'snad' in materials (did you mean 'sand'?)"});
}

TEST(MalformedCase, PorousRegionWithoutMaterial) {
  expect_case_error(with_line(9, "  bed: {kind: porous, polygon: [[1, 0], [2, 0], [2, 0.3], [1, 0.3]]}"),
                    {9, 3, "regions.bed", "a porous region needs a material"});
}

TEST(MalformedCase, MaterialOnAFluidRegion) {
  expect_case_error(with_line(8, "  water: {kind: fluid, material: sand, polygon: [[0, 0], [1, 0], [1, 0.5], [0, 0.5]]}"),
                    {8, 34, "regions.water.material", "only porous regions have a material; this region is fluid"});
}

TEST(MalformedCase, UnknownClosureWithSuggestion) {
  expect_case_error(with_inserted(6, "    resistance: {closure: ergum}"),
                    {7, 27, "materials.sand.resistance.closure", "expected one of ergun, kozeny_carman, engelund, van_gent, found 'ergum' (did you mean 'ergun'?)"});
}

TEST(MalformedCase, UnknownRegionKind) {
  expect_case_error(with_line(8, "  water: {kind: liquid, polygon: [[0, 0], [1, 0], [1, 0.5], [0, 0.5]]}"),
                    {8, 17, "regions.water.kind", "expected one of fluid, porous, wall, found 'liquid'"});
}

TEST(MalformedCase, OverlappingPorousRegions) {
  expect_case_error(
      with_inserted(9, "  toe: {kind: porous, material: sand, polygon: [[1.5, 0], [2.2, 0], [2.2, 0.3], [1.5, 0.3]]}"),
      {10, 48, "regions.toe.polygon", "overlaps porous region 'bed' by 0.15 m²"});
}

TEST(MalformedCase, OverlappingFluidRegions) {
  expect_case_error(with_inserted(9, "  more: {kind: fluid, polygon: [[0.5, 0], [0.8, 0], [0.8, 0.6], [0.5, 0.6]]}"),
                    {10, 32, "regions.more.polygon", "overlaps fluid region 'water'"});
}

TEST(MalformedCase, AdjacentPorousRegionsAreFine) {
  EXPECT_NO_THROW(load_case_from_text(
      with_inserted(9, "  toe: {kind: porous, material: sand, polygon: [[2, 0], [2.4, 0], [2.4, 0.3], [2, 0.3]]}"),
      "case.yaml"));
}

TEST(MalformedCase, WallThinnerThanTheKernelSupport) {
  // d0 = 0.05, min n = 0.4: h = 1.2 (0.05²/0.4)^½ = 0.09487, 2h = 0.1897 needs 4 layers.
  expect_case_error(with_line(11, "  floor: {polyline: [[0, 0], [2, 0]], layers: 2}"),
                    {11, 47, "walls.floor.layers", "2 layers of d_0 = 0.05 m are 0.1 m thick, less than the kernel support"});
}

TEST(MalformedCase, DomainUpsideDown) {
  expect_case_error(with_line(2, "domain: {min: [-0.5, -0.5], max: [-1, 1.5]}"),
                    {2, 34, "domain.max", "expected a point above and to the right of domain.min"});
}

TEST(MalformedCase, FractionalIntegerKey) {
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, ppe: {max_iterations: 2.5}}"),
                    {14, 69, "isph.ppe.max_iterations", "expected an integer in [1, 100000], found '2.5'"});
}

// Integers are never cut to 32 bits (issue 12, class 1): each integer key has a range. (More
// inputs of each class at the command line: tests/app/test_hostile_input.cpp.)
TEST(MalformedCase, IntegerBeyondItsRangeIsRefusedNotCut) {
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, reorder_interval: 0x100000000}"),
                    {14, 65, "isph.reorder_interval", "expected an integer in [1, 1000000], found '0x100000000'"});
  expect_case_error(with_line(11, "  floor: {polyline: [[0, 0], [2, 0]], layers: 4294967300}"),
                    {11, 47, "walls.floor.layers", "expected an integer in [1, 64], found '4294967300'"});
}

// No bound of Δt and no interval below the time-step floor 1e-9 end_time (issue 12, class 3): a run
// that would freeze simulated time or spin in its schedule is refused before it starts.
TEST(MalformedCase, IntervalsAndTimeStepBoundsBelowTheFloorAreRefused) {
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, output_interval: 1.0e-20}"),
                    {14, 64, "isph.output_interval", "an interval of 1e-20 s is below the time-step floor 1e-9 isph.end_time = 1e-09 s"});
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, dt_max: 1.0e-300}"),
                    {14, 55, "isph.dt_max", "Δt_max = '1.0e-300' s is below the time-step floor"});
  expect_case_error(with_inserted(1, "gravity: [0, -1.0e300]"),
                    {2, 10, "gravity", "limits Δt to 0.25 (h/|g|)^(1/2) ="});
}

TEST(MalformedCase, NotABoolean) {
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, schemes: {HS: maybe}}"),
                    {14, 61, "isph.schemes.HS", "expected true or false, found 'maybe'"});
}

TEST(MalformedCase, DuplicateKey) {
  expect_case_error(with_line(13, "  points: {p1: [0.5, 0.1], p1: [0.6, 0.1]}"),
                    {13, 28, "probes.points.p1", "duplicate key 'p1'"});
}

TEST(MalformedCase, YamlSyntaxError) {
  expect_case_error(with_line(8, "  water: {kind: fluid, polygon: [[0, 0], [1, 0], [1, 0.5], [0, 0.5]}"),
                    {8, 0, "", "invalid YAML"});
}

TEST(MalformedCase, RegionVertexOutsideTheDomain) {
  expect_case_error(with_line(9, "  bed: {kind: porous, material: sand, polygon: [[1, 0], [3, 0], [2, 0.3], [1, 0.3]]}"),
                    {9, 57, "regions.bed.polygon.1", "point (3, 0) lies outside the domain"});
}

TEST(MalformedCase, ThreeDimensionalCase) {
  expect_case_error(with_inserted(1, "dimension: 3"), {2, 12, "dimension", "3-D cases are not supported yet"});
}

TEST(MalformedCase, GravityWithThreeComponents) {
  expect_case_error(with_inserted(1, "gravity: [0, -9.81, 0]"), {2, 10, "gravity", "expected a point [x, y], found a list of 3"});
}

TEST(MalformedCase, ScalarWhereAMapIsExpected) {
  expect_case_error(with_line(14, "isph: 0.05"), {14, 7, "isph", "expected a map with keys"});
}

TEST(MalformedCase, NameWithASpace) {
  expect_case_error(with_line(4, "  my sand:"), {4, 3, "materials.my sand", "expected a name of letters, digits"});
}

TEST(MalformedCase, CourantNumberAboveOne) {
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, cfl: 1.5}"),
                    {14, 52, "isph.cfl", "expected a Courant number in (0, 1], found '1.5'"});
}

TEST(MalformedCase, DensityRelaxationAboveItsRange) {
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, schemes: {density_relaxation: 0.5}}"),
                    {14, 77, "isph.schemes.density_relaxation",
                     "expected a relaxation coefficient in [0, 0.1] (0.05 already blows up the filling case), found '0.5'"});
}

TEST(MalformedCase, SchemeParameterOutsideItsRange) {
  // A key a scheme declares (isph/schemes/), read by its declared range.
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, ds: {alpha: 1.5}}"),
                    {14, 59, "isph.ds.alpha", "expected a fraction of the particle spacing in (0, 1], found '1.5'"});
}

TEST(MalformedCase, ConjugateGradientsOnTheNonSymmetricPpe) {
  // The wall extrapolation makes the PPE non-symmetric: CG is refused, not run on it.
  expect_case_error(with_line(14, "isph: {particle_spacing: 0.05, end_time: 1.0, ppe: {solver: cg}}"),
                    {14, 61, "isph.ppe.solver", "cg needs a symmetric matrix"});
}

TEST(MalformedCase, PeriodicDirectionShorterThanThreeNeighbourCells) {
  // d0 = 0.1, clear water: h = 0.12, neighbour cells of 2h (1 + skin/2) = 0.252 m; the 0.5 m period
  // holds one whole cell, and the neighbour search would meet a particle's images twice.
  expect_case_error("name: short\n"
                    "domain: {min: [0, -0.5], max: [0.5, 1.0], periodic_x: true}\n"
                    "regions: {water: {kind: fluid, polygon: [[0, 0], [0.5, 0], [0.5, 0.2], [0, 0.2]]}}\n"
                    "walls: {floor: {polyline: [[0, 0], [0.5, 0]]}}\n"
                    "isph: {particle_spacing: 0.1, end_time: 1.0}\n",
                    {2, 31, "domain.max", "the periodic x direction is 0.5 m long, less than three neighbour cells"});
}

TEST(MalformedCase, NoWater) {
  std::vector<std::string> lines = base_lines;
  lines.erase(lines.begin() + 7);  // drop the water region (line 8)
  expect_case_error(join(lines), {7, 1, "regions", "the case has no water"});
}

// Measured profiles (docs/case-format.md "Measured data"): two profiles at one time, a gauge that is
// not a station, an empty scoring window, other keys without the profiles.
TEST(MalformedCase, MeasuredProfilesAtTheSameTime) {
  expect_case_error(with_inserted(14, "measured: {profiles: {a: {time: 0.2, file: a.dat}, b: {time: 0.2, file: b.dat}}}"),
                    {15, 62, "measured.profiles.b.time", "profile 'a' has the same time, '0.2' s"});
}

TEST(MalformedCase, MeasuredGaugeThatIsNotAStation) {
  expect_case_error(with_inserted(14, "measured: {profiles: {a: {time: 0.2, file: a.dat}}, gauge: p1}"),
                    {15, 60, "measured.gauge", "expected the name of a probes.stations entry, found 'p1'"});
}

TEST(MalformedCase, MeasuredScoringWindowEmpty) {
  expect_case_error(with_inserted(14, "measured: {profiles: {a: {time: 0.2, file: a.dat}}, score_from: 0.5, score_to: 0.4}"),
                    {15, 80, "measured.score_to", "the scoring window [0.500000, 0.400000] s is empty"});
}

TEST(MalformedCase, MeasuredKeysWithoutProfiles) {
  expect_case_error(with_inserted(14, "measured: {score_from: 0.5}"),
                    {15, 1, "measured", "expected measured.profiles"});
}

TEST(MalformedCase, EmptyFile) { expect_case_error("", {0, 0, "name", "missing required key"}); }

}  // namespace
}  // namespace isph
