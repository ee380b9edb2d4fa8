// coverage_bench's command line: its options, their --help text, and the parser.
#pragma once

#include "bench_sensors.h"

#include <online_coverage/core/backtracking_points.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/strategy.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
namespace bench
{
/// What coverage_bench runs and prints.
struct BenchOptions
{
  std::vector<std::string> maps;
  std::vector<std::string> generated;
  std::vector<std::string> planners;
  std::vector<Criterion> criteria{ Criterion::kEq5 };
  std::vector<Selection> selections{ Selection::kEuclidean };
  std::vector<Strategy> strategies{ Strategy::kPaper };
  double robot_radius = 0.1;
  std::optional<Eigen::Vector2d> start;
  SensorOptions sensor;
  bool fallback = true;
  bool offline = false;  //!< --offline: the offline reference of each map too (bench_offline.h)
  std::string json;
  std::string snapshots;   //!< folder for one PNG per run; empty: none
  std::string save_state;  //!< folder for one run state per run; empty: none
  bool quiet = false;
  int repeat = 1;                    //!< repetitions of each configuration
  double progress_interval = 4.0;    //!< [s] between progress lines during a run
  std::vector<std::string> dynamic;  //!< --dynamic scenario files
  double wait_for_clear = 10.0;
  double scan_rate = 10.0;  //!< --dynamic: the laser's rate [Hz of simulated time]
  bool verbose = false;
  std::string first_map;  //!< the first --map given (for scenarios that name no map)
};

/// Parses coverage_bench's arguments; -h/--help prints the usage and exits 0, a bad argument exits 2 with one
/// error line naming the flag (cli::fail). Sets the load limits (--max-pixels, --max-tiles) as it reads them.
BenchOptions parseBenchOptions(int argc, char** argv);

}  // namespace bench
}  // namespace online_coverage
