#include "isph/app/cli.hpp"

#include <CLI/CLI.hpp>

#include "coupling/case/case.hpp"
#include "coupling/comparison/measured_profiles.hpp"
#include "isph/app/check_command.hpp"
#include "isph/app/compare_command.hpp"
#include "isph/app/exit_codes.hpp"
#include "isph/app/run_command.hpp"
#include "isph/app/schemes_command.hpp"
#include "isph/app/seepage_command.hpp"
#include "isph/build_info/build_info.hpp"

namespace isph {

namespace {
/// The options every case subcommand takes.
void add_case_options(CLI::App &command, std::string &case_file, std::vector<std::string> &overrides) {
  command.add_option("CASE", case_file, "case file (YAML, see docs/case-format.md)")->required();
  command.add_option("--set", overrides, "override a case key before validation: key.path=value (repeatable)")
      ->type_size(1)
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}
}  // namespace

int isph_main(int argc, const char *const *argv, std::ostream &out, std::ostream &err) {
  CLI::App app{"isph: Enhanced ISPH mixture-theory solver for flow through saturated and unsaturated porous media,\n"
               "with a deal.II Darcy-Forchheimer seepage reference."};
  app.name("isph");
  app.set_version_flag("--version", std::string("isph ") + version() + " (commit " + git_commit() + ")");
  app.require_subcommand(1);

  CheckOptions check;
  CLI::App *check_command = app.add_subcommand("check", "validate a case, print its derived set-up, write the initial particles");
  add_case_options(*check_command, check.case_file, check.overrides);
  check_command->add_option("-o,--output", check.output_directory, "write OUT/initial.h5, OUT/initial.xdmf, OUT/setup.json")
      ->type_name("OUT");

  RunCommandOptions run;
  std::string run_output, run_restart;
  CLI::App *run_command = app.add_subcommand("run", "run the ISPH simulation of a case");
  add_case_options(*run_command, run.case_file, run.overrides);
  run_command->add_option("-o,--output", run_output, "output directory (snapshots, probes.csv, checkpoint, summary.json)")
      ->required()
      ->type_name("OUT");
  run_command->add_option("--restart", run_restart, "continue from a checkpoint (OUT/checkpoint.h5)")->type_name("CHECKPOINT");
  run_command->add_option("--threads", run.run.threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  run_command->add_option("--progress", run.run.progress_seconds, "seconds between progress lines (0: none)")
      ->default_val(2.0);
  SeepageOptions seepage;
  CLI::App *seepage_command =
      app.add_subcommand("seepage", "solve the steady Darcy-Forchheimer seepage of a case with the deal.II continuum reference");
  add_case_options(*seepage_command, seepage.case_file, seepage.overrides);
  seepage_command
      ->add_option("-o,--output", seepage.output_directory,
                   "write OUT/seepage.vtu, OUT/probes.csv, OUT/phreatic_line.csv, OUT/summary.json")
      ->type_name("OUT")
      ->required();

  CompareOptions compare;
  std::string compare_run;
  CLI::App *compare_command = app.add_subcommand(
      "compare",
      "run the particle solver on a case and compare it with the FE reference, or with the measured profiles of its "
      "`measured` section (OUT/report.md)");
  add_case_options(*compare_command, compare.case_file, compare.overrides);
  compare_command->add_option("-o,--output", compare.output_directory, "write OUT/report.md, the tables, the plots and the runs")
      ->required()
      ->type_name("OUT");
  compare_command->add_option("--run", compare_run, "reuse this `isph run` output directory instead of running")->type_name("DIR");
  compare_command->add_option("--study", compare.study, "one variant per value, all in one report")->type_name("KEY=V1,V2,...");
  compare_command->add_option("--tolerance", compare.tolerance, "verdict tolerance as a fraction of H1 (against the FE reference)")
      ->default_val(0.05)
      ->check(CLI::Range(1e-6, 1.0));
  compare_command->add_option("--threads", compare.threads, "OpenMP threads (default: all cores)")->check(CLI::PositiveNumber);
  compare_command->add_option("--progress", compare.progress_seconds, "seconds between progress lines (0: none)")
      ->default_val(10.0);

  bool schemes_markdown = false;
  CLI::App *schemes_command =
      app.add_subcommand("schemes", "list the registered schemes of the step with their citations, defaults and case keys");
  schemes_command->add_flag("--markdown", schemes_markdown, "print the case-key table of docs/case-format.md");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? exit_code::ok : exit_code::bad_input;
  }

  try {
    if (*check_command) return run_check(check, out, err);
    if (*run_command) {
      run.run.output = run_output;
      if (!run_restart.empty()) run.run.restart = run_restart;
      return run_run(run, out, err);
    }
    if (*schemes_command) return list_schemes(schemes_markdown, out);
    if (*compare_command) {
      if (!compare_run.empty()) compare.run_directory = compare_run;
      return run_compare(compare, out, err);
    }
    if (*seepage_command) return run_seepage(seepage, out, err);
  } catch (const CaseError &e) {
    err << e.what() << "\n";
    return exit_code::bad_input;
  } catch (const DataError &e) {
    err << e.what() << "\n";
    return exit_code::bad_input;
  } catch (const std::invalid_argument &e) {
    err << "isph: " << e.what() << "\n";
    return exit_code::bad_input;
  } catch (const std::exception &e) {
    err << "isph: error: " << e.what() << "\n";
    return exit_code::failure;
  }
  return exit_code::failure;
}

}  // namespace isph
