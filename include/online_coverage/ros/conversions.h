// Conversions between ROS messages and the core's and the mapping's types, used by CoverageRos. Plain
// functions with no node handle and no master (tested by test/test_visualization.cpp).
#pragma once

#include <online_coverage/CoverageStatus.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/executor.h>
#include <online_coverage/mapping/laser_scanner.h>

#include <geometry_msgs/Polygon.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <Eigen/Geometry>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
/// A tf message parent <- child at `stamp`: a translation and a rotation about z by `yaw`.
geometry_msgs::TransformStamped makeTransform(const std::string& parent, const std::string& child,
                                              const ros::Time& stamp, double x, double y, double z, double yaw);

/// The rigid transform of a tf message (its rotation normalised).
Eigen::Isometry3d toEigen(const geometry_msgs::TransformStamped& tf);

/**
 * A LaserScan as the mapping's scan, taken with the transform map <- the scan's frame at its stamp: the
 * sensor's x, y and yaw and its height; +inf ranges (REP 117: no return) become range_max, which the mapper
 * reads as no return. A message whose beam count its angles cannot hold (angle_min + k angle_increment
 * ending elsewhere than at angle_max by more than 1.5 increments) is refused: std::nullopt, with the reason
 * in `why`.
 */
std::optional<mapping::LaserScan> toLaserScan(const sensor_msgs::LaserScan& msg,
                                              const geometry_msgs::TransformStamped& tf, std::string* why);

/// The map-frame end points of a scan's valid beams (finite, within [min_range, max_range]), and whether each
/// is a hit (shorter than max_range) or a no-return.
struct ScanEnds
{
  std::vector<Eigen::Vector2d> points;
  std::vector<std::uint8_t> hits;
};
ScanEnds scanEndPoints(const mapping::LaserScan& scan);

/// A PointCloud2's points moved by `T`; points with a NaN or infinite coordinate are left out and counted.
struct CloudPoints
{
  std::vector<Eigen::Vector3d> points;
  std::size_t invalid = 0;
};
/// @throws std::runtime_error when the cloud has no float32 x, y, z fields
CloudPoints toCloudPoints(const sensor_msgs::PointCloud2& msg, const Eigen::Isometry3d& T);

/// The vertices of a polygon moved by `tf` (z dropped).
std::vector<Eigen::Vector2d> transformPolygon(const geometry_msgs::Polygon& polygon,
                                              const geometry_msgs::TransformStamped& tf);

/// True when an occupancy grid's data match its width x height and its resolution is positive.
bool priorConsistent(const nav_msgs::OccupancyGrid& grid);

/**
 * Applies a prior occupancy grid to the model's tiles: a tile becomes an obstacle when one prior cell centred
 * in it is occupied (>= 65), free when every prior cell centred in it is free (0); unknown cells (-1) and
 * tiles without a cell change nothing. The grid's origin is taken without rotation. @return the tiles changed
 * @throws std::invalid_argument when !priorConsistent(grid)
 */
std::size_t applyPrior(const nav_msgs::OccupancyGrid& grid, CoverageModel& model);

/// CoverageStatus.state for an execution state: one of the message's constants.
std::string statusState(ExecutionState state);

}  // namespace online_coverage
