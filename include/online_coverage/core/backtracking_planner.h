// The abstract backtracking path planner: the pluginlib base class of the package.
#pragma once

#include <online_coverage/core/coverage_model.h>

#include <cstddef>
#include <string>
#include <vector>

namespace online_coverage
{
/// Outcome of a planning query.
enum class PlanStatus
{
  kSolved,        //!< a path was found
  kNoPath,        //!< start and goal are valid but not connected through sensed traversable tiles
  kInvalidStart,  //!< the start is outside the grid or not traversable
  kInvalidGoal,   //!< the goal is outside the grid or not traversable
};

const char* toString(PlanStatus s);

/// What a query cost.
struct PlannerStats
{
  std::size_t expanded = 0;   //!< tiles expanded (their neighbours examined)
  std::size_t peak_held = 0;  //!< most tiles held at once in the planner's open/closed lists and paths
  double seconds = 0.0;       //!< wall time of the query [s]
};

/// A planned backtracking path.
struct PlanResult
{
  PlanStatus status = PlanStatus::kNoPath;
  /// Polyline vertices from start to goal (tile centres); empty unless solved. Consecutive vertices
  /// are joined by straight segments that a disc of the robot's radius sweeps clear of blocked tiles.
  std::vector<Tile> waypoints;
  double length = 0.0;  //!< polyline length [tiles]
  PlannerStats stats;

  bool solved() const { return status == PlanStatus::kSolved; }
};

/**
 * A planner for the path from a critical point back to the next backtracking point.
 *
 * It plans over the sensed tiles of M only: free and covered tiles are traversable, obstacle and
 * unknown ones are not. Moves are 8-connected with costs 1 and sqrt 2, and no diagonal step passes a
 * blocked orthogonal neighbour. Implementations are pluginlib plugins (planner_plugins.xml) and can
 * also be created without ROS by makePlanner() (planners.h).
 */
class BacktrackingPlanner
{
public:
  virtual ~BacktrackingPlanner() = default;
  BacktrackingPlanner(const BacktrackingPlanner&) = delete;
  BacktrackingPlanner& operator=(const BacktrackingPlanner&) = delete;

  /// The short name: "AStar", "AStarSPT", "DStarLite", "TWPS" or "TWPSAStar".
  virtual std::string name() const = 0;

  /// Plans from start to goal on the model as it is now.
  virtual PlanResult plan(const CoverageModel& model, const Tile& start, const Tile& goal) = 0;

  /// Drops whatever the planner keeps between queries (D* Lite's search); the next query starts afresh.
  virtual void reset() {}

protected:
  BacktrackingPlanner() = default;
};

}  // namespace online_coverage
