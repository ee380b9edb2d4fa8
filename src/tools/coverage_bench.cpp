// coverage_bench: runs the online coverage on maps with the backtracking planners and prints the
// paper's Tables 1-3 side by side as Markdown. Needs no ROS master.
#include "bench_dynamic.h"
#include "bench_json_stream.h"
#include "bench_offline.h"
#include "bench_options.h"
#include "bench_sensors.h"
#include "bench_table.h"
#include "cli_args.h"

#include <online_coverage/core/cpu_time.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/offline_reference.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/core/stopwatch.h>
#include <online_coverage/render/snapshot.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace oc = online_coverage;

namespace
{
using oc::cli::fail;
using Options = oc::bench::BenchOptions;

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

/// --save-state: writes the finished run's state, loads it back into a model and an engine, and reports.
void saveAndReloadState(const std::string& folder, const oc::OnlineCoverage& engine, const oc::CoverageModel& model,
                        const std::string& map, const std::string& sensor, double robot_radius, const oc::Tile& start,
                        bool quiet)
{
  try
  {
    oc::Stopwatch timer;
    const oc::CoverageMetrics metrics = oc::computeMetrics(engine, model, std::vector<std::uint8_t>{}, 0.0);
    const oc::RunState state = oc::captureRunState(engine, model, map, "map", sensor, robot_radius, start, metrics);
    const double capture_ms = timer.millis();
    timer.restart();
    const oc::RunStateFiles files = oc::saveRunState(folder, state);
    const double write_ms = timer.millis();
    timer.restart();
    const oc::LoadedRunState loaded = oc::loadRunState(folder);
    oc::CoverageModel restored = oc::modelFromRunState(loaded.state);
    auto planner = oc::makePlanner(loaded.state.planner);
    oc::OnlineCoverage again(restored, *planner, engine.options());
    again.restore(loaded.state.progress);
    const double load_ms = timer.millis();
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

/// --dynamic: the scenarios through the execution layer (bench_dynamic.h) instead of the static batch.
int runDynamicScenarios(const Options& opt)
{
  oc::bench::DynamicOptions d;
  d.scenarios = opt.dynamic;
  d.planners = opt.planners;
  d.robot_radius = opt.robot_radius;
  d.wait_for_clear = opt.wait_for_clear;
  d.scan_rate = opt.scan_rate;
  d.map = opt.first_map;
  d.json = opt.json;
  d.quiet = opt.quiet;
  d.verbose = opt.verbose;
  return oc::bench::runDynamic(d, opt.sensor, std::cout);
}

/// A world of the batch: a loaded or generated map and the start tile.
struct Job
{
  std::string name;
  oc::GroundTruth truth;
  oc::Tile start;
};

/// The start tile of a job: --start's tile, which must be free, or the map's default start.
oc::Tile startOf(const Job& job, const Options& opt)
{
  if (!opt.start)
  {
    try
    {
      return oc::defaultStart(job.truth);
    }
    catch (const oc::MapLoadError& e)
    {
      fail(e.what());
    }
  }
  const std::optional<oc::Tile> tile = job.truth.tileAt(*opt.start);
  std::ostringstream given;
  given << opt.start->x() << "," << opt.start->y();
  if (!tile)
    fail(job.name + ": --start " + given.str() + " lies outside the map");
  const oc::Tile t = *tile;
  if (!job.truth.isFree(t))
    fail(job.name + ": --start " + std::to_string(opt.start->x()) + "," + std::to_string(opt.start->y()) +
         " is in an obstacle tile (" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")");
  return t;
}

/// Every --map and --generate world, loaded before the first run so that a bad one fails at once.
std::vector<Job> loadJobs(const Options& opt)
{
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
    job.start = startOf(job, opt);
  return jobs;
}

/// One configuration of the batch: a world, a criterion, a selection, a planner and a strategy.
struct Configuration
{
  const Job& job;
  std::size_t reachable;  //!< the job's tiles reachable from its start
  oc::Criterion criterion;
  oc::Selection selection;
  const std::string& planner;
  oc::Strategy strategy;
  std::size_t number, total;  //!< its place in the batch, from 1
};

/// The progress and run lines' prefix: "[3/16] map1 eq5 euclidean TWPS (repetition 2/5)".
std::string runLabel(const Configuration& c, int rep, int repeat)
{
  char label[512];
  std::snprintf(
      label, sizeof label, "[%zu/%zu] %s %s %s %s%s%s%s", c.number, c.total, oc::bench::mapStem(c.job.name).c_str(),
      oc::toString(c.criterion), oc::toString(c.selection), c.planner.c_str(),
      c.strategy == oc::Strategy::kPaper ? "" : " ", c.strategy == oc::Strategy::kPaper ? "" : oc::toString(c.strategy),
      repeat > 1 ? (" (repetition " + std::to_string(rep + 1) + "/" + std::to_string(repeat) + ")").c_str() : "");
  return label;
}

/// The first repetition's run, written as soon as it ends (--snapshots, --json), then slimmed.
void publish(oc::RunRecord& run, const Job& job, const Options& opt, std::optional<oc::bench::RunJsonStream>& json)
{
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
}

/// Runs one configuration opt.repeat times. @return the first repetition's run (slimmed) and every one's times
std::pair<oc::RunRecord, oc::bench::RunTimes> runConfiguration(const Configuration& c, const Options& opt,
                                                               std::optional<oc::bench::RunJsonStream>& json)
{
  oc::bench::SensorOptions repeated_sensor = opt.sensor;  // a repetition writes no OctoMap
  repeated_sensor.save_octomap.clear();
  oc::RunRecord run;
  oc::bench::RunTimes run_times;
  for (int rep = 0; rep < opt.repeat; ++rep)
  {
    auto planner = oc::makePlanner(c.planner);
    const std::unique_ptr<oc::Sensor> sensor = oc::bench::makeSensor(opt.sensor, c.job.truth);
    oc::SimulationOptions sim;
    sim.coverage.criterion = c.criterion;
    sim.coverage.fallback = opt.fallback;
    sim.coverage.selection = c.selection;
    sim.coverage.strategy = c.strategy;
    const std::string label = runLabel(c, rep, opt.repeat);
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
                     label.c_str(), p.covered_tiles, c.reachable,
                     c.reachable ? 100.0 * p.covered_tiles / c.reachable : 0.0,
                     p.wall_seconds > 0 ? p.covered_tiles / p.wall_seconds : 0.0, p.backtracks, p.wall_seconds,
                     oc::processCpuSeconds() - cpu0);
      };
    }
    if (rep == 0 && !opt.save_state.empty())
      sim.on_finish = [&](const oc::OnlineCoverage& engine, const oc::CoverageModel& model) {
        oc::RunRecord named;
        named.map = c.job.name;
        named.criterion = c.criterion;
        named.selection = c.selection;
        named.planner = c.planner;
        named.strategy = c.strategy;
        const std::string stem = oc::render::snapshotFileName(named);
        saveAndReloadState(opt.save_state + "/" + stem.substr(0, stem.size() - 4), engine, model, c.job.name,
                           sensor->name(), opt.robot_radius, c.job.start, opt.quiet);
      };
    oc::RunRecord this_run;
    try
    {
      this_run = oc::simulateCoverage(c.job.truth, c.job.name, *sensor, *planner, c.job.start, sim);
    }
    catch (const std::exception& e)  // e.g. a start tile the sensor does not see free
    {
      fail(c.job.name + " (" + c.planner + "): " + e.what());
    }
    const double cpu = oc::processCpuSeconds() - cpu0;
    this_run.robot_radius = opt.robot_radius;
    run_times.add(this_run.metrics.planner_seconds, this_run.metrics.total_seconds, cpu);
    std::ostream quiet_log(nullptr);  // --quiet: no per-run sensor counters either
    if (const std::string e = oc::bench::afterRun(rep == 0 ? opt.sensor : repeated_sensor, *sensor, c.job.name,
                                                  c.planner, opt.quiet ? quiet_log : std::cerr);
        !e.empty())
      fail(e);
    if (!opt.quiet)
    {
      const auto& m = this_run.metrics;
      std::fprintf(stderr, "%s: %.2f%% of %zu tiles, length %.1f, %zu regions, %zu turns, %.3f s (%.3f s CPU)\n",
                   label.c_str(), 100.0 * m.coverage_rate, m.reachable_tiles, m.coverage_length, m.regions, m.turns,
                   m.total_seconds, cpu);
    }
    if (rep == 0)
    {
      run = std::move(this_run);
      publish(run, c.job, opt, json);
      continue;
    }
    // A repetition is the same run again: only its times may differ.
    if (this_run.metrics.coverage_length != run.metrics.coverage_length ||
        this_run.metrics.covered_tiles != run.metrics.covered_tiles)
      std::fprintf(stderr, "%s: warning: differs from the first repetition (length %.2f against %.2f)\n", label.c_str(),
                   this_run.metrics.coverage_length, run.metrics.coverage_length);
  }
  return { std::move(run), std::move(run_times) };
}

/// --offline: the job's offline reference, written to the JSON (planner "offline"), kept without its path.
oc::bench::OfflineResult offlineReference(const Job& job, const Options& opt,
                                          std::optional<oc::bench::RunJsonStream>& json)
{
  oc::bench::OfflineResult r;
  r.map = job.name;
  r.tile_size = job.truth.tile_size;
  try
  {
    r.offline = oc::planOfflineCoverage(job.truth, job.start);
  }
  catch (const std::exception& e)
  {
    fail(job.name + " (offline reference): " + e.what());
  }
  const oc::CoverageMetrics& m = r.offline.metrics;
  if (!opt.quiet)
    std::fprintf(stderr,
                 "%s offline: %.2f%% of %zu tiles, length %.1f (%.4f x LB), %zu turns, %s lanes, %zu cells, "
                 "%.3f s\n",
                 oc::bench::mapStem(job.name).c_str(), 100.0 * m.coverage_rate, m.reachable_tiles, m.coverage_length,
                 m.lowerBoundRatio(), m.turns, oc::toString(r.offline.axis), r.offline.cells, r.offline.seconds);
  if (json)
  {
    try
    {
      oc::RunRecord record = oc::offlineRunRecord(r.offline, job.truth, job.name, job.start);
      record.robot_radius = opt.robot_radius;
      json->append(record);
    }
    catch (const std::exception& e)
    {
      fail(std::string("--json: ") + e.what());
    }
  }
  std::vector<oc::Tile>().swap(r.offline.path);
  std::vector<std::uint8_t>().swap(r.offline.lane);
  return r;
}

/// The Markdown tables of the batch on stdout.
void printTables(const std::vector<oc::RunRecord>& runs, const std::vector<oc::bench::RunTimes>& times,
                 const std::vector<oc::bench::OfflineResult>& offline)
{
  std::cout << "## Coverage runs (Tables 1-3 side by side)\n\n";
  oc::bench::printRunTable(std::cout, runs);
  std::ostringstream strategies;
  oc::bench::printStrategyComparison(strategies, runs);
  if (!strategies.str().empty())
    std::cout << "\n## Strategies: adaptive against paper (the same map, criterion and planner)\n\n"
              << strategies.str();
  if (!offline.empty())
  {
    std::cout << "\n## The offline reference: the map known in advance\n\n";
    oc::bench::printOfflineTable(std::cout, offline);
    std::cout << "\n## Online against the offline reference (the same map)\n\n";
    oc::bench::printOfflineComparison(std::cout, runs, offline);
  }
  std::cout << "\n## Planner time per backtrack\n\n";
  oc::bench::printPerBacktrackTable(std::cout, runs);
  std::cout << "\n## Times: wall, CPU and planner\n\n";
  oc::bench::printTimingTable(std::cout, runs, times);
  std::cout << "\n";
  oc::bench::printPeakMemory(std::cout);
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
}

}  // namespace

int main(int argc, char** argv)
{
  oc::cli::setProgramName("coverage_bench");
  const Options opt = oc::bench::parseBenchOptions(argc, argv);
  if (!opt.dynamic.empty())
    return runDynamicScenarios(opt);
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
  const std::vector<Job> jobs = loadJobs(opt);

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

  std::vector<oc::RunRecord> runs;         // without their tiles and waypoints once written (see slim)
  std::vector<oc::bench::RunTimes> times;  // times[k]: runs[k]'s over the repetitions
  std::vector<oc::bench::OfflineResult> offline;
  const std::size_t total =
      jobs.size() * opt.criteria.size() * opt.selections.size() * opt.planners.size() * opt.strategies.size();
  std::size_t done = 0;
  for (const Job& job : jobs)
  {
    std::size_t reachable = 0;
    for (const std::uint8_t r : oc::reachableFrom(job.truth, job.start))
      reachable += r != 0;
    if (opt.offline)
      offline.push_back(offlineReference(job, opt, json));
    for (const oc::Criterion criterion : opt.criteria)
      for (const oc::Selection selection : opt.selections)
        for (const std::string& planner : opt.planners)
          for (const oc::Strategy strategy : opt.strategies)
          {
            const Configuration c{ job, reachable, criterion, selection, planner, strategy, ++done, total };
            auto [run, run_times] = runConfiguration(c, opt, json);
            runs.push_back(std::move(run));
            times.push_back(std::move(run_times));
          }
  }
  printTables(runs, times, offline);
  return 0;
}
