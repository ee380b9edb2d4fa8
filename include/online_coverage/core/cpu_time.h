// CPU time next to wall time: a run's or a phase's cost that does not move with the machine's load.
#pragma once

#include <time.h>

namespace online_coverage
{
/// CPU time used by the whole process so far, all its threads [s] (CLOCK_PROCESS_CPUTIME_ID).
inline double processCpuSeconds()
{
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time used by the calling thread so far [s] (CLOCK_THREAD_CPUTIME_ID).
inline double threadCpuSeconds()
{
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace online_coverage
