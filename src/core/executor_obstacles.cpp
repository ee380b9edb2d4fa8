// The executor in a changing world: the corridor watch ahead of the robot, the waits for an obstacle
// that appeared in the way, the replanning around it, the tiles borrowed for it and the blocked tiles reported.
#include <online_coverage/core/executor.h>

#include <online_coverage/core/grid_search.h>

#include "executor_detail.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace online_coverage
{
using namespace executor_detail;  // NOLINT(google-build-using-namespace): the executor's own helpers

void CoverageExecutor::observeScan(const Eigen::Vector2d& origin, std::vector<Eigen::Vector2d> ends,
                                   std::vector<std::uint8_t> hit, double now)
{
  if (!origin.allFinite() || ends.size() != hit.size())
    return;
  LiveScan scan;
  scan.origin = origin;
  scan.ends = std::move(ends);
  scan.hit = std::move(hit);
  scan.stamp = now;
  live_ = std::move(scan);
  releaseBorrowed(false);
}

std::vector<Eigen::Vector2d> CoverageExecutor::corridorHits(const Eigen::Vector2d& robot, const MotionGoal& goal) const
{
  std::vector<Eigen::Vector2d> found;
  if (!live_)
    return found;
  // The polyline ahead: to the goal, then on along the goal's path after it (a backtrack's next vertices).
  std::vector<Eigen::Vector2d> line{ robot, goal.position };
  for (std::size_t k = 0; k + 1 < goal.path.size(); ++k)
    if ((goal.path[k] - goal.position).norm() < 1e-9)
    {
      line.insert(line.end(), goal.path.begin() + static_cast<long>(k) + 1, goal.path.end());
      break;
    }
  // The disc's sweep plus a clearance, so that something walking in from the side is seen before it touches the
  // robot. Walls never count (see below), however close the path runs along them.
  const double half = options_.robot_radius + options_.clearance;
  double left = options_.lookahead;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments;
  for (std::size_t k = 0; k + 1 < line.size() && left > 0.0; ++k)
  {
    const Eigen::Vector2d a = line[k];
    Eigen::Vector2d b = line[k + 1];
    const double len = (b - a).norm();
    if (len < 1e-9)
      continue;
    if (len > left)
      b = a + (b - a) * (left / len);
    left -= len;
    segments.emplace_back(a, b);
  }
  if (segments.empty())
    return found;
  const Eigen::Vector2d heading = (segments.front().second - segments.front().first).normalized();
  for (std::size_t k = 0; k < live_->ends.size(); ++k)
  {
    if (!live_->hit[k])
      continue;
    const Eigen::Vector2d& p = live_->ends[k];
    if ((p - robot).dot(heading) <= 0.0)
      continue;  // beside or behind the robot: driving on does not sweep it
    // Something that moved in: a hit on a tile the model calls free or covered (sensing never makes a covered
    // tile an obstacle), or on one that turned into an obstacle during the run (a person coming closer). Hits on
    // other obstacle tiles (walls, the execution's own blocked marks) are the planners' business.
    // On a tile that became an obstacle only the disc's own sweep counts, not the clearance: the mapping may see
    // a wall tile free from afar before a beam hits the wall in it, and paths run a radius from walls.
    double widen = options_.clearance;
    if (const auto t = model_.worldToTile(p))
    {
      const TileState st = model_.state(*t);
      const int idx = model_.index(*t);
      if (st == TileState::kUnreachable ||
          (st == TileState::kObstacle && (!appeared_.count(idx) || waited_.count(idx))))
        continue;  // waited for already: the planners go around it now
      if (st == TileState::kObstacle)
        widen = -0.03 * options_.robot_radius;
      if (range_noise_ > 0.0 && nearWall(p, *t, 3.0 * range_noise_))
        continue;  // a wall's face, seen through the range noise
    }
    for (std::size_t s = 0; s < segments.size(); ++s)
    {
      const auto& [a, b] = segments[s];
      const Eigen::Vector2d ab = b - a;
      const double along = (p - a).dot(ab) / ab.squaredNorm();
      // Past the end of the path the robot stops: only its disc there counts, not the clearance.
      const double limit = s + 1 == segments.size() && along > 1.0 ? std::min(options_.robot_radius, half)
                                                                   : options_.robot_radius + widen;
      if (pointSegmentDistance(p, a, b) < limit)
      {
        found.push_back(p);
        break;
      }
    }
  }
  return found;
}

bool CoverageExecutor::nearWall(const Eigen::Vector2d& p, const Tile& t, double margin) const
{
  const double ts = model_.tileSize();
  const Eigen::Vector2d lo = model_.origin() + Eigen::Vector2d(t.i, t.j) * ts;  // the tile's lower corner
  const Eigen::Vector2d in = p - lo;                                            // p within the tile, [0, ts)
  const auto wall = [&](int di, int dj) {
    const Tile n{ t.i + di, t.j + dj };
    if (!model_.contains(n) || model_.state(n) != TileState::kObstacle)
      return false;
    return appeared_.count(model_.index(n)) == 0;  // there from the start: a wall, not something that came
  };
  return (in.x() < margin && wall(-1, 0)) || (ts - in.x() < margin && wall(1, 0)) || (in.y() < margin && wall(0, -1)) ||
         (ts - in.y() < margin && wall(0, 1));
}

bool CoverageExecutor::watchAhead(const Eigen::Vector2d& robot, double now)
{
  if (!live_)
    return false;
  if (!blocked_since_)
  {
    if (!goal_ || corridorHits(robot, *goal_).empty())
      return false;
    blocked_since_ = now;
    blocked_goal_ = goal_;
    blocked_progress_ = { last_progress_, best_distance_ };
    goal_.reset();
    pending_.reset();
    cancel_pending_ = true;
    ++stats_.obstacle_stops;
    std::ostringstream s;
    s << "obstacle in the way of the " << toString(blocked_goal_->kind) << " goal (" << blocked_goal_->position.x()
      << ", " << blocked_goal_->position.y() << "): stopped at (" << robot.x() << ", " << robot.y()
      << "), waiting up to " << options_.wait_for_clear << " s for it to leave";
    event(s.str());
  }
  const std::vector<Eigen::Vector2d> hits = corridorHits(robot, *blocked_goal_);
  if (hits.empty())
  {
    ++stats_.cleared_waits;
    std::ostringstream s;
    s << "the way is clear again after " << now - *blocked_since_ << " s: going on";
    event(s.str());
    const double stopped_at = *blocked_since_;
    blocked_since_.reset();
    const MotionGoal g = *blocked_goal_;
    blocked_goal_.reset();
    issue(g.kind, g.position, g.yaw, g.path, now);
    goal_->aim = g.aim;
    goal_->attempt = g.attempt;
    // The same goal goes on with its progress clock, the wait left out: a robot that makes no progress between
    // stops (a person passing again and again) still fails the try after progress_timeout, instead of standing
    // there for as long as the stops come more often than that.
    last_progress_ = blocked_progress_.first + (now - stopped_at);
    best_distance_ = blocked_progress_.second;
    return false;
  }
  if (now - *blocked_since_ < options_.wait_for_clear)
    return true;
  // Still blocked: plan around it. The tiles holding the hits are marked blocked (the map may call them covered:
  // a covered tile is never made an obstacle by sensing), then the lane or the backtrack is planned again.
  const auto t0 = WallClock::now();
  const std::size_t marked = borrow(hits, robot);
  // Hits on tiles the mapping has made obstacles already: the planners see those; no second wait at them.
  std::size_t known = 0;
  for (const Eigen::Vector2d& p : hits)
    if (const auto t = model_.worldToTile(p); t && model_.state(*t) == TileState::kObstacle)
    {
      ++known;
      waited_[model_.index(*t)] = 1;
    }
  ++stats_.obstacle_replans;
  const MotionGoal g = *blocked_goal_;
  blocked_goal_.reset();
  blocked_since_.reset();
  event("still blocked after " + std::to_string(options_.wait_for_clear) + " s: " + std::to_string(marked) +
        " tiles marked blocked, replanning");
  issue(g.kind, g.position, g.yaw, g.path, now);
  goal_->aim = g.aim;
  if (marked == 0 && known == 0)
    fail("blocked by an obstacle for " + std::to_string(options_.wait_for_clear) + " s", now);
  else if (phase_ == Phase::kBacktrack)
    redirectBacktrack(robot, now);
  else
  {
    goal_.reset();
    join_.clear();
    updateLane(robot, now);
  }
  stats_.replan_seconds.push_back(secondsSince(t0));
  return true;
}

std::size_t CoverageExecutor::borrow(const std::vector<Eigen::Vector2d>& hits, const Eigen::Vector2d& robot)
{
  const auto own = model_.worldToTile(robot);
  std::size_t marked = 0;
  for (const Eigen::Vector2d& p : hits)
  {
    const auto t = model_.worldToTile(p);
    if (!t || (own && *t == *own) || !model_.traversable(*t))
      continue;
    const int idx = model_.index(*t);
    Borrowed b;
    b.before = model_.state(*t);
    borrowed_.emplace(idx, b);
    model_.setState(*t, TileState::kObstacle);
    ++marked;
  }
  stats_.borrowed_tiles += marked;
  journal_cursor_ = model_.journal().size();
  return marked;
}

void CoverageExecutor::releaseBorrowed(bool all)
{
  if (borrowed_.empty())
    return;
  const double s = model_.tileSize();
  std::vector<int> released;
  for (auto& [idx, b] : borrowed_)
  {
    const Tile t = model_.tileAt(idx);
    // At completion a covered tile goes back to covered (the disc swept it; it stays counted), a free one
    // stays blocked (reported by blockedTiles()).
    bool clear = all && b.before == TileState::kCovered;
    if (!all && live_)
    {
      const Eigen::Vector2d c = model_.tileCenter(t);
      bool passed = false, hit_inside = false;
      for (std::size_t k = 0; k < live_->ends.size() && !hit_inside; ++k)
      {
        const Eigen::Vector2d& e = live_->ends[k];
        if (live_->hit[k] && (e - c).cwiseAbs().maxCoeff() <= 0.5 * s)
          hit_inside = true;
        else if (pointSegmentDistance(c, live_->origin, e) < 0.35 * s && (e - c).norm() > 0.75 * s)
          passed = true;
      }
      b.clear_scans = hit_inside ? 0 : b.clear_scans + (passed ? 1 : 0);
      clear = b.clear_scans >= 3;
    }
    if (!clear)
      continue;
    const TileState now_state = model_.state(t);
    if (now_state == TileState::kObstacle || (now_state == TileState::kFree && b.before == TileState::kCovered))
      model_.setState(t, b.before);
    released.push_back(idx);
  }
  for (const int idx : released)
    borrowed_.erase(idx);
  if (!released.empty())
  {
    journal_cursor_ = model_.journal().size();
    event(std::to_string(released.size()) + " blocked tiles given back: scans show them clear");
  }
}

bool CoverageExecutor::waitAtCut(const std::optional<Tile>& next, double now)
{
  // The lane would have gone straight on, but the tile ahead became an obstacle during the run: a person or
  // furniture in the way. Wait there (no goal) up to wait_for_clear for it to clear, once per blocking.
  if (options_.wait_for_clear <= 0.0 || !lane_direction_ || !engine_.started() || engine_.followingBacktrack())
  {
    lane_wait_since_.reset();
    return false;
  }
  const Tile ahead = engine_.robot() + *lane_direction_;
  const bool cut = model_.contains(ahead) && model_.state(ahead) == TileState::kObstacle &&
                   appeared_.count(model_.index(ahead)) && !waited_.count(model_.index(ahead)) && !bordersWall(ahead) &&
                   (!next || *next != ahead);
  if (!cut)
  {
    if (lane_wait_since_)
    {
      ++stats_.cleared_waits;
      std::ostringstream s;
      s << "the lane is free again after " << now - *lane_wait_since_ << " s: going on";
      event(s.str());
      lane_wait_since_.reset();
    }
    return false;
  }
  // Arrived at the cut first (the lane's goal was shortened to it).
  if (goal_ && goal_->kind == MotionGoal::Kind::kLane && last_pose_ &&
      (*last_pose_ - goal_->aim).norm() > options_.goal_tolerance)
    return false;
  if (!lane_wait_since_)
  {
    lane_wait_since_ = now;
    ++stats_.lane_waits;
    if (goal_)
      cancel_pending_ = true;
    goal_.reset();
    event("lane cut at tile " + tileText(ahead) + " by an obstacle that appeared: waiting up to " +
          std::to_string(options_.wait_for_clear) + " s");
  }
  if (now - *lane_wait_since_ < options_.wait_for_clear)
    return true;
  waited_[model_.index(ahead)] = 1;
  lane_wait_since_.reset();
  ++stats_.obstacle_replans;
  event("lane still cut at tile " + tileText(ahead) + ": the rest of it becomes a later region");
  replan_timing_ = true;  // update() times the step that follows
  return false;
}

bool CoverageExecutor::anyAppearedBlocked() const
{
  if (!borrowed_.empty())
    return true;
  for (const auto& [idx, when] : appeared_)
    if (model_.stateAt(idx) == TileState::kObstacle && (waited_.count(idx) || !bordersWall(model_.tileAt(idx))))
      return true;  // one the robot stopped for, or one away from the walls
  return false;
}

bool CoverageExecutor::bordersWall(const Tile& t) const
{
  // A tile next to an obstacle that was never seen free is most likely a wall tile that the mapping saw free from
  // afar before a beam hit the wall in it: not worth waiting for (it is still reported by blockedTiles()).
  for (const Tile& d : kNeighbourOffsets)
  {
    const Tile n = t + d;
    if (model_.contains(n) && model_.state(n) == TileState::kObstacle && !appeared_.count(model_.index(n)) &&
        !borrowed_.count(model_.index(n)))
      return true;
  }
  return false;
}

std::vector<Tile> CoverageExecutor::blockedTiles() const
{
  std::vector<int> indices;
  // Not the tiles next to a wall that the robot never stopped for: the mapping sees wall tiles free from afar before
  // a beam hits the wall in them (a static run reported them: 2 on u_trap in the nodelet, 30-60 on map1 and map6
  // at 120 beams). The same rule as for the wait before completion (anyAppearedBlocked).
  for (const auto& [idx, when] : appeared_)
    if (model_.stateAt(idx) == TileState::kObstacle && (waited_.count(idx) || !bordersWall(model_.tileAt(idx))))
      indices.push_back(idx);
  for (const auto& [idx, b] : borrowed_)
    if (b.before == TileState::kFree && model_.stateAt(idx) == TileState::kObstacle)
      indices.push_back(idx);
  for (const auto& [idx, one] : given_up_)
    if (model_.stateAt(idx) != TileState::kCovered || (complete_ && gave_up_.count(idx)))
      indices.push_back(idx);  // given up after replanning its backtrack max_redirects times
  std::sort(indices.begin(), indices.end());
  indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
  std::vector<Tile> tiles;
  for (const int idx : indices)
    tiles.push_back(model_.tileAt(idx));
  return tiles;
}

}  // namespace online_coverage
