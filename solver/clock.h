#pragma once
// Wall-clock seconds for the solver's own timings (SimulationTimings).
#include <chrono>

namespace whipple::solver {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace whipple::solver
