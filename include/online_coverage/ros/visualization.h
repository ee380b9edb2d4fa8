// Conversions of the core's state into ROS messages for rviz: tiles, paths, markers, OctoMap voxels.
#pragma once

#include <online_coverage/core/coverage.h>
#include <online_coverage/core/coverage_model.h>

#include <Eigen/Core>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <octomap/OcTree.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
/// Cell values of ~tiles (nav_msgs/OccupancyGrid, one cell per tile).
constexpr std::int8_t kGridUnknown = -1;
constexpr std::int8_t kGridFree = 0;
constexpr std::int8_t kGridCovered = 30;
constexpr std::int8_t kGridObstacle = 100;
constexpr std::int8_t kGridUnreachable = 70;  //!< free, but the robot failed to reach it

/// The tile model as an occupancy grid in `frame`: unknown -1, free 0, covered 30, unreachable 70, obstacle 100.
nav_msgs::OccupancyGrid makeTileGrid(const CoverageModel& model, const std::string& frame, const ros::Time& stamp);

/// A path through tile centres.
nav_msgs::Path makePath(const std::vector<Tile>& tiles, const CoverageModel& model, const std::string& frame,
                        const ros::Time& stamp);

/// A path through map-frame points (the robot's own path).
nav_msgs::Path makePointPath(const std::vector<Eigen::Vector2d>& points, const std::string& frame,
                             const ros::Time& stamp);

/// The colour of region k (1-based): well separated hues, the same in rviz and in the snapshots' spirit.
std_msgs::ColorRGBA regionColour(int region_index, float alpha = 0.6f);

/**
 * Markers of a coverage: namespaces `regions` (one cube list per region, tinted), `lanes` (each region's
 * boustrophedon polyline), `starts` / `ends` (spheres S_i, E_i) with `labels` ("S1", "E1", ...),
 * `backtracks` (line strips), `backtracking_points` (the current list BL), `critical_point`.
 * Every marker of a namespace not used any more is deleted with DELETEALL first.
 */
visualization_msgs::MarkerArray makeCoverageMarkers(const OnlineCoverage& engine, const CoverageModel& model,
                                                    const std::string& frame, const ros::Time& stamp,
                                                    const std::optional<Tile>& critical_point);

/// Occupied leaves of the OcTree as one cube list (leaf size per cube), in `frame`.
visualization_msgs::MarkerArray makeOctomapMarkers(const octomap::OcTree& tree, const std::string& frame,
                                                   const ros::Time& stamp);

}  // namespace online_coverage
