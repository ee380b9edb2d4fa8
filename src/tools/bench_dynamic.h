// coverage_bench --dynamic: the changing-world scenarios (people, moved furniture, a door) without ROS.
#pragma once

#include "bench_sensors.h"

#include <ostream>
#include <string>
#include <vector>

namespace online_coverage
{
namespace bench
{
struct DynamicOptions
{
  std::vector<std::string> scenarios;  //!< scenario files (--dynamic, repeatable)
  std::vector<std::string> planners;
  double robot_radius = 0.1;
  double wait_for_clear = 10.0;  //!< [s] the executor's wait (--wait-for-clear)
  double scan_rate = 10.0;       //!< [Hz] of simulated time, the laser's (--scan-rate)
  double max_seconds = 20000.0;  //!< [s] simulated time limit of one run
  std::string map;               //!< a map for scenarios without `map`
  std::string json;              //!< write the runs here (deterministic: no wall-clock fields)
  bool quiet = false;
  bool verbose = false;  //!< the executor's events and every collision on stderr (--verbose)
};

/**
 * Runs every scenario with every planner twice, in simulated time (control 20 Hz, scans at --scan-rate, 10 Hz by
 * default, the simulated robot's motion model): once on the static map and once with the scenario's obstacles, which
 * the laser sees. The executor drives; collisions with walls and with moving obstacles are counted apart. Prints a
 * Markdown table on `out` and writes the JSON. @return 0, or 1 when a run did not complete. Exits 2 on bad input.
 */
int runDynamic(const DynamicOptions& options, const SensorOptions& sensor, std::ostream& out);

}  // namespace bench
}  // namespace online_coverage
