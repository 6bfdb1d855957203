#pragma once
// What both kinds of `isph compare` share: the variants of a `--study`, the particle run of each
// (or the one given with --run), and the plot scripts they call.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "coupling/case/case.hpp"
#include "isph/app/compare_command.hpp"

namespace isph {

struct CompareVariant {
  std::string label;  ///< "" for a single comparison, else "key=value"
  std::vector<std::string> overrides;
  std::filesystem::path directory;
};

/// One variant per value of options.study (each in OUT/label), else the one in OUT.
std::vector<CompareVariant> compare_variants(const CompareOptions &options);

/// The particle run of a variant: options.run_directory if given (nothing is run), else a run into
/// variant.directory/isph. Returns the exit code to stop with, or exit_code::ok and sets `run_directory`.
int particle_run(const Case &c, const CompareOptions &options, const CompareVariant &variant,
                 std::filesystem::path &run_directory, std::ostream &out, std::ostream &err);

/// Runs scripts/SCRIPT OUT LABEL::DIR … with /usr/bin/python3, its output in OUT/plots.log; false
/// (and a line on `err`) if it failed.
bool plot(const std::string &script, const std::filesystem::path &output, const std::vector<CompareVariant> &variants,
          std::ostream &err);

/// "label: " for a study variant, "" alone: the prefix of progress lines.
std::string variant_tag(const Case &c, const CompareVariant &v);

}  // namespace isph
