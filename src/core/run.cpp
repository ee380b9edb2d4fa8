// A coverage run without ROS: its metrics, its record, and the simulation that produces both. Runs as JSON are
// in run_json.cpp.
#include <online_coverage/core/run.h>

#include <online_coverage/core/reachability.h>

#include <online_coverage/core/stopwatch.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace online_coverage
{
double CoverageMetrics::estimatedSeconds(double tile_size, double speed, double turn_rate) const
{
  return coverage_length * tile_size / speed + static_cast<double>(turns) * (M_PI / 2.0) / turn_rate;
}

CoverageMetrics computeMetrics(const OnlineCoverage& engine, const CoverageModel& model,
                               const std::vector<std::uint8_t>& reach, double total_seconds)
{
  CoverageMetrics m;
  m.boustrophedon_length = static_cast<double>(engine.boustrophedonSteps());
  for (const Backtrack& bt : engine.backtracks())
  {
    m.backtracking_length += bt.length;
    m.expanded += bt.stats.expanded;
    m.peak_held = std::max(m.peak_held, bt.stats.peak_held);
    m.planner_seconds += bt.stats.seconds;
  }
  m.coverage_length = m.boustrophedon_length + m.backtracking_length;
  m.regions = engine.regions().size();
  m.backtracks = engine.backtracks().size();
  m.covered_tiles = model.count(TileState::kCovered);
  std::size_t covered_reachable = 0;
  for (std::size_t k = 0; k < reach.size() && k < model.size(); ++k)
  {
    if (!reach[k])
      continue;
    ++m.reachable_tiles;
    if (model.stateAt(static_cast<int>(k)) == TileState::kCovered)
      ++covered_reachable;
    else if (model.stateAt(static_cast<int>(k)) == TileState::kUnreachable)
      ++m.unreachable_tiles;
  }
  m.coverage_rate = m.reachable_tiles ? static_cast<double>(covered_reachable) / m.reachable_tiles : 0.0;
  m.total_seconds = total_seconds;
  m.turns = countTurns(engine.fullPath());
  m.fallback_points = engine.fallbackPoints();
  m.unreachable_points = engine.unreachablePoints();
  m.selection_expanded = engine.selectionExpanded();
  return m;
}

CoverageMetrics computeMetrics(const OnlineCoverage& engine, const CoverageModel& model, const GroundTruth& truth,
                               const Tile& start, double total_seconds)
{
  return computeMetrics(engine, model, reachableFrom(truth, start), total_seconds);
}

std::vector<std::uint8_t> knownReachable(const CoverageModel& model, const Tile& start)
{
  std::vector<std::uint8_t> seen(model.size(), 0);
  if (!model.traversable(start))
    return seen;
  std::vector<Tile> stack{ start };
  seen[model.index(start)] = 1;
  while (!stack.empty())
  {
    const Tile t = stack.back();
    stack.pop_back();
    for (const Tile& d : kBoustrophedonOrder)
    {
      const Tile n = t + d;
      // Unreachable tiles are sensed free: they count as reachable (and are reported), as do tiles behind them.
      const TileState s = model.state(n);
      if ((!isTraversable(s) && s != TileState::kUnreachable) || seen[model.index(n)])
        continue;
      seen[model.index(n)] = 1;
      stack.push_back(n);
    }
  }
  return seen;
}

RunRecord makeRunRecord(const OnlineCoverage& engine, const CoverageModel& model, const std::string& map_name,
                        const std::string& sensor, double robot_radius, const Tile& start)
{
  RunRecord r;
  r.map = map_name;
  r.planner = engine.planner().name();
  r.sensor = sensor;
  r.criterion = engine.options().criterion;
  r.selection = engine.options().selection;
  r.strategy = engine.options().strategy;
  r.tile_size = model.tileSize();
  r.robot_radius = robot_radius;
  r.grid_origin = model.origin();
  r.cols = model.cols();
  r.rows = model.rows();
  r.start = start;
  r.regions = engine.regions();
  r.backtracks = engine.backtracks();
  return r;
}

RunRecord simulateCoverage(const GroundTruth& truth, const std::string& map_name, Sensor& sensor,
                           BacktrackingPlanner& planner, const Tile& start, const SimulationOptions& options)
{
  if (!truth.isFree(start))
    throw std::invalid_argument(map_name + ": start tile (" + std::to_string(start.i) + ", " + std::to_string(start.j) +
                                ") is " + (truth.contains(start) ? "an obstacle" : "outside the map"));
  const Stopwatch timer;
  CoverageModel model = makeModel(truth);
  OnlineCoverage engine(model, planner, options.coverage);
  auto poseAt = [&](const Tile& t, double heading) {
    const Eigen::Vector2d c = model.tileCenter(t);
    return Pose2D{ c.x(), c.y(), heading };
  };
  std::size_t skipped = sensor.sense(poseAt(start, 0.0), model).skipped_readings;
  engine.start(start);
  // Each step covers a tile or backtracks next to a free one, so a run ends within 2 steps per tile.
  const std::size_t max_steps = 2 * model.size() + 2;
  std::size_t steps = 0;
  double last_report = 0.0;  //!< [s] since the start
  auto report = [&](double now, bool done) {
    RunProgress p;
    p.steps = steps;
    p.covered_tiles = model.count(TileState::kCovered);
    p.backtracks = engine.backtracks().size();
    p.wall_seconds = now;
    p.done = done;
    options.on_progress(p);
    last_report = now;
  };
  while (true)
  {
    const CoverageStep s = engine.step();
    if (options.on_step)
      options.on_step(engine, s);
    if (s.type == StepType::kComplete)
      break;
    skipped += sensor.sense(poseAt(s.to, s.heading), model).skipped_readings;
    if (++steps > max_steps)
      throw std::logic_error(map_name + ": coverage did not finish within " + std::to_string(max_steps) + " steps");
    if (options.on_progress)
    {
      const double now = timer.seconds();
      if (now - last_report >= options.progress_interval)
        report(now, false);
    }
  }
  const double seconds = timer.seconds();
  if (options.on_progress)
    report(timer.seconds(), true);
  if (options.on_finish)
    options.on_finish(engine, model);

  RunRecord r = makeRunRecord(engine, model, map_name, sensor.name(), truth.tile_size / 2.0, start);
  r.metrics = computeMetrics(engine, model, truth, start, seconds);
  r.metrics.skipped_readings = skipped;
  return r;
}

}  // namespace online_coverage
