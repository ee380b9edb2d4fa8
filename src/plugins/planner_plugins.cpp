// pluginlib exports of the four backtracking planners (base class online_coverage::BacktrackingPlanner).
// The classes live in the ROS-free core; this library only registers them, and nothing links to it.
#include <online_coverage/core/planners.h>

#include <pluginlib/class_list_macros.hpp>

PLUGINLIB_EXPORT_CLASS(online_coverage::AStarPlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::AStarSPTPlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::DStarLitePlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::TWPSPlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::TWPSAStarPlanner, online_coverage::BacktrackingPlanner)
