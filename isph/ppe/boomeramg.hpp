#pragma once
// BoomerAMG set up for a matrix as the PPE configures it (hypre_solver.cpp), outside the solver:
// its hierarchy, and hypre's own V-cycle — the reference the threaded cycle (amg_vcycle.hpp) is
// tested against.
#include <memory>
#include <vector>

#include "isph/ppe/amg_vcycle.hpp"
#include "isph/ppe/csr_matrix.hpp"

namespace isph {

class BoomerAmg {
 public:
  explicit BoomerAmg(const CsrMatrix &A);
  ~BoomerAmg();
  BoomerAmg(const BoomerAmg &) = delete;
  BoomerAmg &operator=(const BoomerAmg &) = delete;

  /// The levels, pointing into this object.
  AmgHierarchy hierarchy() const;
  /// One of hypre's V-cycles from u = 0 for A u = f.
  std::vector<double> cycle(const std::vector<double> &f) const;

 private:
  struct Setup;
  std::unique_ptr<Setup> setup_;
};

}  // namespace isph
