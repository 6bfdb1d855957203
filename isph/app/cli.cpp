#include "isph/app/cli.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "coupling/case/case.hpp"
#include "coupling/case/case_tree.hpp"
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
/// An argument as it may be echoed on one line: control characters as \xNN, cut at 200 characters.
std::string shown_argument(const std::string &a) { return one_line(a.size() > 200 ? a.substr(0, 200) + "…" : a); }

std::string join_names(const std::vector<std::string> &names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k ? ", " : "") + names[k];
  return s;
}

/// The options every case subcommand takes.
void add_case_options(CLI::App &command, std::string &case_file, std::vector<std::string> &overrides,
                      std::uint64_t &max_memory) {
  command.add_option("CASE", case_file, "case file (YAML, see docs/case-format.md)")->required();
  command.add_option("--set", overrides, "override a case key before validation: key.path=value (repeatable)")
      ->type_size(1)
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  command.add_option("--max-memory", max_memory, "refuse a case estimated to need more (e.g. 4GB, 512MB; default 80 % of the machine's)")
      ->transform(CLI::AsSizeValue(true))
      ->type_name("SIZE");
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
  add_case_options(*check_command, check.case_file, check.overrides, check.max_memory);
  check_command->add_option("-o,--output", check.output_directory, "write OUT/initial.h5, OUT/initial.xdmf, OUT/setup.json")
      ->type_name("OUT");

  RunCommandOptions run;
  std::string run_output, run_restart;
  CLI::App *run_command = app.add_subcommand("run", "run the ISPH simulation of a case");
  add_case_options(*run_command, run.case_file, run.overrides, run.max_memory);
  run_command->add_option("-o,--output", run_output, "output directory (snapshots, probes.csv, checkpoint, summary.json)")
      ->required()
      ->type_name("OUT");
  run_command->add_option("--restart", run_restart, "continue from a checkpoint (OUT/checkpoint.h5)")->type_name("CHECKPOINT");
  run_command->add_option("--threads", run.run.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  run_command->add_option("--progress", run.run.progress_seconds, "seconds between progress lines (0: none)")
      ->default_val(2.0);
  SeepageOptions seepage;
  CLI::App *seepage_command =
      app.add_subcommand("seepage", "solve the steady Darcy-Forchheimer seepage of a case with the deal.II continuum reference");
  add_case_options(*seepage_command, seepage.case_file, seepage.overrides, seepage.max_memory);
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
  add_case_options(*compare_command, compare.case_file, compare.overrides, compare.max_memory);
  compare_command->add_option("-o,--output", compare.output_directory, "write OUT/report.md, the tables, the plots and the runs")
      ->required()
      ->type_name("OUT");
  compare_command->add_option("--run", compare_run, "reuse this `isph run` output directory instead of running")->type_name("DIR");
  compare_command->add_option("--study", compare.study, "one variant per value, all in one report")->type_name("KEY=V1,V2,...");
  compare_command->add_option("--tolerance", compare.tolerance, "verdict tolerance as a fraction of H1 (against the FE reference)")
      ->default_val(0.05)
      ->check(CLI::Range(1e-6, 1.0));
  compare_command->add_option("--threads", compare.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  compare_command->add_option("--progress", compare.progress_seconds, "seconds between progress lines (0: none)")
      ->default_val(10.0);

  bool schemes_markdown = false;
  CLI::App *schemes_command =
      app.add_subcommand("schemes", "list the registered schemes of the step with their citations, defaults and case keys");
  schemes_command->add_flag("--markdown", schemes_markdown, "print the case-key table of docs/case-format.md");

  if (argc <= 1) {
    err << "isph: a command is required: check, run, seepage, compare or schemes (isph --help)\n";
    return exit_code::bad_input;
  }
  // An unknown first word is a mistyped command, not a missing one.
  std::vector<std::string> commands;
  for (const CLI::App *c : app.get_subcommands([](const CLI::App *) { return true; })) commands.push_back(c->get_name());
  if (argc > 1 && argv[1][0] != '-' && std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
    const std::string guess = did_you_mean(argv[1], commands);
    err << "isph: unknown command '" << shown_argument(argv[1]) << "'"
        << (guess.empty() ? std::string() : " (did you mean '" + guess + "'?)") << "; the commands are "
        << join_names(commands) << " (isph --help)\n";
    return exit_code::bad_input;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e, out, err) == 0 ? exit_code::ok : exit_code::bad_input;
  } catch (const CLI::CallForAllHelp &e) {
    return app.exit(e, out, err) == 0 ? exit_code::ok : exit_code::bad_input;
  } catch (const CLI::CallForVersion &e) {
    return app.exit(e, out, err) == 0 ? exit_code::ok : exit_code::bad_input;
  } catch (const CLI::ParseError &e) {
    // One line, as every other refusal: CLI11's message and where the usage is.
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    err << "isph: " << shown_argument(message) << " (isph " << (argc > 1 && argv[1][0] != '-' ? std::string(argv[1]) + " " : "")
        << "--help)\n";
    return exit_code::bad_input;
  }

  // An output folder must be one: '' would write into the working directory, and a file would
  // fail only after the work is done.
  for (const auto &[command, directory] : {std::pair<CLI::App *, const std::string *>{check_command, &check.output_directory},
                                           {run_command, &run_output},
                                           {seepage_command, &seepage.output_directory},
                                           {compare_command, &compare.output_directory}}) {
    if (!*command || command->get_option("--output")->count() == 0) continue;
    std::error_code ec;
    if (directory->empty()) {
      err << "isph " << command->get_name() << ": -o: expected an output directory, found ''\n";
      return exit_code::bad_input;
    }
    if (std::filesystem::exists(*directory, ec) && !std::filesystem::is_directory(*directory, ec)) {
      err << "isph " << command->get_name() << ": -o: '" << shown_argument(*directory) << "' exists and is not a directory\n";
      return exit_code::bad_input;
    }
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
