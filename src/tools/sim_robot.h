// The simulated robot's motion model for the ROS-free benches (execution_bench, coverage_bench --dynamic):
// the one of src/ros/simulated_robot.cpp, driven to one goal at a time.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <optional>

namespace online_coverage
{
namespace bench
{
/// Speed, turn rate and acceleration limits (the simulated robot's defaults).
struct SimMotion
{
  double max_speed = 0.5, max_turn_rate = 2.0, max_accel = 1.0;
};

inline double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/// Turns in place towards the goal, then drives with a trapezoidal speed profile and arrives exactly; brakes
/// before a turn, and at the acceleration limit when the goal is withdrawn.
struct SimRobot
{
  Eigen::Vector3d pose{ 0, 0, 0 };  //!< x, y, yaw
  double v = 0.0;
  std::optional<Eigen::Vector2d> goal;

  void step(double dt, const SimMotion& m)
  {
    const Eigen::Vector2d forward(std::cos(pose.z()), std::sin(pose.z()));
    if (!goal)
    {
      v = std::max(0.0, v - m.max_accel * dt);
      pose.head<2>() += forward * v * dt;
      return;
    }
    const Eigen::Vector2d d = *goal - pose.head<2>();
    const double dist = d.norm();
    if (dist < 1e-4)
    {
      pose.head<2>() = *goal;
      v = 0.0;
      goal.reset();
      return;
    }
    const double err = wrapAngle(std::atan2(d.y(), d.x()) - pose.z());
    if (std::abs(err) >= 0.05 && v > 0.0)
    {
      v = std::max(0.0, v - m.max_accel * dt);
      pose.head<2>() += forward * v * dt;
      return;
    }
    pose.z() = wrapAngle(pose.z() + std::clamp(err / dt, -m.max_turn_rate, m.max_turn_rate) * dt);
    if (std::abs(err) < 0.05)
    {
      const double target = std::min(m.max_speed, std::sqrt(2.0 * m.max_accel * dist));
      v = target > v ? std::min(target, v + m.max_accel * dt) : target;
      pose.head<2>() += d / dist * std::min(v * dt, dist);
    }
  }
};

}  // namespace bench
}  // namespace online_coverage
