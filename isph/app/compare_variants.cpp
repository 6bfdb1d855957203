#include "isph/app/compare_variants.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "isph/app/exit_codes.hpp"
#include "isph/run/simulation.hpp"

namespace isph {

namespace fs = std::filesystem;

std::vector<CompareVariant> compare_variants(const CompareOptions &o) {
  const fs::path out(o.output_directory);
  if (o.study.empty()) return {{"", o.overrides, out}};
  const std::size_t eq = o.study.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == o.study.size())
    throw std::invalid_argument("--study expects KEY=V1,V2,…, found '" + o.study + "'");
  const std::string key = o.study.substr(0, eq);
  std::vector<CompareVariant> v;
  std::istringstream values(o.study.substr(eq + 1));
  for (std::string value; std::getline(values, value, ',');) {
    if (value.empty() || value.find_first_of("/\\") != std::string::npos || value == "." || value == "..")
      throw std::invalid_argument("--study value '" + value + "' cannot name a variant folder (empty, '.', '..' or a path separator)");
    std::vector<std::string> overrides = o.overrides;
    overrides.push_back(key + "=" + value);
    const std::string label = key.substr(key.rfind('.') + 1) + "=" + value;
    v.push_back({label, overrides, out / label});
  }
  if (o.run_directory && v.size() > 1)
    throw std::invalid_argument("--run reuses one particle run; it cannot be combined with --study");
  return v;
}

int particle_run(const Case &c, const CompareOptions &options, const CompareVariant &variant, fs::path &run_directory,
                 std::ostream &out, std::ostream &err) {
  if (options.run_directory) {
    run_directory = *options.run_directory;
    return exit_code::ok;
  }
  run_directory = variant.directory / "isph";
  out << "compare " << variant_tag(c, variant) << ": the particle run\n";
  RunOptions run;
  run.output = run_directory;
  run.threads = options.threads;
  run.progress_seconds = options.progress_seconds;
  const RunOutcome outcome = run_simulation(c, run, out, err);
  if (outcome == RunOutcome::completed) return exit_code::ok;
  return outcome == RunOutcome::failed ? exit_code::diverged : exit_code::interrupted;
}

namespace {
/// The argument quoted for the POSIX shell: in single quotes, each ' written as '\''.
std::string shell_quoted(const std::string &s) {
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
}  // namespace

bool plot(const std::string &script, const fs::path &output, const std::vector<CompareVariant> &variants, std::ostream &err) {
  std::ostringstream command;
  command << "/usr/bin/python3 " << shell_quoted(std::string(ISPH_SOURCE_DIR) + "/scripts/" + script) << " "
          << shell_quoted(output.string());
  for (const CompareVariant &v : variants) command << " " << shell_quoted(v.label + "::" + v.directory.string());
  command << " > " << shell_quoted((output / "plots.log").string()) << " 2>&1";
  if (std::system(command.str().c_str()) == 0) return true;
  err << "isph compare: the plots failed (see " << (output / "plots.log").string() << "); the tables are written\n";
  return false;
}

std::string variant_tag(const Case &c, const CompareVariant &v) {
  return c.name + (v.label.empty() ? "" : " [" + v.label + "]");
}

}  // namespace isph
