// execution_bench: the execution layer against a kinematic robot, with no ROS and no wall clock.
//
// For each map, the CoverageExecutor drives a robot with the simulated robot's motion model (turn in place,
// trapezoidal speed with an acceleration limit, brake before a turn, exact arrival at a goal) through the
// simulated laser and the online OctoMap, in simulated time: control at 20 Hz, scans at 10 Hz. It reports
// the simulated seconds to complete against the ideal of the same run,
//   ideal = length x tile / max_speed + turns x (pi/2) / max_turn_rate,
// once with continuous lanes (one goal per lane) and once with one goal per tile (stop and go), so the two
// are measured with the same physics, and once as the nodelet drove before the execution layer: one goal
// per tile, reached to the centre (the robot stops), the next only after a scan taken there ("stop and go").
// Deterministic: the same arguments give the same numbers.
//
//   execution_bench [--max-speed 0.5] [--max-turn-rate 2] [--max-accel 1] [--radius 0.1] MAP.yaml...
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/executor.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_sensor.h>

#include "sim_robot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace oc = online_coverage;

namespace
{
using Motion = oc::bench::SimMotion;
using Robot = oc::bench::SimRobot;

struct Result
{
  bool complete = false;
  double seconds = 0.0, ideal = 0.0, length = 0.0, rate = 0.0;
  std::size_t turns = 0, goals = 0, unreachable = 0, collisions = 0;
};

enum class Mode
{
  kStopAndGo,  //!< before: a goal per tile, stop at its centre, wait for a scan there
  kPerTile,    //!< the executor with one goal per tile
  kPerLane,    //!< the executor with continuous lanes (the default)
};

const char* modeName(Mode m)
{
  return m == Mode::kStopAndGo ? "stop+go" : m == Mode::kPerTile ? "per tile" : "per lane";
}

Result run(const oc::GroundTruth& truth, double radius, const Motion& motion, Mode mode)
{
  const bool continuous = mode == Mode::kPerLane;
  oc::CoverageModel model = oc::makeModel(truth);
  oc::mapping::LaserSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  oc::ExecutorOptions options;
  options.robot_radius = radius;
  options.goal_tolerance = radius;
  options.continuous_lanes = continuous;
  oc::CoverageExecutor exec(model, engine, *planner, options);
  Robot robot;
  const oc::Tile start = oc::defaultStart(truth);
  robot.pose.head<2>() = model.tileCenter(start);
  const double control = 0.05, sub = 0.01, scan_period = 0.1;
  double now = 0.0, next_scan = 0.0;
  std::uint64_t sent = 0;
  std::optional<Eigen::Vector2d> held;  // stop and go: the next goal, held until the robot stopped and scanned
  bool scanned_since_arrival = false;
  Result r;
  bool in_collision = false;
  const auto blocked = [&](const Eigen::Vector2d& p) {
    if (sensor.laser().grid().blocked(p.x(), p.y()))
      return true;
    for (int k = 0; k < 16; ++k)
    {
      const double a = k * M_PI / 8.0;
      if (sensor.laser().grid().blocked(p.x() + 0.9 * radius * std::cos(a), p.y() + 0.9 * radius * std::sin(a)))
        return true;
    }
    return false;
  };
  for (; now < 50000.0 && exec.state() != oc::ExecutionState::kComplete;)
  {
    for (double t = 0.0; t < control - 1e-12; t += sub)
    {
      robot.step(sub, motion);
      const bool hit = blocked(robot.pose.head<2>());
      r.collisions += hit && !in_collision;
      in_collision = hit;
    }
    now += control;
    if (now + 1e-9 >= next_scan)
    {
      sensor.sense({ robot.pose.x(), robot.pose.y(), robot.pose.z() }, model);
      exec.scanInserted();
      next_scan += scan_period;
      scanned_since_arrival = !robot.goal;
    }
    if (held && !robot.goal && scanned_since_arrival)
    {
      robot.goal = held;
      held.reset();
      scanned_since_arrival = false;
    }
    exec.update({ robot.pose.x(), robot.pose.y(), robot.pose.z() }, now);
    if (exec.goal() && exec.goal()->id != sent)
    {
      sent = exec.goal()->id;
      if (mode == Mode::kStopAndGo && robot.goal)
        held = exec.goal()->position;  // the robot first stops at its current goal and scans there
      else
        robot.goal = exec.goal()->position;
      ++r.goals;
    }
  }
  r.complete = exec.state() == oc::ExecutionState::kComplete;
  r.seconds = exec.stats().completed_at - exec.stats().started_at;
  const oc::CoverageMetrics m = oc::computeMetrics(engine, model, truth, start, 0.0);
  r.length = m.coverage_length;
  r.turns = m.turns;
  r.rate = m.coverage_rate;
  r.unreachable = m.unreachable_tiles;
  r.ideal = r.length * truth.tile_size / motion.max_speed + r.turns * (M_PI / 2.0) / motion.max_turn_rate;
  return r;
}

}  // namespace

int main(int argc, char** argv)
{
  Motion motion;
  double radius = 0.1;
  std::vector<std::string> maps;
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    auto value = [&](const char* name) {
      if (k + 1 >= argc)
      {
        std::fprintf(stderr, "execution_bench: %s needs a value\n", name);
        std::exit(2);
      }
      char* end = nullptr;
      const double v = std::strtod(argv[++k], &end);
      if (!end || *end || !(v > 0.0) || !std::isfinite(v))
      {
        std::fprintf(stderr, "execution_bench: %s must be a positive number, not '%s'\n", name, argv[k]);
        std::exit(2);
      }
      return v;
    };
    if (a == "--max-speed")
      motion.max_speed = value("--max-speed");
    else if (a == "--max-turn-rate")
      motion.max_turn_rate = value("--max-turn-rate");
    else if (a == "--max-accel")
      motion.max_accel = value("--max-accel");
    else if (a == "--radius")
      radius = value("--radius");
    else if (a == "-h" || a == "--help")
    {
      std::printf(
          "usage: execution_bench [--max-speed 0.5] [--max-turn-rate 2] [--max-accel 1] [--radius 0.1] "
          "MAP.yaml...\n");
      return 0;
    }
    else if (!a.empty() && a[0] == '-')
    {
      std::fprintf(stderr, "execution_bench: unknown option '%s'\n", a.c_str());
      return 2;
    }
    else
      maps.push_back(a);
  }
  if (maps.empty())
  {
    std::fprintf(stderr, "execution_bench: no map given (see --help)\n");
    return 2;
  }
  std::printf("%-10s %-10s %9s %9s %6s %7s %6s %6s %5s %5s\n", "map", "goals", "sim [s]", "ideal [s]", "ratio",
              "covered", "unrch", "goals", "turns", "hits");
  int status = 0;
  for (const std::string& path : maps)
  {
    oc::GroundTruth truth;
    try
    {
      truth = oc::loadGroundTruth(path, radius);
    }
    catch (const std::exception& e)
    {
      std::fprintf(stderr, "execution_bench: %s\n", e.what());
      return 2;
    }
    std::string name = path.substr(path.find_last_of('/') + 1);
    name = name.substr(0, name.find('.'));
    for (const Mode mode : { Mode::kStopAndGo, Mode::kPerTile, Mode::kPerLane })
    {
      const Result r = run(truth, radius, motion, mode);
      std::printf("%-10s %-10s %9.1f %9.1f %6.3f %6.2f%% %6zu %6zu %5zu %5zu%s\n", name.c_str(), modeName(mode),
                  r.seconds, r.ideal, r.ideal > 0 ? r.seconds / r.ideal : 0.0, 100.0 * r.rate, r.unreachable, r.goals,
                  r.turns, r.collisions, r.complete ? "" : "  NOT COMPLETE");
      std::fflush(stdout);
      status |= r.complete ? 0 : 1;
    }
  }
  return status;
}
