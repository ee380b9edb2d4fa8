// Google Benchmark micro-benchmarks of the planners and the coverage loop, for ratios measured in one
// run on a noisy machine (coverage_bench gives the paper's tables; this gives statistics).
//
//   coverage_microbench [--benchmark_filter=...] [--benchmark_repetitions=5]
//
// BM_Backtracks/<planner>/<map>: every backtracking query of a coverage run of that map, replayed on
// the run's final model (the same geometry the planners saw, slightly better known).
// BM_Coverage/<planner>/<map>: a whole simulated coverage run with the neighbour sensor.
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>

#include <benchmark/benchmark.h>

#include <iostream>
#include <string>
#include <vector>

#ifndef ONLINE_COVERAGE_MAPS_DIR
#define ONLINE_COVERAGE_MAPS_DIR "maps"
#endif

namespace oc = online_coverage;

namespace
{
struct Workload
{
  std::string name;
  oc::GroundTruth truth;
  oc::Tile start;
  std::unique_ptr<oc::CoverageModel> final_model;
  std::vector<std::pair<oc::Tile, oc::Tile>> queries;
};

std::vector<Workload>& workloads()
{
  static std::vector<Workload> all;
  return all;
}

Workload makeWorkload(const std::string& name, oc::GroundTruth truth)
{
  Workload w{ name, std::move(truth), {}, nullptr, {} };
  w.start = oc::defaultStart(w.truth);
  auto planner = oc::makePlanner("AStar");
  oc::NeighbourSensor sensor(w.truth);
  oc::SimulationOptions options;
  const oc::RunRecord run = oc::simulateCoverage(w.truth, name, sensor, *planner, w.start, options);
  // Rebuild the final model: the ground truth of every tile the run sensed is what it knows; sensing
  // again along the covered tiles reproduces it exactly with the neighbour sensor.
  w.final_model = std::make_unique<oc::CoverageModel>(oc::makeModel(w.truth));
  oc::NeighbourSensor again(w.truth);
  for (const oc::Region& r : run.regions)
    for (const oc::Tile& t : r.tiles)
    {
      const Eigen::Vector2d c = w.final_model->tileCenter(t);
      again.sense({ c.x(), c.y(), 0.0 }, *w.final_model);
      w.final_model->markCovered(t);
    }
  for (const oc::Backtrack& b : run.backtracks)
    w.queries.emplace_back(b.from, b.to);
  return w;
}

void BM_Backtracks(benchmark::State& state, std::size_t workload, std::string planner_name)
{
  const Workload& w = workloads()[workload];
  auto planner = oc::makePlanner(planner_name);
  std::size_t expanded = 0;
  for (auto _ : state)
  {
    for (const auto& [from, to] : w.queries)
    {
      const oc::PlanResult r = planner->plan(*w.final_model, from, to);
      expanded += r.stats.expanded;
      benchmark::DoNotOptimize(r.length);
    }
  }
  state.counters["queries"] = static_cast<double>(w.queries.size());
  state.counters["expanded/iter"] =
      benchmark::Counter(static_cast<double>(expanded), benchmark::Counter::kAvgIterations);
}

void BM_Coverage(benchmark::State& state, std::size_t workload, std::string planner_name)
{
  const Workload& w = workloads()[workload];
  double length = 0.0;
  for (auto _ : state)
  {
    auto planner = oc::makePlanner(planner_name);
    oc::NeighbourSensor sensor(w.truth);
    const oc::RunRecord run = oc::simulateCoverage(w.truth, w.name, sensor, *planner, w.start);
    length = run.metrics.coverage_length;
    benchmark::DoNotOptimize(length);
  }
  state.counters["length"] = length;
}

/// Growth of the tile grid: a robot walks the diagonal from (0, 0) to (n, n) and, at every tile,
/// senses the 3 x 3 tiles around it, so the grid grows from one chunk to about n x n tiles in both directions
/// of both axes (every other step it looks as far towards -x, -y). The time per final tile and the tiles
/// copied per final tile should stay flat as n grows: growth costs amortised O(1) per tile.
void BM_GridGrowth(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  std::size_t copied = 0, size = 0, epochs = 0;
  for (auto _ : state)
  {
    oc::CoverageModel m(32, 32, { 0.0, 0.0 }, 0.2);
    oc::GrowthPolicy g;
    g.enabled = true;
    g.chunk = 32;
    m.setGrowthPolicy(g);
    m.setState({ 16, 16 }, oc::TileState::kFree);
    // The walk in map-frame tile coordinates (kept apart from the grid's shifting indices).
    const Eigen::Vector2d o0 = m.origin();
    for (int k = 0; k < n; ++k)
    {
      const int sign = (k % 2 == 0) ? 1 : -1;
      const Eigen::Vector2d p = o0 + Eigen::Vector2d(16.5 + sign * k / 2.0, 16.5 + sign * k / 2.0) * 0.2;
      m.growToInclude(Eigen::Vector2d(p - Eigen::Vector2d::Constant(0.2)),
                      Eigen::Vector2d(p + Eigen::Vector2d::Constant(0.2)));
      const oc::Tile c = m.worldToTileUnchecked(p);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          m.observe({ c.i + di, c.j + dj }, oc::Observation::kFree);
    }
    copied = m.tilesCopied();
    size = m.size();
    epochs = m.layoutEpoch();
    benchmark::DoNotOptimize(copied);
  }
  state.counters["tiles"] = static_cast<double>(size);
  state.counters["copied_per_tile"] = static_cast<double>(copied) / static_cast<double>(size);
  state.counters["growths"] = static_cast<double>(epochs);
  state.counters["time_per_tile"] = benchmark::Counter(
      static_cast<double>(size), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv)
{
  try
  {
    for (int k = 1; k <= 8; ++k)
    {
      const std::string path = std::string(ONLINE_COVERAGE_MAPS_DIR) + "/map" + std::to_string(k) + ".yaml";
      workloads().push_back(makeWorkload("map" + std::to_string(k), oc::loadGroundTruth(path, 0.1)));
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "coverage_microbench: " << e.what() << "\n";
    return 2;
  }
  for (std::size_t w = 0; w < workloads().size(); ++w)
    for (const std::string& p : oc::allPlannerNames())
    {
      benchmark::RegisterBenchmark(("BM_Backtracks/" + p + "/" + workloads()[w].name).c_str(), BM_Backtracks, w, p)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_Coverage/" + p + "/" + workloads()[w].name).c_str(), BM_Coverage, w, p)
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::RegisterBenchmark("BM_GridGrowth", BM_GridGrowth)
      ->RangeMultiplier(4)
      ->Range(256, 4096)
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
