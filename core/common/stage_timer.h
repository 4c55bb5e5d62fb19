#pragma once

#include <chrono>

namespace apfplan {

/// Adds the wall time from its construction to its destruction to a field [ms] (a stage's
/// timing column).
class StageTimer {
 public:
  explicit StageTimer(double& ms) : ms_(ms), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
               .count();
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& ms_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace apfplan
