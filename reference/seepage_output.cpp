// The seepage reference's results: VTU output, point sampling, the phreatic line, gauge-station
// elevations, and the deal.II-free Seepage handle (reference/seepage.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include "reference/seepage_problem.hpp"

namespace isph::reference {

using namespace dealii;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// The derived fields of seepage-reference §8.5 at every output point: h, ψ = h − z, the Darcy
/// flux U = −k_r K_F ∇h and the saturation indicator k_r.
template <int dim>
class SeepagePostprocessor : public DataPostprocessor<dim> {
 public:
  SeepagePostprocessor(const SeepageProblem<dim> &problem, const RelativeConductivity &kr, double forchheimer)
      : problem_(problem), kr_(kr), forchheimer_(forchheimer) {}

  void evaluate_scalar_field(const DataPostprocessorInputs::Scalar<dim> &in,
                             std::vector<Vector<double>> &out) const override {
    const auto cell = in.template get_cell<dim>();
    for (std::size_t q = 0; q < in.solution_values.size(); ++q) {
      const HeadLossCoefficients m = problem_.resistance_at(cell->material_id(), in.evaluation_points[q]);
      const double psi = in.solution_values[q] - in.evaluation_points[q][dim - 1];
      const Tensor<1, dim> &g = in.solution_gradients[q];
      const double kr = kr_.value(psi);
      const double kf = forchheimer_conductivity(g.norm(), m.a, forchheimer_ * m.b);
      out[q](0) = in.solution_values[q];
      out[q](1) = psi;
      for (unsigned d = 0; d < dim; ++d) out[q](2 + d) = -kr * kf * g[d];
      out[q](2 + dim) = kr;
    }
  }
  std::vector<std::string> get_names() const override {
    std::vector<std::string> names{"head", "pressure_head"};
    for (unsigned d = 0; d < dim; ++d) names.emplace_back("darcy_velocity");
    names.emplace_back("relative_conductivity");
    return names;
  }
  std::vector<DataComponentInterpretation::DataComponentInterpretation> get_data_component_interpretation()
      const override {
    using namespace DataComponentInterpretation;
    std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds{component_is_scalar, component_is_scalar};
    for (unsigned d = 0; d < dim; ++d) kinds.push_back(component_is_part_of_vector);
    kinds.push_back(component_is_scalar);
    return kinds;
  }
  UpdateFlags get_needed_update_flags() const override {
    return update_values | update_gradients | update_quadrature_points;
  }

 private:
  const SeepageProblem<dim> &problem_;
  RelativeConductivity kr_;
  double forchheimer_;  ///< fraction of b in use
};

}  // namespace

template <int dim>
void SeepageProblem<dim>::output_vtu(std::ostream &out) const {
  const SeepagePostprocessor<dim> postprocessor(*this, kr_, forchheimer_);
  Vector<float> material(triangulation_.n_active_cells());
  for (const auto &cell : triangulation_.active_cell_iterators())
    material[cell->active_cell_index()] = static_cast<float>(cell->material_id());
  DataOut<dim> data_out;
  data_out.attach_dof_handler(dof_handler_);
  data_out.add_data_vector(solution_, postprocessor);
  data_out.add_data_vector(material, "material", DataOut<dim>::type_cell_data);
  data_out.build_patches(mapping_, fe_.degree);
  DataOutBase::VtkFlags flags;
  flags.print_date_and_time = false;  // the same input gives the same file
  data_out.set_flags(flags);
  data_out.write_vtu(out);
}

// ----------------------------------------------------------------------------------------------
// Point sampling (seepage-reference §10, §12.10).
// ----------------------------------------------------------------------------------------------

template <int dim>
std::optional<std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>> SeepageProblem<dim>::locate(
    const Point<dim> &p, typename Triangulation<dim>::active_cell_iterator &hint) const {
  // Points on the boundary (transducers on the floor, particles at a face) can miss every cell by
  // round-off. Search with a growing tolerance in reference coordinates, then clamp the reference
  // point into the cell: a point within 1e-6 cell sizes outside the body is snapped onto it.
  for (const double tolerance : {1e-10, 1e-8, 1e-6}) {
    std::pair<typename Triangulation<dim>::active_cell_iterator, Point<dim>> found;
    try {
      found = GridTools::find_active_cell_around_point(*cache_, p, hint, {}, tolerance);
    } catch (const std::exception &) {
      continue;
    }
    if (found.first.state() != IteratorState::valid) continue;
    hint = found.first;
    Point<dim> unit = found.second;
    for (unsigned d = 0; d < dim; ++d) unit[d] = std::clamp(unit[d], 0.0, 1.0);
    return std::make_pair(
        typename DoFHandler<dim>::active_cell_iterator(&triangulation_, found.first->level(), found.first->index(),
                                                       &dof_handler_),
        unit);
  }
  return std::nullopt;
}

template <int dim>
std::vector<double> SeepageProblem<dim>::head_at(const std::vector<Point<dim>> &points) const {
  std::vector<double> heads(points.size(), nan);
  typename Triangulation<dim>::active_cell_iterator hint;
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto found = locate(points[k], hint);
    if (!found) continue;
    found->first->get_dof_indices(dofs);
    double h = 0.0;  // FE_Q shape functions are defined on the reference cell
    for (unsigned i = 0; i < dofs.size(); ++i) h += solution_(dofs[i]) * fe_.shape_value(i, found->second);
    heads[k] = h;
  }
  return heads;
}

template <int dim>
std::vector<double> SeepageProblem<dim>::pressure_head_at(const std::vector<Point<dim>> &points) const {
  std::vector<double> psi = head_at(points);
  for (std::size_t k = 0; k < points.size(); ++k) psi[k] -= points[k][dim - 1];
  return psi;
}

// ----------------------------------------------------------------------------------------------
// The phreatic line and gauge stations.
// ----------------------------------------------------------------------------------------------

template <int dim>
std::vector<Point<dim>> SeepageProblem<dim>::phreatic_line() const {
  // The zero level set of ψ_h = h_h − z by marching squares on a (2k+1)² lattice of each cell
  // (k = degree), crossings interpolated linearly between mapped lattice points. A point counts as
  // wet for ψ ≥ −1e-9 m, so the wetted seepage face (h = z up to round-off) is not a crossing.
  std::vector<Point<dim>> line;
  if constexpr (dim == 2) {
    const unsigned n = 2 * fe_.degree;
    std::vector<Point<dim>> lattice;
    for (unsigned j = 0; j <= n; ++j)
      for (unsigned i = 0; i <= n; ++i) lattice.emplace_back(double(i) / n, double(j) / n);
    const Quadrature<dim> quadrature(lattice);
    FEValues<dim> fe_values(mapping_, fe_, quadrature, update_values | update_quadrature_points);
    std::vector<double> values(lattice.size());
    const double wet_threshold = -1e-9;
    for (const auto &cell : dof_handler_.active_cell_iterators()) {
      fe_values.reinit(cell);
      fe_values.get_function_values(solution_, values);
      std::vector<double> psi(lattice.size());
      bool any_wet = false, any_dry = false;
      for (unsigned k = 0; k < lattice.size(); ++k) {
        psi[k] = values[k] - fe_values.quadrature_point(k)[dim - 1];
        (psi[k] >= wet_threshold ? any_wet : any_dry) = true;
      }
      if (!(any_wet && any_dry)) continue;
      auto crossing = [&](unsigned p, unsigned q) {
        const double t = std::clamp(psi[p] / (psi[p] - psi[q]), 0.0, 1.0);
        return Point<dim>(fe_values.quadrature_point(p) + t * (fe_values.quadrature_point(q) - fe_values.quadrature_point(p)));
      };
      for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i) {
          const unsigned corner[4] = {j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i};
          for (unsigned e = 0; e < 4; ++e) {
            const unsigned p = corner[e], q = corner[(e + 1) % 4];
            if ((psi[p] >= wet_threshold) != (psi[q] >= wet_threshold)) line.push_back(crossing(p, q));
          }
        }
    }
    std::sort(line.begin(), line.end(), [](const Point<dim> &a, const Point<dim> &b) {
      return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
    });
    line.erase(std::unique(line.begin(), line.end(),
                           [](const Point<dim> &a, const Point<dim> &b) { return a.distance(b) < 1e-12; }),
               line.end());
  }
  return line;
}

template <int dim>
double SeepageProblem<dim>::body_top_at(double x) const {
  double top = -std::numeric_limits<double>::infinity();
  for (const auto &cell : triangulation_.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const Point<dim> p0 = cell->face(f)->vertex(0), p1 = cell->face(f)->vertex(1);
      if ((x - p0[0]) * (x - p1[0]) > 0.0) continue;
      const double z = p0[0] == p1[0] ? std::max(p0[dim - 1], p1[dim - 1])
                                      : p0[dim - 1] + (x - p0[0]) / (p1[0] - p0[0]) * (p1[dim - 1] - p0[dim - 1]);
      top = std::max(top, z);
    }
  return std::isfinite(top) ? top : nan;
}

template <int dim>
double SeepageProblem<dim>::free_surface_elevation(double x) const {
  // Upstream of the body: the reservoir; downstream: the tailwater. Inside: the phreatic line,
  // then the seepage face (the body's top) between the exit point and the tailwater.
  const double top = body_top_at(x);
  if (std::isnan(top)) {
    double x0 = std::numeric_limits<double>::infinity();
    for (const auto &p : support_points_) x0 = std::min(x0, p[0]);
    return x < x0 ? upstream_level_ : tailwater_level_;
  }
  const std::vector<Point<dim>> line = phreatic_line();
  if (line.empty() || x < line.front()[0]) return std::min(top, upstream_level_);
  if (x > line.back()[0]) return std::max(std::min(top, line.back()[dim - 1]), tailwater_level_);
  const auto after = std::lower_bound(line.begin(), line.end(), x, [](const Point<dim> &p, double v) { return p[0] < v; });
  if (after == line.begin()) return (*after)[dim - 1];
  const Point<dim> &b = *after, &a = *(after - 1);
  return b[0] == a[0] ? std::max(a[dim - 1], b[dim - 1]) : a[dim - 1] + (x - a[0]) / (b[0] - a[0]) * (b[dim - 1] - a[dim - 1]);
}

// The members defined in this file, for dim = 2 (the class itself is instantiated in seepage_problem.cpp).
template void SeepageProblem<2>::output_vtu(std::ostream &) const;
template std::optional<std::pair<DoFHandler<2>::active_cell_iterator, Point<2>>> SeepageProblem<2>::locate(
    const Point<2> &, Triangulation<2>::active_cell_iterator &) const;
template std::vector<double> SeepageProblem<2>::head_at(const std::vector<Point<2>> &) const;
template std::vector<double> SeepageProblem<2>::pressure_head_at(const std::vector<Point<2>> &) const;
template std::vector<Point<2>> SeepageProblem<2>::phreatic_line() const;
template double SeepageProblem<2>::body_top_at(double) const;
template double SeepageProblem<2>::free_surface_elevation(double) const;

// ----------------------------------------------------------------------------------------------
// The deal.II-free handle.
// ----------------------------------------------------------------------------------------------

namespace {
std::vector<Point<2>> to_points(const std::vector<Vec2> &points) {
  std::vector<Point<2>> p;
  p.reserve(points.size());
  for (const Vec2 &v : points) p.emplace_back(v.x(), v.y());
  return p;
}
}  // namespace

Seepage::Seepage(const Case &c, std::ostream *progress) : problem_(std::make_unique<SeepageProblem<2>>(c, progress)) {}
Seepage::~Seepage() = default;
void Seepage::run() { problem_->run(); }
void Seepage::set_resistance_field(std::function<HeadLossCoefficients(const Vec2 &)> field) {
  problem_->set_resistance_field(
      [field = std::move(field)](const Point<2> &p) { return field(Vec2(p[0], p[1])); });
}
const SeepageSummary &Seepage::summary() const { return problem_->summary(); }
std::vector<double> Seepage::head_at(const std::vector<Vec2> &points) const { return problem_->head_at(to_points(points)); }
std::vector<double> Seepage::pressure_head_at(const std::vector<Vec2> &points) const {
  return problem_->pressure_head_at(to_points(points));
}
std::vector<Vec2> Seepage::phreatic_line() const {
  std::vector<Vec2> line;
  for (const Point<2> &p : problem_->phreatic_line()) line.emplace_back(p[0], p[1]);
  return line;
}
double Seepage::free_surface_elevation(double x) const { return problem_->free_surface_elevation(x); }
void Seepage::write_vtu(std::ostream &out) const { problem_->output_vtu(out); }

}  // namespace isph::reference
