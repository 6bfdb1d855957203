#pragma once
// Adds the wall time of a stretch of code to a StepReport field.
#include <chrono>

namespace isph {

class Stopwatch {
 public:
  explicit Stopwatch(double &total) : total_(total), start_(Clock::now()) {}
  ~Stopwatch() { total_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
  Stopwatch(const Stopwatch &) = delete;
  Stopwatch &operator=(const Stopwatch &) = delete;

 private:
  using Clock = std::chrono::steady_clock;
  double &total_;
  Clock::time_point start_;
};

}  // namespace isph
