// The zone mesh of the porous body: conforming quadrilaterals, one material per cell, cell areas
// summing to each zone's polygon area (to round-off: straight-edged cells tile straight-edged
// zones exactly), boundary edges classified by kind.
#include <cmath>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "coupling/discretisation/zone_mesh.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {
namespace {

const std::filesystem::path cases_dir = std::filesystem::path(ISPH_SOURCE_DIR) / "cases";

class ZoneMeshOf : public testing::TestWithParam<std::string> {};

TEST_P(ZoneMeshOf, CellAreasPerMaterialEqualTheZoneAreas) {
  const Case c = load_case((cases_dir / GetParam() / "case.yaml").string());
  const QuadMesh mesh = make_zone_mesh(c, c.reference.mesh_size);
  ASSERT_GT(mesh.cells.size(), 50u);
  std::map<int, double> cell_area, zone_area;
  for (std::size_t k = 0; k < mesh.cells.size(); ++k) {
    const double a = mesh.cell_area(k);
    ASSERT_GT(a, 0.0) << "cell " << k << " is inverted or degenerate";
    cell_area[mesh.cell_material[k]] += a;
  }
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous) zone_area[r.material] += r.polygon.area();
  ASSERT_EQ(cell_area.size(), zone_area.size());
  for (const auto &[material, area] : zone_area)
    EXPECT_NEAR(cell_area[material], area, 1e-10 * area) << c.materials[material].name;
}

TEST_P(ZoneMeshOf, IsConformingWithClassifiedBoundary) {
  const Case c = load_case((cases_dir / GetParam() / "case.yaml").string());
  const QuadMesh mesh = make_zone_mesh(c, c.reference.mesh_size);
  // Every edge has one or two cells (no hanging vertices); boundary edges are the one-cell edges.
  std::map<std::pair<unsigned, unsigned>, std::vector<std::size_t>> cells_of;
  for (std::size_t k = 0; k < mesh.cells.size(); ++k)
    for (int j = 0; j < 4; ++j) {
      const unsigned a = mesh.cells[k][j], b = mesh.cells[k][(j + 1) % 4];
      cells_of[{std::min(a, b), std::max(a, b)}].push_back(k);
    }
  std::size_t single = 0;
  double interface = 0.0;  // length of interior edges between two zones
  for (const auto &[edge, cells] : cells_of) {
    ASSERT_LE(cells.size(), 2u);
    if (cells.size() == 1) ++single;
    else if (mesh.cell_region[cells[0]] != mesh.cell_region[cells[1]])
      interface += (mesh.vertices[edge.second] - mesh.vertices[edge.first]).norm();
  }
  EXPECT_EQ(single, mesh.boundary.size());
  // The boundary is the perimeter of the union: the zone perimeters minus both sides of each interface.
  std::map<BoundaryKind, double> length;
  for (const auto &e : mesh.boundary) length[e.kind] += (mesh.vertices[e.v1] - mesh.vertices[e.v0]).norm();
  double perimeter = 0.0, zone_perimeters = 0.0;
  for (const auto &[kind, l] : length) perimeter += l;
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous)
      for (std::size_t i = 0; i < r.polygon.size(); ++i) zone_perimeters += (r.polygon.edge_end(i) - r.polygon.edge_start(i)).norm();
  EXPECT_NEAR(perimeter, zone_perimeters - 2.0 * interface, 1e-9);
  EXPECT_GT(length[BoundaryKind::wall], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Cases, ZoneMeshOf,
                         testing::Values("rockfill_dam", "rockfill_dam_drain", "rockfill_protection_layer",
                                         "liu1999_porous_dam_break", "hydrostatic_porous_layer"));

TEST(ZoneMesh, RockfillDamBoundaryLengths) {
  const Case c = load_case((cases_dir / "rockfill_dam/case.yaml").string());
  const QuadMesh mesh = make_zone_mesh(c, c.reference.mesh_size);
  std::map<BoundaryKind, double> length;
  for (const auto &e : mesh.boundary) length[e.kind] += (mesh.vertices[e.v1] - mesh.vertices[e.v0]).norm();
  const double slope = std::hypot(1.22, 0.8133);  // 1.5H:1V faces of the 0.8133 m dam
  EXPECT_NEAR(length[BoundaryKind::wall], 2.64, 1e-12);
  EXPECT_NEAR(length[BoundaryKind::upstream], slope, 1e-12);
  EXPECT_NEAR(length[BoundaryKind::downstream], slope, 1e-12);
  EXPECT_NEAR(length[BoundaryKind::top], 0.2, 1e-12);
  EXPECT_EQ(length.count(BoundaryKind::bottom), 0u);
}

TEST(ZoneMesh, LayerAcrossATankIsWalledOnThreeSides) {
  const Case c = load_case((cases_dir / "hydrostatic_porous_layer/case.yaml").string());
  const QuadMesh mesh = make_zone_mesh(c, c.reference.mesh_size);
  std::map<BoundaryKind, double> length;
  for (const auto &e : mesh.boundary) length[e.kind] += (mesh.vertices[e.v1] - mesh.vertices[e.v0]).norm();
  EXPECT_NEAR(length[BoundaryKind::wall], 1.0 + 2 * 0.2, 1e-12);
  EXPECT_NEAR(length[BoundaryKind::top], 1.0, 1e-12);
  EXPECT_EQ(length.size(), 2u);
}

TEST(ZoneMesh, NoCellStraddlesTheDrainInterface) {
  // Every cell lies inside the polygon of its own zone (its centroid and all vertices).
  const Case c = load_case((cases_dir / "rockfill_dam_drain/case.yaml").string());
  const QuadMesh mesh = make_zone_mesh(c, 0.04);
  for (std::size_t k = 0; k < mesh.cells.size(); ++k) {
    const Polygon &zone = c.regions[mesh.cell_region[k]].polygon;
    Vec2 centroid = Vec2::Zero();
    for (unsigned v : mesh.cells[k]) {
      EXPECT_LE(zone.signed_distance(mesh.vertices[v]), 1e-12);
      centroid += 0.25 * mesh.vertices[v];
    }
    EXPECT_TRUE(zone.contains(centroid)) << "cell " << k;
  }
}

TEST(ZoneMesh, FinerSizeGivesMoreCells) {
  const Case c = load_case((cases_dir / "rockfill_dam/case.yaml").string());
  const std::size_t coarse = make_zone_mesh(c, 0.1).cells.size(), fine = make_zone_mesh(c, 0.05).cells.size();
  EXPECT_NEAR(double(fine) / coarse, 4.0, 1.0);
}

}  // namespace
}  // namespace isph
