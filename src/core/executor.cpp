#include <online_coverage/core/executor.h>

#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/run.h>

#include "executor_detail.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace online_coverage
{
using namespace executor_detail;  // NOLINT(google-build-using-namespace): this file's own helpers

const char* toString(MotionOutcome o)
{
  switch (o)
  {
    case MotionOutcome::kSucceeded:
      return "succeeded";
    case MotionOutcome::kAborted:
      return "aborted";
    case MotionOutcome::kRejected:
      return "rejected";
    case MotionOutcome::kPreempted:
      return "preempted";
  }
  return "invalid";
}

const char* toString(ExecutionState s)
{
  switch (s)
  {
    case ExecutionState::kWaiting:
      return "waiting";
    case ExecutionState::kExploring:
      return "exploring";
    case ExecutionState::kBacktracking:
      return "backtracking";
    case ExecutionState::kPaused:
      return "paused";
    case ExecutionState::kStopped:
      return "stopped";
    case ExecutionState::kComplete:
      return "complete";
  }
  return "invalid";
}

const char* toString(MotionGoal::Kind k)
{
  switch (k)
  {
    case MotionGoal::Kind::kLane:
      return "lane";
    case MotionGoal::Kind::kWaypoint:
      return "waypoint";
    case MotionGoal::Kind::kJoin:
      return "join";
  }
  return "invalid";
}

void ExecutorOptions::validate(double tile_size) const
{
  auto bad = [](const std::string& name, double value, const std::string& why) {
    std::ostringstream s;
    s << name << " = " << value << ": " << why;
    throw std::invalid_argument(s.str());
  };
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius))
    bad("robot_radius", robot_radius, "must be a positive number");
  if (!(goal_tolerance > 0.0) || !(goal_tolerance <= tile_size + 1e-12))
    bad("goal_tolerance", goal_tolerance,
        "must be > 0 and at most one tile (" + std::to_string(tile_size) + " m); use <= robot_radius so that "
        "arriving at a tile means having swept its centre");
  if (!(progress_timeout > 0.0) || !std::isfinite(progress_timeout))
    bad("progress_timeout", progress_timeout, "must be a positive number of seconds");
  if (attempts < 1)
    bad("attempts", attempts, "must be at least 1");
  if (max_reoffers < 0)
    bad("max_reoffers", max_reoffers, "must be >= 0");
  if (max_lane_tiles < 1)
    bad("max_lane_tiles", static_cast<double>(max_lane_tiles), "must be at least 1");
  if (!(wait_for_clear >= 0.0) || !std::isfinite(wait_for_clear))
    bad("wait_for_clear", wait_for_clear, "must be a finite number of seconds >= 0");
  if (!(lookahead > 0.0) || !std::isfinite(lookahead))
    bad("lookahead", lookahead, "must be a positive number of metres");
  if (!(clearance >= 0.0) || !std::isfinite(clearance))
    bad("clearance", clearance, "must be a finite number of metres >= 0");
  if (max_redirects < 0)
    bad("max_redirects", max_redirects, "must be >= 0");
}

CoverageExecutor::CoverageExecutor(CoverageModel& model, OnlineCoverage& engine, BacktrackingPlanner& planner,
                                   ExecutorOptions options)
  : model_(model), engine_(engine), planner_(planner), options_(options)
{
  options_.validate(model_.tileSize());
  journal_cursor_ = model_.journal().size();
  model_.addListener(this);
}

CoverageExecutor::~CoverageExecutor() { model_.removeListener(this); }

void CoverageExecutor::gridShifted(const GridShift& shift)
{
  if (try_key_)
    try_key_ = shift.apply(*try_key_);
  if (joined_)
    joined_ = shift.apply(*joined_);
  for (Tile& t : traveled_)
    t = shift.apply(t);
  std::unordered_map<int, int> reoffers;
  reoffers.reserve(reoffers_.size());
  for (const auto& [index, count] : reoffers_)
    reoffers.emplace(shift.applyIndex(index), count);
  reoffers_.swap(reoffers);
  auto shiftKeys = [&](auto& m) {
    std::decay_t<decltype(m)> out;
    out.reserve(m.size());
    for (const auto& [index, v] : m)
      out.emplace(shift.applyIndex(index), v);
    m.swap(out);
  };
  shiftKeys(appeared_);
  shiftKeys(waited_);
  shiftKeys(borrowed_);
  shiftKeys(redirected_);
  shiftKeys(given_up_);
  shiftKeys(gave_up_);
}

ExecutionState CoverageExecutor::state() const
{
  if (stopped_)
    return ExecutionState::kStopped;
  if (complete_)
    return ExecutionState::kComplete;
  if (paused_)
    return ExecutionState::kPaused;
  if (!engine_.started())
    return ExecutionState::kWaiting;
  return phase_ == Phase::kBacktrack ? ExecutionState::kBacktracking : ExecutionState::kExploring;
}

bool CoverageExecutor::takeCancel()
{
  const bool c = cancel_pending_;
  cancel_pending_ = false;
  return c;
}

void CoverageExecutor::event(const std::string& line) const
{
  if (on_event)
    on_event(line);
}

bool CoverageExecutor::pause(std::string& why)
{
  if (complete_ || stopped_)
  {
    why = std::string("cannot pause: the coverage is ") + (complete_ ? "complete" : "stopped");
    return false;
  }
  if (paused_)
  {
    why = "already paused";
    return false;
  }
  paused_ = true;
  if (goal_)
    cancel_pending_ = true;
  held_ = goal_;
  goal_.reset();
  why = "paused: goal cancelled, coverage state kept";
  return true;
}

bool CoverageExecutor::resume(double now, std::string& why)
{
  if (!paused_)
  {
    why = std::string("cannot resume: not paused (") + toString(state()) + ")";
    return false;
  }
  paused_ = false;
  if (held_)
  {
    MotionGoal g = *held_;
    held_.reset();
    issue(g.kind, g.position, g.yaw, g.path, now);
    goal_->attempt = g.attempt;
    goal_->aim = g.aim;
  }
  last_progress_ = now;
  why = "resumed";
  return true;
}

bool CoverageExecutor::stop(std::string& why)
{
  if (stopped_ || complete_)
  {
    why = std::string("cannot stop: the coverage is already ") + (complete_ ? "complete" : "stopped");
    return false;
  }
  stopped_ = true;
  if (goal_ || held_)
    cancel_pending_ = true;
  goal_.reset();
  held_.reset();
  why = "stopped: goal cancelled; ~reset starts a new coverage";
  return true;
}

void CoverageExecutor::reportOutcome(std::uint64_t goal_id, MotionOutcome outcome, double /*now*/)
{
  switch (outcome)
  {
    case MotionOutcome::kSucceeded:
      ++stats_.succeeded;
      break;
    case MotionOutcome::kAborted:
      ++stats_.aborted;
      break;
    case MotionOutcome::kRejected:
      ++stats_.rejected;
      break;
    case MotionOutcome::kPreempted:
      ++stats_.preempted;
      break;
  }
  if (goal_ && goal_->id == goal_id)
    pending_ = std::make_pair(goal_id, outcome);  // handled at the next update, after the poses so far
}

void CoverageExecutor::issue(MotionGoal::Kind kind, const Eigen::Vector2d& position, double yaw,
                             std::vector<Eigen::Vector2d> path, double now, bool retry)
{
  MotionGoal g;
  g.id = next_id_++;
  g.kind = kind;
  g.position = position;
  g.aim = position;
  g.yaw = yaw;
  g.path = std::move(path);
  g.attempt = retry && goal_ ? goal_->attempt + 1 : 1;
  goal_ = std::move(g);
  pending_.reset();
  success_since_.reset();
  ++stats_.goals_sent;
  best_distance_ = last_pose_ ? (*last_pose_ - position).norm() : 0.0;
  last_progress_ = now;
}

void CoverageExecutor::update(const Pose2D& pose, double now)
{
  const Eigen::Vector2d robot(pose.x, pose.y);
  if (!robot.allFinite() || !std::isfinite(now))
    return;
  const Eigen::Vector2d previous = last_pose_.value_or(robot);
  last_pose_ = robot;
  if (stopped_ || complete_)
    return;
  if (!engine_.started())
  {
    begin(pose, now);
    if (!engine_.started())
      return;
  }
  if (resume_pending_ && !paused_)
  {
    // A restored run: the robot's own tile is traversable whatever the map says of it yet (it stands there).
    const auto t = model_.worldToTile(robot);
    if (!t)
      return;
    if (!model_.traversable(*t))
      model_.observe(*t, Observation::kFree);
    if (!model_.traversable(*t))
      return;  // an obstacle tile under the robot: wait for sensing to clear it
    resume_pending_ = false;
    stats_.started_at = now;
    phase_ = Phase::kLane;
    goal_.reset();
    join_.clear();
    traveled_.clear();
    const CoverageStep step = engine_.resumeFrom(*t);
    event("resuming at tile " + tileText(*t) +
          (step.type == StepType::kComplete ? std::string(": nothing left to cover")
                                            : ": next region from " + tileText(step.to)));
    if (step.type == StepType::kBacktrack)
      beginBacktrack(step, robot, now);
    else
      finishOrReopen(now);
    return;
  }
  stats_.travelled += (robot - previous).norm();
  if (robot_path_.empty() || (robot - robot_path_.back()).norm() >= 0.25 * model_.tileSize())
    robot_path_.push_back(robot);
  reofferOnSensing();
  if (paused_)
    return;
  if (phase_ == Phase::kLane)
    creditSweep(previous, robot, now);
  if (watchAhead(robot, now))
    return;
  const auto t0 = WallClock::now();
  if (phase_ == Phase::kLane)
    updateLane(robot, now);
  else
    updateBacktrack(robot, now);
  if (replan_timing_ && !waitingForClear())
  {
    replan_timing_ = false;
    stats_.replan_seconds.push_back(secondsSince(t0));
  }
  if (goal_ && !paused_ && !stopped_ && !complete_)
    checkProgress(robot, now);
}

void CoverageExecutor::begin(const Pose2D& pose, double now)
{
  const auto t = model_.worldToTile({ pose.x, pose.y });
  if (!t || model_.state(*t) != TileState::kFree)
    return;  // waiting for a scan that shows the tile under the robot free
  engine_.start(*t);
  stats_.started_at = now;
  phase_ = Phase::kLane;
  robot_path_.push_back({ pose.x, pose.y });
  event("coverage started at tile " + tileText(*t));
}

void CoverageExecutor::creditSweep(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double now)
{
  // Step the loop onto every next tile whose centre the disc swept on the way from a to b. The loop's
  // next tile is re-read after each step, so a fast robot is credited for several tiles in one cycle.
  for (std::size_t k = 0; k < options_.max_lane_tiles; ++k)
  {
    const auto next = engine_.peekMove();
    if (!next || pointSegmentDistance(model_.tileCenter(*next), a, b) > options_.robot_radius + 1e-9)
      return;
    engine_.step();
    best_distance_ = goal_ ? (b - goal_->position).norm() : 0.0;
    last_progress_ = now;
  }
}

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

bool CoverageExecutor::needsJoin(const Eigen::Vector2d& robot, const Tile& from, const Tile& next, const Tile& end) const
{
  // The robot may drive straight to the lane's end if it is on the lane's line (close enough for its
  // disc to sweep the lane's centres) and the straight segment is clear for its disc.
  const Eigen::Vector2d a = model_.tileCenter(from);
  const Eigen::Vector2d b = model_.tileCenter(end);
  const Eigen::Vector2d u = (b - a).normalized();
  const Eigen::Vector2d v = robot - a;
  const double along = v.dot(u);
  const double cross = std::abs(v.x() * u.y() - v.y() * u.x());
  const Eigen::Vector2d p = (robot - model_.origin()) / model_.tileSize();
  const Eigen::Vector2d q = (b - model_.origin()) / model_.tileSize();
  // Past the loop's next tile on the lane's line (the robot came there another way: it stopped for an obstacle, or
  // was pushed): driving on to the end would never sweep that tile, and the lane would wait for it forever.
  if (along > (model_.tileCenter(next) - a).dot(u) + options_.robot_radius)
    return true;
  if (joined_ && *joined_ == from)
    return false;  // just came back to this tile: go on from wherever the base stopped
  if (cross > options_.robot_radius + 1e-9 || along < -options_.robot_radius)
    return true;
  return !segmentClear(model_, p, q, kRobotRadiusInTiles);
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
  const Eigen::Vector2d target = model_.tileCenter(to);
  const Eigen::Vector2d p = (robot - model_.origin()) / model_.tileSize();
  const Eigen::Vector2d q = (target - model_.origin()) / model_.tileSize();
  if ((robot - target).norm() > 1.5 * model_.tileSize() || !segmentClear(model_, p, q, kRobotRadiusInTiles))
  {
    const Tile origin = planningOrigin(robot);
    const PlanResult plan = planner_.plan(model_, origin, to);
    if (plan.solved())
    {
      for (std::size_t k = 0; k < plan.waypoints.size(); ++k)
        if (k > 0 || (robot - model_.tileCenter(plan.waypoints[k])).norm() > options_.goal_tolerance)
          join_.push_back(model_.tileCenter(plan.waypoints[k]));
      event("off the coverage: joining tile " + tileText(to) + " over " + std::to_string(join_.size()) + " waypoints");
    }
  }
  if (join_.empty())
    join_.push_back(target);
  std::vector<Eigen::Vector2d> path{ robot };
  path.insert(path.end(), join_.begin(), join_.end());
  const Eigen::Vector2d d = join_.front() - robot;
  issue(MotionGoal::Kind::kJoin, join_.front(), std::atan2(d.y(), d.x()), path, now);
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
      {
        if (!join_.empty())
          join_.erase(join_.begin());
        goal_.reset();
        if (join_.empty())
          joined_ = engine_.robot();
      }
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
    if ((robot - goal_->position).norm() > options_.goal_tolerance)
      return;
    if (!join_.empty())
      join_.erase(join_.begin());
    goal_.reset();
    if (join_.empty())
      joined_ = engine_.robot();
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

void CoverageExecutor::beginBacktrack(const CoverageStep& step, const Eigen::Vector2d& robot, double now)
{
  phase_ = Phase::kBacktrack;
  try_key_ = step.to;
  failed_tries_ = 0;
  join_.clear();
  const std::vector<Tile>& wps = step.backtrack->waypoints;
  // After a redirect the path starts with what was already traveled: continue from its last vertex.
  std::size_t first = traveled_.empty() ? 0 : std::min(traveled_.size() - 1, wps.size() - 1);
  if (traveled_.empty())
    traveled_.push_back(wps.front());
  waypoints_.clear();
  for (std::size_t k = first; k < wps.size(); ++k)
    waypoints_.push_back(model_.tileCenter(wps[k]));
  waypoint_ = 0;
  // Skip the first vertex (where the robot is) when the way to the second is clear from here.
  if (waypoints_.size() >= 2)
  {
    const Eigen::Vector2d p = (robot - model_.origin()) / model_.tileSize();
    const Eigen::Vector2d q = (waypoints_[1] - model_.origin()) / model_.tileSize();
    if ((robot - waypoints_[0]).norm() <= model_.tileSize() && segmentClear(model_, p, q, kRobotRadiusInTiles))
      waypoint_ = 1;
  }
  std::vector<Eigen::Vector2d> path{ robot };
  path.insert(path.end(), waypoints_.begin() + static_cast<long>(waypoint_), waypoints_.end());
  const Eigen::Vector2d d = waypoints_[waypoint_] - robot;
  issue(MotionGoal::Kind::kWaypoint, waypoints_[waypoint_], std::atan2(d.y(), d.x()), path, now);
}

bool CoverageExecutor::remainingBacktrackClear() const
{
  if (waypoints_.empty() || traveled_.empty())
    return true;
  auto units = [&](const Eigen::Vector2d& p) { Eigen::Vector2d q = (p - model_.origin()) / model_.tileSize(); return q; };
  Eigen::Vector2d a = units(model_.tileCenter(traveled_.back()));
  for (std::size_t k = waypoint_; k < waypoints_.size(); ++k)
  {
    const Eigen::Vector2d b = units(waypoints_[k]);
    if (!segmentClear(model_, a, b, kRobotRadiusInTiles))
      return false;
    a = b;
  }
  return true;
}

void CoverageExecutor::updateBacktrack(const Eigen::Vector2d& robot, double now)
{
  bool arrived = false;
  if (pending_ && goal_ && pending_->first == goal_->id)
  {
    const MotionOutcome o = pending_->second;
    pending_.reset();
    if (o != MotionOutcome::kSucceeded)
    {
      fail(std::string("goal ") + toString(o), now);
      return;
    }
    arrived = true;
  }
  if (!goal_)
    return;
  if (!arrived && (robot - goal_->position).norm() <= options_.goal_tolerance)
    arrived = true;
  if (arrived)
  {
    traveled_.push_back(model_.worldToTileUnchecked(waypoints_[waypoint_]));
    if (++waypoint_ >= waypoints_.size())
    {
      // At the next start: the lanes take over from here.
      phase_ = Phase::kLane;
      goal_.reset();
      traveled_.clear();
      waypoints_.clear();
      try_key_.reset();
      failed_tries_ = 0;
      updateLane(robot, now);
      return;
    }
    std::vector<Eigen::Vector2d> path{ robot };
    path.insert(path.end(), waypoints_.begin() + static_cast<long>(waypoint_), waypoints_.end());
    const Eigen::Vector2d d = waypoints_[waypoint_] - robot;
    issue(MotionGoal::Kind::kWaypoint, waypoints_[waypoint_], std::atan2(d.y(), d.x()), path, now);
    return;
  }
  if (!remainingBacktrackClear())
    redirectBacktrack(robot, now);
}

void CoverageExecutor::redirectBacktrack(const Eigen::Vector2d& robot, double now)
{
  // A bound on the replans of one target: the mapping may block a path and free it again each time the robot
  // comes close (a wall tile seen free from afar, a door frame), and every replan then drove the same way again.
  if (try_key_ && model_.contains(*try_key_) && ++redirected_[model_.index(*try_key_)] > options_.max_redirects)
  {
    ++stats_.redirect_give_ups;
    const Tile target = *try_key_;
    // The target itself is where the next region starts (a free tile): mark it too, or the selection picks it
    // again at once (the corridor run gave up on the same target every few seconds).
    std::vector<Tile> free_before;
    if (model_.markUnreachable(target))
    {
      ++stats_.unreachable_marked;
      given_up_[model_.index(target)] = 1;
    }
    for (const Tile& d : kBoustrophedonOrder)
      if (model_.contains(target + d) && model_.state(target + d) == TileState::kFree)
        free_before.push_back(target + d);
    // Given up already (max_reoffers + 1 times) and selected again: nothing is left that the robot can reach; the
    // coverage ends here, the target reported (blockedTiles) rather than tried forever.
    if (++gave_up_[model_.index(target)] > options_.max_reoffers + 1)
    {
      given_up_[model_.index(target)] = 1;
      event("the backtrack to tile " + tileText(target) + " was given up " + std::to_string(options_.max_reoffers + 1) +
            " times and selected again: ending the coverage");
      goal_.reset();
      join_.clear();
      cancel_pending_ = true;
      phase_ = Phase::kLane;
      traveled_.clear();
      waypoints_.clear();
      releaseBorrowed(true);
      complete_ = true;
      stats_.completed_at = now;
      return;
    }
    giveUp("the backtrack to tile " + tileText(target) + " was replanned " + std::to_string(options_.max_redirects) +
               " times without reaching it",
           now);
    for (const Tile& t : free_before)
      if (model_.contains(t) && model_.state(t) == TileState::kUnreachable)
        given_up_[model_.index(t)] = 1;
    return;
  }
  {
    const Tile current = planningOrigin(robot);
    std::vector<Tile> traveled = traveled_;
    if (traveled.back() != current)
      traveled.push_back(current);
    event("backtracking path blocked by new sensing: replanning from tile " + tileText(current));
    ++stats_.redirects;
    const CoverageStep step = engine_.redirect(current, traveled);
    traveled_ = traveled;
    if (step.type == StepType::kBacktrack)
      beginBacktrack(step, robot, now);
    else
    {
      phase_ = Phase::kLane;
      traveled_.clear();
      goal_.reset();
      finishOrReopen(now);
    }
  }
}

void CoverageExecutor::checkProgress(const Eigen::Vector2d& robot, double now)
{
  const double d = (robot - goal_->position).norm();
  const double step = std::min(0.05, 0.25 * model_.tileSize());
  if (d < best_distance_ - step)
  {
    best_distance_ = d;
    last_progress_ = now;
    return;
  }
  if (now - last_progress_ > options_.progress_timeout)
  {
    if (phase_ == Phase::kLane && goal_->kind == MotionGoal::Kind::kLane && !engine_.peekMove())
    {
      goal_.reset();  // the lane's end is covered already: the base stopped near it, which is arrival enough
      return;
    }
    ++stats_.timeouts;
    std::ostringstream why;
    why << "no progress towards the " << toString(goal_->kind) << " goal for " << options_.progress_timeout << " s";
    fail(why.str(), now);
  }
}

void CoverageExecutor::fail(const std::string& why, double now)
{
  ++stats_.failures;
  ++failed_tries_;
  if (failed_tries_ < options_.attempts && goal_)
  {
    ++stats_.retries;
    event(why + ": trying again (" + std::to_string(failed_tries_ + 1) + " of " + std::to_string(options_.attempts) +
          ")");
    MotionGoal g = *goal_;
    if (g.kind == MotionGoal::Kind::kLane)
    {
      const Tile end = model_.worldToTileUnchecked(g.aim);
      const Tile from = engine_.robot();
      const Tile d{ end.i == from.i ? 0 : (end.i > from.i ? 1 : -1), end.j == from.j ? 0 : (end.j > from.j ? 1 : -1) };
      g.position = laneGoalPoint(end, d);
    }
    const Eigen::Vector2d aim = g.aim;
    issue(g.kind, g.position, g.yaw, g.path, now, true);
    goal_->aim = aim;
    return;
  }
  giveUp(why, now);
}

void CoverageExecutor::giveUp(const std::string& why, double now)
{
  failed_tries_ = 0;
  goal_.reset();
  join_.clear();
  if (phase_ == Phase::kLane)
  {
    const auto next = engine_.peekMove();
    try_key_.reset();
    if (next && model_.markUnreachable(*next))
    {
      ++stats_.unreachable_marked;
      event(why + ": tile " + tileText(*next) + " marked unreachable");
    }
    return;
  }
  // A backtrack: its target's free neighbours are what it was for.
  const Tile target = try_key_.value_or(engine_.robot());
  std::size_t marked = 0;
  for (const Tile& d : kBoustrophedonOrder)
    if (model_.markUnreachable(target + d))
      ++marked;
  stats_.unreachable_marked += marked;
  ++stats_.abandoned;
  event(why + ": backtrack to " + tileText(target) + " given up, " + std::to_string(marked) +
        " tiles marked unreachable");
  const Eigen::Vector2d robot = last_pose_.value_or(model_.tileCenter(engine_.robot()));
  const Tile current = planningOrigin(robot);
  std::vector<Tile> traveled = traveled_;
  if (traveled.empty() || traveled.back() != current)
    traveled.push_back(current);
  const CoverageStep step = engine_.abandonBacktrack(current, traveled);
  traveled_ = traveled;
  if (step.type == StepType::kBacktrack)
    beginBacktrack(step, robot, now);
  else
  {
    phase_ = Phase::kLane;
    traveled_.clear();
    finishOrReopen(now);
  }
}

void CoverageExecutor::finishOrReopen(double now)
{
  // Obstacles that appeared on tiles seen free (a person standing, a chair): wait for them once, up to
  // wait_for_clear, before declaring the coverage complete; tiles they free are covered first.
  if (options_.wait_for_clear > 0.0 && !final_waited_ && anyAppearedBlocked())
  {
    if (!final_wait_since_)
    {
      final_wait_since_ = now;
      event("before completing: waiting up to " + std::to_string(options_.wait_for_clear) +
            " s for obstacles that appeared to leave");
    }
    if (now - *final_wait_since_ < options_.wait_for_clear)
    {
      engine_.reopenCompletion();
      goal_.reset();
      return;
    }
    final_waited_ = true;
  }
  final_wait_since_.reset();
  std::size_t reopened = 0;
  for (std::size_t k = 0; k < model_.size(); ++k)
  {
    const int idx = static_cast<int>(k);
    if (model_.stateAt(idx) != TileState::kUnreachable || reoffers_[idx] >= options_.max_reoffers)
      continue;
    ++reoffers_[idx];
    reopened += model_.reopen(model_.tileAt(idx)) ? 1 : 0;
  }
  if (reopened > 0)
  {
    stats_.reoffered += reopened;
    journal_cursor_ = model_.journal().size();
    engine_.reopenCompletion();
    event("before completing: " + std::to_string(reopened) + " unreachable tiles offered again");
    return;
  }
  // Free tiles still left are reachable only through unreachable ones: report them as unreachable too.
  if (model_.count(TileState::kUnreachable) > 0 && model_.count(TileState::kFree) > 0 && engine_.started())
  {
    const std::vector<std::uint8_t> reach = knownReachable(model_, engine_.regions().front().start);
    std::size_t behind = 0;
    for (std::size_t k = 0; k < reach.size(); ++k)
      if (reach[k] && model_.markUnreachable(model_.tileAt(static_cast<int>(k))))
        ++behind;
    stats_.unreachable_marked += behind;
    if (behind > 0)
      event(std::to_string(behind) + " free tiles behind unreachable ones reported unreachable");
  }
  releaseBorrowed(true);
  complete_ = true;
  goal_.reset();
  stats_.completed_at = now;
  event("coverage complete: " + std::to_string(model_.count(TileState::kCovered)) + " tiles covered, " +
        std::to_string(model_.count(TileState::kUnreachable)) + " unreachable" +
        (blockedTiles().empty() ? std::string() : ", " + std::to_string(blockedTiles().size()) + " blocked"));
}

void CoverageExecutor::reofferOnSensing()
{
  const auto& journal = model_.journal();
  for (; journal_cursor_ < journal.size(); ++journal_cursor_)
  {
    const TileChange& c = journal[journal_cursor_];
    if (borrowed_.count(c.index))
      continue;  // the execution's own mark (or its release)
    if (c.after == TileState::kObstacle && (c.before == TileState::kFree || c.before == TileState::kCovered) &&
        engine_.started())
      appeared_.emplace(c.index, 0.0);
    else if (c.after != TileState::kObstacle)
    {
      appeared_.erase(c.index);
      waited_.erase(c.index);
    }
    if (c.after == TileState::kCovered || c.after == TileState::kUnreachable || c.before == TileState::kUnreachable)
      continue;  // the coverage's own marks, not sensing
    const Tile t = model_.tileAt(c.index);
    for (const Tile& d : kNeighbourOffsets)
    {
      const Tile n = t + d;
      if (model_.state(n) != TileState::kUnreachable)
        continue;
      int& count = reoffers_[model_.index(n)];
      if (count >= options_.max_reoffers)
        continue;
      ++count;
      model_.reopen(n);
      ++stats_.reoffered;
      event("tile " + tileText(n) + " offered again: sensing changed its neighbourhood");
    }
  }
  journal_cursor_ = journal.size();
}

}  // namespace online_coverage
