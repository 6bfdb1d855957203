#pragma once
// Why a step could not be completed; the run stops with this one-line diagnosis (exit code 3).
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace isph {

class StepFailure : public std::runtime_error {
 public:
  static constexpr std::uint64_t no_particle = std::numeric_limits<std::uint64_t>::max();
  StepFailure(long s, double t, std::uint64_t p, const std::string &what)
      : std::runtime_error(what), step(s), time(t), particle(p) {}
  long step;
  double time;
  std::uint64_t particle;  ///< global id, or no_particle if no single particle is to blame
};

}  // namespace isph
