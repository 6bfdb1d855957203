// The zone mesh as a deal.II triangulation keeps materials, areas and boundary ids.
#include <filesystem>
#include <map>

#include <deal.II/grid/tria.h>
#include <gtest/gtest.h>

#include "reference/zone_triangulation.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {
namespace {

const std::filesystem::path cases_dir = std::filesystem::path(ISPH_SOURCE_DIR) / "cases";

TEST(ZoneTriangulation, MaterialAreasAndBoundaryIdsSurvive) {
  const Case c = load_case((cases_dir / "rockfill_dam_drain/case.yaml").string());
  const QuadMesh mesh = make_zone_mesh(c, c.reference.mesh_size);
  dealii::Triangulation<2> tria;
  reference::build_zone_triangulation(mesh, tria);
  EXPECT_EQ(tria.n_active_cells(), mesh.cells.size());

  std::map<dealii::types::material_id, double> area;
  std::map<dealii::types::boundary_id, double> boundary;
  for (const auto &cell : tria.active_cell_iterators()) {
    area[cell->material_id()] += cell->measure();
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary()) boundary[cell->face(f)->boundary_id()] += cell->face(f)->measure();
  }
  ASSERT_EQ(area.size(), 2u);
  for (const Region &r : c.regions)
    EXPECT_NEAR(area[r.material], r.polygon.area(), 1e-10 * r.polygon.area()) << r.name;
  // The downstream face is the drain's edge plus the body's (not exactly collinear: the drain corner
  // (4.545, 0.2) is given to the mm, the face runs to the 0.8133 m crest).
  const double downstream = std::hypot(4.845 - 4.545, 0.2) + std::hypot(4.545 - 3.625, 0.8133 - 0.2);
  EXPECT_NEAR(boundary[static_cast<int>(BoundaryKind::wall)], 2.64, 1e-12);
  EXPECT_NEAR(boundary[static_cast<int>(BoundaryKind::upstream)], std::hypot(1.22, 0.8133), 1e-12);
  EXPECT_NEAR(boundary[static_cast<int>(BoundaryKind::downstream)], downstream, 1e-12);
  EXPECT_NEAR(boundary[static_cast<int>(BoundaryKind::top)], 0.2, 1e-12);
}

}  // namespace
}  // namespace isph
