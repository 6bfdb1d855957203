#pragma once
// What the case fixes for the whole run and every stage of a step reads: the kernel with the common
// smoothing length (formulation §7), the cell grid, the lattice references, the fluid constants, the
// porous medium and the particle-solver settings. Built once; stages take it as a const input.
#include "coupling/case/case.hpp"
#include "isph/kernel/lattice_sums.hpp"
#include "isph/kernel/lattice_table.hpp"
#include "isph/kernel/wendland.hpp"
#include "isph/neighbours/cell_grid.hpp"
#include "isph/porous/porous_medium.hpp"

namespace isph {

template <int dim>
struct StepContext {
  explicit StepContext(const Case &c);

  const IsphSettings &settings;
  Box<dim> domain;          ///< particles leaving it stop the run
  WendlandQuintic<dim> kernel;
  CellGrid<dim> grid;
  double search_radius;    ///< of the Verlet list: 2h + skin
  LatticeSums clear_water;  ///< sums over the d_0 lattice (formulation §6.4)
  PorousMedium medium;
  LatticeTable lattice;     ///< Γ_lat(φ) and the lattice neighbour count (formulation §8.4)
  double rho0, nu, d0, V0;
  Vec<dim> gravity;

  bool volume_variation() const { return settings.volume_variation; }
};

}  // namespace isph
