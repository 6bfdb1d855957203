// The initial particle layout: polygon fills, wall layers, the skeleton under walls, the buffer.
#include <cmath>
#include <filesystem>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coupling/discretisation/particle_layout.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {
namespace {

const std::filesystem::path cases_dir = std::filesystem::path(ISPH_SOURCE_DIR) / "cases";

double sum_if(const ParticleLayout &l, ParticleKind k, int material) {
  double s = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l.kind[i] == k && l.material[i] == material) s += l.spacing[i] * l.spacing[i];
  return s;
}

// A tank with a fluid region given by `polygon`; d0 = 0.02.
Case tank_with_fluid(const std::string &polygon) {
  return load_case_from_text("name: fill\n"
                             "domain: {min: [-0.2, -0.2], max: [1.2, 1.2]}\n"
                             "regions:\n"
                             "  water: {kind: fluid, polygon: " + polygon + "}\n"
                             "walls:\n"
                             "  tank: {polyline: [[0, 1], [0, 0], [1, 0], [1, 1]]}\n"
                             "isph: {particle_spacing: 0.02, end_time: 1}\n",
                             "fill.yaml");
}

TEST(ParticleLayout, LatticeAlignedRectangleIsFilledExactly) {
  // Edges on lattice lines: exactly area/d² particles, half a spacing from each edge.
  const ParticleLayout l = make_particle_layout(tank_with_fluid("[[0, 0], [1, 0], [1, 0.5], [0, 0.5]]"));
  EXPECT_EQ(l.count(ParticleKind::fluid), 50u * 25u);
  double lowest = 1e9;
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l.kind[i] == ParticleKind::fluid) lowest = std::min(lowest, l.position[i].y());
  EXPECT_DOUBLE_EQ(lowest, 0.01);
}

TEST(ParticleLayout, PolygonFillMatchesTheAreaWithinOneLatticeRow) {
  // count × d² = area up to boundary cells: |error| ≤ perimeter × d (one lattice row).
  const double d = 0.02;
  for (const std::string &polygon : {std::string("[[0.013, 0.007], [0.93, 0.05], [0.5, 0.77]]"),
                                     std::string("[[0.1, 0.1], [0.9, 0.2], [0.8, 0.9], [0.45, 0.5], [0.2, 0.8]]")}) {
    const Case c = tank_with_fluid(polygon);
    const ParticleLayout l = make_particle_layout(c);
    const Polygon &p = c.regions[0].polygon;
    double perimeter = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) perimeter += (p.edge_end(i) - p.edge_start(i)).norm();
    const double filled = l.count(ParticleKind::fluid) * d * d;
    EXPECT_NEAR(filled, p.area(), perimeter * d) << polygon;
  }
}

TEST(ParticleLayout, FluidInsideAPorousZoneHasTheLargerVolume) {
  // formulation §5.5: V ≈ V_0/n inside a zone of porosity n (spacing ≈ d_0 n^(−1/2)), the lattice
  // fitted to the water's extent in the zone: whole rows and columns, so the particles fill the
  // 1 m × 0.2 m layer exactly (Σ V = its area) and meet the walls half a cell from them.
  const Case c = load_case((cases_dir / "hydrostatic_porous_layer/case.yaml").string());
  const ParticleLayout l = make_particle_layout(c);
  const double n = 0.41, d0 = 0.02, dp = d0 / std::sqrt(n);
  std::size_t inside = 0;
  double left = 1.0, right = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l.kind[i] == ParticleKind::fluid && l.material[i] == 0) {
      ++inside;
      EXPECT_NEAR(l.spacing[i], dp, 0.04 * dp);
      EXPECT_LT(l.position[i].y(), 0.2);
      left = std::min(left, l.position[i].x());
      right = std::max(right, l.position[i].x());
    }
  EXPECT_GT(inside, 0u);
  EXPECT_NEAR(sum_if(l, ParticleKind::fluid, 0), 1.0 * 0.2, 1e-12);
  // What the zone holds once the solver gives each particle V_0/n: its count × d_0²/n is the
  // water in the layer, n × 0.2 m², to the whole-rows-and-columns fit (1 %; rounding rows and
  // columns each to the nearest whole number gave −6.4 %, 192 particles instead of 205).
  EXPECT_NEAR(inside * dp * dp, 0.2, 0.01 * 0.2);
  EXPECT_NEAR(left, 1.0 - right, 1e-12);  // symmetric: the same gap at both walls
  EXPECT_NEAR(sum_if(l, ParticleKind::fluid, -1), 1.0 * 0.3, 2 * (1.0 + 0.3) * d0);
}

TEST(ParticleLayout, WallLayersReachTheKernelSupport) {
  const Case c = load_case((cases_dir / "hydrostatic_porous_layer/case.yaml").string());
  const ParticleLayout l = make_particle_layout(c);
  const double d0 = c.isph.particle_spacing, support = 2 * c.smoothing_length();
  const int layers = c.layers_for_support();
  ASSERT_EQ(layers, 4);
  // Under the floor, away from the corners: rows at −(k + ½) d0, k = 0 … layers − 1.
  std::vector<int> per_layer(layers, 0);
  double deepest = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Vec2 &p = l.position[i];
    if ((l.kind[i] != ParticleKind::wall && l.kind[i] != ParticleKind::dummy) || p.x() < 0.0 || p.x() > 1.0) continue;
    const int k = static_cast<int>(std::lround(-p.y() / d0 - 0.5));
    ASSERT_NEAR(p.y(), -(k + 0.5) * d0, 1e-12);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, layers);
    EXPECT_EQ(l.layer[i], k);
    EXPECT_EQ(l.kind[i], k == 0 ? ParticleKind::wall : ParticleKind::dummy);
    ++per_layer[k];
    deepest = std::max(deepest, -p.y());
  }
  for (int k = 0; k < layers; ++k) EXPECT_EQ(per_layer[k], 50) << "layer " << k;
  // The band [0, layers d0] covers the support: the deepest centre is half a spacing above its bottom.
  EXPECT_GE(deepest + 0.5 * d0, support);
}

TEST(ParticleLayout, CornersAreFilledAndWallPointsAreUnique) {
  const Case c = load_case((cases_dir / "hydrostatic_porous_layer/case.yaml").string());
  const ParticleLayout l = make_particle_layout(c);
  std::set<std::pair<long, long>> seen;
  std::size_t in_corner = 0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    if (l.kind[i] != ParticleKind::wall && l.kind[i] != ParticleKind::dummy) continue;
    const Vec2 &p = l.position[i];
    EXPECT_TRUE(seen.insert({std::lround(p.x() / 0.01), std::lround(p.y() / 0.01)}).second) << p.transpose();
    if (p.x() < 0 && p.y() < 0) ++in_corner;
  }
  // The bottom-left corner block behind both walls, within 4 d0 of the corner (a quarter disc):
  // the 16 lattice points of the 4 × 4 block minus those farther than 0.08 m from the corner.
  std::size_t expected = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) expected += std::hypot((i + 0.5) * 0.02, (j + 0.5) * 0.02) <= 0.08 + 1e-12;
  EXPECT_EQ(in_corner, expected);
}

TEST(ParticleLayout, SkeletonContinuesUnderTheFloorAcrossTheDamBaseOnly) {
  // formulation §4.3: skeleton through the wall, as deep as the wall, only beneath the porous body.
  const Case c = load_case((cases_dir / "rockfill_dam/case.yaml").string());
  const ParticleLayout l = make_particle_layout(c);
  const double ds = c.isph.skeleton_spacing, depth = c.layers_for_support() * c.isph.particle_spacing;
  const double heel = 2.205, toe = 4.845;
  std::size_t under = 0;
  double deepest = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    if (l.kind[i] != ParticleKind::skeleton || l.position[i].y() > 0.0) continue;
    ++under;
    EXPECT_GT(l.position[i].x(), heel);
    EXPECT_LT(l.position[i].x(), toe);
    deepest = std::max(deepest, -l.position[i].y());
  }
  // Lattice columns x = (i + ½) d_s strictly between heel and toe, one per wall layer.
  // (Heel and toe fall on lattice columns at d_s = 0.01 m; those lie on the dam's boundary and are excluded.)
  long columns = 0;
  for (long i = 0; (i + 0.5) * ds < toe - 1e-9; ++i) columns += (i + 0.5) * ds > heel + 1e-9;
  const long rows = std::lround(depth / ds);  // skeleton rows within the wall thickness
  EXPECT_EQ(under, static_cast<std::size_t>(columns * rows));
  EXPECT_NEAR(deepest, depth - 0.5 * ds, 1e-12);
  EXPECT_GE(deepest + 0.5 * ds, 2 * c.smoothing_length());
  // Inside the dam: the polygon area in lattice cells, within one lattice row of the perimeter.
  const Polygon &dam = c.regions[0].polygon;
  const double above = l.count(ParticleKind::skeleton) - under;
  const double perimeter = 2.64 + 0.2 + 2 * std::hypot(1.22, 0.8133);
  EXPECT_NEAR(above * ds * ds, dam.area(), perimeter * ds);
}

TEST(ParticleLayout, SkeletonContinuesIntoSideWallsAndTheirCorner) {
  // A layer across the whole tank touches both side walls and the floor.
  const Case c = load_case((cases_dir / "hydrostatic_porous_layer/case.yaml").string());
  const ParticleLayout l = make_particle_layout(c);
  std::size_t left = 0, corner = 0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    if (l.kind[i] != ParticleKind::skeleton) continue;
    const Vec2 &p = l.position[i];
    EXPECT_LT(p.y(), 0.2);  // never above the layer
    left += p.x() < 0.0 && p.y() > 0.0;
    corner += p.x() < 0.0 && p.y() < 0.0;
  }
  // Rows of the 0.2 m layer × columns through the wall thickness (4 d0), on the d_s lattice.
  const double ds = c.isph.skeleton_spacing, thickness = c.layers_for_support() * c.isph.particle_spacing;
  EXPECT_EQ(left, static_cast<std::size_t>(std::lround(0.2 / ds) * std::lround(thickness / ds)));
  EXPECT_GT(corner, 0u);
}

TEST(ParticleLayout, InflowBufferCarriesTheDischarge) {
  const Case c = load_case((cases_dir / "rockfill_dam/case.yaml").string());
  const ParticleLayout l = make_particle_layout(c);
  // H_in = 0.16 m = 8 d0, 4 columns behind x = 0.
  EXPECT_EQ(l.count(ParticleKind::buffer), 32u);
  EXPECT_NEAR(l.inflow_velocity.x(), 0.02546 / 0.16, 1e-15);
  EXPECT_EQ(l.inflow_velocity.y(), 0.0);
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l.kind[i] == ParticleKind::buffer) {
      EXPECT_LT(l.position[i].x(), 0.0);
      EXPECT_GT(l.position[i].y(), 0.0);
      EXPECT_LT(l.position[i].y(), 0.16);
    }
}

TEST(ParticleLayout, FluidRegionReachingIntoAWallIsAnError) {
  try {
    make_particle_layout(tank_with_fluid("[[0, -0.1], [1, -0.1], [1, 0.5], [0, 0.5]]"));
    FAIL() << "expected a CaseError";
  } catch (const CaseError &e) {
    EXPECT_EQ(e.key_path(), "regions.water.polygon");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_THAT(e.message(), testing::HasSubstr("fluid region 'water' reaches into wall 'tank'"));
  }
}

TEST(ParticleLayout, IsDeterministic) {
  const Case c = load_case((cases_dir / "liu1999_porous_dam_break/case.yaml").string());
  const ParticleLayout a = make_particle_layout(c), b = make_particle_layout(c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position[i], b.position[i]);
    ASSERT_EQ(a.kind[i], b.kind[i]);
  }
}

TEST(ParticleLayout, CoarserSpacingQuartersTheAreaFills) {
  // Area fills scale with 1/d²; walls (fixed layer count) and the skeleton under walls with 1/d.
  const std::string file = (cases_dir / "hydrostatic_porous_layer/case.yaml").string();
  const ParticleLayout fine = make_particle_layout(load_case(file));
  const ParticleLayout coarse = make_particle_layout(load_case(file, {"isph.particle_spacing=0.04"}));
  const double fluid_ratio = double(coarse.count(ParticleKind::fluid)) / fine.count(ParticleKind::fluid);
  EXPECT_NEAR(fluid_ratio, 0.25, 0.03);
  const double wall_ratio = double(coarse.count(ParticleKind::wall)) / fine.count(ParticleKind::wall);
  EXPECT_NEAR(wall_ratio, 0.5, 0.05);
}

}  // namespace
}  // namespace isph
