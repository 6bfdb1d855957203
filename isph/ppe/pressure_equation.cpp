#include "isph/ppe/pressure_equation.hpp"

#include <algorithm>
#include <cmath>

#include "isph/neighbours/pair_loop.hpp"
#include "isph/porous/drag.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace isph {

template <int dim>
PressureEquation<dim>::PressureEquation(const StepContext<dim> &context, const LaplacianCoefficient<dim> &laplacian)
    : context_(context), laplacian_(laplacian) {
  const double V0 = context.V0, d0 = context.d0, support = context.kernel.support();
  const long reach = static_cast<long>(std::ceil(support / d0));
  double sum = 0.0;
  for (long a = -reach; a <= reach; ++a)
    for (long b = -reach; b <= reach; ++b) {
      const double r = d0 * std::sqrt(double(a * a + b * b));
      if (r > 0.0 && r < support) sum += laplacian_(r);  // 2-D lattice: the scale only needs the order
    }
  identity_scale_ = V0 * V0 * sum;
}

template <int dim>
void PressureEquation<dim>::number_rows(const ParticleSet<dim> &p) {
  row_of_.assign(p.size(), -1);
  particle_of_row_.clear();
  row_ids_.clear();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) {
      row_of_[i] = static_cast<int>(particle_of_row_.size());
      particle_of_row_.push_back(static_cast<std::uint32_t>(i));
      row_ids_.push_back(p.id[i]);
    }
}

// Each thread assembles a contiguous block of rows into its own buffer; the blocks are then copied
// in order into the CSR arrays, so the matrix does not depend on the thread count.
template <int dim>
void PressureEquation<dim>::assemble(const StepView<dim> &v) {
  number_rows(v.particles);
  const int rows = static_cast<int>(particle_of_row_.size());
  rhs_.assign(rows, 0.0);
  solution_.assign(rows, 0.0);
  anchored_.assign(rows, 0);
  std::vector<int> block_first;
  matrix_.rows = rows;
  matrix_.row_offsets.assign(rows + 1, 0);
#pragma omp parallel if (rows >= static_cast<int>(parallel_threshold))
  {
#pragma omp single
    {
      int threads = 1;
#ifdef _OPENMP
      threads = omp_get_num_threads();
#endif
      if (buffers_.size() < static_cast<std::size_t>(threads)) buffers_.resize(threads);
      split_by_work(v, threads, block_first);
    }
    int thread = 0;
#ifdef _OPENMP
    thread = omp_get_thread_num();
#endif
    RowBuffer &buffer = buffers_[thread];
    assemble_block(v, block_first[thread], block_first[thread + 1], buffer);
#pragma omp barrier
#pragma omp single
    {
      for (int r = 0; r < rows; ++r) matrix_.row_offsets[r + 1] += matrix_.row_offsets[r];
      matrix_.columns.resize(matrix_.row_offsets[rows]);
      matrix_.values.resize(matrix_.row_offsets[rows]);
    }
    concatenate(block_first, thread, buffer);
  }
  pin_floating_components(v);
}

/// Blocks of rows with about equal work, a row costing its neighbours (a free-surface row one):
/// equal row counts left one thread with 60 % of the work where the surface rows sit in one half.
template <int dim>
void PressureEquation<dim>::split_by_work(const StepView<dim> &v, int threads, std::vector<int> &block_first) const {
  const int rows = static_cast<int>(particle_of_row_.size());
  const NeighbourList<dim> &list = v.neighbours.all();
  auto work = [&](int row) {
    const std::uint32_t i = particle_of_row_[row];
    return v.state.surface.has_equation(i) ? 1 + list.count(i) : 1;
  };
  std::size_t total = 0;
  for (int row = 0; row < rows; ++row) total += work(row);
  block_first.assign(threads + 1, rows);
  block_first[0] = 0;
  std::size_t done = 0;
  for (int row = 0, t = 1; row < rows && t < threads; ++row) {
    done += work(row);
    while (t < threads && done * threads >= total * t) block_first[t++] = row + 1;
  }
}

template <int dim>
void PressureEquation<dim>::assemble_block(const StepView<dim> &v, int first, int last, RowBuffer &buffer) {
  const int rows = static_cast<int>(particle_of_row_.size());
  buffer.prepare(rows);
  buffer.columns.clear();
  buffer.values.clear();
  buffer.lengths.clear();
  for (int row = first; row < last; ++row) {
    const std::uint32_t i = particle_of_row_[row];
    if (v.state.surface.has_equation(i))
      assemble_interior_row(v, row, buffer);
    else
      make_identity_row(row, v.state.surface.pressure[i], buffer);
    buffer.finish_row();
  }
  // Row offsets of this block; the entries follow once every block knows where it starts.
  for (int r = first; r < last; ++r) matrix_.row_offsets[r + 1] = buffer.lengths[r - first];
}

template <int dim>
void PressureEquation<dim>::make_identity_row(int row, double pressure, RowBuffer &buffer) {
  buffer.add(row, identity_scale_);
  rhs_[row] = identity_scale_ * pressure;
  solution_[row] = pressure;
  anchored_[row] = 1;
}

// Flattened: the per-pair bookkeeping (RowBuffer::add) inlined, as the compiler does by itself in one
// large loop body; left as calls they cost 14 % more instructions in the assembly (callgrind, 10^4
// particles).
template <int dim>
[[gnu::flatten]] void PressureEquation<dim>::assemble_interior_row(const StepView<dim> &v, int row, RowBuffer &buffer) {
  const ParticleSet<dim> &p = v.particles;
  const StepState<dim> &s = v.state;
  const WallState<dim> &walls = s.walls;
  const FreeSurface &surface = s.surface;
  const double *V = p.volume.data();
  const ParticleKind *kind = p.kind.data();
  const std::uint32_t i = particle_of_row_[row];
  const double rho0 = context_.rho0;
  double b = -V[i] * (rho0 / s.dt) * s.source.rhs[i] * s.prediction.drag_factor[i];
  double diagonal = 0.0;
  Vec<dim> moment = Vec<dim>::Zero();  // m_i = Σ_j V_j c_ij r_ij
  // The diagonal's entry is made (at 0) before the first neighbour after i, so that a row without
  // walls arrives in column order; its value is the same sum, in the same order.
  bool diagonal_placed = false;
  for_each_pair(i, v.neighbours.all(), context_.grid, p.position, context_.kernel.support(),
                [&](std::uint32_t j, const Vec<dim> &r, double d) {
                  if (!diagonal_placed && j > i) {
                    if (!buffer.slotted) buffer.diagonal = buffer.row_entries;
                    buffer.add(row, 0.0);
                    diagonal_placed = true;
                  }
                  const bool fluid = kind[j] == ParticleKind::fluid;
                  if (!fluid && !is_boundary(kind[j])) return;
                  const double L = laplacian_(d), Vj = V[j];
                  const double c = V[i] * Vj * L;
                  diagonal += c;
                  moment += (Vj * L) * r;
                  if (fluid) {
                    if (!surface.has_equation(j)) {
                      b += c * surface.pressure[j];
                      anchored_[row] = 1;
                    } else {
                      buffer.add(row_of_[j], -c);
                    }
                    return;
                  }
                  b += c * walls.hydrostatic[j];
                  if (walls.offsets[j] < walls.offsets[j + 1]) buffer.use_slots();
                  for (std::uint64_t m = walls.offsets[j]; m < walls.offsets[j + 1]; ++m) {
                    const std::uint32_t f = walls.fluid[m];
                    if (!surface.has_equation(f)) {
                      b += c * walls.weight[m] * surface.pressure[f];
                      anchored_[row] = 1;
                    } else {
                      buffer.add(row_of_[f], -c * walls.weight[m]);
                    }
                  }
                });
  if (context_.settings.ppe.consistency_correction)
    b -= V[i] * moment.dot(momentum_pressure_gradient<dim>(rho0, context_.gravity, s.prediction.drag_acceleration[i]));
  if (diagonal_placed && !buffer.slotted) {
    buffer.value[buffer.diagonal] += diagonal;
  } else {
    if (!buffer.slotted) buffer.diagonal = buffer.row_entries;  // no neighbour came after i
    buffer.add(row, diagonal);
  }
  rhs_[row] = b;
  solution_[row] = p.pressure[i];  // warm start from p^k
  const double net = buffer.entry(row);
  if (!(net > no_equation_fraction * diagonal)) {
    std::fill(buffer.value.begin(), buffer.value.begin() + buffer.row_entries, 0.0);
    buffer.entry(row) = identity_scale_;
    rhs_[row] = 0.0;
    solution_[row] = 0.0;
    anchored_[row] = 1;
  }
}

template <int dim>
void PressureEquation<dim>::concatenate(const std::vector<int> &block_first, int thread, const RowBuffer &buffer) {
  const int start = matrix_.row_offsets[block_first[thread]];
  std::copy(buffer.columns.begin(), buffer.columns.end(), matrix_.columns.begin() + start);
  std::copy(buffer.values.begin(), buffer.values.end(), matrix_.values.begin() + start);
}

template <int dim>
void PressureEquation<dim>::scatter_solution(std::vector<double> &pressure) const {
  for (std::size_t r = 0; r < particle_of_row_.size(); ++r) pressure[particle_of_row_[r]] = solution_[r];
}

template class PressureEquation<2>;

}  // namespace isph
