#include <online_coverage/core/twps.h>

#include <algorithm>
#include <deque>

namespace online_coverage
{
bool TWPSPlanner::greedyPass(const CoverageModel& m, const Tile& from, const Tile& to, std::vector<Tile>& pass,
                             const StampedArray<int>* stop, int* met, PlannerStats& stats)
{
  pass.assign(1, from);
  Tile cur = from;
  long long cur_d = squaredDistance(cur, to);
  while (cur != to)
  {
    ++stats.expanded;
    // Eq. 6: the legal neighbour with the smallest Euclidean distance to the target; ties to the first.
    int best = -1;
    long long best_d = 0;
    for (int k = 0; k < 8; ++k)
    {
      if (!canStep(m, cur, kNeighbourOffsets[k]))
        continue;
      const long long d = squaredDistance(cur + kNeighbourOffsets[k], to);
      if (best < 0 || d < best_d)
      {
        best = k;
        best_d = d;
      }
    }
    // A local minimum: no legal neighbour, or none strictly closer (which also rules out a revisit).
    if (best < 0 || best_d >= cur_d)
      return false;
    cur = cur + kNeighbourOffsets[best];
    cur_d = best_d;
    pass.push_back(cur);
    if (stop && met)
    {
      const int pos = stop->get(m.index(cur));
      if (pos >= 0)
      {
        *met = pos;
        return true;
      }
    }
  }
  return true;
}

bool TWPSPlanner::breadthFirst(const CoverageModel& m, const Tile& start, const Tile& goal, std::vector<Tile>& path,
                               PlannerStats& stats, std::size_t already_held)
{
  parent_.reset(m.size());
  const int s = m.index(start), t = m.index(goal);
  std::deque<int> queue{ s };
  parent_.set(s, s);
  std::size_t visited = 1;
  bool found = false;
  while (!queue.empty())
  {
    const int u = queue.front();
    queue.pop_front();
    ++stats.expanded;
    if (u == t)
    {
      found = true;
      break;
    }
    const Tile ut = m.tileAt(u);
    for (const Tile& d : kNeighbourOffsets)
    {
      if (!canStep(m, ut, d))
        continue;
      const int v = m.index(ut + d);
      if (parent_.has(v))
        continue;
      parent_.set(v, u);
      ++visited;
      queue.push_back(v);
    }
    stats.peak_held = std::max(stats.peak_held, already_held + visited);
  }
  stats.peak_held = std::max(stats.peak_held, already_held + visited);
  if (!found)
    return false;
  path.clear();
  for (int k = t;; k = parent_.get(k))
  {
    path.push_back(m.tileAt(k));
    if (k == s)
      break;
  }
  std::reverse(path.begin(), path.end());
  return true;
}

void TWPSPlanner::rejected(PlanStatus /*status*/) { outcome_ = Outcome::kNone; }

void TWPSPlanner::search(const CoverageModel& m, const Tile& start, const Tile& goal, PlanResult& result)
{
  outcome_ = Outcome::kNone;
  std::vector<Tile> path;
  std::vector<Tile> forward;
  if (greedyPass(m, start, goal, forward, nullptr, nullptr, result.stats))
  {
    outcome_ = Outcome::kForward;
    result.stats.peak_held = forward.size();
    path = std::move(forward);
  }
  else
  {
    // sourceList failed: mark its tiles, then the reverse pass (goalList) runs from the goal.
    forward_index_.reset(m.size());
    for (std::size_t k = 0; k < forward.size(); ++k)
      forward_index_.set(m.index(forward[k]), static_cast<int>(k));
    std::vector<Tile> reverse;
    int met = -1;
    const int goal_on_forward = forward_index_.get(m.index(goal));
    bool ok;
    if (goal_on_forward >= 0)
    {
      met = goal_on_forward;
      reverse.assign(1, goal);
      ok = true;
    }
    else
      ok = greedyPass(m, goal, start, reverse, &forward_index_, &met, result.stats);
    result.stats.peak_held = forward.size() + reverse.size();
    if (ok)
    {
      // Forward up to the meeting tile (the start itself when the reverse pass reached it), then the
      // reverse pass backwards; the meeting tile appears once.
      if (met < 0)
        met = 0;
      outcome_ = met == 0 && reverse.back() == start ? Outcome::kReverse : Outcome::kJoined;
      path.assign(forward.begin(), forward.begin() + met);
      path.insert(path.end(), reverse.rbegin(), reverse.rend());
    }
    else if (astar_fallback_)
    {
      PlanResult exact = astar_.plan(m, start, goal);
      result.stats.expanded += exact.stats.expanded;
      result.stats.peak_held =
          std::max(result.stats.peak_held, forward.size() + reverse.size() + exact.stats.peak_held);
      if (!exact.solved())
      {
        result.status = PlanStatus::kNoPath;
        return;
      }
      path = std::move(exact.waypoints);
      outcome_ = Outcome::kBreadthFirst;
    }
    else if (breadthFirst(m, start, goal, path, result.stats, forward.size() + reverse.size()))
      outcome_ = Outcome::kBreadthFirst;
    else
    {
      result.status = PlanStatus::kNoPath;
      return;
    }
  }
  result.waypoints = smoothPath(m, path, kRobotRadiusInTiles);
  result.length = polylineLength(result.waypoints);
  result.status = PlanStatus::kSolved;
}

}  // namespace online_coverage
