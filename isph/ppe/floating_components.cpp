// Floating pressure levels. A group of interior particles that never sees a known pressure — the
// whole fluid of a closed or periodic box, or a pocket the surface detection missed — has a
// pure-Neumann block: singular. Each such group gets its pressure level fixed at its first particle
// (p = 0 there, identity row), and loses the source terms only a free surface lets it satisfy
// (PpeSource::open_only: a closed body cannot change its volume).
#include "isph/ppe/pressure_equation.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

template <int dim>
void PressureEquation<dim>::pin_floating_components(const StepView<dim> &v) {
  const int rows = matrix_.rows;
  std::vector<std::uint8_t> reached(anchored_);
  // The pattern is structurally symmetric (a wall links i to f and f back to i), so following
  // columns from the anchored rows finds everything they determine. The threads flood from their
  // share of the anchors; a row is claimed by one of them (an atomic mark) and followed by it, so
  // the reached set is the same closure whatever the thread count or timing. The pinning below
  // floods from each unreached row with the same routine, on one thread.
  auto flood = [&](std::vector<int> &queue) {
    while (!queue.empty()) {
      const int r = queue.back();
      queue.pop_back();
      for (int k = matrix_.row_offsets[r]; k < matrix_.row_offsets[r + 1]; ++k) {
        std::uint8_t *mark = &reached[matrix_.columns[k]];
        if (!__atomic_load_n(mark, __ATOMIC_RELAXED) && !__atomic_exchange_n(mark, 1, __ATOMIC_RELAXED))
          queue.push_back(matrix_.columns[k]);
      }
    }
  };
  if (flood_queues_.empty()) flood_queues_.resize(1);
#pragma omp parallel if (rows >= static_cast<int>(parallel_threshold))
  {
    int thread = 0;
#ifdef _OPENMP
#pragma omp single
    if (flood_queues_.size() < static_cast<std::size_t>(omp_get_num_threads())) flood_queues_.resize(omp_get_num_threads());
    thread = omp_get_thread_num();
#endif
    std::vector<int> &own = flood_queues_[thread].rows;
    own.clear();
    // Seeds read `reached` plainly: the loop's closing barrier (no nowait) keeps them ahead of the
    // atomic marks of the flood.
#pragma omp for schedule(static, particle_chunk)
    for (int r = 0; r < rows; ++r)
      if (reached[r]) own.push_back(r);
    flood(own);
  }
  std::vector<int> &queue = flood_queues_[0].rows;  // empty: the region emptied every queue
  // Remove the open-only part of the source as it was added: −V_i (ρ_0/Δt) (1 + Δt c_i) S_i.
  const double rho0 = context_.rho0, dt = v.state.dt;
  for (int r = 0; r < rows; ++r)
    if (!reached[r]) {
      const std::uint32_t i = particle_of_row_[r];
      rhs_[r] += v.particles.volume[i] * (rho0 / dt) * v.state.source.open_only[i] * v.state.prediction.drag_factor[i];
    }
  for (int r = 0; r < rows; ++r) {
    if (reached[r]) continue;
    for (int k = matrix_.row_offsets[r]; k < matrix_.row_offsets[r + 1]; ++k)
      matrix_.values[k] = matrix_.columns[k] == r ? identity_scale_ : 0.0;
    rhs_[r] = 0.0;
    solution_[r] = 0.0;
    reached[r] = 1;
    queue.push_back(r);
    flood(queue);
  }
}

template void PressureEquation<2>::pin_floating_components(const StepView<2> &);

}  // namespace isph
