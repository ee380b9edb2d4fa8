// Shared by the rostest nodes that spin the global callback queue themselves.
#pragma once

#include <ros/ros.h>

namespace testing_ros
{
/// Spins the global callback queue until pred() holds or `seconds` of wall time have passed; returns pred().
/// Wall time, so that a simulation running at any speed (or a stopped /clock) cannot stall the wait.
template <typename Pred>
bool waitFor(Pred pred, double seconds)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    ros::spinOnce();
    if (pred())
      return true;
    ros::WallDuration(0.02).sleep();
  }
  return pred();
}
}  // namespace testing_ros
