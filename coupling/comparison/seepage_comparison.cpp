#include "coupling/comparison/seepage_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "coupling/comparison/run_records.hpp"
#include "coupling/comparison/table_format.hpp"
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/diagnostics/probes.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/hdf5_file.hpp"
#include "isph/io/particle_snapshot.hpp"
#include "isph/run/steady_state.hpp"

namespace isph {

namespace fs = std::filesystem;

namespace {

double mean_of(const std::vector<double> &v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : NAN;
}

double std_of(const std::vector<double> &v) {
  const double m = mean_of(v);
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += (x - m) * (x - m), ++n;
  return n ? std::sqrt(s / n) : NAN;
}

const Region *porous_zone_at(const Case &c, const Vec2 &p) {
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous && r.polygon.covers(p)) return &r;
  return nullptr;
}

}  // namespace

SeepageComparison compare_with_reference(const Case &c, const fs::path &run_dir, const reference::Seepage &fe,
                                         const reference::Seepage *fe_kernel, double tolerance) {
  SeepageComparison out;
  out.case_name = c.name;
  out.run_directory = fs::absolute(run_dir);
  out.tolerance = tolerance;
  out.fe_upstream_level = fe.summary().upstream_level;
  const double H1 = out.fe_upstream_level, rho_g = c.fluid.density * c.gravity.norm();
  const RunRecords run = read_run(run_dir);

  // The averaging window: the steady window the run reported, else its last window.
  const double W = c.isph.steady_state.window;
  const double t_end = run.rows.empty() ? 0.0 : run.rows.back().front();
  const nlohmann::json &steady = run.summary.value("steady_state", nlohmann::json::object());
  out.steady = steady.value("reached", false);
  if (out.steady) {
    out.steady_time = steady["time"].get<double>();
    out.window_from = steady["averaged_over"][0].get<double>();
    out.window_to = steady["averaged_over"][1].get<double>();
  } else {
    out.window_from = std::max(0.0, t_end - W);
    out.window_to = t_end;
  }
  if (c.boundaries.inflow) {
    out.q = c.boundaries.inflow->unit_discharge;
    out.isph_discharge_in = mean_discharge(run.rows, column_of(run, "V_in"), out.window_from, out.window_to);
    out.isph_discharge_out = mean_discharge(run.rows, column_of(run, "V_out"), out.window_from, out.window_to);
  }
  for (const GaugeStation &s : c.gauge_stations)
    if (s.name == "reservoir")
      out.isph_upstream_level = column_statistics(run.rows, column_of(run, s.name), out.window_from, out.window_to).mean;

  // Transducers: the probe records over the window against the FE.
  std::vector<Vec2> points;
  for (const PointProbe &p : c.probe_points) points.push_back(p.position);
  const std::vector<double> fe_heads = fe.pressure_head_at(points);
  for (std::size_t k = 0; k < c.probe_points.size(); ++k) {
    const ColumnStatistics st = column_statistics(run.rows, column_of(run, c.probe_points[k].name), out.window_from, out.window_to);
    out.probes.push_back({c.probe_points[k].name, points[k], st.mean, st.std, fe_heads[k], st.mean - fe_heads[k],
                          (st.mean - fe_heads[k]) / H1});
  }
  if (fe_kernel) {
    out.fe_kernel_upstream_level = fe_kernel->summary().upstream_level;
    const std::vector<double> heads = fe_kernel->pressure_head_at(points);
    for (std::size_t k = 0; k < heads.size(); ++k) out.probes[k].fe_kernel = heads[k];
  }

  // Fields over the snapshots of the window.
  const std::vector<ParticleSet<2>> sets = snapshots_in(run_dir, out.window_from, out.window_to);
  out.snapshots_averaged = static_cast<int>(sets.size());
  const StepContext<2> context(c);
  const double h = c.smoothing_length(), delta = 2.0 * h;

  // The base of the porous body and its extent there, sampled every 0.05 m.
  double base = INFINITY, x_lo = INFINITY, x_hi = -INFINITY;
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous)
      for (const Vec2 &v : r.polygon.vertices()) base = std::min(base, v.y());
  for (const Region &r : c.regions)
    if (r.kind == RegionKind::porous)
      for (const Vec2 &v : r.polygon.vertices())
        if (std::abs(v.y() - base) < 1e-9) x_lo = std::min(x_lo, v.x()), x_hi = std::max(x_hi, v.x());
  std::vector<Vec2> profile_points;
  for (double x = x_lo + 0.05; x < x_hi - 1e-9; x += 0.05) profile_points.emplace_back(x, base);
  const std::vector<double> fe_profile = fe.pressure_head_at(profile_points);
  std::vector<std::vector<double>> isph_profile(profile_points.size()), isph_surface(profile_points.size());
  std::vector<double> l2;
  for (const ParticleSet<2> &p : sets) {
    const ProbeSampler<2> sampler(context, p);
    for (std::size_t k = 0; k < profile_points.size(); ++k) {
      isph_profile[k].push_back(sampler.pressure_head(profile_points[k]));
      isph_surface[k].push_back(sampler.surface_elevation(profile_points[k].x()));
    }
    // L2 over the saturated porous body: particle heads against the FE at the particles.
    std::vector<Vec2> at;
    std::vector<double> head, volume;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid && porous_zone_at(c, p.position[i])) {
        at.push_back(p.position[i]);
        head.push_back(p.pressure[i] / rho_g);
        volume.push_back(p.volume[i] * p.volume_fraction[i]);
      }
    const std::vector<double> fe_at = fe.pressure_head_at(at);
    double sum = 0, weight = 0;
    for (std::size_t k = 0; k < at.size(); ++k)
      if (std::isfinite(fe_at[k]) && fe_at[k] > 0) sum += volume[k] * std::pow(head[k] - fe_at[k], 2), weight += volume[k];
    if (weight > 0) l2.push_back(std::sqrt(sum / weight) / H1);
  }
  out.l2_head = mean_of(l2);
  for (std::size_t k = 0; k < profile_points.size(); ++k) {
    out.base_profile.push_back({profile_points[k].x(), mean_of(isph_profile[k]), std_of(isph_profile[k]), fe_profile[k]});
    out.isph_phreatic.emplace_back(profile_points[k].x(), mean_of(isph_surface[k]));
    // over the submerged upstream slope the water surface is the reservoir's, not the body's top
    const double x = profile_points[k].x();
    const double fe_surface = x < c.porous_upstream_face(H1) ? std::max(H1, fe.free_surface_elevation(x))
                                                              : fe.free_surface_elevation(x);
    out.fe_phreatic.emplace_back(x, fe_surface);
  }

  // Interfaces: three samples along every edge of every porous zone that faces water or another zone.
  const SolidMap solids(c);
  auto in_solid = [&](const Vec2 &p) { return !c.domain.contains(p, 0.0) || solids.find(p).has_value(); };
  for (const Region &zone : c.regions) {
    if (zone.kind != RegionKind::porous) continue;
    const std::vector<Vec2> &v = zone.polygon.vertices();  // counter-clockwise: outward is the right normal
    for (std::size_t e = 0; e < v.size(); ++e) {
      const Vec2 a = v[e], b = v[(e + 1) % v.size()], t = (b - a).normalized(), n(t.y(), -t.x());
      for (const double f : {0.25, 0.5, 0.75}) {
        const Vec2 m = a + f * (b - a), in = m - delta * n, outside = m + delta * n;
        if (in_solid(outside) || in_solid(in)) continue;
        const Region *other = porous_zone_at(c, outside);
        const std::vector<double> fe_pair = fe.pressure_head_at({in, outside});
        if (!(fe_pair[0] > 0)) continue;  // dry here: no interface flow to compare
        std::vector<double> grad, ratio;
        for (const ParticleSet<2> &p : sets) {
          const ProbeSampler<2> sampler(context, p);
          const double psi_in = sampler.pressure_head(in), psi_out = sampler.pressure_head(outside);
          grad.push_back((psi_out - psi_in) / (2 * delta));
          double v_in = 0, n_in = 0, v_out = 0, n_out = 0;
          for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] != ParticleKind::fluid) continue;
            if ((p.position[i] - in).norm() < 0.5 * delta) v_in += p.volume[i], ++n_in;
            if ((p.position[i] - outside).norm() < 0.5 * delta) v_out += p.volume[i], ++n_out;
          }
          ratio.push_back(n_in > 0 && n_out > 0 ? (v_in / n_in) / (v_out / n_out) : NAN);
        }
        const double n_zone = c.materials[zone.material].porosity;
        const double n_other = other ? c.materials[other->material].porosity : 1.0;
        const double fe_gradient = std::isfinite(fe_pair[1]) ? (fe_pair[1] - fe_pair[0]) / (2 * delta) : NAN;
        out.interfaces.push_back({zone.name + "/edge " + std::to_string(e), other ? "porous-porous" : "fluid-porous", m,
                                  mean_of(grad), fe_gradient, mean_of(ratio), n_other / n_zone});
      }
    }
  }

  // The verdict on the transducers (benchmarks.md §7: interior heads within 5 % of H1); a probe
  // without a reading on either side (dry, outside the body) fails it.
  double worst = 0;
  std::string worst_name, unread;
  for (const ProbeComparison &p : out.probes) {
    if (!std::isfinite(p.relative)) {
      unread += (unread.empty() ? "" : ", ") + p.name;
      continue;
    }
    if (std::abs(p.relative) > worst) worst = std::abs(p.relative), worst_name = p.name;
  }
  std::ostringstream verdict;
  verdict.precision(3);
  const bool agree = unread.empty() && worst <= tolerance && out.steady;
  verdict << (agree ? "AGREE" : "DISAGREE") << ": ISPH and FE pressure heads at " << out.probes.size()
          << " transducers within " << 100 * worst << " % of the FE upstream level H1 = " << H1 << " m (worst "
          << worst_name << "; tolerance " << 100 * tolerance << " %)" << (out.steady ? "" : "; the run did not reach steady state")
          << (unread.empty() ? "" : "; no reading at " + unread);
  out.verdict = verdict.str();
  return out;
}

void write_comparison(const SeepageComparison &c, const fs::path &dir) {
  const auto num = csv_number;
  const auto jnum = json_number;
  std::ostringstream probes, profile, phreatic, interfaces;
  probes << "probe,x,z,isph_head,isph_std,fe_head,difference,relative_to_H1,fe_kernel_head,relative_to_fe_kernel\n";
  for (const ProbeComparison &p : c.probes)
    probes << p.name << "," << num(p.position.x()) << "," << num(p.position.y()) << "," << num(p.isph) << ","
           << num(p.isph_std) << "," << num(p.fe) << "," << num(p.difference) << "," << num(p.relative) << ","
           << num(p.fe_kernel) << "," << num((p.isph - p.fe_kernel) / c.fe_upstream_level) << "\n";
  profile << "x,isph_head,isph_std,fe_head\n";
  for (const ProfilePoint &p : c.base_profile)
    profile << num(p.x) << "," << num(p.isph) << "," << num(p.isph_std) << "," << num(p.fe) << "\n";
  phreatic << "x,isph_surface,fe_surface\n";
  for (std::size_t k = 0; k < c.isph_phreatic.size(); ++k)
    phreatic << num(c.isph_phreatic[k].x()) << "," << num(c.isph_phreatic[k].y()) << "," << num(c.fe_phreatic[k].y()) << "\n";
  interfaces << "interface,kind,x,z,isph_head_gradient,fe_head_gradient,isph_volume_ratio,expected_volume_ratio\n";
  for (const InterfaceSample &s : c.interfaces)
    interfaces << s.interface << "," << s.kind << "," << num(s.point.x()) << "," << num(s.point.y()) << ","
               << num(s.isph_gradient) << "," << num(s.fe_gradient) << "," << num(s.volume_ratio) << ","
               << num(s.expected_ratio) << "\n";
  write_text_atomically(dir / "compare.csv", probes.str());
  write_text_atomically(dir / "base_profile.csv", profile.str());
  write_text_atomically(dir / "phreatic_lines.csv", phreatic.str());
  write_text_atomically(dir / "interfaces.csv", interfaces.str());
  nlohmann::json j;
  j["case"] = c.case_name;
  j["verdict"] = c.verdict;
  j["run_directory"] = c.run_directory.string();
  j["tolerance"] = c.tolerance;
  j["fe_upstream_level"] = c.fe_upstream_level;
  j["fe_kernel_upstream_level"] = jnum(c.fe_kernel_upstream_level);
  j["isph_upstream_level"] = jnum(c.isph_upstream_level);
  j["steady"] = c.steady;
  j["steady_time"] = jnum(c.steady_time);
  j["window"] = {c.window_from, c.window_to};
  j["snapshots_averaged"] = c.snapshots_averaged;
  j["q"] = jnum(c.q);
  j["isph_discharge_in"] = jnum(c.isph_discharge_in);
  j["isph_discharge_out"] = jnum(c.isph_discharge_out);
  j["l2_head_relative_to_H1"] = jnum(c.l2_head);
  double worst = 0;
  for (const ProbeComparison &p : c.probes) worst = std::isfinite(p.relative) ? std::max(worst, std::abs(p.relative)) : NAN;
  j["max_probe_difference_relative_to_H1"] = jnum(worst);
  write_text_atomically(dir / "comparison.json", j.dump(2) + "\n");
}

}  // namespace isph
