#include "isph/app/case_budget.hpp"
#include "isph/app/seepage_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coupling/case/case.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/app/setup_report.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/setup/continuum_reference.hpp"
#include "reference/seepage.hpp"

namespace isph {

namespace {

std::string g(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

/// CSV number: full precision, "nan" for a probe outside the porous body.
std::string csv(double v) {
  if (std::isnan(v)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

/// JSON number, null for NaN.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// One row at time 0 (the steady state), the columns the particle solver writes: point probes
/// (pressure head p/(ρg) [m]) then gauge stations (free-surface elevation [m]), in case order.
std::string probes_csv(const Case &c, const reference::Seepage &seepage) {
  std::vector<Vec2> points;
  for (const PointProbe &p : c.probe_points) points.push_back(p.position);
  const std::vector<double> heads = seepage.pressure_head_at(points);
  std::ostringstream s;
  s << "time";
  for (const PointProbe &p : c.probe_points) s << "," << p.name;
  for (const GaugeStation &st : c.gauge_stations) s << "," << st.name;
  s << "\n0";
  for (double h : heads) s << "," << csv(h);
  for (const GaugeStation &st : c.gauge_stations) s << "," << csv(seepage.free_surface_elevation(st.x));
  s << "\n";
  return s.str();
}

std::string phreatic_csv(const reference::Seepage &seepage) {
  std::ostringstream s;
  s << "x,z\n";
  for (const Vec2 &p : seepage.phreatic_line()) s << csv(p.x()) << "," << csv(p.y()) << "\n";
  return s.str();
}

nlohmann::json summary_json(const Case &c, const reference::Seepage &seepage) {
  const reference::SeepageSummary &s = seepage.summary();
  nlohmann::json j = provenance_json(c);
  j["porosity"] = c.reference.porosity == ReferenceSettings::Porosity::particle_kernel
                      ? "particle_kernel (the particles' φ(x) at isph.particle_spacing)"
                      : "sharp";
  j["upstream_level"] = s.upstream_level;
  j["upstream_level_source"] = s.level_from_discharge ? "found from boundaries.inflow.unit_discharge"
                                                      : "boundaries.reservoir_level";
  j["target_discharge"] = number(s.target_discharge);
  j["tailwater_level"] = s.tailwater_level;
  j["discharge_in"] = s.discharge_in;
  j["discharge_out"] = s.discharge_out;
  j["seepage_face_discharge"] = s.seepage_discharge;
  j["mass_balance_error"] = s.mass_balance_error;
  j["exit_point"] = {number(s.exit_point[0]), number(s.exit_point[1])};
  j["seepage_face_nodes"] = s.seepage_nodes;
  j["epsilon"] = s.epsilon;
  j["delta"] = s.delta;
  j["degree"] = c.reference.degree;
  j["dofs"] = s.dofs;
  j["cells"] = s.cells;
  j["adaptive_cycles"] = s.cycles - 1;
  j["newton_iterations"] = s.newton_iterations;
  j["picard_steps"] = s.picard_steps;
  j["active_set_iterations"] = s.active_set_iterations;
  j["level_iterations"] = s.level_iterations;
  j["wall_time"] = s.wall_time;
  nlohmann::json probes = nlohmann::json::object();
  std::vector<Vec2> points;
  for (const PointProbe &p : c.probe_points) points.push_back(p.position);
  const std::vector<double> heads = seepage.pressure_head_at(points);
  nlohmann::json positions = nlohmann::json::object();
  for (std::size_t k = 0; k < points.size(); ++k) {
    probes[c.probe_points[k].name] = number(heads[k]);
    positions[c.probe_points[k].name] = {points[k].x(), points[k].y()};
  }
  j["probe_pressure_heads"] = probes;
  j["probe_positions"] = positions;
  j["cycles"] = nlohmann::json::array();
  for (const reference::CycleSummary &cy : s.cycle_summaries) {
    nlohmann::json e{{"cycle", cy.cycle},
                     {"cells", cy.cells},
                     {"dofs", cy.dofs},
                     {"upstream_level", cy.upstream_level},
                     {"discharge_in", cy.discharge_in},
                     {"discharge_out", cy.discharge_out},
                     {"exit_height", number(cy.exit_height)}};
    nlohmann::json p = nlohmann::json::object();
    for (std::size_t k = 0; k < cy.probe_pressure_heads.size(); ++k)
      p[c.probe_points[k].name] = number(cy.probe_pressure_heads[k]);
    e["probe_pressure_heads"] = p;
    j["cycles"].push_back(e);
  }
  j["history"] = nlohmann::json::array();
  for (const reference::IterationRecord &r : s.history)
    j["history"].push_back({{"cycle", r.cycle},
                            {"level_iteration", r.level_iteration},
                            {"stage", r.stage},
                            {"active_set_iteration", r.active_set_iteration},
                            {"iteration", r.iteration},
                            {"step", r.step},
                            {"step_length", r.step_length},
                            {"residual", r.residual},
                            {"upstream_level", r.upstream_level}});
  return j;
}

}  // namespace

void write_seepage_results(const Case &c, const reference::Seepage &seepage, const std::filesystem::path &dir) {
  std::filesystem::create_directories(dir);
  remove_stale_temporaries(dir);
  write_atomically(dir / "seepage.vtu", [&](const std::filesystem::path &temporary) {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    seepage.write_vtu(file);
    file.close();
    if (!file) throw std::runtime_error("cannot write " + temporary.string());
  });
  write_text_atomically(dir / "probes.csv", probes_csv(c, seepage));
  write_text_atomically(dir / "phreatic_line.csv", phreatic_csv(seepage));
  write_text_atomically(dir / "summary.json", summary_json(c, seepage).dump(2) + "\n");
}

int run_seepage(const SeepageOptions &options, std::ostream &out, std::ostream &err) {
  const Case c = load_case_within_budget(options.case_file, options.overrides, options.max_memory, SolverUse::reference);
  const std::unique_ptr<reference::Seepage> fe = make_continuum_reference(c, &out);
  reference::Seepage &seepage = *fe;
  out << "case       " << c.name << "  (" << c.file << ")\n"
      << "reference  Q" << c.reference.degree << ", mesh size " << g(c.reference.mesh_size) << " m, "
      << c.reference.global_refinements << " global refinements, " << c.reference.adaptive_cycles << " adaptive cycles\n";
  try {
    seepage.run();
  } catch (const reference::NonConvergence &e) {
    err << "isph seepage: " << c.file << ": did not converge: " << e.what() << "\n";
    return exit_code::diverged;
  }
  const reference::SeepageSummary &s = seepage.summary();
  out << "levels     H1 " << g(s.upstream_level) << " m" << (s.level_from_discharge ? " (found for q = " + g(s.target_discharge) + " m^2/s)" : "")
      << ", H2 " << g(s.tailwater_level) << " m\n"
      << "discharge  Q_in " << g(s.discharge_in) << " m^2/s, Q_out " << g(s.discharge_out) << " m^2/s (seepage face "
      << g(s.seepage_discharge) << "), mass balance " << g(s.mass_balance_error) << "\n"
      << "exit point (" << g(s.exit_point[0]) << ", " << g(s.exit_point[1]) << ") m\n"
      << "solve      " << s.dofs << " DoFs, " << s.cells << " cells, " << s.newton_iterations << " nonlinear iterations ("
      << s.picard_steps << " Picard), " << s.active_set_iterations << " active-set iterations, " << s.level_iterations
      << " level solves, " << g(s.wall_time) << " s\n";

  const std::filesystem::path dir(options.output_directory);
  write_seepage_results(c, seepage, dir);
  out << "wrote      " << (dir / "summary.json").string() << " (+ seepage.vtu, probes.csv, phreatic_line.csv)\n";
  return exit_code::ok;
}

}  // namespace isph
