// The executor's backtracks (followed waypoint by waypoint, replanned when blocked), its failed tries (progress,
// retries, unreachable tiles offered again) and the completion.
#include <online_coverage/core/executor.h>

#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/run.h>

#include "executor_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace online_coverage
{
using namespace executor_detail;  // NOLINT(google-build-using-namespace): the executor's own helpers

void CoverageExecutor::beginBacktrack(const CoverageStep& step, const Eigen::Vector2d& robot, double now)
{
  phase_ = Phase::kBacktrack;
  try_key_ = step.to;
  failed_tries_ = 0;
  join_.clear();
  expected_.clear();
  for (const Tile& d : kBoustrophedonOrder)
    if (model_.contains(step.to + d) && model_.state(step.to + d) == TileState::kFree)
      expected_.push_back(model_.index(step.to + d));
  const std::vector<Tile>& wps = step.backtrack->waypoints;
  // After a redirect the path starts with what was already traveled: continue from its last vertex.
  std::size_t first = traveled_.empty() ? 0 : std::min(traveled_.size() - 1, wps.size() - 1);
  if (traveled_.empty())
  {
    // A path that does not start at the robot: the engine went on from where the robot is after a reopened
    // completion, and the path begins with the way the robot went since E_i (its lead). Follow it from the vertex
    // nearest the robot, never straight to E_i (ipa_intel_map: a 15 m leg through the clutter, 17 wall contacts).
    if ((model_.tileCenter(wps.front()) - robot).norm() > model_.tileSize())
    {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < wps.size(); ++k)
        if (const double d = (model_.tileCenter(wps[k]) - robot).norm(); d < best)
        {
          best = d;
          first = k;
        }
    }
    traveled_.assign(wps.begin(), wps.begin() + static_cast<long>(first) + 1);
  }
  waypoints_.clear();
  for (std::size_t k = first; k < wps.size(); ++k)
    waypoints_.push_back(model_.tileCenter(wps[k]));
  waypoint_ = 0;
  // Skip the first vertex (where the robot is) when the way to the second is clear from here.
  if (waypoints_.size() >= 2)
  {
    if ((robot - waypoints_[0]).norm() <= model_.tileSize() && discClear(model_, robot, waypoints_[1]))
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
  Eigen::Vector2d a = model_.tileCenter(traveled_.back());
  for (std::size_t k = waypoint_; k < waypoints_.size(); ++k)
  {
    if (!discClear(model_, a, waypoints_[k]))
      return false;
    a = waypoints_[k];
  }
  return true;
}

bool CoverageExecutor::nextLegClear(const Eigen::Vector2d& robot) const
{
  // A waypoint taken as reached within the tolerance, short of it: the robot then drives straight from where it
  // stands to the next one, which may cut the corner the waypoint was there to go round (a wall contact after a
  // cleared wait, on person_loop_room). Take it only when that straight leg is clear for the disc; otherwise
  // drive on to the waypoint itself (the base's own success still counts: it plans its own path).
  if (waypoint_ + 1 >= waypoints_.size() ||
      (robot - goal_->position).norm() <= kOnWaypoint * model_.tileSize() + kArrivalSlack)
    return true;
  return discClear(model_, robot, waypoints_[waypoint_ + 1]);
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
  if (!arrived && (robot - goal_->position).norm() <= options_.goal_tolerance + kArrivalSlack && nextLegClear(robot))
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
  // Free tiles left: covered tiles the execution marked blocked to replan around something in the way go back now,
  // not at the end, and the backtracking points the engine dropped while the way to them was blocked come back
  // (one may be the only way on: a doorway where a return stopped the robot; fcpp_basement's run completed with 133
  // free tiles behind such a door). Then the coverage goes on, at most max_reoffers times.
  if (model_.count(TileState::kFree) > 0 && final_releases_ < options_.max_reoffers)
  {
    const std::size_t held = borrowed_.size();
    releaseBorrowed(true);
    const std::size_t given_back = held - borrowed_.size();
    const std::size_t points = engine_.reconsiderDropped();
    if (given_back > 0 || points > 0)
    {
      ++final_releases_;
      engine_.reopenCompletion();
      goal_.reset();
      event("before completing: " + std::to_string(given_back) + " blocked tiles given back, " +
            std::to_string(points) + " dropped backtracking points reconsidered: covering the free tiles left");
      return;
    }
  }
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
  std::vector<int> vanished_free;  // tiles given up by noteVanished that sensing shows free again
  for (; journal_cursor_ < journal.size(); ++journal_cursor_)
  {
    const TileChange& c = journal[journal_cursor_];
    if (c.after == TileState::kFree && suppressed(c.index))
      vanished_free.push_back(c.index);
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
  // Marked after the cursor, so that the next call sees these marks as before (the coverage's own, skipped).
  for (const int idx : vanished_free)
    model_.markUnreachable(model_.tileAt(idx));
}

void CoverageExecutor::noteVanished()
{
  // Arrived at the backtrack's target and about to leave again without a single move: the free tiles it was selected
  // for are gone. Obstacles now, they were wall tiles the mapping saw free from afar (or something stood there).
  for (const int idx : expected_)
  {
    if (model_.stateAt(idx) != TileState::kObstacle)
      continue;
    ++stats_.vanished_on_arrival;
    if (++vanished_[idx] == options_.max_vanished)
    {
      // Given up: no re-offer opens it again (both re-offer paths stop at max_reoffers), and reofferOnSensing marks
      // it unreachable whenever sensing shows it free.
      reoffers_[idx] = std::max(reoffers_[idx], options_.max_reoffers);
      ++stats_.vanished_given_up;
      event("tile " + tileText(model_.tileAt(idx)) + " was an obstacle on " + std::to_string(options_.max_vanished) +
            " arrivals beside it after being seen free: no longer selected (marked unreachable when seen free)");
    }
  }
  expected_.clear();
}

bool CoverageExecutor::suppressed(int index) const
{
  const auto it = vanished_.find(index);
  return it != vanished_.end() && it->second >= options_.max_vanished;
}

}  // namespace online_coverage
