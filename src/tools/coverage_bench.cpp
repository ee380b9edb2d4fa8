// coverage_bench: runs the online coverage on maps with the backtracking planners and prints the
// paper's Tables 1-3 side by side as Markdown. Needs no ROS master.
#include "bench_json_stream.h"
#include "bench_dynamic.h"
#include "bench_sensors.h"
#include "bench_table.h"

#include <online_coverage/core/cpu_time.h>
#include <online_coverage/core/limits.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/render/snapshot.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#ifndef ONLINE_COVERAGE_MAPS_DIR
#define ONLINE_COVERAGE_MAPS_DIR "maps"
#endif

namespace oc = online_coverage;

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
  --robot-radius M    robot radius [m] (default 0.1); tiles are 2 x radius
  --start X,Y         start point in map-frame metres (default: the tile of the largest free
                      component nearest the map centre)
%s  --no-fallback       disable the completeness fallback (the paper's rule alone)
  --json FILE         write every run as JSON (an array, the schema of the core issue); each run is added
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
  --dynamic SPEC      a changing world (issue 13): run the scenario file SPEC (maps/scenarios/*.yaml; repeatable)
                      with each planner through the execution layer in simulated time, once on the static map
                      and once with the scenario's moving obstacles; prints coverage of the static-free tiles,
                      blocked tiles, collisions, extra length and time, replanning time; --json writes it
  --wait-for-clear S  --dynamic: how long the robot waits for an obstacle in its way to leave [s] (default 10)
  --verbose           --dynamic: the execution's events and every collision on stderr
  --quiet             no progress lines, no per-run lines
  -h, --help          this text
)";

struct Options
{
  std::vector<std::string> maps;
  std::vector<std::string> generated;
  std::vector<std::string> planners;
  std::vector<oc::Criterion> criteria{ oc::Criterion::kEq5 };
  std::vector<oc::Selection> selections{ oc::Selection::kEuclidean };
  std::vector<oc::Strategy> strategies{ oc::Strategy::kPaper };
  double robot_radius = 0.1;
  std::optional<Eigen::Vector2d> start;
  oc::bench::SensorOptions sensor;
  bool fallback = true;
  std::string json;
  std::string snapshots;  //!< folder for one PNG per run; empty: none
  std::string save_state;  //!< folder for one run state per run; empty: none
  bool quiet = false;
  int repeat = 1;                 //!< repetitions of each configuration
  double progress_interval = 4.0;  //!< [s] between progress lines during a run
  std::vector<std::string> dynamic;  //!< --dynamic scenario files
  double wait_for_clear = 10.0;
  bool verbose = false;
  std::string first_map;  //!< the first --map given (for scenarios that name no map)
};

[[noreturn]] void fail(const std::string& message)
{
  std::cerr << "coverage_bench: " << message << "\n";
  std::exit(2);
}

double parseDouble(const std::string& flag, const std::string& value)
{
  try
  {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used != value.size() || !std::isfinite(v))
      throw std::invalid_argument(value);
    return v;
  }
  catch (const std::exception&)
  {
    fail(flag + ": '" + value + "' is not a number");
  }
}

Options parse(int argc, char** argv)
{
  Options o;
  auto value = [&](int& k) -> std::string {
    if (k + 1 >= argc)
      fail(std::string(argv[k]) + " needs a value (see --help)");
    return argv[++k];
  };
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    if (a == "-h" || a == "--help")
    {
      std::printf(kUsage, oc::bench::sensorUsage());
      std::exit(0);
    }
    else if (a == "--map")
      o.maps.push_back(value(k));
    else if (a == "--generate")
      o.generated.push_back(value(k));
    else if (a == "--planner")
    {
      const std::string p = value(k);
      if (p == "all")
        o.planners.insert(o.planners.end(), oc::plannerNames().begin(), oc::plannerNames().end());
      else if (p == "extended")
        o.planners.insert(o.planners.end(), oc::allPlannerNames().begin(), oc::allPlannerNames().end());
      else
      {
        try
        {
          o.planners.push_back(oc::makePlanner(p)->name());
        }
        catch (const std::invalid_argument& e)
        {
          fail(std::string("--planner: ") + e.what());
        }
      }
    }
    else if (a == "--criterion")
    {
      const std::string c = value(k);
      if (c == "both")
        o.criteria = { oc::Criterion::kEq2, oc::Criterion::kEq5 };
      else if (auto parsed = oc::parseCriterion(c))
        o.criteria = { *parsed };
      else
        fail("--criterion: '" + c + "' is not eq2, eq5 or both");
    }
    else if (a == "--selection")
    {
      const std::string c = value(k);
      if (c == "both")
        o.selections = { oc::Selection::kEuclidean, oc::Selection::kGeodesic };
      else if (auto parsed = oc::parseSelection(c))
        o.selections = { *parsed };
      else
        fail("--selection: '" + c + "' is not euclidean, geodesic or both");
    }
    else if (a == "--strategy")
    {
      const std::string c = value(k);
      if (c == "both")
        o.strategies = { oc::Strategy::kPaper, oc::Strategy::kAdaptive };
      else if (auto parsed = oc::parseStrategy(c))
        o.strategies = { *parsed };
      else
        fail("--strategy: '" + c + "' is not paper, adaptive or both");
    }
    else if (a == "--robot-radius")
    {
      o.robot_radius = parseDouble(a, value(k));
      if (!(o.robot_radius > 0.0))
        fail("--robot-radius: " + std::to_string(o.robot_radius) + " m must be positive");
    }
    else if (a == "--start")
    {
      const std::string v = value(k);
      const auto comma = v.find(',');
      if (comma == std::string::npos)
        fail("--start: '" + v + "' is not X,Y");
      o.start = Eigen::Vector2d(parseDouble(a, v.substr(0, comma)), parseDouble(a, v.substr(comma + 1)));
    }
    else if (oc::bench::parseSensorFlag(argc, argv, k, o.sensor, fail))
      continue;
    else if (a == "--no-fallback")
      o.fallback = false;
    else if (a == "--json")
      o.json = value(k);
    else if (a == "--snapshots")
      o.snapshots = value(k);
    else if (a == "--save-state")
      o.save_state = value(k);
    else if (a == "--max-pixels" || a == "--max-tiles")
    {
      const double v = parseDouble(a, value(k));
      if (!(v >= 1.0 && v <= 1e15))
        fail(a + ": " + std::to_string(v) + " must be between 1 and 1e15");
      oc::LoadLimits limits = oc::loadLimits();
      (a == "--max-pixels" ? limits.max_pixels : limits.max_tiles) = static_cast<std::uint64_t>(v);
      oc::setLoadLimits(limits);
    }
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--repeat")
    {
      const std::string v = value(k);
      const double n = parseDouble(a, v);
      if (!(n >= 1 && n <= 1000) || n != std::floor(n))
        fail("--repeat: '" + v + "' must be a whole number between 1 and 1000");
      o.repeat = static_cast<int>(n);
    }
    else if (a == "--progress-interval")
    {
      const std::string v = value(k);
      o.progress_interval = parseDouble(a, v);
      if (!(o.progress_interval > 0.0 && o.progress_interval <= 86400.0))
        fail("--progress-interval: '" + v + "' s must be positive and at most 86400");
    }
    else if (a == "--verbose")
      o.verbose = true;
    else if (a == "--dynamic")
      o.dynamic.push_back(value(k));
    else if (a == "--wait-for-clear")
    {
      o.wait_for_clear = parseDouble(a, value(k));
      if (!(o.wait_for_clear >= 0.0))
        fail("--wait-for-clear: " + std::to_string(o.wait_for_clear) + " s must not be negative");
    }
    else
      fail("unknown option '" + a + "' (see --help)");
  }
  if (const std::string e = oc::bench::validateSensorOptions(o.sensor); !e.empty())
    fail(e);
  if (o.planners.empty())
    o.planners = oc::plannerNames();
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

oc::GroundTruth generate(const std::string& spec, double robot_radius)
{
  try
  {
    return oc::generateFromSpec(spec, 2.0 * robot_radius);
  }
  catch (const oc::MapLoadError& e)
  {
    fail(std::string("--generate: ") + e.what());
  }
}

double millisSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// --save-state: writes the finished run's state, loads it back into a model and an engine, and reports.
void saveAndReloadState(const std::string& folder, const oc::OnlineCoverage& engine, const oc::CoverageModel& model,
                        const std::string& map, const std::string& sensor, double robot_radius, const oc::Tile& start,
                        bool quiet)
{
  try
  {
    const auto t0 = std::chrono::steady_clock::now();
    const oc::CoverageMetrics metrics = oc::computeMetrics(engine, model, std::vector<std::uint8_t>{}, 0.0);
    const oc::RunState state = oc::captureRunState(engine, model, map, "map", sensor, robot_radius, start, metrics);
    const double capture_ms = millisSince(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const oc::RunStateFiles files = oc::saveRunState(folder, state);
    const double write_ms = millisSince(t1);
    const auto t2 = std::chrono::steady_clock::now();
    const oc::LoadedRunState loaded = oc::loadRunState(folder);
    oc::CoverageModel restored = oc::modelFromRunState(loaded.state);
    auto planner = oc::makePlanner(loaded.state.planner);
    oc::OnlineCoverage again(restored, *planner, engine.options());
    again.restore(loaded.state.progress);
    const double load_ms = millisSince(t2);
    if (restored.count(oc::TileState::kCovered) != model.count(oc::TileState::kCovered) ||
        again.regions().size() != engine.regions().size())
      fail(files.manifest + ": the state loaded back differs from the run");
    if (!quiet)
      std::fprintf(stderr,
                   "state %s: %ju bytes (%dx%d tiles, %zu regions, %zu backtracks); capture %.1f ms, write %.1f ms "
                   "(atomic, fsync), load + restore %.1f ms\n",
                   files.manifest.c_str(), static_cast<std::uintmax_t>(files.bytes), model.cols(), model.rows(),
                   engine.regions().size(), engine.backtracks().size(), capture_ms, write_ms, load_ms);
  }
  catch (const oc::RunStateError& e)
  {
    fail(std::string("--save-state: ") + e.what());
  }
}

/// Drops what only the JSON and the snapshot need (the regions' tiles and the backtracks' waypoints), so that
/// a batch holds its finished runs' metrics, not their paths: the tables read the metrics and backtrack stats.
void slim(oc::RunRecord& run)
{
  for (oc::Region& g : run.regions)
    std::vector<oc::Tile>().swap(g.tiles);
  for (oc::Backtrack& b : run.backtracks)
    std::vector<oc::Tile>().swap(b.waypoints);
  std::vector<oc::TileState>().swap(run.tile_states);
}

}  // namespace

int main(int argc, char** argv)
{
  const Options opt = parse(argc, argv);
  if (!opt.dynamic.empty())
  {
    oc::bench::DynamicOptions d;
    d.scenarios = opt.dynamic;
    d.planners = opt.planners;
    d.robot_radius = opt.robot_radius;
    d.wait_for_clear = opt.wait_for_clear;
    d.map = opt.first_map;
    d.json = opt.json;
    d.quiet = opt.quiet;
    d.verbose = opt.verbose;
    return oc::bench::runDynamic(d, opt.sensor, std::cout);
  }
  if (!opt.snapshots.empty())
  {
    try
    {
      oc::render::prepareOutputFolder(opt.snapshots);
    }
    catch (const oc::render::SnapshotError& e)
    {
      fail(std::string("--snapshots: ") + e.what());
    }
  }

  struct Job
  {
    std::string name;
    oc::GroundTruth truth;
    oc::Tile start;
  };
  std::vector<Job> jobs;
  try
  {
    for (const std::string& path : opt.maps)
      jobs.push_back({ path, oc::bench::loadWorld(path, opt.robot_radius, opt.sensor), {} });
    for (const std::string& spec : opt.generated)
      jobs.push_back({ "generated:" + spec, generate(spec, opt.robot_radius), {} });
  }
  catch (const oc::MapLoadError& e)
  {
    fail(e.what());
  }
  for (Job& job : jobs)
  {
    if (opt.start)
    {
      const std::optional<oc::Tile> tile = job.truth.tileAt(*opt.start);
      std::ostringstream given;
      given << opt.start->x() << "," << opt.start->y();
      if (!tile)
        fail(job.name + ": --start " + given.str() + " lies outside the map");
      const oc::Tile t = *tile;
      if (!job.truth.isFree(t))
        fail(job.name + ": --start " + std::to_string(opt.start->x()) + "," + std::to_string(opt.start->y()) +
             " is in an obstacle tile (" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")");
      job.start = t;
    }
    else
    {
      try
      {
        job.start = oc::defaultStart(job.truth);
      }
      catch (const oc::MapLoadError& e)
      {
        fail(e.what());
      }
    }
  }

  // The JSON file exists (an empty array) before the first run: a bad path fails now, not after the batch.
  std::optional<oc::bench::RunJsonStream> json;
  if (!opt.json.empty())
  {
    try
    {
      json.emplace(opt.json);
    }
    catch (const std::exception& e)
    {
      fail(std::string("--json: ") + e.what());
    }
  }

  std::vector<oc::RunRecord> runs;        // without their tiles and waypoints once written (see slim)
  std::vector<oc::bench::RunTimes> times;  // times[k]: runs[k]'s over the repetitions
  const std::size_t total =
      jobs.size() * opt.criteria.size() * opt.selections.size() * opt.planners.size() * opt.strategies.size();
  std::size_t done = 0;
  oc::bench::SensorOptions repeated_sensor = opt.sensor;  // a repetition writes no OctoMap
  repeated_sensor.save_octomap.clear();
  for (const Job& job : jobs)
  {
    std::size_t reachable = 0;
    for (const std::uint8_t r : oc::reachableFrom(job.truth, job.start))
      reachable += r != 0;
    for (const oc::Criterion criterion : opt.criteria)
      for (const oc::Selection selection : opt.selections)
      for (const std::string& planner_name : opt.planners)
      for (const oc::Strategy strategy : opt.strategies)
      {
        ++done;
        oc::RunRecord run;
        oc::bench::RunTimes run_times;
        for (int rep = 0; rep < opt.repeat; ++rep)
        {
          auto planner = oc::makePlanner(planner_name);
          const std::unique_ptr<oc::Sensor> sensor = oc::bench::makeSensor(opt.sensor, job.truth);
          oc::SimulationOptions sim;
          sim.coverage.criterion = criterion;
          sim.coverage.fallback = opt.fallback;
          sim.coverage.selection = selection;
          sim.coverage.strategy = strategy;
          char label[512];
          std::snprintf(label, sizeof label, "[%zu/%zu] %s %s %s %s%s%s%s", done, total,
                        oc::bench::mapStem(job.name).c_str(), oc::toString(criterion), oc::toString(selection),
                        planner_name.c_str(), strategy == oc::Strategy::kPaper ? "" : " ",
                        strategy == oc::Strategy::kPaper ? "" : oc::toString(strategy),
                        opt.repeat > 1 ? (" (repetition " + std::to_string(rep + 1) + "/" + std::to_string(opt.repeat) +
                                          ")").c_str()
                                       : "");
          const double cpu0 = oc::processCpuSeconds();
          if (!opt.quiet)
          {
            sim.progress_interval = opt.progress_interval;
            sim.on_progress = [&](const oc::RunProgress& p) {
              if (p.done)
                return;  // the line of the finished run follows
              std::fprintf(stderr,
                           "%s: %zu of %zu reachable tiles covered (%.1f %%), %.0f tiles/s, %zu backtracks; "
                           "%.1f s elapsed, %.1f s CPU\n",
                           label, p.covered_tiles, reachable, reachable ? 100.0 * p.covered_tiles / reachable : 0.0,
                           p.wall_seconds > 0 ? p.covered_tiles / p.wall_seconds : 0.0, p.backtracks, p.wall_seconds,
                           oc::processCpuSeconds() - cpu0);
            };
          }
          if (rep == 0 && !opt.save_state.empty())
            sim.on_finish = [&](const oc::OnlineCoverage& engine, const oc::CoverageModel& model) {
              oc::RunRecord named;
              named.map = job.name;
              named.criterion = criterion;
              named.selection = selection;
              named.planner = planner_name;
              named.strategy = strategy;
              const std::string stem = oc::render::snapshotFileName(named);
              saveAndReloadState(opt.save_state + "/" + stem.substr(0, stem.size() - 4), engine, model, job.name,
                                 sensor->name(), opt.robot_radius, job.start, opt.quiet);
            };
          oc::RunRecord this_run;
          try
          {
            this_run = oc::simulateCoverage(job.truth, job.name, *sensor, *planner, job.start, sim);
          }
          catch (const std::exception& e)  // e.g. a start tile the sensor does not see free
          {
            fail(job.name + " (" + planner_name + "): " + e.what());
          }
          const double cpu = oc::processCpuSeconds() - cpu0;
          this_run.robot_radius = opt.robot_radius;
          run_times.add(this_run.metrics.planner_seconds, this_run.metrics.total_seconds, cpu);
          std::ostream quiet_log(nullptr);  // --quiet: no per-run sensor counters either
          if (const std::string e = oc::bench::afterRun(rep == 0 ? opt.sensor : repeated_sensor, *sensor, job.name,
                                                        planner_name, opt.quiet ? quiet_log : std::cerr);
              !e.empty())
            fail(e);
          if (!opt.quiet)
          {
            const auto& m = this_run.metrics;
            std::fprintf(stderr, "%s: %.2f%% of %zu tiles, length %.1f, %zu regions, %zu turns, %.3f s (%.3f s CPU)\n",
                         label, 100.0 * m.coverage_rate, m.reachable_tiles, m.coverage_length, m.regions, m.turns,
                         m.total_seconds, cpu);
          }
          if (rep == 0)
          {
            // The run is written as soon as it ends; the repetitions only add times.
            run = std::move(this_run);
            if (!opt.snapshots.empty())
            {
              try
              {
                oc::render::writeSnapshot(opt.snapshots + "/" + oc::render::snapshotFileName(run), run, job.truth);
              }
              catch (const oc::render::SnapshotError& e)
              {
                fail(std::string("--snapshots: ") + e.what());
              }
            }
            if (json)
            {
              try
              {
                json->append(run);
              }
              catch (const std::exception& e)
              {
                fail(std::string("--json: ") + e.what());
              }
            }
            slim(run);
            continue;
          }
          // A repetition is the same run again: only its times may differ.
          if (this_run.metrics.coverage_length != run.metrics.coverage_length ||
              this_run.metrics.covered_tiles != run.metrics.covered_tiles)
            std::fprintf(stderr, "%s: warning: differs from the first repetition (length %.2f against %.2f)\n", label,
                         this_run.metrics.coverage_length, run.metrics.coverage_length);
        }
        runs.push_back(std::move(run));
        times.push_back(std::move(run_times));
      }
  }

  std::cout << "## Coverage runs (Tables 1-3 side by side)\n\n";
  oc::bench::printRunTable(std::cout, runs);
  std::ostringstream strategies;
  oc::bench::printStrategyComparison(strategies, runs);
  if (!strategies.str().empty())
    std::cout << "\n## Strategies: adaptive against paper (the same map, criterion and planner)\n\n"
              << strategies.str();
  std::cout << "\n## Planner time per backtrack\n\n";
  oc::bench::printPerBacktrackTable(std::cout, runs);
  std::cout << "\n## Times: wall, CPU and planner\n\n";
  oc::bench::printTimingTable(std::cout, runs, times);
  std::cout << "\n## Against the paper (ratios measured in this run)\n\n";
  oc::bench::printPaperComparison(std::cout, runs, times);
  std::ostringstream improvements;
  oc::bench::printImprovements(improvements, runs);
  if (!improvements.str().empty())
    std::cout << "\n## This package's improvements against the paper's variants\n\n" << improvements.str();
  std::ostringstream selection;
  oc::bench::printSelectionComparison(selection, runs, times);
  if (!selection.str().empty())
    std::cout << "\n## Geodesic selection against Eq. 4: length and time\n\n" << selection.str();
  return 0;
}
