#include "coupling/discretisation/particle_layout.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace isph {

std::size_t ParticleLayout::count(ParticleKind k) const {
  std::size_t n = 0;
  for (ParticleKind x : kind) n += (x == k);
  return n;
}

namespace {

std::string format_point(const Vec2 &p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

/// The cell-centred lattice origin + (k + ½) d restricted to a box; calls f(point, i, j).
template <typename F>
void for_lattice_points(const Box<2> &box, const Vec2 &origin, double d, F &&f) {
  const long i0 = static_cast<long>(std::ceil((box.min.x() - origin.x()) / d - 0.5));
  const long i1 = static_cast<long>(std::floor((box.max.x() - origin.x()) / d - 0.5));
  const long j0 = static_cast<long>(std::ceil((box.min.y() - origin.y()) / d - 0.5));
  const long j1 = static_cast<long>(std::floor((box.max.y() - origin.y()) / d - 0.5));
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i) f(Vec2(origin.x() + (i + 0.5) * d, origin.y() + (j + 0.5) * d), i, j);
}

Box<2> grown(Box<2> b, double by) {
  b.min.array() -= by;
  b.max.array() += by;
  return b;
}

Box<2> bounding_box(const std::vector<Vec2> &points) { return Polygon(points).bounding_box(); }

/// The cell (dx, dy) of a lattice of whole rows and columns in a box of the given extent whose cell
/// area is closest to d²: the particles there will carry V_0/n = d² (formulation §5.5), so the
/// cell area, not its shape, decides how much water the zone holds (rounding rows and columns
/// independently to the nearest whole number put 6.4 % too little water into a 0.2 m layer at
/// d = 0.031 m: 6 rows of 0.033 m). Among row counts next to extent.y/d the one with the smallest
/// area error wins, ties (within 1e-3) to the squarer cell.
std::pair<double, double> fitted_cell(const Vec2 &extent, double d) {
  const double rows_ideal = extent.y() / d;
  double best_dx = 0, best_dy = 0, best_score = 1e300;
  for (double rows = std::max(1.0, std::floor(rows_ideal) - 1); rows <= std::ceil(rows_ideal) + 1; ++rows) {
    const double dy = extent.y() / rows;
    const double dx = extent.x() / std::max(1.0, std::round(extent.x() * dy / (d * d)));
    const double area_error = std::abs(dx * dy / (d * d) - 1.0), shape = std::abs(std::log(dy / dx));
    if (shape > std::log(1.15)) continue;  // keep the cell within 15 % of square
    const double score = std::round(area_error * 1e3) + 1e-3 * shape;
    if (score < best_score) best_score = score, best_dx = dx, best_dy = dy;
  }
  if (best_score == 1e300) {  // a zone thinner than a cell: one row at the nominal column spacing
    best_dy = extent.y() / std::max(1.0, std::round(rows_ideal));
    best_dx = extent.x() / std::max(1.0, std::round(extent.x() / d));
  }
  return {best_dx, best_dy};
}

class LayoutBuilder {
 public:
  explicit LayoutBuilder(const Case &c) : c_(c), solid_(c) {}

  ParticleLayout build(const WaterPredicate *water = nullptr) {
    if (water)
      add_water(*water);
    else
      for (std::size_t r = 0; r < c_.regions.size(); ++r)
        if (c_.regions[r].kind == RegionKind::fluid) add_fluid(r);
    if (c_.boundaries.inflow) add_buffer(*c_.boundaries.inflow);
    add_walls();
    add_skeleton();
    return std::move(layout_);
  }

 private:
  void add(const Vec2 &p, ParticleKind kind, int material, double spacing, int layer,
           const Vec2 &normal = Vec2::Zero(), bool free_slip = false) {
    layout_.position.push_back(p);
    layout_.kind.push_back(kind);
    layout_.material.push_back(material);
    layout_.spacing.push_back(spacing);
    layout_.layer.push_back(layer);
    layout_.normal.push_back(normal);
    layout_.free_slip.push_back(free_slip);
  }

  [[noreturn]] void reaches_into_wall(const std::string &key, const std::string &what, const Vec2 &p,
                                      const SolidMap::Hit &hit) const {
    const std::string wall = hit.wall >= 0 ? "wall '" + c_.walls[hit.wall].name + "'"
                                           : "wall region '" + c_.regions[hit.region].name + "'";
    c_.fail(key, what + " reaches into " + wall + " at " + format_point(p) +
                     "; keep it on the fluid side of the wall surface");
  }

  // Initial water: d_0 lattice in clear water; inside porous zone of porosity n the particles are
  // larger (V_0/n, formulation §5.5), so there the lattice spacing is d_0 n^(−1/D).
  void add_fluid(std::size_t r) {
    const Region &region = c_.regions[r];
    const std::string key = "regions." + region.name + ".polygon";
    const double d0 = c_.isph.particle_spacing;
    const Vec2 &origin = c_.isph.lattice_origin;
    auto accept = [&](const Vec2 &p) {
      if (auto hit = solid_.find(p)) reaches_into_wall(key, "fluid region '" + region.name + "'", p, *hit);
    };
    const std::size_t first = layout_.position.size();
    for_lattice_points(region.polygon.bounding_box(), origin, d0, [&](const Vec2 &p, long, long) {
      if (!region.polygon.contains(p)) return;
      for (const Region &z : c_.regions)
        if (z.kind == RegionKind::porous && z.polygon.covers(p)) return;
      accept(p);
      add(p, ParticleKind::fluid, -1, d0, 0);
    });
    // Inside a porous zone the lattice is fitted to the water's extent there: whole rows and
    // columns between its bounding lines, so the particles meet walls and the periodic seam at
    // the right distance.
    for (const Region &zone : c_.regions) {
      if (zone.kind != RegionKind::porous) continue;
      const std::optional<Box<2>> box = region.polygon.overlap_bounding_box(zone.polygon);
      if (!box) continue;
      const double n = c_.materials[zone.material].porosity;
      const double d = c_.isph.volume_variation ? d0 * std::pow(n, -1.0 / c_.dimension) : d0;
      const auto [dx, dy] = fitted_cell(box->extent(), d);
      for (double y = box->min.y() + 0.5 * dy; y < box->max.y(); y += dy)
        for (double x = box->min.x() + 0.5 * dx; x < box->max.x(); x += dx) {
          const Vec2 p(x, y);
          if (!region.polygon.contains(p) || !zone.polygon.contains(p)) continue;
          accept(p);
          add(p, ParticleKind::fluid, zone.material, std::sqrt(dx * dy), 0);
        }
    }
    // A region that discretises to nothing is a spacing too coarse for it, not an empty run.
    if (layout_.position.size() == first) {
      std::ostringstream m;
      m << "fluid region '" << region.name << "' holds no particle at d_0 = " << d0 << " m (its bounding box is "
        << region.polygon.bounding_box().extent().x() << " × " << region.polygon.bounding_box().extent().y()
        << " m); refine isph.particle_spacing or remove the region";
      c_.fail(key, m.str());
    }
  }

  // Water given by a predicate: the same lattices as add_fluid, over the whole domain, skipping
  // solids and the buffer's side of the inlet. The porous zones' fitted lattices go first; a clear-
  // water point closer than 3/4 d_0 to one of their particles is left out, since along a face that
  // is not a lattice line the two lattices would otherwise place near-coincident pairs (at d_0 =
  // 0.02 m such a pair at the upstream face of the rockfill dam threw a particle out of the domain
  // within 0.2 s).
  void add_water(const WaterPredicate &water) {
    const double d0 = c_.isph.particle_spacing;
    auto upstream_of_inlet = [&](const Vec2 &p) {
      if (!c_.boundaries.inflow) return false;
      const Inflow &in = *c_.boundaries.inflow;
      return (p - in.start).dot(in.normal()) < 0.0;
    };
    auto free = [&](const Vec2 &p) { return !solid_.find(p) && !upstream_of_inlet(p) && water(p); };
    std::map<std::pair<long, long>, std::vector<Vec2>> porous_cells;  // the porous water by d_0 cell
    auto cell_of = [&](const Vec2 &p) {
      return std::pair<long, long>(std::lround(std::floor(p.x() / d0)), std::lround(std::floor(p.y() / d0)));
    };
    for (const Region &zone : c_.regions) {
      if (zone.kind != RegionKind::porous) continue;
      const double n = c_.materials[zone.material].porosity;
      const double d = c_.isph.volume_variation ? d0 * std::pow(n, -1.0 / c_.dimension) : d0;
      const Box<2> box = zone.polygon.bounding_box();
      const auto [dx, dy] = fitted_cell(box.extent(), d);
      for (double y = box.min.y() + 0.5 * dy; y < box.max.y(); y += dy)
        for (double x = box.min.x() + 0.5 * dx; x < box.max.x(); x += dx) {
          const Vec2 p(x, y);
          if (!zone.polygon.contains(p) || !free(p)) continue;
          add(p, ParticleKind::fluid, zone.material, std::sqrt(dx * dy), 0);
          porous_cells[cell_of(p)].push_back(p);
        }
    }
    auto near_porous_water = [&](const Vec2 &p) {
      const auto [i, j] = cell_of(p);
      for (long a = i - 1; a <= i + 1; ++a)
        for (long b = j - 1; b <= j + 1; ++b)
          if (const auto it = porous_cells.find({a, b}); it != porous_cells.end())
            for (const Vec2 &q : it->second)
              if ((q - p).norm() < 0.75 * d0) return true;
      return false;
    };
    for_lattice_points(c_.domain, c_.isph.lattice_origin, d0, [&](const Vec2 &p, long, long) {
      for (const Region &z : c_.regions)
        if (z.kind == RegionKind::porous && z.polygon.covers(p)) return;
      if (free(p) && !near_porous_water(p)) add(p, ParticleKind::fluid, -1, d0, 0);
    });
  }

  // Inflow buffer (formulation §14.2): columns behind the inlet segment, the first column half a
  // spacing upstream of it, moving at U_in = q / (m d_0) so that the m particles of a column, which
  // enter as fluid of volume V_0 = d_0² each, carry exactly q.
  void add_buffer(const Inflow &in) {
    const double d0 = c_.isph.particle_spacing;
    const Vec2 t = (in.end - in.start).normalized();
    const Vec2 n = in.normal();  // into the fluid
    const double length = (in.end - in.start).norm();
    const long m = c_.inlet_particles();
    const double dt = length / static_cast<double>(m);
    const int columns = c_.inlet_columns();
    auto require_free = [&](const Vec2 &p, const std::string &where) {
      if (auto hit = solid_.find(p)) reaches_into_wall("boundaries.inflow.segment", "the inflow buffer", p, *hit);
      if (!c_.domain.contains(p, 0.0))
        c_.fail("boundaries.inflow.segment", "the inflow buffer (the segment's right side, " + std::to_string(columns) +
                                                 " columns deep" + where + ") leaves the domain at " + format_point(p));
    };
    for (int col = 0; col < columns; ++col)
      for (long k = 0; k < m; ++k) {
        const Vec2 p = in.start + (k + 0.5) * dt * t - (col + 0.5) * d0 * n;
        require_free(p, "");
        add(p, ParticleKind::buffer, -1, std::sqrt(dt * d0), col, n);
      }
    // A respawned buffer particle starts one buffer depth upstream of the one it replaces, half a
    // spacing beyond the last column laid out here: that row must be free too.
    for (long k = 0; k < m; ++k)
      require_free(in.start + (k + 0.5) * dt * t - columns * d0 * n, ", where respawned particles start");
    // The water must enter fluid space: half a spacing downstream of the inlet is not a solid.
    for (long k = 0; k < m; ++k) {
      const Vec2 p = in.start + (k + 0.5) * dt * t + 0.5 * d0 * n;
      if (auto hit = solid_.find(p))
        reaches_into_wall("boundaries.inflow.segment", "the water entering through the inlet (its left side)", p, *hit);
      if (!c_.domain.contains(p, 0.0))
        c_.fail("boundaries.inflow.segment", "the water entering through the inlet (its left side) leaves the domain at " +
                                                 format_point(p) + "; give the segment with the fluid on its left");
    }
    layout_.inflow_velocity = c_.inflow_speed() * n;
  }

  // Wall and dummy particles: d_0 lattice points within the wall thickness behind each wall
  // surface (formulation §13.1). Lattice points shared by two walls (a corner) are kept once.
  void add_walls() {
    const double d0 = c_.isph.particle_spacing;
    std::set<std::pair<long, long>> taken;
    auto place = [&](const Vec2 &p, long i, long j, const SolidMap::Hit &hit, int layers, bool free_slip) {
      if (!taken.insert({i, j}).second) return;
      const int layer = std::min(layers - 1, static_cast<int>(hit.depth / d0));
      add(p, layer == 0 ? ParticleKind::wall : ParticleKind::dummy, -1, d0, layer, hit.into_fluid, free_slip);
    };
    for (std::size_t w = 0; w < c_.walls.size(); ++w) {
      const Wall &wall = c_.walls[w];
      const int layers = c_.layers_or_auto(wall.layers);
      const double thickness = solid_.wall_thickness(w);
      for_lattice_points(grown(bounding_box(wall.polyline.vertices()), thickness), c_.isph.lattice_origin, d0,
                         [&](const Vec2 &p, long i, long j) {
                           const auto hit = solid_.find(p);
                           if (hit && hit->wall == static_cast<int>(w))
                             place(p, i, j, *hit, layers, wall.slip == Slip::free_slip);
                         });
    }
    for (std::size_t r = 0; r < c_.regions.size(); ++r) {
      const Region &region = c_.regions[r];
      if (region.kind != RegionKind::wall) continue;
      const int layers = c_.layers_or_auto(region.wall_layers);
      for_lattice_points(region.polygon.bounding_box(), c_.isph.lattice_origin, d0, [&](const Vec2 &p, long i, long j) {
        const auto hit = solid_.find(p);
        if (hit && hit->region == static_cast<int>(r) && hit->depth <= layers * d0)
          place(p, i, j, *hit, layers, region.slip == Slip::free_slip);
      });
    }
  }

  // Porous skeleton (formulation §4): d_s lattice points filling each porous zone, continued
  // through every wall it touches, along the wall normal, as deep as the wall is thick — otherwise
  // φ rises spuriously near the wall and a false Dφ/Dt appears (formulation §4.3).
  void add_skeleton() {
    const double ds = c_.isph.skeleton_spacing;
    const double nudge = 1e-6 * ds;
    std::set<std::pair<long, long>> taken;
    for (const Region &zone : c_.regions) {
      if (zone.kind != RegionKind::porous) continue;
      for_lattice_points(zone.polygon.bounding_box(), c_.isph.lattice_origin, ds, [&](const Vec2 &p, long i, long j) {
        if (zone.polygon.contains(p) && taken.insert({i, j}).second)
          add(p, ParticleKind::skeleton, zone.material, ds, 0);
      });
    }
    double deepest = 0.0;
    for (std::size_t w = 0; w < c_.walls.size(); ++w) deepest = std::max(deepest, solid_.wall_thickness(w));
    deepest = std::max(deepest, c_.layers_for_support() * c_.isph.particle_spacing);
    for (const Region &zone : c_.regions) {
      if (zone.kind != RegionKind::porous) continue;
      for_lattice_points(grown(zone.polygon.bounding_box(), deepest), c_.isph.lattice_origin, ds,
                         [&](const Vec2 &p, long i, long j) {
                           if (zone.polygon.covers(p)) return;
                           const auto hit = solid_.find(p);
                           if (!hit) return;
                           const double depth_limit = hit->wall >= 0 ? solid_.wall_thickness(hit->wall) : deepest;
                           if (hit->depth > depth_limit) return;
                           if (zone.polygon.contains(hit->surface + nudge * hit->into_fluid) && taken.insert({i, j}).second)
                             add(p, ParticleKind::skeleton, zone.material, ds, 0);
                         });
    }
  }

  const Case &c_;
  SolidMap solid_;
  ParticleLayout layout_;
};

}  // namespace

SolidMap::SolidMap(const Case &c) : case_(c) {
  for (const Wall &w : c.walls) wall_thickness_.push_back(c.layers_or_auto(w.layers) * c.isph.particle_spacing);
  for (const Region &r : c.regions)
    region_boundaries_.push_back(r.kind == RegionKind::wall ? Polyline(r.polygon.vertices(), true) : Polyline());
}

std::optional<SolidMap::Hit> SolidMap::find(const Vec2 &p) const {
  std::optional<Hit> best;
  for (std::size_t w = 0; w < case_.walls.size(); ++w) {
    const Wall &wall = case_.walls[w];
    const Polyline::Closest c = wall.polyline.closest(p);
    const Vec2 into_fluid = wall.fluid_on_left ? c.normal : Vec2(-c.normal);
    const double fluid_side = (p - c.point).dot(into_fluid);
    // Walls end squarely at their end vertices (no rounded cap): an inlet opening next to a wall
    // stays open, and two walls meeting at a corner must overlap or be one polyline.
    if (c.beyond_end) continue;
    if (fluid_side < 0.0 && c.distance <= wall_thickness_[w] + 1e-12 && (!best || c.distance < best->depth))
      best = Hit{static_cast<int>(w), -1, c.distance, c.point, into_fluid};
  }
  for (std::size_t r = 0; r < case_.regions.size(); ++r) {
    if (case_.regions[r].kind != RegionKind::wall || !case_.regions[r].polygon.covers(p)) continue;
    // Counter-clockwise boundary: the interior (solid) is on the left, the fluid on the right.
    const Polyline::Closest c = region_boundaries_[r].closest(p);
    if (!best || c.distance < best->depth) best = Hit{-1, static_cast<int>(r), c.distance, c.point, Vec2(-c.normal)};
  }
  return best;
}

ParticleLayout make_particle_layout(const Case &c) { return LayoutBuilder(c).build(); }

ParticleLayout make_particle_layout(const Case &c, const WaterPredicate &water) { return LayoutBuilder(c).build(&water); }

}  // namespace isph
