#pragma once
// Builds a solver from case text, as `isph run` does, for the verification tests.
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "coupling/case/case.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/setup/initial_particles.hpp"
#include "isph/projection/isph_solver.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph::testing_support {

/// The whole text of a file (a case file to edit or to load with overrides).
inline std::string read_text(const std::string &file) {
  std::ifstream in(file);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

struct SolverRun {
  Case c;
  std::unique_ptr<IsphSolver<2>> solver;

  explicit SolverRun(const std::string &yaml, const std::vector<std::string> &overrides = {})
      : c(load_case_from_text(yaml, "test.yaml", overrides)),
        solver(std::make_unique<IsphSolver<2>>(c, make_initial_particles(c, make_particle_layout(c)))) {}

  /// Advances until time t; returns the largest PPE iteration count seen.
  int run_to(double t) {
    int iterations = 0;
    while (solver->time() < t - 1e-12) iterations = std::max(iterations, solver->advance().ppe.iterations);
    return iterations;
  }
  const ParticleSet<2> &particles() const { return solver->particles(); }
};

/// A still-water tank of width L and depth H at spacing d (walls all round, open top).
inline std::string tank_case(double L, double H, double d, const std::string &extra = "") {
  const std::string l = std::to_string(L), h = std::to_string(H), top = std::to_string(H + 0.3);
  return "name: tank\n"
         "domain: {min: [-0.2, -0.2], max: [" + std::to_string(L + 0.2) + ", " + std::to_string(H + 0.5) + "]}\n"
         "regions:\n  water: {kind: fluid, polygon: [[0, 0], [" + l + ", 0], [" + l + ", " + h + "], [0, " + h + "]]}\n"
         "walls:\n  tank: {polyline: [[0, " + top + "], [0, 0], [" + l + ", 0], [" + l + ", " + top + "]]}\n"
         "isph: {particle_spacing: " + std::to_string(d) + ", end_time: 100, ppe: {preconditioner: amg}}\n" + extra;
}

}  // namespace isph::testing_support
