#include "bench_options.h"

#include "cli_args.h"

#include <online_coverage/core/limits.h>
#include <online_coverage/core/planners.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#ifndef ONLINE_COVERAGE_MAPS_DIR
#define ONLINE_COVERAGE_MAPS_DIR "maps"
#endif

namespace online_coverage
{
namespace bench
{
namespace
{
constexpr const char* kUsage = R"(usage: coverage_bench [options]

Runs online boustrophedon coverage with backtracking on each map, planner and criterion, and prints
the paper's Tables 1-3 side by side as Markdown (stdout). On stderr: a line per finished run, and during a
run a progress line every --progress-interval seconds (tiles covered, rate, elapsed wall and CPU time).

  --map FILE          map_server YAML (repeatable; default: map1 ... map8 of the package)
  --generate SPEC     a generated map instead: rooms:COLSxROWS[:SEED] (repeatable), e.g. rooms:1000x1000:1
  --planner NAME|all  AStar, AStarSPT, DStarLite, TWPS, TWPSAStar, all (the paper's four, the
                      default) or extended (all five); repeatable
  --criterion C       eq2, eq5 or both (default eq5)
  --selection S       euclidean (the paper's Eq. 4, default), geodesic (nearest by path) or both
  --strategy S        paper (Algorithm 1 + Eq. 4/5 with --selection: Tables 1-3, the default here),
                      adaptive (the package's default for users, README "Strategies"; ignores --selection)
                      or both (then a table compares them run by run)
  --offline           also the offline reference of each map: the map known in advance, covered by
                      boustrophedon cells in greedy nearest order (README "The offline reference"); its
                      tables compare it with the runs, and --json adds it as a run of planner "offline"
  --robot-radius M    robot radius [m] (default 0.1); tiles are 2 x radius
  --start X,Y         start point in map-frame metres (default: the tile of the largest free
                      component nearest the map centre)
%s  --no-fallback       disable the completeness fallback (the paper's rule alone)
  --json FILE         write every run as JSON (an array; see the README, "The JSON result"); each run is added
                      as soon as it ends, and the file is a complete array after every run
  --repeat N          run each configuration N times (default 1): the JSON and the tables hold the first
                      run, the time tables and the ratios against the paper the median [min-max] over all N
  --progress-interval S  seconds between progress lines during a run (default 4)
  --snapshots DIR     write a PNG of every run into DIR (created if missing), e.g. DIR/map1_eq5_TWPS.png
  --save-state DIR    write the run state of every finished run into DIR/<run>/ (state.json; what the nodelet's
                      ~save writes, without the OctoMap), load it back, and print its size and the write and
                      load times on stderr
  --max-pixels N      largest map image or OctoMap slice to load [pixels] (default 1e8)
  --max-tiles N       largest tile grid to load or generate [tiles] (default 1e8)
  --dynamic SPEC      a changing world: run the scenario file SPEC (maps/scenarios/*.yaml; repeatable)
                      with each planner through the execution layer in simulated time, once on the static map
                      and once with the scenario's moving obstacles; prints coverage of the static-free tiles,
                      blocked tiles, collisions, extra length and time, replanning time; --json writes it
  --wait-for-clear S  --dynamic: how long the robot waits for an obstacle in its way to leave [s] (default 10)
  --scan-rate HZ      --dynamic: the simulated laser's scans per second of simulated time (default 10)
  --verbose           --dynamic: the execution's events and every collision on stderr
  --quiet             no progress lines, no per-run lines
  -h, --help          this text
)";

/// --planner, --criterion, --selection, --strategy: what is compared. False for another flag.
bool parseStudyFlag(cli::Args& args, const std::string& a, BenchOptions& o)
{
  if (a == "--planner")
  {
    const std::string p = args.value();
    if (p == "all")
      o.planners.insert(o.planners.end(), plannerNames().begin(), plannerNames().end());
    else if (p == "extended")
      o.planners.insert(o.planners.end(), allPlannerNames().begin(), allPlannerNames().end());
    else
    {
      try
      {
        o.planners.push_back(makePlanner(p)->name());
      }
      catch (const std::invalid_argument& e)
      {
        cli::fail(std::string("--planner: ") + e.what());
      }
    }
  }
  else if (a == "--criterion")
  {
    const std::string c = args.value();
    if (c == "both")
      o.criteria = { Criterion::kEq2, Criterion::kEq5 };
    else if (auto parsed = parseCriterion(c))
      o.criteria = { *parsed };
    else
      cli::fail("--criterion: '" + c + "' is not eq2, eq5 or both");
  }
  else if (a == "--selection")
  {
    const std::string c = args.value();
    if (c == "both")
      o.selections = { Selection::kEuclidean, Selection::kGeodesic };
    else if (auto parsed = parseSelection(c))
      o.selections = { *parsed };
    else
      cli::fail("--selection: '" + c + "' is not euclidean, geodesic or both");
  }
  else if (a == "--strategy")
  {
    const std::string c = args.value();
    if (c == "both")
      o.strategies = { Strategy::kPaper, Strategy::kAdaptive };
    else if (auto parsed = parseStrategy(c))
      o.strategies = { *parsed };
    else
      cli::fail("--strategy: '" + c + "' is not paper, adaptive or both");
  }
  else
    return false;
  return true;
}

/// The flags with a number: --robot-radius, --start, --max-pixels, --max-tiles, --repeat, --progress-interval,
/// --wait-for-clear, --scan-rate. False for another flag.
bool parseNumberFlag(cli::Args& args, const std::string& a, BenchOptions& o)
{
  if (a == "--robot-radius")
  {
    o.robot_radius = cli::number(a, args.value());
    if (!(o.robot_radius > 0.0))
      cli::fail("--robot-radius: " + std::to_string(o.robot_radius) + " m must be positive");
  }
  else if (a == "--start")
  {
    const auto [x, y] = cli::numberPair(a, args.value(), "X,Y");
    o.start = Eigen::Vector2d(x, y);
  }
  else if (a == "--max-pixels" || a == "--max-tiles")
  {
    const double v = cli::number(a, args.value());
    if (!(v >= 1.0 && v <= 1e15))
      cli::fail(a + ": " + std::to_string(v) + " must be between 1 and 1e15");
    LoadLimits limits = loadLimits();
    (a == "--max-pixels" ? limits.max_pixels : limits.max_tiles) = static_cast<std::uint64_t>(v);
    setLoadLimits(limits);
  }
  else if (a == "--repeat")
  {
    const std::string v = args.value();
    const double n = cli::number(a, v);
    if (!(n >= 1 && n <= 1000) || n != std::floor(n))
      cli::fail("--repeat: '" + v + "' must be a whole number between 1 and 1000");
    o.repeat = static_cast<int>(n);
  }
  else if (a == "--progress-interval")
  {
    const std::string v = args.value();
    o.progress_interval = cli::number(a, v);
    if (!(o.progress_interval > 0.0 && o.progress_interval <= 86400.0))
      cli::fail("--progress-interval: '" + v + "' s must be positive and at most 86400");
  }
  else if (a == "--scan-rate")
  {
    o.scan_rate = cli::number(a, args.value());
    if (!(o.scan_rate >= 0.1 && o.scan_rate <= 1000.0))
      cli::fail("--scan-rate: " + std::to_string(o.scan_rate) + " Hz must lie in [0.1, 1000]");
  }
  else if (a == "--wait-for-clear")
  {
    o.wait_for_clear = cli::number(a, args.value());
    if (!(o.wait_for_clear >= 0.0))
      cli::fail("--wait-for-clear: " + std::to_string(o.wait_for_clear) + " s must not be negative");
  }
  else
    return false;
  return true;
}

}  // namespace

BenchOptions parseBenchOptions(int argc, char** argv)
{
  BenchOptions o;
  for (cli::Args args(argc, argv); args.next();)
  {
    const std::string a = args.flag();
    if (a == "-h" || a == "--help")
    {
      std::printf(kUsage, sensorUsage());
      std::exit(0);
    }
    else if (parseStudyFlag(args, a, o) || parseNumberFlag(args, a, o) || parseSensorFlag(args, o.sensor))
      continue;
    else if (a == "--map")
      o.maps.push_back(args.value());
    else if (a == "--generate")
      o.generated.push_back(args.value());
    else if (a == "--no-fallback")
      o.fallback = false;
    else if (a == "--offline")
      o.offline = true;
    else if (a == "--json")
      o.json = args.value();
    else if (a == "--snapshots")
      o.snapshots = args.value();
    else if (a == "--save-state")
      o.save_state = args.value();
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--verbose")
      o.verbose = true;
    else if (a == "--dynamic")
      o.dynamic.push_back(args.value());
    else
      cli::fail("unknown option '" + a + "' (see --help)");
  }
  if (const std::string e = validateSensorOptions(o.sensor); !e.empty())
    cli::fail(e);
  if (o.planners.empty())
    o.planners = plannerNames();
  if (!o.maps.empty())
    o.first_map = o.maps.front();
  if (o.maps.empty() && o.generated.empty())
  {
    std::string dir = ONLINE_COVERAGE_MAPS_DIR;
    if (const char* env = std::getenv("ONLINE_COVERAGE_MAPS_DIR"))
      dir = env;
    for (int k = 1; k <= 8; ++k)
      o.maps.push_back(dir + "/map" + std::to_string(k) + ".yaml");
  }
  return o;
}

}  // namespace bench
}  // namespace online_coverage
