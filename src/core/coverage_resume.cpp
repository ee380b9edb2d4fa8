// OnlineCoverage's persistence: its progress for a run state, and the restore and resume from one (run_state.h).
#include <online_coverage/core/coverage.h>

#include <stdexcept>
#include <string>

namespace online_coverage
{
OnlineCoverage::Progress OnlineCoverage::progress() const
{
  Progress p;
  p.regions = regions_;
  p.backtracks = backtracks_;
  p.robot = robot_;
  p.heading = heading_;
  p.complete = complete_;
  p.boustrophedon_steps = bm_steps_;
  p.fallback_points = fallback_points_;
  p.unreachable_points = unreachable_points_;
  p.detection_work = detection_work_;
  p.selection_expanded = selection_expanded_;
  return p;
}

void OnlineCoverage::restore(const Progress& p)
{
  if (started())
    throw std::logic_error("coverage: restore() on an engine that has started");
  if (p.regions.empty())
    throw std::invalid_argument("coverage: restore() needs at least one region");
  auto check = [&](const Tile& t, const std::string& what) {
    if (!model_.contains(t))
      throw std::invalid_argument("coverage: restore(): " + what + " (" + std::to_string(t.i) + ", " +
                                  std::to_string(t.j) + ") lies outside the " + std::to_string(model_.cols()) + " x " +
                                  std::to_string(model_.rows()) + " tile grid");
  };
  check(p.robot, "the robot tile");
  for (const Region& r : p.regions)
  {
    check(r.start, "region " + std::to_string(r.index) + "'s start");
    check(r.end, "region " + std::to_string(r.index) + "'s end");
    for (const Tile& t : r.tiles)
      check(t, "a tile of region " + std::to_string(r.index));
  }
  for (const Backtrack& b : p.backtracks)
    for (const Tile& t : b.waypoints)
      check(t, "a backtrack waypoint");
  regions_ = p.regions;
  backtracks_ = p.backtracks;
  robot_ = p.robot;
  heading_ = p.heading;
  complete_ = p.complete;
  bm_steps_ = p.boustrophedon_steps;
  fallback_points_ = p.fallback_points;
  unreachable_points_ = p.unreachable_points;
  detection_work_ = p.detection_work;
  selection_expanded_ = p.selection_expanded;
  // Candidates dropped as unreachable before the save come back here; the planner drops them again.
  list_.update();
  beginRegion();  // the lane order is not saved: chosen again from what is sensed now
}

CoverageStep OnlineCoverage::resumeFrom(const Tile& current)
{
  if (!started())
    throw std::logic_error("coverage: resumeFrom() before start() or restore()");
  if (!model_.traversable(current))
    throw std::invalid_argument("coverage: resumeFrom(): the robot's tile (" + std::to_string(current.i) + ", " +
                                std::to_string(current.j) + ") is " + toString(model_.state(current)) +
                                ", not free or covered (sense there first)");
  complete_ = false;
  pending_lead_.clear();  // the robot's pose says where it is
  detection_work_ += list_.update();
  robot_ = current;
  if (model_.state(current) == TileState::kFree)
  {
    // The robot stopped on a tile the saved state does not have covered (it moved on after the save): the
    // next region starts right here, after a backtrack of length 0. A backtrack to the saved area could also
    // fail: what the robot sensed after the save is lost, so the two may not be connected in M yet.
    Backtrack bt;
    bt.from = current;
    bt.to = current;
    bt.waypoints = { current };
    CoverageStep out = arriveAt(std::move(bt), current);  // the lane order chosen with current still free
    model_.markCovered(current);
    return out;
  }
  return backtrackFrom(current, {});
}

}  // namespace online_coverage
