#include "isph/app/case_budget.hpp"
#include "isph/app/compare_command.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "coupling/comparison/seepage_comparison.hpp"
#include "coupling/comparison/table_format.hpp"
#include "isph/app/compare_profiles.hpp"
#include "isph/app/compare_variants.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/app/seepage_command.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/setup/continuum_reference.hpp"
#include "reference/seepage.hpp"

namespace isph {

namespace fs = std::filesystem;

namespace {

std::string pct(double v) { return report_number(100 * v, "%+.2f %%"); }
std::string g(double v, const char *format = "%.4g") { return report_number(v, format); }

std::string variant_section(const CompareVariant &v, const SeepageComparison &c) {
  std::ostringstream s;
  const std::string prefix = v.label.empty() ? "" : v.label + "/";
  s << "\n## " << (v.label.empty() ? "Result" : v.label) << "\n\n**" << c.verdict << "**\n\n";
  s << "- FE upstream level H1 = " << g(c.fe_upstream_level) << " m; ISPH reservoir level " << g(c.isph_upstream_level)
    << " m (" << pct((c.isph_upstream_level - c.fe_upstream_level) / c.fe_upstream_level) << ")\n";
  s << "- ISPH " << (c.steady ? "steady at t = " + g(c.steady_time) + " s" : std::string("not steady")) << "; averaged over t = "
    << g(c.window_from) << "–" << g(c.window_to) << " s (" << c.snapshots_averaged << " snapshots for the fields)\n";
  if (std::isfinite(c.q))
    s << "- discharge q = " << g(c.q) << " m²/s; ISPH Q_in " << g(c.isph_discharge_in) << " ("
      << pct(c.isph_discharge_in / c.q - 1) << "), Q_out " << g(c.isph_discharge_out) << " ("
      << pct(c.isph_discharge_out / c.q - 1) << ")\n";
  s << "- L2 difference of the pressure head over the saturated porous body: " << pct(c.l2_head) << " of H1\n";
  if (std::isfinite(c.fe_kernel_upstream_level))
    s << "- FE with the particles' kernel-smoothed porosity (`reference.porosity: particle_kernel`, the 2h bands at "
         "every face): H1 = "
      << g(c.fe_kernel_upstream_level) << " m (" << pct((c.fe_kernel_upstream_level - c.fe_upstream_level) / c.fe_upstream_level)
      << " of the sharp FE): the part of ISPH − FE that the smoothing of the faces explains at this spacing\n";
  s << "\n| probe | x [m] | ISPH ψ [m] | ± std | FE ψ [m] | ISPH − FE [m] | / H1 | FE, particles' φ [m] | ISPH − it / H1 |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  for (const ProbeComparison &p : c.probes)
    s << "| " << p.name << " | " << g(p.position.x()) << " | " << g(p.isph) << " | " << g(p.isph_std) << " | " << g(p.fe)
      << " | " << g(p.difference, "%+.4f") << " | " << pct(p.relative) << " | " << g(p.fe_kernel) << " | "
      << pct((p.isph - p.fe_kernel) / c.fe_upstream_level) << " |\n";
  s << "\nInterfaces (samples 2h either side of each wetted face; gradient of ψ across it, particle volume ratio "
       "inside/outside against n_out/n_in):\n\n| interface | kind | (x, z) | ISPH ∂ψ/∂n | FE ∂ψ/∂n | V ratio | expected |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const InterfaceSample &i : c.interfaces)
    s << "| " << i.interface << " | " << i.kind << " | (" << g(i.point.x(), "%.3f") << ", " << g(i.point.y(), "%.3f")
      << ") | " << g(i.isph_gradient, "%.3f") << " | " << g(i.fe_gradient, "%.3f") << " | " << g(i.volume_ratio, "%.3f")
      << " | " << g(i.expected_ratio, "%.3f") << " |\n";
  s << "\nTables: `" << prefix << "compare.csv`, `" << prefix << "base_profile.csv`, `" << prefix
    << "phreatic_lines.csv`, `" << prefix << "interfaces.csv`; the runs: `" << prefix << "isph/`, `" << prefix << "seepage/`"
    << (std::isfinite(c.fe_kernel_upstream_level) ? ", `" + prefix + "seepage_particle_porosity/`" : std::string()) << ".\n";
  return s.str();
}

/// The particle run against the FE reference on the same case (benchmarks.md §7).
int compare_with_continuum(const CompareOptions &options, std::ostream &out, std::ostream &err) {
  const std::vector<CompareVariant> variants = compare_variants(options);
  std::vector<SeepageComparison> results;
  std::string name, description;  // of the case, for the report
  for (const CompareVariant &v : variants) {
    const Case c = load_case_within_budget(options.case_file, v.overrides, options.max_memory, SolverUse::both);
    if (name.empty()) name = c.name, description = c.description;
    fs::create_directories(v.directory);
    out << "compare " << variant_tag(c, v) << ": the FE reference\n";
    const std::unique_ptr<reference::Seepage> fe = make_continuum_reference(c, nullptr);
    try {
      fe->run();
    } catch (const reference::NonConvergence &e) {
      err << "isph compare: " << c.file << ": the reference did not converge: " << e.what() << "\n";
      return exit_code::diverged;
    }
    // The same FE with the particles' porosity separates the smoothing of the faces from the rest.
    std::unique_ptr<reference::Seepage> fe_kernel;
    if (c.reference.porosity == ReferenceSettings::Porosity::sharp) {
      out << "compare " << variant_tag(c, v) << ": the FE reference with the particles' porosity field\n";
      fe_kernel = make_continuum_reference(c, ReferenceSettings::Porosity::particle_kernel, nullptr);
      try {
        fe_kernel->run();
      } catch (const reference::NonConvergence &e) {
        err << "isph compare: " << c.file << ": the reference with the particles' porosity did not converge (left out): "
            << e.what() << "\n";
        fe_kernel.reset();
      }
    }
    write_seepage_results(c, *fe, v.directory / "seepage");
    if (fe_kernel) write_seepage_results(c, *fe_kernel, v.directory / "seepage_particle_porosity");
    fs::path run_dir;
    if (const int code = particle_run(c, options, v, run_dir, out, err); code != exit_code::ok) return code;
    results.push_back(compare_with_reference(c, run_dir, *fe, fe_kernel.get(), options.tolerance));
    write_comparison(results.back(), v.directory);
    out << results.back().verdict << "\n";
  }

  // Plots of every variant together, then the report that embeds them.
  const fs::path dir(options.output_directory);
  const bool plotted = plot("plot_compare.py", dir, variants, err);

  std::ostringstream report;
  report << "# " << name << ": ISPH against the FE seepage reference\n\n" << description << "\n\n";
  if (description.find("placeholder") != std::string::npos)
    report << "> The geometry of this case is a documented placeholder (benchmarks.md §2.2): this is a solver-to-solver "
              "comparison only, not a comparison with the experiment.\n\n";
  report << "**" << (results.size() == 1 ? results.front().verdict : "study of " + options.study) << "**\n\n";
  report << "Protocol: benchmarks.md §7 — the ISPH pressure heads time-averaged over the steady window of the run against "
            "the FE head ψ of the same case (same zones, closures, q and tailwater); tolerance "
         << 100 * options.tolerance << " % of the FE upstream level.\n\n";
  if (plotted)
    report << "![pressure head along the base](base_profile.png)\n\n![phreatic lines](phreatic_line.png)\n\n"
              "![transducer time series](probes_time_series.png)\n";
  for (std::size_t k = 0; k < variants.size(); ++k) report << variant_section(variants[k], results[k]);
  write_text_atomically(dir / "report.md", report.str());
  out << "report: " << (dir / "report.md").string() << "\n";
  return exit_code::ok;
}

}  // namespace

int run_compare(const CompareOptions &options, std::ostream &out, std::ostream &err) {
  const Case c = load_case_within_budget(options.case_file, compare_variants(options).front().overrides, options.max_memory, SolverUse::both);
  if (!c.measured && !c.boundaries.inflow && !c.boundaries.reservoir_level)
    c.fail("boundaries", "nothing to compare with: isph compare needs the FE reference (boundaries.inflow or "
                         "boundaries.reservoir_level) or measured data (measured.profiles)");
  return c.measured ? compare_with_measured(options, out, err) : compare_with_continuum(options, out, err);
}

}  // namespace isph
