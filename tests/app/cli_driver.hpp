#pragma once
// Drives the `isph` command in-process for the CLI and run tests: exit code and both streams,
// a fresh scratch directory per test, and JSON outputs.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isph/app/cli.hpp"

namespace isph::testing_support {

struct CliResult {
  int code;
  std::string out, err;
};

/// `isph ARGS...` as the shell would run it, with stdout and stderr captured.
inline CliResult run_isph(std::vector<std::string> args) {
  args.insert(args.begin(), "isph");
  std::vector<const char *> argv;
  for (const std::string &a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = isph_main(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

/// An empty directory under the temp path, unique per test name and process.
inline std::filesystem::path fresh_directory(const std::string &name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("isph_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

inline nlohmann::json read_json(const std::filesystem::path &file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

}  // namespace isph::testing_support
