#include "isph/setup/seepage_start.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "coupling/discretisation/particle_layout.hpp"
#include "isph/neighbours/cell_index.hpp"
#include "isph/setup/continuum_reference.hpp"
#include "isph/setup/initial_particles.hpp"
#include "reference/seepage.hpp"

namespace isph {

namespace {

const char *const key = "isph.initial_state";

std::unique_ptr<reference::Seepage> reference_for(const Case &c, std::ostream *progress) {
  try {
    return make_continuum_reference(c, progress);
  } catch (const CaseError &e) {
    c.fail(key, "seepage starts from the continuum reference, which refuses this case (" + e.key_path() + ": " +
                    e.message() + ")");
  }
}

bool in_porous_zone(const Case &c, const Vec2 &p) {
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous && r.polygon.covers(p)) return true;
  return false;
}

/// Wall, dummy and buffer pressures from the nearest fluid particle within the kernel support (found
/// through a cell index) plus
/// the hydrostatic offset, so that the probes read the FE state at t = 0 as well (the first step
/// extrapolates them properly; only the record at t = 0 would otherwise read walls at p = 0).
void set_boundary_pressures(const Case &c, ParticleSet<2> &p) {
  const double support = 2.0 * c.smoothing_length(), rho_g = c.fluid.density * c.gravity.norm();
  const CellGrid<2> grid(c.domain, support, {c.periodic_x, c.periodic_y});
  CellIndex<2> cells;
  cells.build(grid, p.position);
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!is_boundary(p.kind[b])) continue;
    double best = support;
    std::size_t nearest = p.size();
    cells.for_each_near(grid, p.position[b], [&](std::uint32_t f) {
      if (p.kind[f] != ParticleKind::fluid) return;
      const double d = (p.position[f] - p.position[b]).norm();
      if (d < best || (d == best && f < nearest)) best = d, nearest = f;  // ties: the lowest index
    });
    if (nearest < p.size())
      p.pressure[b] = p.pressure[nearest] + rho_g * (p.position[nearest].y() - p.position[b].y());
  }
}

}  // namespace

void check_seepage_start(const Case &c) {
  if (c.isph.initial_state == InitialState::seepage) reference_for(c, nullptr);
}

SeepageStart make_seepage_start(const Case &c, std::ostream *progress) {
  std::unique_ptr<reference::Seepage> fe = reference_for(c, progress);
  try {
    fe->run();
  } catch (const reference::NonConvergence &e) {
    c.fail(key, std::string("the continuum reference did not converge, so there is no seepage state to start from: ") +
                    e.what());
  }
  const double H1 = fe->summary().upstream_level;
  auto pressure_head = [&](const Vec2 &p) { return fe->pressure_head_at({p}).front(); };
  const ParticleLayout layout = make_particle_layout(c, [&](const Vec2 &p) {
    if (in_porous_zone(c, p)) return pressure_head(p) >= 0.0;  // NaN (outside the FE body) is false
    const double face = c.porous_upstream_face(p.y());  // +∞ above and below the body: no reservoir there
    return p.y() < H1 && std::isfinite(face) && p.x() < face;
  });
  SeepageStart start{make_initial_particles(c, layout), H1};
  ParticleSet<2> &particles = start.particles;
  std::vector<Vec2> porous;
  std::vector<std::size_t> porous_index;
  const double rho_g = c.fluid.density * c.gravity.norm();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] != ParticleKind::fluid) continue;
    if (layout.material[i] >= 0) {
      porous.push_back(particles.position[i]);
      porous_index.push_back(i);
    } else {
      particles.pressure[i] = rho_g * (H1 - particles.position[i].y());
    }
  }
  const std::vector<double> psi = fe->pressure_head_at(porous);
  for (std::size_t k = 0; k < porous.size(); ++k) particles.pressure[porous_index[k]] = rho_g * std::max(0.0, psi[k]);
  set_boundary_pressures(c, particles);
  return start;
}

}  // namespace isph
