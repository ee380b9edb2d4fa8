// The executor's lanes: the lane goal from the coverage loop's next move, the join back onto the coverage, the
// base's tolerance learnt at arrivals.
#include <online_coverage/core/executor.h>

#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/run.h>

#include "executor_detail.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace online_coverage
{
using namespace executor_detail;  // NOLINT(google-build-using-namespace): the executor's own helpers

CoverageExecutor::Lane CoverageExecutor::computeLane(const Tile& from, const Tile& next) const
{
  // The strategy's move rule (Algorithm 1 for `paper`) replayed on the model as it is now, with the lane's
  // own tiles counted as covered: the lane goes on while the next move is the one straight on.
  Lane lane{ next, next, { next.i - from.i, next.j - from.j } };
  if (!options_.continuous_lanes)
    return lane;
  Tile p = next;
  Tile behind = from;
  for (std::size_t k = 1; k < options_.max_lane_tiles; ++k)
  {
    const std::optional<Tile> choice = engine_.moveAt(p, behind);
    if (!choice || *choice != p + lane.direction)
      break;
    behind = p;
    p = *choice;
    lane.end = p;
  }
  return lane;
}

bool CoverageExecutor::needsJoin(const Eigen::Vector2d& robot, const Tile& from, const Tile& next,
                                 const Tile& end) const
{
  // The robot may drive straight to the lane's end if it is on the lane's line (close enough for its
  // disc to sweep the lane's centres) and the straight segment is clear for its disc.
  const Eigen::Vector2d a = model_.tileCenter(from);
  const Eigen::Vector2d b = model_.tileCenter(end);
  const Eigen::Vector2d u = (b - a).normalized();
  const Eigen::Vector2d v = robot - a;
  const double along = v.dot(u);
  const double cross = std::abs(v.x() * u.y() - v.y() * u.x());
  // Past the loop's next tile on the lane's line (the robot came there another way: it stopped for an obstacle, or
  // was pushed): driving on to the end would never sweep that tile, and the lane would wait for it forever.
  if (along > (model_.tileCenter(next) - a).dot(u) + options_.robot_radius + kArrivalSlack)
    return true;
  if (joined_ && *joined_ == from)
  {
    // Just came back to this tile. A base that said it arrived plans its own way on: go on from where it stopped.
    // Reached by distance, short of the centre, the robot would drive straight from where it stands, which may cut
    // the corner the join went round (a lane east from a tile entered from the south, beside a wall's end): only
    // when that is clear, or from the centre itself.
    if (joined_by_base_ || (robot - a).norm() <= kOnWaypoint * model_.tileSize() + kArrivalSlack)
      return false;
    return !discClear(model_, robot, b);
  }
  if (cross > options_.robot_radius + 1e-9 || along < -options_.robot_radius)
    return true;
  return !discClear(model_, robot, b);
}

Tile CoverageExecutor::planningOrigin(const Eigen::Vector2d& robot) const
{
  // The robot's own tile when the planners can start there; else the last tile it is known to have
  // reached on the coverage (the loop's tile, or the backtrack's last vertex).
  if (const auto t = model_.worldToTile(robot); t && model_.traversable(*t))
    return *t;
  if (phase_ == Phase::kBacktrack && !traveled_.empty())
    return traveled_.back();
  return engine_.robot();
}

void CoverageExecutor::planJoin(const Eigen::Vector2d& robot, const Tile& to, double now)
{
  join_.clear();
  // Back to the tile just joined, short of its centre (needsJoin): this time to the centre itself.
  precise_join_ = joined_ && *joined_ == to && !joined_by_base_;
  const Eigen::Vector2d target = model_.tileCenter(to);
  if ((robot - target).norm() > 1.5 * model_.tileSize() || !discClear(model_, robot, target))
  {
    const Tile origin = planningOrigin(robot);
    const PlanResult plan = planner_.plan(model_, origin, to);
    if (plan.solved())
    {
      for (std::size_t k = 0; k < plan.waypoints.size(); ++k)
        if (k > 0 || (robot - model_.tileCenter(plan.waypoints[k])).norm() > options_.goal_tolerance)
          join_.push_back(model_.tileCenter(plan.waypoints[k]));
      // A plan that ends where the robot stands is the tile's centre alone (below): after most backtracks the robot
      // arrives within goal_tolerance and is set on the lane's line first. That is no news (130 of the 200 INFO
      // lines of a map1 demo said "over 0 waypoints").
      if (!join_.empty())
        event("off the coverage: joining tile " + tileText(to) + " over " + std::to_string(join_.size()) +
              " waypoints");
    }
  }
  if (join_.empty())
    join_.push_back(target);
  std::vector<Eigen::Vector2d> path{ robot };
  path.insert(path.end(), join_.begin(), join_.end());
  const Eigen::Vector2d d = join_.front() - robot;
  issue(MotionGoal::Kind::kJoin, join_.front(), std::atan2(d.y(), d.x()), path, now);
}

void CoverageExecutor::joinWaypointReached(bool by_base)
{
  if (!join_.empty())
    join_.erase(join_.begin());
  goal_.reset();
  if (join_.empty())
  {
    joined_ = engine_.robot();
    joined_by_base_ = by_base;
    precise_join_ = false;
  }
}

void CoverageExecutor::updateLane(const Eigen::Vector2d& robot, double now)
{
  // Pending outcomes first: a success is an arrival, anything else a failed try.
  if (pending_ && goal_ && pending_->first == goal_->id)
  {
    const MotionOutcome o = pending_->second;
    pending_.reset();
    if (o == MotionOutcome::kSucceeded)
    {
      learnTolerance(robot);
      if (goal_->kind == MotionGoal::Kind::kJoin)
        joinWaypointReached(true);
      else
      {
        // The base says it arrived. If the lane is still the same and its next tile was not swept, the
        // robot stopped short of it (a base tolerance larger than the robot's radius) - after a grace
        // for the last poses to arrive.
        const auto next = engine_.peekMove();
        const bool same_lane = next && model_.tileCenter(computeLane(engine_.robot(), *next).end) == goal_->aim;
        if (same_lane && !success_since_)
        {
          success_since_ = now;
          pending_ = std::make_pair(goal_->id, o);
          return;
        }
        if (same_lane && now - *success_since_ < kSuccessGrace)
        {
          pending_ = std::make_pair(goal_->id, o);
          return;
        }
        success_since_.reset();
        if (same_lane)
        {
          ++stats_.stopped_short;
          fail("the base reported arrival but the robot stopped short of tile " + tileText(*next), now);
          return;
        }
        goal_.reset();  // the lane ended or changed: plan again below
      }
    }
    else
    {
      fail(std::string("goal ") + toString(o), now);
      return;
    }
  }
  // Joining the coverage: reach the join waypoints by distance.
  if (goal_ && goal_->kind == MotionGoal::Kind::kJoin)
  {
    const double tolerance =
        (precise_join_ ? kOnWaypoint * model_.tileSize() : options_.goal_tolerance) + kArrivalSlack;
    if ((robot - goal_->position).norm() > tolerance)
      return;
    joinWaypointReached(false);
  }
  if (!join_.empty())
  {
    std::vector<Eigen::Vector2d> path{ robot };
    path.insert(path.end(), join_.begin(), join_.end());
    const Eigen::Vector2d d = join_.front() - robot;
    issue(MotionGoal::Kind::kJoin, join_.front(), std::atan2(d.y(), d.x()), path, now);
    return;
  }

  const auto next = engine_.peekMove();
  if (waitAtCut(next, now))
    return;
  if (!next)
  {
    // A critical point: decide once the robot is there (by distance, or the base's word) and a scan
    // taken there is in the model.
    if (goal_ && goal_->kind == MotionGoal::Kind::kLane && (robot - goal_->aim).norm() > options_.goal_tolerance)
      return;
    goal_.reset();
    if (options_.wait_for_scan)
    {
      if (!critical_scans_)
        critical_scans_ = scans_;
      if (scans_ == *critical_scans_)
        return;
    }
    critical_scans_.reset();
    try_key_.reset();
    failed_tries_ = 0;
    noteVanished();
    const CoverageStep step = engine_.step();
    if (step.type == StepType::kBacktrack)
      beginBacktrack(step, robot, now);
    else if (step.type == StepType::kComplete)
      finishOrReopen(now);
    return;
  }
  critical_scans_.reset();
  if (!try_key_ || *try_key_ != *next)
  {
    try_key_ = *next;
    failed_tries_ = 0;
  }
  if (joined_ && *joined_ != engine_.robot())
    joined_.reset();
  const Tile from = engine_.robot();
  const Lane lane = computeLane(from, *next);
  const Eigen::Vector2d end = model_.tileCenter(lane.end);
  if (goal_ && goal_->kind == MotionGoal::Kind::kLane && goal_->aim == end)
    return;  // already on its way
  if (needsJoin(robot, from, lane.next, lane.end))
  {
    planJoin(robot, from, now);
    return;
  }
  const Eigen::Vector2d point = laneGoalPoint(lane.end, lane.direction);
  issue(MotionGoal::Kind::kLane, point, std::atan2(lane.direction.j, lane.direction.i), { robot, point }, now);
  goal_->aim = end;
  lane_direction_ = lane.direction;
}

void CoverageExecutor::learnTolerance(const Eigen::Vector2d& robot)
{
  if (!goal_)
    return;
  const double d = (robot - goal_->position).norm();
  if (d > options_.robot_radius && d < 2.0 * model_.tileSize() && d > stats_.base_tolerance)
  {
    stats_.base_tolerance = d;
    std::ostringstream s;
    s << "the base reports arrival up to " << d << " m from its goal (more than the robot's radius): lane goals "
      << "are placed that far past their last tile where there is room";
    event(s.str());
  }
}

Eigen::Vector2d CoverageExecutor::laneGoalPoint(const Tile& end, const Tile& direction) const
{
  const Eigen::Vector2d c = model_.tileCenter(end);
  if (stats_.base_tolerance <= options_.robot_radius)
    return c;
  const Eigen::Vector2d u(direction.i, direction.j);
  const double past = std::min(stats_.base_tolerance - 0.5 * options_.robot_radius, 0.95 * model_.tileSize());
  // The robot's disc at that point reaches into the tile past the end: it must be traversable, or the
  // base would refuse (or hit) a goal there.
  if (!model_.traversable(end + direction))
    return c;
  return c + u.normalized() * past;
}

}  // namespace online_coverage
