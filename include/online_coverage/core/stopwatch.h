// Wall-clock time of a query, a phase or a run (the CPU-time counterparts are in cpu_time.h).
#pragma once

#include <chrono>

namespace online_coverage
{
/// Measures wall time (steady clock) since its construction or its last restart().
class Stopwatch
{
public:
  using Clock = std::chrono::steady_clock;

  /// Time since the start [s].
  double seconds() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  /// Time since the start [ms].
  double millis() const { return std::chrono::duration<double, std::milli>(Clock::now() - t0_).count(); }
  /// Starts again from now.
  void restart() { t0_ = Clock::now(); }

private:
  Clock::time_point t0_ = Clock::now();
};

}  // namespace online_coverage
