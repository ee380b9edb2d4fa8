#include "bench_dynamic.h"
#include "cli_args.h"
#include "sim_robot.h"

#include <online_coverage/core/coverage.h>
#include <online_coverage/core/executor.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/scenario.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_sensor.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

namespace online_coverage
{
namespace bench
{
namespace
{
using Robot = SimRobot;

struct Result
{
  bool complete = false;
  double seconds = 0.0;  //!< simulated, start to completion
  double length = 0.0;   //!< [m] driven
  std::size_t free_tiles = 0, covered = 0, blocked = 0, blocked_explained = 0, blocked_other = 0, unseen = 0,
              unreachable = 0;
  std::size_t covered_walls = 0;  //!< covered tiles that are not free in the static map (a wrong re-opening)
  std::size_t wall_collisions = 0, obstacle_collisions = 0, struck_while_stopped = 0;
  ExecutorStats stats;
};

/// A contact with a moving obstacle or furniture at time t: the robot's fault when it moved into it (faster
/// towards it than the obstacle towards the robot), else it was struck while stopping or stopped.
void recordContact(Result& res, const ScenarioMotion& people, const Robot& robot, int which, const Eigen::Vector2d& p,
                   double t, bool verbose, ExecutionState state)
{
  const Scenario& scenario = people.scenario();
  // Who moved into whom: the robot's speed towards the obstacle against the obstacle's towards the robot.
  double towards_robot = 0.0, robot_towards = 0.0;
  const Eigen::Vector2d forward(std::cos(robot.pose.z()), std::sin(robot.pose.z()));
  if (which > 0)
  {
    const std::size_t k = static_cast<std::size_t>(which - 1);
    const Eigen::Vector2d u = (p - people.snapshot().discs[k].center).normalized();
    towards_robot = people.velocity(k).dot(u);
    robot_towards = -(forward * robot.v).dot(u);
  }
  else
    robot_towards = robot.v;  // furniture stands still (it may appear on the robot: then v is 0)
  const bool robot_fault = robot_towards > 0.01 && robot_towards >= towards_robot;
  (robot_fault ? res.obstacle_collisions : res.struck_while_stopped) += 1;
  if (verbose)
    std::fprintf(stderr, "  t=%.2f s: %s %s, robot at (%.2f, %.2f) %s at %.2f m/s, %s\n", t,
                 robot_fault ? "ran into" : "was walked into by",
                 which > 0 ? scenario.discs[which - 1].name.c_str() : scenario.furniture[-which - 1].name.c_str(),
                 p.x(), p.y(), robot.goal ? "driving" : "braking", robot.v, toString(state));
}

/// Hands the scan's valid readings to the executor (its end points in the map, and which are hits).
void observeScan(CoverageExecutor& exec, const mapping::LaserScan& scan, const Eigen::Vector2d& robot, double now)
{
  std::vector<Eigen::Vector2d> ends;
  std::vector<std::uint8_t> hits;
  ends.reserve(scan.size());
  hits.reserve(scan.size());
  for (std::size_t k = 0; k < scan.size(); ++k)
  {
    const double range = scan.ranges[k];
    if (!std::isfinite(range) || range < scan.min_range || range > scan.max_range)
      continue;
    ends.push_back(scan.pointInMap(k).head<2>());
    hits.push_back(range < scan.max_range ? 1 : 0);
  }
  exec.observeScan(robot, std::move(ends), std::move(hits), now);
}

/// The tiles at the end of a run, top row first (--verbose): # a wall, ! a covered wall, . covered, X an
/// obstacle tile that is free in the static map, f free and not covered, u unreachable, ? unknown.
void printTiles(const GroundTruth& truth, const CoverageModel& model)
{
  for (int j = model.rows() - 1; j >= 0; --j)
  {
    std::string row;
    for (int i = 0; i < model.cols(); ++i)
    {
      const std::size_t k = static_cast<std::size_t>(j) * model.cols() + i;
      const TileState st = model.stateAt(static_cast<int>(k));
      const bool covered = st == TileState::kCovered;
      if (!truth.free[k])
        row += covered ? '!' : '#';
      else
        row += covered                      ? '.'
               : st == TileState::kObstacle ? 'X'
               : st == TileState::kFree     ? 'f'
               : st == TileState::kUnknown  ? '?'
                                            : 'u';
    }
    std::fprintf(stderr, "  %s\n", row.c_str());
  }
}

/// The end of a run: its free tiles covered, unseen or unreachable, and its blocked tiles, explained when an
/// obstacle of the scenario still covers them at the end (last).
void tally(Result& res, const GroundTruth& truth, const CoverageModel& model, const std::vector<Tile>& blocked,
           const ObstacleSnapshot& last, const Tile& start)
{
  const std::vector<std::uint8_t> reach = reachableFrom(truth, start);
  // Blocked tiles that are free in the static map (the others are walls the mapping saw free for a while), and
  // of those the ones an obstacle of the scenario still covers at the end.
  for (const Tile& t : blocked)
    if (reach[static_cast<std::size_t>(model.index(t))])
    {
      ++res.blocked;
      res.blocked_explained += last.overlapsDisc(model.tileCenter(t), 0.75 * model.tileSize(), 0.0) ? 1 : 0;
    }
  res.blocked_other = blocked.size() - res.blocked;
  for (std::size_t k = 0; k < reach.size(); ++k)
  {
    if (!truth.free[k] && model.stateAt(static_cast<int>(k)) == TileState::kCovered)
      ++res.covered_walls;
    if (!reach[k])
      continue;
    ++res.free_tiles;
    const TileState s = model.stateAt(static_cast<int>(k));
    res.covered += s == TileState::kCovered;
    res.unseen += s == TileState::kUnknown;
    res.unreachable += s == TileState::kUnreachable;
  }
}

Result runOnce(const GroundTruth& truth, const Scenario& scenario, const std::string& planner_name,
               const DynamicOptions& options, const SensorOptions& sensor_options)
{
  CoverageModel model = makeModel(truth);
  mapping::LaserSensorConfig config = sensor_options.laser;
  if (!sensor_options.voxel_given)
    config.map.resolution = mapping::alignedVoxelSize(truth.tile_size, truth.origin).resolution;
  // Obstacles that leave must free their tiles again, unless --clear-obstacles says otherwise (0: the nodelet's
  // default, a static world).
  config.clear_obstacles = sensor_options.clear_obstacles_given ? sensor_options.laser.clear_obstacles : true;
  mapping::LaserSensor sensor(truth, config);
  auto planner = makePlanner(planner_name);
  OnlineCoverage engine(model, *planner);
  ExecutorOptions eo;
  eo.robot_radius = options.robot_radius;
  eo.goal_tolerance = options.robot_radius;
  eo.wait_for_clear = options.wait_for_clear;
  CoverageExecutor exec(model, engine, *planner, eo);
  double now = 0.0, next_scan = 0.0;
  if (options.verbose)
    exec.on_event = [&](const std::string& e) { std::fprintf(stderr, "  t=%.2f s: %s\n", now, e.c_str()); };
  const Tile start = defaultStart(truth);
  Robot robot;
  const SimMotion motion;  // the simulated robot's defaults
  robot.pose.head<2>() = model.tileCenter(start);
  const double control = 0.05, sub = 0.01, r = options.robot_radius;
  const double scan_period = 1.0 / options.scan_rate;
  ScenarioMotion people(scenario);  // the scenario's obstacles; the ones that yield wait for the robot
  std::uint64_t sent = 0;
  bool in_wall = false, in_obstacle = false;
  Result res;
  const auto wall = [&](const Eigen::Vector2d& p) {
    if (sensor.laser().grid().blocked(p.x(), p.y()))
      return true;
    for (int k = 0; k < 16; ++k)
    {
      const double a = k * M_PI / 8.0;
      if (sensor.laser().grid().blocked(p.x() + 0.9 * r * std::cos(a), p.y() + 0.9 * r * std::sin(a)))
        return true;
    }
    return false;
  };
  // What the model believes of the tiles whose wall the disc touches (a wall the mapping never showed, or cleared).
  const auto wallTiles = [&](const Eigen::Vector2d& p) {
    std::string out = "the wall's tiles in the model:";
    std::vector<Tile> seen;
    for (int k = -1; k < 16; ++k)
    {
      const double a = k * M_PI / 8.0, d = k < 0 ? 0.0 : 0.9 * r;
      const Eigen::Vector2d q(p.x() + d * std::cos(a), p.y() + d * std::sin(a));
      const auto t = model.worldToTile(q);
      if (!sensor.laser().grid().blocked(q.x(), q.y()) || !t || std::count(seen.begin(), seen.end(), *t))
        continue;
      seen.push_back(*t);
      out += " (" + std::to_string(t->i) + ", " + std::to_string(t->j) + ") " + toString(model.state(*t));
    }
    if (const auto& g = exec.goal())
    {
      char goal[160];
      std::snprintf(goal, sizeof goal, "; goal (%.3f, %.3f), its path from (%.3f, %.3f), %zu vertices", g->position.x(),
                    g->position.y(), g->path.empty() ? 0.0 : g->path.front().x(),
                    g->path.empty() ? 0.0 : g->path.front().y(), g->path.size());
      out += goal;
    }
    return out;
  };
  while (now < options.max_seconds && exec.state() != ExecutionState::kComplete)
  {
    for (int k = 0; k < static_cast<int>(std::lround(control / sub)); ++k)
    {
      robot.step(sub, motion);
      const double t = now + (k + 1) * sub;
      const Eigen::Vector2d p = robot.pose.head<2>();
      const bool hit_wall = wall(p);
      res.wall_collisions += hit_wall && !in_wall;
      if (hit_wall && !in_wall && options.verbose)
        std::fprintf(stderr, "  t=%.2f s: hit a wall, robot at (%.3f, %.3f) heading %.2f rad at %.2f m/s, %s; %s\n", t,
                     p.x(), p.y(), robot.pose.z(), robot.v, toString(exec.state()), wallTiles(p).c_str());
      in_wall = hit_wall;
      people.advance(t, p, r);
      int which = 0;
      const bool hit = !scenario.empty() && people.snapshot().overlapsDisc(p, r, 0.005, &which);
      if (hit && !in_obstacle)
        recordContact(res, people, robot, which, p, t, options.verbose, exec.state());
      in_obstacle = hit;
    }
    now += control;
    if (now + 1e-9 >= next_scan)
    {
      next_scan += scan_period;
      const Pose2D pose{ robot.pose.x(), robot.pose.y(), robot.pose.z() };
      if (!scenario.empty())
        sensor.setDynamicObstacles(people.snapshot());
      sensor.sense(pose, model);
      exec.scanInserted();
      exec.setRangeNoise(sensor.map().rangeNoiseSigma());  // as the nodelet does
      observeScan(exec, sensor.lastScan(), robot.pose.head<2>(), now);
    }
    exec.update({ robot.pose.x(), robot.pose.y(), robot.pose.z() }, now);
    if (exec.takeCancel())
      robot.goal.reset();
    if (exec.goal() && exec.goal()->id != sent)
    {
      sent = exec.goal()->id;
      robot.goal = exec.goal()->position;
    }
    else if (!exec.goal())
      robot.goal.reset();
  }
  res.complete = exec.state() == ExecutionState::kComplete;
  res.stats = exec.stats();
  res.seconds = (res.complete ? exec.stats().completed_at : now) - exec.stats().started_at;
  res.length = exec.stats().travelled;
  tally(res, truth, model, exec.blockedTiles(), people.snapshot(), start);
  if (options.verbose)
    printTiles(truth, model);
  return res;
}

double median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int runDynamic(const DynamicOptions& options, const SensorOptions& sensor, std::ostream& out)
{
  if (sensor.name != "laser")
    cli::fail("--dynamic needs the laser sensor (the moving obstacles are seen by its beams)");
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  out << "## Dynamic scenarios\n\n"
      << "| scenario | planner | complete | covered / static-free | blocked static-free (explained) | unseen | "
         "unreachable | "
         "collisions: robot into obstacle / obstacle into robot / wall | stops | cleared | lane waits | replans | "
         "extra length [m] | "
         "extra time [s] | replan median / max [ms] |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int status = 0;
  std::map<std::pair<std::string, std::string>, Result> static_runs;  // (map, planner): the same for every scenario
  for (const std::string& path : options.scenarios)
  {
    std::string map;
    Scenario scenario;
    GroundTruth truth;
    try
    {
      map = scenarioMapPath(path);
      if (map.empty())
        map = options.map;
      if (map.empty())
        cli::fail(path + ": the scenario names no map: give one with --map");
      truth = loadWorld(map, options.robot_radius, sensor);
      scenario = loadScenario(path, truth);
    }
    catch (const ScenarioError& e)
    {
      cli::fail(e.what());
    }
    catch (const MapLoadError& e)
    {
      cli::fail(path + ": " + e.what());
    }
    const Scenario none;
    for (const std::string& planner : options.planners)
    {
      const auto key = std::make_pair(map, planner);
      if (!static_runs.count(key))
        static_runs.emplace(key, runOnce(truth, none, planner, options, sensor));
      const Result& base = static_runs.at(key);
      const Result dyn = runOnce(truth, scenario, planner, options, sensor);
      status |= dyn.complete && base.complete ? 0 : 1;
      const std::vector<double>& rt = dyn.stats.replan_seconds;
      const double med = 1e3 * median(rt), max = rt.empty() ? 0.0 : 1e3 * *std::max_element(rt.begin(), rt.end());
      const std::string name = std::filesystem::path(path).stem().string();
      char line[1024];
      std::snprintf(
          line, sizeof line,
          "| %s | %s | %s | %zu / %zu (%.2f %%) | %zu (%zu) | %zu | %zu | %zu / %zu / %zu | %zu | %zu | %zu | "
          "%zu | %+.1f | %+.1f | %.3f / %.3f |\n",
          name.c_str(), planner.c_str(), dyn.complete ? "yes" : "NO", dyn.covered, dyn.free_tiles,
          dyn.free_tiles ? 100.0 * dyn.covered / dyn.free_tiles : 0.0, dyn.blocked, dyn.blocked_explained, dyn.unseen,
          dyn.unreachable, dyn.obstacle_collisions, dyn.struck_while_stopped, dyn.wall_collisions,
          dyn.stats.obstacle_stops, dyn.stats.cleared_waits, dyn.stats.lane_waits, dyn.stats.obstacle_replans,
          dyn.length - base.length, dyn.seconds - base.seconds, med, max);
      out << line << std::flush;
      if (!options.quiet)
        std::fprintf(stderr,
                     "%s %s: static %.1f s %.1f m %zu/%zu covered; dynamic %.1f s %.1f m %zu/%zu covered, "
                     "%zu blocked, %zu obstacle collisions, %zu covered wall tiles\n",
                     name.c_str(), planner.c_str(), base.seconds, base.length, base.covered, base.free_tiles,
                     dyn.seconds, dyn.length, dyn.covered, dyn.free_tiles, dyn.blocked, dyn.obstacle_collisions,
                     dyn.covered_walls);
      auto record = [](const Result& r) {
        nlohmann::ordered_json j;
        j["complete"] = r.complete;
        j["sim_seconds"] = r.seconds;
        j["length_m"] = r.length;
        j["static_free_tiles"] = r.free_tiles;
        j["covered_tiles"] = r.covered;
        j["covered_wall_tiles"] = r.covered_walls;
        j["blocked_tiles"] = r.blocked;
        j["blocked_explained"] = r.blocked_explained;
        j["blocked_not_static_free"] = r.blocked_other;
        j["unseen_tiles"] = r.unseen;
        j["unreachable_tiles"] = r.unreachable;
        j["obstacle_collisions"] = r.obstacle_collisions;
        j["walked_into_robot"] = r.struck_while_stopped;
        j["wall_collisions"] = r.wall_collisions;
        j["obstacle_stops"] = r.stats.obstacle_stops;
        j["cleared_waits"] = r.stats.cleared_waits;
        j["lane_waits"] = r.stats.lane_waits;
        j["obstacle_replans"] = r.stats.obstacle_replans;
        j["borrowed_tiles"] = r.stats.borrowed_tiles;
        j["replanning_events"] = r.stats.replan_seconds.size();
        j["goals_sent"] = r.stats.goals_sent;
        j["redirects"] = r.stats.redirects;
        j["vanished_on_arrival"] = r.stats.vanished_on_arrival;
        j["vanished_given_up"] = r.stats.vanished_given_up;
        return j;
      };
      nlohmann::ordered_json j;
      j["scenario"] = path;
      j["map"] = map;
      j["planner"] = planner;
      j["robot_radius"] = options.robot_radius;
      j["wait_for_clear"] = options.wait_for_clear;
      j["static"] = record(base);
      j["dynamic"] = record(dyn);
      j["extra_length_m"] = dyn.length - base.length;
      j["extra_seconds"] = dyn.seconds - base.seconds;
      runs.push_back(std::move(j));
    }
  }
  out << "\nCollisions: the robot's disc overlapping a moving obstacle or furniture, counted once per contact: the "
         "robot drove into it (its speed towards the obstacle the larger), or the obstacle walked into the robot (a "
         "scenario's person walks blindly unless it has yields: true, and then keeps a gap and waits). Replanning "
         "times are wall clock and not in the JSON, "
         "which is deterministic.\n";
  if (!options.json.empty())
  {
    std::ofstream f(options.json);
    f << runs.dump(2) << "\n";
    if (!f)
      cli::fail(options.json + ": cannot write the JSON");
  }
  return status;
}

}  // namespace bench
}  // namespace online_coverage
