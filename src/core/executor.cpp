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
        "must be > 0 and at most one tile (" + std::to_string(tile_size) +
            " m); use <= robot_radius so that "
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
  if (max_vanished < 1)
    bad("max_vanished", max_vanished, "must be at least 1");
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

namespace
{
template <typename Map>
std::vector<ExecutionMemory::Count> countsOf(const Map& m, const CoverageModel& model)
{
  std::vector<std::pair<int, int>> sorted(m.begin(), m.end());
  std::sort(sorted.begin(), sorted.end());  // by index: by row, then column
  std::vector<ExecutionMemory::Count> out;
  out.reserve(sorted.size());
  for (const auto& [index, count] : sorted)
    if (count > 0)  // operator[] leaves zeros behind: they say nothing
      out.push_back({ model.tileAt(index), count });
  return out;
}
}  // namespace

ExecutionMemory CoverageExecutor::memory() const
{
  ExecutionMemory m;
  m.reoffers = countsOf(reoffers_, model_);
  m.redirected = countsOf(redirected_, model_);
  m.gave_up = countsOf(gave_up_, model_);
  m.vanished = countsOf(vanished_, model_);
  for (const ExecutionMemory::Count& c : countsOf(given_up_, model_))
    m.given_up.push_back(c.tile);
  std::vector<int> borrowed;
  borrowed.reserve(borrowed_.size());
  for (const auto& entry : borrowed_)
    borrowed.push_back(entry.first);
  std::sort(borrowed.begin(), borrowed.end());
  for (const int index : borrowed)
    m.borrowed.push_back({ model_.tileAt(index), borrowed_.at(index).before });
  m.final_releases = final_releases_;
  return m;
}

void CoverageExecutor::restoreMemory(const ExecutionMemory& memory)
{
  const auto take = [&](const std::vector<ExecutionMemory::Count>& from, std::unordered_map<int, int>& to) {
    to.clear();
    for (const ExecutionMemory::Count& c : from)
      if (model_.contains(c.tile) && c.count > 0)
        to[model_.index(c.tile)] = c.count;
  };
  take(memory.reoffers, reoffers_);
  take(memory.redirected, redirected_);
  take(memory.gave_up, gave_up_);
  take(memory.vanished, vanished_);
  given_up_.clear();
  for (const Tile& t : memory.given_up)
    if (model_.contains(t))
      given_up_[model_.index(t)] = 1;
  borrowed_.clear();
  for (const ExecutionMemory::Borrowed& b : memory.borrowed)
    if (model_.contains(b.tile) && model_.state(b.tile) == TileState::kObstacle)
      borrowed_[model_.index(b.tile)] = Borrowed{ b.before, 0 };
  final_releases_ = std::max(0, memory.final_releases);
}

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
  shiftKeys(vanished_);
  for (int& index : expected_)
    index = shift.applyIndex(index);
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
    expected_.clear();  // the region went on: the backtrack found what it was for
    best_distance_ = goal_ ? (b - goal_->position).norm() : 0.0;
    last_progress_ = now;
  }
}

}  // namespace online_coverage
