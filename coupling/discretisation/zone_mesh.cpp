#include "coupling/discretisation/zone_mesh.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

#include <gmsh.h>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

const char *to_string(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::wall: return "wall";
    case BoundaryKind::upstream: return "upstream";
    case BoundaryKind::downstream: return "downstream";
    case BoundaryKind::top: return "top";
    case BoundaryKind::bottom: return "bottom";
  }
  return "?";
}

double QuadMesh::cell_area(std::size_t cell) const {
  double twice = 0.0;
  for (int k = 0; k < 4; ++k) twice += cross(vertices[cells[cell][k]], vertices[cells[cell][(k + 1) % 4]]);
  return 0.5 * twice;
}

namespace {

// gmsh keeps global state: one model at a time, set up and torn down around each use. It also sets
// the process's OpenMP team size from General.NumThreads (to 1 here), which the session gives back:
// the particle steps after a seepage start ran on one thread where the caller had asked for more.
std::mutex gmsh_mutex;

class GmshSession {
 public:
  GmshSession() {
#ifdef _OPENMP
    caller_threads_ = omp_get_max_threads();
#endif
    gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.NumThreads", 1);  // deterministic meshes
    gmsh::model::add("zones");
  }
  ~GmshSession() {
    gmsh::finalize();
#ifdef _OPENMP
    omp_set_num_threads(caller_threads_);
#endif
  }
  GmshSession(const GmshSession &) = delete;
  GmshSession &operator=(const GmshSession &) = delete;

 private:
  int caller_threads_ = 1;
};

int add_polygon_surface(const Polygon &polygon, double size) {
  std::vector<int> points, lines;
  for (const Vec2 &v : polygon.vertices()) points.push_back(gmsh::model::occ::addPoint(v.x(), v.y(), 0.0, size));
  for (std::size_t i = 0; i < points.size(); ++i)
    lines.push_back(gmsh::model::occ::addLine(points[i], points[(i + 1) % points.size()]));
  return gmsh::model::occ::addPlaneSurface({gmsh::model::occ::addCurveLoop(lines)});
}

bool on_walls(const Case &c, const Vec2 &a, const Vec2 &b, double tolerance) {
  const Vec2 mid = 0.5 * (a + b);
  for (const Wall &w : c.walls)
    if (w.polyline.closest(a).distance <= tolerance && w.polyline.closest(b).distance <= tolerance &&
        w.polyline.closest(mid).distance <= tolerance)
      return true;
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::wall && r.polygon.distance_to_boundary(a) <= tolerance &&
        r.polygon.distance_to_boundary(b) <= tolerance && r.polygon.distance_to_boundary(mid) <= tolerance)
      return true;
  return false;
}

}  // namespace

QuadMesh make_zone_mesh(const Case &c, double mesh_size) {
  std::vector<int> zones;  // region indices of the porous regions, in case order
  for (std::size_t r = 0; r < c.regions.size(); ++r)
    if (c.regions[r].kind == RegionKind::porous) zones.push_back(static_cast<int>(r));
  if (zones.empty()) c.fail("regions", "the continuum reference needs at least one porous region");

  std::lock_guard<std::mutex> lock(gmsh_mutex);
  GmshSession session;

  // The all-quad subdivision halves every edge, so mesh triangles at twice the target size.
  const double coarse = 2.0 * mesh_size;
  std::vector<std::pair<int, int>> inputs;
  for (int r : zones) inputs.push_back({2, add_polygon_surface(c.regions[r].polygon, coarse)});
  std::vector<std::pair<int, int>> fragments;
  std::vector<std::vector<std::pair<int, int>>> fragment_of;
  if (inputs.size() > 1) {
    // Fragmenting makes the zones share their interface curves, so the mesh conforms there.
    gmsh::model::occ::fragment({inputs.front()}, {inputs.begin() + 1, inputs.end()}, fragments, fragment_of);
  } else {
    fragment_of = {{inputs.front()}};
  }
  gmsh::model::occ::synchronize();

  gmsh::option::setNumber("Mesh.MeshSizeMax", coarse);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.25 * coarse);
  gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay
  gmsh::option::setNumber("Mesh.RecombineAll", 1);
  gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 1);  // Blossom
  gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 1);    // all quadrilaterals
  gmsh::model::mesh::generate(2);

  QuadMesh mesh;
  std::vector<std::size_t> node_tags;
  std::vector<double> coordinates, parametric;
  gmsh::model::mesh::getNodes(node_tags, coordinates, parametric, -1, -1, /*includeBoundary=*/true);
  std::map<std::size_t, unsigned> index_of;
  for (std::size_t k = 0; k < node_tags.size(); ++k) {
    if (index_of.count(node_tags[k])) continue;
    index_of[node_tags[k]] = static_cast<unsigned>(mesh.vertices.size());
    mesh.vertices.emplace_back(coordinates[3 * k], coordinates[3 * k + 1]);
  }

  for (std::size_t z = 0; z < zones.size(); ++z) {
    if (fragment_of[z].size() != 1)
      throw std::logic_error("zone mesh: porous region '" + c.regions[zones[z]].name + "' fragmented into " +
                             std::to_string(fragment_of[z].size()) + " surfaces");
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> element_tags, element_nodes;
    gmsh::model::mesh::getElements(types, element_tags, element_nodes, 2, fragment_of[z].front().second);
    for (std::size_t t = 0; t < types.size(); ++t) {
      if (types[t] != 3) throw std::logic_error("zone mesh: gmsh produced non-quadrilateral elements");
      for (std::size_t e = 0; e < element_tags[t].size(); ++e) {
        std::array<unsigned, 4> quad;
        for (int k = 0; k < 4; ++k) quad[k] = index_of.at(element_nodes[t][4 * e + k]);
        mesh.cells.push_back(quad);
        if (mesh.cell_area(mesh.cells.size() - 1) < 0.0) std::reverse(mesh.cells.back().begin(), mesh.cells.back().end());
        mesh.cell_region.push_back(zones[z]);
        mesh.cell_material.push_back(c.regions[zones[z]].material);
      }
    }
  }

  // Boundary edges: those with one adjacent cell, classified by walls and outward normal.
  std::map<std::pair<unsigned, unsigned>, std::pair<int, std::pair<unsigned, unsigned>>> edges;
  for (const auto &quad : mesh.cells)
    for (int k = 0; k < 4; ++k) {
      const unsigned a = quad[k], b = quad[(k + 1) % 4];
      auto &entry = edges[{std::min(a, b), std::max(a, b)}];
      entry.first += 1;
      entry.second = {a, b};
    }
  const double tolerance = 1e-9 * std::max(1.0, c.domain.extent().maxCoeff());
  for (const auto &[key, entry] : edges) {
    if (entry.first != 1) continue;
    const auto [a, b] = entry.second;
    const Vec2 pa = mesh.vertices[a], pb = mesh.vertices[b];
    const Vec2 outward = -left_normal((pb - pa).normalized());
    BoundaryKind kind;
    if (on_walls(c, pa, pb, tolerance))
      kind = BoundaryKind::wall;
    else if (outward.x() < -1e-9)
      kind = BoundaryKind::upstream;
    else if (outward.x() > 1e-9)
      kind = BoundaryKind::downstream;
    else
      kind = outward.y() > 0.0 ? BoundaryKind::top : BoundaryKind::bottom;
    mesh.boundary.push_back({a, b, kind});
  }
  return mesh;
}

}  // namespace isph
