// Every shipped case loads; overrides change exactly the key they name.
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coupling/case/case.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {
namespace {

const std::filesystem::path cases_dir = std::filesystem::path(ISPH_SOURCE_DIR) / "cases";

std::vector<std::string> shipped_cases() {
  std::vector<std::string> names;
  for (const auto &entry : std::filesystem::directory_iterator(cases_dir))
    if (std::filesystem::exists(entry.path() / "case.yaml")) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ShippedCases, TheIssueListIsPresentEachWithAReadme) {
  const std::vector<std::string> expected{"dam_break",          "hydrostatic_porous_layer",  "liu1999_porous_dam_break",
                                          "rockfill_dam",       "rockfill_dam_drain",        "rockfill_protection_layer"};
  const std::vector<std::string> present = shipped_cases();
  for (const std::string &name : expected) {
    EXPECT_THAT(present, testing::Contains(name));
    EXPECT_TRUE(std::filesystem::exists(cases_dir / name / "README.md")) << name;
  }
}

class EveryShippedCase : public testing::TestWithParam<std::string> {};

TEST_P(EveryShippedCase, LoadsAndIsNamedAfterItsFolder) {
  const Case c = load_case((cases_dir / GetParam() / "case.yaml").string());
  EXPECT_EQ(c.name, GetParam());
  EXPECT_EQ(c.dimension, 2);
  EXPECT_GT(c.isph.particle_spacing, 0.0);
  EXPECT_FALSE(c.walls.empty());
}

INSTANTIATE_TEST_SUITE_P(Cases, EveryShippedCase, testing::ValuesIn(shipped_cases()));

TEST(ShippedCases, RockfillDamMatchesBenchmarksSection1) {
  const Case c = load_case((cases_dir / "rockfill_dam/case.yaml").string());
  ASSERT_EQ(c.materials.size(), 1u);
  EXPECT_DOUBLE_EQ(c.materials[0].porosity, 0.41);
  EXPECT_DOUBLE_EQ(c.materials[0].d50, 0.03504);
  EXPECT_STREQ(c.materials[0].closure->name, "ergun");
  ASSERT_TRUE(c.boundaries.inflow.has_value());
  EXPECT_DOUBLE_EQ(c.boundaries.inflow->unit_discharge, 0.02546);
  // Base 2.64 m, crest 0.2 m at H = 0.8133 m: area (2.64 + 0.2)/2 · 0.8133.
  EXPECT_NEAR(c.regions[0].polygon.area(), 0.5 * (2.64 + 0.2) * 0.8133, 1e-12);
  EXPECT_EQ(c.probe_points.size(), 4u);
  EXPECT_DOUBLE_EQ(c.probe_points[0].position.x(), 2.75);
  // h = 1.2 (d0²/0.41)^½ = 0.03748 m (benchmarks.md §1.5).
  EXPECT_NEAR(c.smoothing_length(), 0.037482, 1e-6);
  EXPECT_EQ(c.layers_for_support(), 4);  // ⌈2h/d0⌉ = ⌈3.748⌉
}

TEST(Overrides, ChangeTheNamedKeyOnly) {
  const std::string file = (cases_dir / "rockfill_dam/case.yaml").string();
  const Case base = load_case(file);
  const Case c = load_case(file, {"isph.particle_spacing=0.04", "materials.gravel.porosity=0.45",
                                  "regions.dam.polygon.2=[3.6, 0.8]", "isph.schemes.DS=false"});
  EXPECT_DOUBLE_EQ(c.isph.particle_spacing, 0.04);
  EXPECT_DOUBLE_EQ(c.materials[0].porosity, 0.45);
  EXPECT_DOUBLE_EQ(c.regions[0].polygon.vertices()[2].y(), 0.8);
  EXPECT_FALSE(c.isph.schemes.boolean("isph.schemes.DS"));
  EXPECT_TRUE(c.isph.schemes.boolean("isph.schemes.HS"));
  EXPECT_DOUBLE_EQ(c.isph.dt_max, base.isph.dt_max);
  EXPECT_DOUBLE_EQ(c.materials[0].d50, base.materials[0].d50);
}

TEST(Overrides, CanAddKeysAndSections) {
  const std::string file = (cases_dir / "dam_break/case.yaml").string();
  const Case c = load_case(file, {"isph.ppe.preconditioner=jacobi", "materials.sand.porosity=0.3",
                                  "materials.sand.d50=0.002"});
  EXPECT_EQ(c.isph.ppe.preconditioner, "jacobi");
  ASSERT_EQ(c.materials.size(), 1u);
  EXPECT_EQ(c.materials[0].name, "sand");
}

TEST(Overrides, LaterOverridesWin) {
  const Case c = load_case((cases_dir / "dam_break/case.yaml").string(), {"isph.cfl=0.3", "isph.cfl=0.1"});
  EXPECT_DOUBLE_EQ(c.isph.cfl, 0.1);
}

TEST(Overrides, BadValuesPointAtTheOverride) {
  const std::string file = (cases_dir / "rockfill_dam/case.yaml").string();
  try {
    load_case(file, {"isph.particle_spacing=-1"});
    FAIL() << "expected a CaseError";
  } catch (const CaseError &e) {
    EXPECT_EQ(e.key_path(), "isph.particle_spacing");
    EXPECT_EQ(e.where().override_text, "isph.particle_spacing=-1");
    EXPECT_THAT(e.what(), testing::HasSubstr("case.yaml: --set isph.particle_spacing=-1: isph.particle_spacing: "
                                             "expected a positive number, found '-1'"));
  }
  EXPECT_THROW(load_case(file, {"isph.particle_spacng=0.04"}), CaseError);
  EXPECT_THROW(load_case(file, {"no_equals_sign"}), CaseError);
  EXPECT_THROW(load_case(file, {"regions.dam.polygon.9=[0, 0]"}), CaseError);
}

}  // namespace
}  // namespace isph
