#include "isph/app/case_budget.hpp"
#include "isph/app/compare_profiles.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "coupling/comparison/profile_tables.hpp"
#include "coupling/comparison/table_format.hpp"
#include "isph/app/compare_variants.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/setup/case_schema.hpp"

namespace isph {

namespace fs = std::filesystem;

namespace {

std::string mm(double metres) { return report_number(1e3 * metres, "%.1f", "–"); }

std::string name_of(const ScoredRun &r) { return r.label.empty() ? std::string("ISPH") : r.label; }

std::string report(const Case &c, const CompareOptions &options, const std::vector<ScoredRun> &runs, bool plotted) {
  const ProfileProtocol &protocol = runs.front().comparison.protocol;
  std::ostringstream s;
  s << "# " << c.name << ": ISPH against the measured free surface\n\n" << c.description << "\n\n";
  for (const ScoredRun &r : runs) s << "**" << (r.label.empty() ? "" : r.label + " — ") << r.verdict << "**\n\n";
  if (runs.size() > 1 && std::isfinite(runs.front().comparison.rms))
    for (std::size_t k = 1; k < runs.size(); ++k)
      s << "- " << name_of(runs[k]) << " is " << mm(runs[k].comparison.rms) << " mm from the data, "
        << std::round(10 * runs[k].comparison.rms / runs.front().comparison.rms) / 10 << "× the RMS of "
        << name_of(runs.front()) << "\n";
  s << (runs.size() > 1 ? "\n" : "");
  s << "Protocol: benchmarks.md §3.6 — the run's free-surface elevation η(x) (the highest fluid particle within d_0 of x "
       "plus half its spacing, inside the porous body the phreatic surface; no water counts as the bed) at the data "
       "points of the snapshot at each data time; points within 2h = "
    << mm(protocol.exclusion) << " mm of the dam faces at x =";
  for (std::size_t k = 0; k < protocol.faces.size(); ++k) s << (k ? ", " : " ") << protocol.faces[k];
  s << " m are left out; RMS per time and pooled over t = " << protocol.score_from << "–" << protocol.score_to
    << " s. The digitisation noise of the data is about ±5 mm.\n\n";
  if (plotted) {
    s << "![free-surface profiles against the data](profiles.png)\n\n";
    if (!c.measured->gauge.empty()) s << "![free surface at the gauge](gauge.png)\n\n";
  }
  s << "| t [s] |";
  for (const ScoredRun &r : runs) s << " " << name_of(r) << ": RMS [mm] (points) |";
  s << "\n|---|";
  for (std::size_t k = 0; k < runs.size(); ++k) s << "---|";
  s << "\n";
  for (std::size_t t = 0; t < runs.front().comparison.scores.size(); ++t) {
    s << "| " << runs.front().comparison.scores[t].time << " |";
    for (const ScoredRun &r : runs) {
      const ProfileScore &score = r.comparison.scores[t];
      s << " " << (std::isfinite(score.snapshot_time) ? mm(score.rms) + " (" + std::to_string(score.scored) + ")"
                                                       : std::string("after the run"))
        << " |";
    }
    s << "\n";
  }
  s << "| **" << protocol.score_from << "–" << protocol.score_to << " pooled** |";
  for (const ScoredRun &r : runs) s << " **" << mm(r.comparison.rms) << "** (" << r.comparison.points << ") |";
  s << "\n\nTables: `scores.csv`" << (c.measured->gauge.empty() ? "" : ", `gauge.csv`");
  for (const ScoredRun &r : runs) {
    const std::string prefix = r.label.empty() ? "" : r.label + "/";
    s << "; `" << prefix << "profile_points.csv`, `" << prefix << "surface.csv`, `" << prefix << "particles.csv`, the run `"
      << (options.run_directory ? r.run_directory.string() : prefix + "isph/") << "`";
  }
  s << ".\n";
  return s.str();
}

}  // namespace

int compare_with_measured(const CompareOptions &options, std::ostream &out, std::ostream &err) {
  const std::vector<CompareVariant> variants = compare_variants(options);
  // Everything that can be refused is refused before the first run: every variant, every data file.
  std::vector<Case> cases;
  std::vector<std::vector<MeasuredProfile>> data;
  for (const CompareVariant &v : variants) {
    cases.push_back(load_case_for_run(options.case_file, v.overrides, options.max_memory));
    if (!cases.back().measured) cases.back().fail("measured", "this variant has no measured profiles to compare with");
    if (!options.run_directory) require_snapshots_at_data_times(cases.back());
    data.push_back(read_measured_profiles(*cases.back().measured));
  }

  std::vector<ScoredRun> runs;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const Case &c = cases[k];
    fs::create_directories(variants[k].directory);
    fs::path run_dir;
    if (const int code = particle_run(c, options, variants[k], run_dir, out, err); code != exit_code::ok) return code;
    const ProfileComparison scored = compare_with_profiles(c, run_dir, data[k], measured_protocol(c));
    runs.push_back({variants[k].label, run_dir, scored, profile_verdict(c, scored)});
    write_profile_tables(c, runs.back(), variants[k].directory);
    out << (variants[k].label.empty() ? "" : variants[k].label + ": ") << runs.back().verdict << "\n";
  }

  const fs::path dir(options.output_directory);
  write_profile_summary(cases.front(), runs, data.front(), dir);
  const bool plotted = plot("plot_profiles.py", dir, variants, err);
  write_text_atomically(dir / "report.md", report(cases.front(), options, runs, plotted));
  out << "report: " << (dir / "report.md").string() << "\n";
  return exit_code::ok;
}

}  // namespace isph
