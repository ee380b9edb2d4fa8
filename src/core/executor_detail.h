// Helpers shared by the executor's translation units (executor.cpp, executor_obstacles.cpp); not installed.
#pragma once

#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/types.h>

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <string>

namespace online_coverage
{
namespace executor_detail
{
inline double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

using WallClock = std::chrono::steady_clock;
inline double secondsSince(WallClock::time_point t0)
{
  return std::chrono::duration<double>(WallClock::now() - t0).count();
}

/// How long a "succeeded" may wait for the poses that show the last tile swept [s].
constexpr double kSuccessGrace = 0.5;

/// A backtrack waypoint this close [tiles] is reached whatever the next leg: the robot stands on it.
constexpr double kOnWaypoint = 0.05;

/// Slack of the arrival distances [m]: a robot that steps onto the tolerance exactly (a simulated base moving
/// in whole steps from a tile centre) is inside it on every grid, whatever the last bits of the tile centres
/// (a grown grid's differ: test_grid_growth runs the same coverage on both and expects the same goals).
constexpr double kArrivalSlack = 1e-9;

/// Whether the robot's disc (kRobotRadiusInTiles) can drive the straight leg a -> b (map frame) clear of every
/// tile that is not traversable (segmentClear, in tile units).
inline bool discClear(const CoverageModel& m, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return segmentClear(m, (a - m.origin()) / m.tileSize(), (b - m.origin()) / m.tileSize(), kRobotRadiusInTiles);
}

inline std::string tileText(const Tile& t) { return "(" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")"; }

}  // namespace executor_detail
}  // namespace online_coverage
