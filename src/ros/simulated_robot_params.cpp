// SimulatedRobotParams: reading and checking the simulated robot's private parameters.
#include <online_coverage/ros/simulated_robot.h>

#include <online_coverage/ros/param_reader.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace online_coverage
{
SimulatedRobotParams SimulatedRobotParams::load(const ros::NodeHandle& pnh)
{
  SimulatedRobotParams p;
  params::readParam(pnh, "map", p.map);
  params::readParam(pnh, "robot_radius", p.robot_radius);
  params::readParam(pnh, "start", p.start);
  params::readParam(pnh, "start_yaw", p.start_yaw);
  params::readParam(pnh, "map_frame", p.map_frame);
  params::readParam(pnh, "odom_frame", p.odom_frame);
  params::readParam(pnh, "base_frame", p.base_frame);
  params::readParam(pnh, "laser_frame", p.laser_frame);
  params::readParam(pnh, "beams", p.beams);
  params::readParam(pnh, "fov", p.fov);
  params::readParam(pnh, "range_min", p.range_min);
  params::readParam(pnh, "range_max", p.range_max);
  params::readParam(pnh, "angular_noise", p.angular_noise);
  params::readParam(pnh, "range_noise", p.range_noise);
  params::readParam(pnh, "seed", p.seed);
  params::readParam(pnh, "mount_height", p.mount_height);
  params::readParam(pnh, "scan_rate", p.scan_rate);
  params::readParam(pnh, "max_speed", p.max_speed);
  params::readParam(pnh, "max_turn_rate", p.max_turn_rate);
  params::readParam(pnh, "max_accel", p.max_accel);
  params::readParam(pnh, "xy_goal_tolerance", p.xy_goal_tolerance);
  params::readParam(pnh, "abort_every", p.abort_every);
  params::readParam(pnh, "abort_delay", p.abort_delay);
  params::readParam(pnh, "speed", p.speed);
  params::readParam(pnh, "publish_clock", p.publish_clock);
  params::readParam(pnh, "step", p.step);
  params::readParam(pnh, "update_rate", p.update_rate);
  params::readParam(pnh, "obstacles", p.obstacles);
  // A misspelt private parameter would silently keep its default: name it.
  params::warnUnknownParams(pnh, { "map", "robot_radius", "start", "start_yaw", "map_frame", "odom_frame", "base_frame", "laser_frame", "beams", "fov", "range_min", "range_max", "angular_noise", "range_noise", "seed", "mount_height", "scan_rate", "max_speed", "max_turn_rate", "max_accel", "xy_goal_tolerance", "abort_every", "abort_delay", "speed", "publish_clock", "step", "update_rate", "obstacles" });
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
  if (!start.empty() && start.size() != 2)
    bad("start", std::to_string(start.size()) + " values", "must be [x, y] in metres");
}

}  // namespace online_coverage
