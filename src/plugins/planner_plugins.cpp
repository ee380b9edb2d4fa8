// pluginlib exports of the five backtracking planners (base class online_coverage::BacktrackingPlanner).
// The classes live in the ROS-free core; this library only registers them, and nothing links to it.
#include <online_coverage/core/astar.h>
#include <online_coverage/core/dstar_lite.h>
#include <online_coverage/core/twps.h>

#include <pluginlib/class_list_macros.hpp>

PLUGINLIB_EXPORT_CLASS(online_coverage::AStarPlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::AStarSPTPlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::DStarLitePlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::TWPSPlanner, online_coverage::BacktrackingPlanner)
PLUGINLIB_EXPORT_CLASS(online_coverage::TWPSAStarPlanner, online_coverage::BacktrackingPlanner)
