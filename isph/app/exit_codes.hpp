#pragma once
// Exit codes of the `isph` command (documented in README.md).
namespace isph::exit_code {
constexpr int ok = 0;
constexpr int failure = 1;       ///< I/O or other runtime failure
constexpr int bad_input = 2;     ///< malformed case file, bad override or bad command line
constexpr int diverged = 3;      ///< the run stopped on NaN/Inf, an escaped particle or a failed PPE
constexpr int interrupted = 130; ///< SIGINT/SIGTERM: checkpoint written
}  // namespace isph::exit_code
