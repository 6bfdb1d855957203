#pragma once
// `isph run`: drives the solver through time and does everything around it — snapshots
// (OUT/particles.xdmf + OUT/snapshots/*.h5), probes (OUT/probes.csv), checkpoints
// (OUT/checkpoint.h5, at an interval and on SIGINT/SIGTERM), the run summary (OUT/summary.json),
// a progress line, and a clean stop with a one-line diagnosis when a step fails.
#include <filesystem>
#include <optional>
#include <ostream>

#include "coupling/case/case.hpp"

namespace isph {

struct RunOptions {
  std::filesystem::path output;
  std::optional<std::filesystem::path> restart;
  int threads = 0;                ///< 0: the OpenMP default
  double progress_seconds = 2.0;  ///< wall time between progress lines (<= 0: none)
};

enum class RunOutcome {
  completed,
  failed,       ///< a step failed: diagnosis on err, last checkpoint kept, failed state in OUT/failure.h5
  interrupted,  ///< SIGINT/SIGTERM: checkpoint written
};

/// Throws CaseError for a checkpoint that does not fit the case.
RunOutcome run_simulation(const Case &c, const RunOptions &options, std::ostream &out, std::ostream &err);

}  // namespace isph
