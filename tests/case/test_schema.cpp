// The schema is the accepted key set: docs/case-format.md documents exactly its keys (and their
// defaults), and a case using every key is read completely (no schema key is silently ignored).
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coupling/case/case.hpp"
#include "coupling/case/schema.hpp"
#include "isph/schemes/registry.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {
namespace {

const std::filesystem::path source_dir(ISPH_SOURCE_DIR);

/// Rows of the key tables in docs/case-format.md (tables headed | key | type | unit | default | meaning |).
std::map<std::string, std::string> documented_keys() {
  std::ifstream in(source_dir / "docs/case-format.md");
  std::map<std::string, std::string> keys;
  const std::regex header(R"(^\|\s*key\s*\|\s*type\s*\|\s*unit\s*\|\s*default\s*\|\s*meaning\s*\|)");
  const std::regex row(R"(^\|\s*`([^`]+)`\s*\|[^|]*\|[^|]*\|\s*([^|]*?)\s*\|)");
  std::smatch m;
  bool in_key_table = false;
  for (std::string line; std::getline(in, line);) {
    if (std::regex_search(line, header)) in_key_table = true;
    else if (line.empty() || line[0] != '|') in_key_table = false;
    else if (in_key_table && std::regex_search(line, m, row)) keys[m[1]] = m[2];
  }
  return keys;
}

TEST(Schema, DocumentedKeysEqualAcceptedKeys) {
  const std::map<std::string, std::string> documented = documented_keys();
  ASSERT_FALSE(documented.empty()) << "no key table found in docs/case-format.md";
  std::set<std::string> accepted, docs;
  for (const KeySpec &k : case_schema().keys()) accepted.insert(std::string(k.path));
  for (const auto &[key, _] : documented) docs.insert(key);
  std::vector<std::string> undocumented, unknown;
  std::set_difference(accepted.begin(), accepted.end(), docs.begin(), docs.end(), std::back_inserter(undocumented));
  std::set_difference(docs.begin(), docs.end(), accepted.begin(), accepted.end(), std::back_inserter(unknown));
  EXPECT_THAT(undocumented, testing::IsEmpty()) << "accepted but not documented";
  EXPECT_THAT(unknown, testing::IsEmpty()) << "documented but not accepted";
}

TEST(Schema, DocumentedDefaultsEqualTheParserDefaults) {
  const std::map<std::string, std::string> documented = documented_keys();
  for (const KeySpec &k : case_schema().keys()) {
    const auto it = documented.find(std::string(k.path));
    if (it == documented.end()) continue;  // reported by the test above
    // The docs write defaults as code: `0.2`.
    std::string doc = it->second;
    if (doc.size() >= 2 && doc.front() == '`' && doc.back() == '`') doc = doc.substr(1, doc.size() - 2);
    EXPECT_EQ(doc, std::string(k.default_value)) << k.path;
  }
}

TEST(Schema, EveryKeyOfTheSchemaIsReadWhenPresent) {
  // A case that sets every key; the loader's internal check throws std::logic_error if it leaves a
  // schema key unread.
  const std::string file = (source_dir / "tests/data/all_keys.yaml").string();
  Case c;
  ASSERT_NO_THROW(c = load_case(file));
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  for (const KeySpec &k : case_schema().keys()) {
    // Every leaf name appears in the file (a cheap guard that the file covers the schema).
    std::string leaf(k.path.substr(k.path.rfind('.') == std::string_view::npos ? 0 : k.path.rfind('.') + 1));
    if (leaf == "<name>") continue;
    EXPECT_THAT(text, testing::HasSubstr(leaf + ":")) << k.path;
  }
  EXPECT_EQ(c.walls.size(), 1u);
  EXPECT_FALSE(c.isph.schemes.boolean("isph.schemes.DS"));
  EXPECT_EQ(c.isph.schemes.number("isph.ds.alpha"), 0.8);
  EXPECT_EQ(c.isph.schemes.choice("isph.hl_normalisation"), "lattice");
  EXPECT_EQ(c.isph.ppe.solver, "bicgstab");
  EXPECT_EQ(c.reference.degree, 1);
}

TEST(Schema, PatternsResolve) {
  const CaseSchema &schema = case_schema();
  EXPECT_EQ(schema.child_pattern("", "materials"), "materials");
  EXPECT_EQ(schema.child_pattern("materials", "gravel"), "materials.<name>");
  EXPECT_EQ(schema.child_pattern("materials.<name>", "porosity"), "materials.<name>.porosity");
  EXPECT_EQ(schema.child_pattern("isph", "nonsense"), "");
  EXPECT_NE(schema.find("isph.schemes.HL"), nullptr);
  EXPECT_THAT(schema.children("isph.schemes"), testing::UnorderedElementsAre("HS", "HL", "ECS", "GC", "DS", "density_relaxation"));
}

// The scheme keys come from the registry, not from the shared table: the shared schema alone
// does not know them, and every registered scheme's keys are accepted.
TEST(Schema, SchemeKeysComeFromTheRegistry) {
  EXPECT_EQ(shared_case_schema().find("isph.schemes.HL"), nullptr);
  EXPECT_FALSE(shared_case_schema().has_prefix("isph.schemes"));
  for (const SchemeEntry &e : scheme_registry())
    for (const KeySpec &k : e.info.keys) EXPECT_NE(case_schema().find(k.path), nullptr) << k.path;
  EXPECT_EQ(case_schema().contributed().size(), scheme_case_keys().size());
}

}  // namespace
}  // namespace isph
