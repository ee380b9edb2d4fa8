#include <online_coverage/core/astar.h>

#include <algorithm>
#include <queue>

namespace online_coverage
{
namespace
{
struct OpenNode
{
  double f;
  double g;
  int index;
};

// Min-heap order: smaller f first, then larger g, then smaller index.
struct OpenNodeAfter
{
  bool operator()(const OpenNode& a, const OpenNode& b) const
  {
    if (a.f != b.f)
      return a.f > b.f;
    if (a.g != b.g)
      return a.g < b.g;
    return a.index > b.index;
  }
};

}  // namespace

void AStarPlanner::search(const CoverageModel& m, const Tile& start, const Tile& goal, PlanResult& result)
{
  const std::size_t n = m.size();
  g_.reset(n);
  parent_.reset(n);
  closed_.reset(n);
  const int s = m.index(start), t = m.index(goal);
  std::priority_queue<OpenNode, std::vector<OpenNode>, OpenNodeAfter> open;
  g_.set(s, 0.0);
  open.push({ octileDistance(start, goal), 0.0, s });
  std::size_t open_count = 1, closed_count = 0;
  bool found = false;
  while (!open.empty())
  {
    const OpenNode top = open.top();
    open.pop();
    if (closed_.get(top.index) || top.g > g_.get(top.index))
      continue;  // stale entry
    closed_.set(top.index, 1);
    --open_count;
    ++closed_count;
    ++result.stats.expanded;
    if (top.index == t)
    {
      found = true;
      break;
    }
    const Tile u = m.tileAt(top.index);
    for (const Tile& d : kNeighbourOffsets)
    {
      if (!canStep(m, u, d))
        continue;
      const Tile v = u + d;
      const int vi = m.index(v);
      if (closed_.get(vi))
        continue;
      const double ng = top.g + stepCost(d);
      if (ng < g_.get(vi))
      {
        if (!g_.has(vi))
          ++open_count;
        g_.set(vi, ng);
        parent_.set(vi, top.index);
        open.push({ ng + octileDistance(v, goal), ng, vi });
      }
    }
    result.stats.peak_held = std::max(result.stats.peak_held, open_count + closed_count);
  }
  result.stats.peak_held = std::max(result.stats.peak_held, open_count + closed_count);
  if (!found)
  {
    result.status = PlanStatus::kNoPath;
    return;
  }
  std::vector<Tile> path;
  for (int k = t; k != -1; k = (k == s) ? -1 : parent_.get(k))
    path.push_back(m.tileAt(k));
  std::reverse(path.begin(), path.end());
  result.waypoints = smooth_ ? smoothPath(m, path, kRobotRadiusInTiles) : std::move(path);
  result.length = polylineLength(result.waypoints);
  result.status = PlanStatus::kSolved;
}

}  // namespace online_coverage
