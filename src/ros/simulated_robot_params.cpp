// SimulatedRobotParams: reading and checking the simulated robot's private parameters.
#include <online_coverage/ros/simulated_robot.h>

#include <online_coverage/ros/param_reader.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace online_coverage
{
std::vector<std::string> SimulatedRobotParams::names()
{
  std::vector<std::string> out;
  SimulatedRobotParams().forEach([&](const char* name, const auto&) { out.emplace_back(name); });
  return out;
}

SimulatedRobotParams SimulatedRobotParams::load(const ros::NodeHandle& pnh)
{
  SimulatedRobotParams p;
  p.forEach([&](const char* name, auto& value) { params::readParam(pnh, name, value); });
  // A misspelt private parameter would silently keep its default: name it.
  params::warnUnknownParams(pnh, names());
  return p;
}

void SimulatedRobotParams::validate() const
{
  auto bad = [](const std::string& name, const std::string& value, const std::string& why) {
    throw std::invalid_argument("parameter ~" + name + " = " + value + ": " + why);
  };
  if (map.empty())
    bad("map", "''", "is required: the map_server YAML of the simulated world");
  for (const auto& [name, v] : { std::pair<const char*, double>{ "robot_radius", robot_radius },
                                 { "scan_rate", scan_rate },
                                 { "max_speed", max_speed },
                                 { "max_turn_rate", max_turn_rate },
                                 { "max_accel", max_accel },
                                 { "speed", speed },
                                 { "step", step },
                                 { "update_rate", update_rate } })
    if (!(v > 0.0) || !std::isfinite(v))
      bad(name, std::to_string(v), "must be a positive number");
  if (!(xy_goal_tolerance >= 0.0) || !std::isfinite(xy_goal_tolerance))
    bad("xy_goal_tolerance", std::to_string(xy_goal_tolerance), "must be >= 0 metres");
  if (abort_every < 0)
    bad("abort_every", std::to_string(abort_every), "must be >= 0 (0: no injected aborts)");
  if (!(abort_delay >= 0.0) || !std::isfinite(abort_delay))
    bad("abort_delay", std::to_string(abort_delay), "must be >= 0 seconds");
  for (const auto& [name, m] : { std::pair<const char*, double>{ "mount_x", mount_x }, { "mount_y", mount_y } })
    if (!std::isfinite(m) || std::abs(m) > 1.0)
      bad(name, std::to_string(m), "must be a distance from the robot's centre of at most 1 m");
  if (std::hypot(mount_x, mount_y) > 1.0)
    bad("mount_x", std::to_string(mount_x) + " with ~mount_y = " + std::to_string(mount_y),
        "the laser must lie within 1 m of the robot's centre");
  if (!start.empty() && start.size() != 2)
    bad("start", std::to_string(start.size()) + " values", "must be [x, y] in metres");
}

}  // namespace online_coverage
