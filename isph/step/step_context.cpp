#include "isph/step/step_context.hpp"

#include <algorithm>

namespace isph {

namespace {

template <int dim>
Box<dim> domain_of(const Case &c) {
  Box<dim> b;
  for (int d = 0; d < dim; ++d) {
    b.min[d] = d < 2 ? c.domain.min[d] : 0.0;
    b.max[d] = d < 2 ? c.domain.max[d] : 1.0;
  }
  return b;
}

template <int dim>
std::array<bool, dim> periodicity(const Case &c) {
  std::array<bool, dim> p{};
  p[0] = c.periodic_x;
  p[1] = c.periodic_y;
  return p;
}

template <int dim>
Vec<dim> gravity_of(const Case &c) {
  Vec<dim> g = Vec<dim>::Zero();
  for (int d = 0; d < std::min(dim, 2); ++d) g[d] = c.gravity[d];
  return g;
}

std::vector<double> porosities(const Case &c) {
  std::vector<double> n;
  for (const Material &m : c.materials) n.push_back(m.porosity);
  return n;
}

}  // namespace

template <int dim>
StepContext<dim>::StepContext(const Case &c)
    : settings(c.isph),
      domain(domain_of<dim>(c)),
      kernel(c.smoothing_length()),
      grid(domain, c.neighbour_cell_size(), periodicity<dim>(c)),
      search_radius(kernel.support() + c.isph.neighbour_skin * kernel.h()),
      clear_water(lattice_sums(kernel, c.isph.particle_spacing)),
      medium(c, lattice_sums(kernel, c.isph.skeleton_spacing).shepard),
      lattice(kernel, c.isph.particle_spacing, medium.phi_floor, porosities(c), c.isph.volume_variation),
      rho0(c.fluid.density),
      nu(c.fluid.kinematic_viscosity),
      d0(c.isph.particle_spacing),
      V0(c.reference_volume()),
      gravity(gravity_of<dim>(c)) {}

template struct StepContext<2>;

}  // namespace isph
