#include "isph/app/setup_report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "isph/build_info/build_info.hpp"
#include "isph/projection/step_description.hpp"

namespace isph {

namespace {
std::string format(const char *fmt, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}
std::string g(double v) { return format("%.6g", v); }
std::string e(double v) { return format("%.4e", v); }

const char *kind_name(RegionKind k) { return k == RegionKind::fluid ? "fluid" : k == RegionKind::porous ? "porous" : "wall"; }

Resistance at_porosity(const Case &c, const Material &m) {
  return evaluate_resistance(*m.closure, m.parameters, m.porosity, m.d50, c.fluid.kinematic_viscosity, c.gravity.norm());
}
}  // namespace

void print_setup(std::ostream &out, const Case &c, const ParticleLayout &layout) {
  const double d0 = c.isph.particle_spacing, h = c.smoothing_length();
  out << "case       " << c.name << "  (" << c.file << ")\n";
  if (!c.description.empty()) out << "           " << c.description << "\n";
  out << "domain     [" << g(c.domain.min.x()) << ", " << g(c.domain.max.x()) << "] x [" << g(c.domain.min.y()) << ", "
      << g(c.domain.max.y()) << "] m, D = " << c.dimension << "\n";
  out << "d0         " << g(d0) << " m   (V0 = " << g(c.reference_volume()) << " m^" << c.dimension << ")\n";
  out << "h          " << g(h) << " m   = " << g(c.isph.smoothing_ratio) << " (V0 / min n_w)^(1/" << c.dimension
      << "), min n_w = " << g(c.min_porosity()) << "\n";
  out << "support    " << g(2 * h) << " m   (2h);  h/d0 = " << g(h / d0) << " in clear water, "
      << g(h / (d0 / std::pow(c.min_porosity(), 1.0 / c.dimension))) << " in the most porous zone\n";
  out << "particles ";
  for (int k = 0; k < particle_kind_count; ++k)
    out << "  " << to_string(static_cast<ParticleKind>(k)) << " " << layout.count(static_cast<ParticleKind>(k));
  out << "   total " << layout.size() << "\n";
  if (c.boundaries.inflow)
    out << "inflow     q = " << g(c.boundaries.inflow->unit_discharge) << " m^2/s, U_in = " << g(layout.inflow_velocity.norm())
        << " m/s\n";
  out << "time       end " << g(c.isph.end_time) << " s, dt_max " << g(c.isph.dt_max) << " s, CFL " << g(c.isph.cfl)
      << ", output every " << g(c.isph.output_interval) << " s\n";
  out << "regions\n";
  for (const Region &r : c.regions)
    out << "  " << r.name << "  " << kind_name(r.kind) << (r.material >= 0 ? " (" + c.materials[r.material].name + ")" : "")
        << "  area " << g(r.polygon.area()) << " m^2\n";
  if (!c.materials.empty()) {
    out << "materials  (drag at phi = n_w; formulation §3.2, seepage-reference §2.1)\n";
    for (const Material &m : c.materials) {
      const Resistance r = at_porosity(c, m);
      out << "  " << m.name << "  n_w " << g(m.porosity) << "  d50 " << g(m.d50) << " m  " << m.closure->name
          << "(alpha " << g(m.parameters.alpha) << ", beta " << g(m.parameters.beta) << ")\n"
          << "      K_p " << e(r.permeability) << " m^2  F_ch " << g(r.forchheimer) << "  c1 " << g(r.c1) << " 1/s  c2 "
          << g(r.c2) << " 1/m  a " << e(r.head.a) << " s/m  b " << g(r.head.b) << " s^2/m^2\n";
    }
  }
  out << "probes     " << c.probe_points.size() << " points, " << c.gauge_stations.size() << " gauge stations\n";
  out << "step       (formulation §11; isph schemes lists the registered schemes)\n";
  int number = 1;
  for (const StageDescription &stage : describe_step(c)) {
    out << "  " << number++ << ". " << stage.stage << " (" << stage.reference << ")\n";
    for (const std::string &m : stage.methods) out << "       " << m << "\n";
  }
}

nlohmann::json provenance_json(const Case &c) {
  return {{"case", c.name}, {"file", c.file}, {"version", version()}, {"commit", git_commit()}};
}

nlohmann::json setup_json(const Case &c, const ParticleLayout &layout) {
  nlohmann::json j = provenance_json(c);
  j["dimension"] = c.dimension;
  j["particle_spacing"] = c.isph.particle_spacing;
  j["smoothing_length"] = c.smoothing_length();
  j["support_radius"] = 2.0 * c.smoothing_length();
  j["min_porosity"] = c.min_porosity();
  for (int k = 0; k < particle_kind_count; ++k)
    j["particles"][to_string(static_cast<ParticleKind>(k))] = layout.count(static_cast<ParticleKind>(k));
  j["particles"]["total"] = layout.size();
  j["inflow_velocity"] = layout.inflow_velocity.norm();
  j["step"] = nlohmann::json::array();
  for (const StageDescription &stage : describe_step(c))
    j["step"].push_back({{"stage", stage.stage}, {"reference", stage.reference}, {"methods", stage.methods}});
  j["materials"] = nlohmann::json::array();
  for (const Material &m : c.materials) {
    const Resistance r = at_porosity(c, m);
    j["materials"].push_back({{"name", m.name}, {"porosity", m.porosity}, {"d50", m.d50}, {"closure", m.closure->name},
                              {"alpha", m.parameters.alpha}, {"beta", m.parameters.beta}, {"K_p", r.permeability},
                              {"F_ch", r.forchheimer}, {"c1", r.c1}, {"c2", r.c2}, {"a", r.head.a}, {"b", r.head.b}});
  }
  return j;
}

}  // namespace isph
