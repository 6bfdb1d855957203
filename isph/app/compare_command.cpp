#include "isph/app/compare_command.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "coupling/comparison/seepage_comparison.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/app/seepage_command.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/run/simulation.hpp"
#include "isph/setup/case_schema.hpp"
#include "isph/setup/continuum_reference.hpp"
#include "reference/seepage.hpp"

namespace isph {

namespace fs = std::filesystem;

namespace {

struct Variant {
  std::string label;  ///< "" for a single comparison
  std::vector<std::string> overrides;
  fs::path directory;
};

std::vector<Variant> variants_of(const CompareOptions &o) {
  const fs::path out(o.output_directory);
  if (o.study.empty()) return {{"", o.overrides, out}};
  const std::size_t eq = o.study.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == o.study.size())
    throw std::invalid_argument("--study expects KEY=V1,V2,…, found '" + o.study + "'");
  const std::string key = o.study.substr(0, eq);
  std::vector<Variant> v;
  std::istringstream values(o.study.substr(eq + 1));
  for (std::string value; std::getline(values, value, ',');) {
    if (value.empty() || value.find_first_of("/\\") != std::string::npos || value == "." || value == "..")
      throw std::invalid_argument("--study value '" + value + "' cannot name a variant folder (empty, '.', '..' or a path separator)");
    std::vector<std::string> overrides = o.overrides;
    overrides.push_back(key + "=" + value);
    const std::string label = key.substr(key.rfind('.') + 1) + "=" + value;
    v.push_back({label, overrides, out / label});
  }
  return v;
}

/// The argument quoted for the POSIX shell: in single quotes, each ' written as '\''.
std::string shell_quoted(const std::string &s) {
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string pct(double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f %%", 100 * v);
  return b;
}
std::string g(double v, const char *format = "%.4g") {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string variant_section(const Variant &v, const SeepageComparison &c) {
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

}  // namespace

int run_compare(const CompareOptions &options, std::ostream &out, std::ostream &err) {
  const std::vector<Variant> variants = variants_of(options);
  if (options.run_directory && variants.size() > 1)
    throw std::invalid_argument("--run reuses one particle run; it cannot be combined with --study");
  std::vector<SeepageComparison> results;
  std::string name, description;  // of the case, for the report
  for (const Variant &v : variants) {
    const Case c = load_case(options.case_file, v.overrides);
    if (name.empty()) name = c.name, description = c.description;
    fs::create_directories(v.directory);
    out << "compare " << c.name << (v.label.empty() ? "" : " [" + v.label + "]") << ": the FE reference\n";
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
      out << "compare " << c.name << (v.label.empty() ? "" : " [" + v.label + "]")
          << ": the FE reference with the particles' porosity field\n";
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
    fs::path run_dir = v.directory / "isph";
    if (options.run_directory) {
      run_dir = *options.run_directory;
    } else {
      out << "compare " << c.name << (v.label.empty() ? "" : " [" + v.label + "]") << ": the particle run\n";
      RunOptions run;
      run.output = run_dir;
      run.threads = options.threads;
      run.progress_seconds = options.progress_seconds;
      const RunOutcome outcome = run_simulation(c, run, out, err);
      if (outcome != RunOutcome::completed) return outcome == RunOutcome::failed ? exit_code::diverged : exit_code::interrupted;
    }
    results.push_back(compare_with_reference(c, run_dir, *fe, fe_kernel.get(), options.tolerance));
    write_comparison(results.back(), v.directory);
    out << results.back().verdict << "\n";
  }

  // Plots of every variant together, then the report that embeds them.
  const fs::path dir(options.output_directory);
  std::ostringstream command;
  command << "/usr/bin/python3 " << shell_quoted(std::string(ISPH_SOURCE_DIR) + "/scripts/plot_compare.py") << " "
          << shell_quoted(dir.string());
  for (const Variant &v : variants) command << " " << shell_quoted(v.label + "::" + v.directory.string());
  command << " > " << shell_quoted((dir / "plots.log").string()) << " 2>&1";
  const bool plotted = std::system(command.str().c_str()) == 0;
  if (!plotted) err << "isph compare: the plots failed (see " << (dir / "plots.log").string() << "); the tables are written\n";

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

}  // namespace isph
