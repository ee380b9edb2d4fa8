#include <online_coverage/core/dstar_lite.h>

#include <algorithm>

namespace online_coverage
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

// Edge cost of the 8-connected graph: both ends traversable, no corner cutting.
double edgeCost(const CoverageModel& m, const Tile& a, const Tile& d)
{
  if (!m.traversable(a) || !canStep(m, a, d))
    return kInf;
  return stepCost(d);
}

}  // namespace

void DStarLitePlanner::reset()
{
  model_ = nullptr;
  model_id_ = 0;
  model_epoch_ = 0;
  goal_ = -1;
  start_ = -1;
  last_start_ = -1;
  km_ = 0.0;
  journal_cursor_ = 0;
  open_ = {};
  open_count_ = 0;
  touched_ = 0;
}

DStarLitePlanner::Key DStarLitePlanner::calculateKey(int s) const
{
  const double m = std::min(g(s), rhs(s));
  return { m + octileDistance(model_->tileAt(start_), model_->tileAt(s)) + km_, m };
}

void DStarLitePlanner::updateVertex(int u)
{
  const bool queued = queued_key_.get(u).k1 >= 0.0;
  if (g(u) != rhs(u))
  {
    const Key k = calculateKey(u);
    if (!queued)
      ++open_count_;
    queued_key_.set(u, k);
    open_.push({ k, u });
  }
  else if (queued)
  {
    queued_key_.set(u, Key{ -1.0, -1.0 });
    --open_count_;
  }
}

void DStarLitePlanner::startSearch(const CoverageModel& model, const Tile& goal)
{
  model_ = &model;
  model_id_ = model.instanceId();
  model_epoch_ = model.layoutEpoch();
  const std::size_t n = model.size();
  g_.reset(n);
  rhs_.reset(n);
  queued_key_.reset(n);
  open_ = {};
  open_count_ = 0;
  km_ = 0.0;
  goal_ = model.index(goal);
  last_start_ = start_;
  journal_cursor_ = model.journal().size();
  rhs_.set(goal_, 0.0);
  touched_ = 1;
  updateVertex(goal_);
}

void DStarLitePlanner::computeShortestPath(PlannerStats& stats)
{
  const CoverageModel& m = *model_;
  auto setRhs = [&](int s, double v) {
    if (!rhs_.has(s) && !g_.has(s))
      ++touched_;
    rhs_.set(s, v);
  };
  auto bestSuccessor = [&](int s) {
    const Tile st = m.tileAt(s);
    double best = kInf;
    for (const Tile& d : kNeighbourOffsets)
    {
      const double c = edgeCost(m, st, d);
      if (c < kInf)
        best = std::min(best, c + g(m.index(st + d)));
    }
    return best;
  };
  while (true)
  {
    // Drop stale heap entries (lazy deletion).
    while (!open_.empty())
    {
      const Entry& top = open_.top();
      const Key live = queued_key_.get(top.index);
      if (live.k1 >= 0.0 && live.k1 == top.key.k1 && live.k2 == top.key.k2)
        break;
      open_.pop();
    }
    if (open_.empty())
      break;
    const Key start_key = calculateKey(start_);
    const Entry top = open_.top();
    if (!(top.key < start_key) && !(rhs(start_) > g(start_)))
      break;
    const int u = top.index;
    const Tile ut = m.tileAt(u);
    const Key k_new = calculateKey(u);
    stats.peak_held = std::max(stats.peak_held, touched_);
    if (top.key < k_new)
    {
      queued_key_.set(u, k_new);
      open_.push({ k_new, u });
      continue;
    }
    ++stats.expanded;
    if (g(u) > rhs(u))
    {
      if (!g_.has(u) && !rhs_.has(u))
        ++touched_;
      g_.set(u, rhs(u));
      queued_key_.set(u, Key{ -1.0, -1.0 });
      --open_count_;
      open_.pop();
      for (const Tile& d : kNeighbourOffsets)
      {
        const Tile st = ut + d;
        if (!m.contains(st))
          continue;
        const int s = m.index(st);
        // Predecessor s of u: the edge s -> u; costs are symmetric.
        const double c = edgeCost(m, ut, d);
        if (c == kInf || s == goal_)
          continue;
        if (c + g(u) < rhs(s))
        {
          setRhs(s, c + g(u));
          updateVertex(s);
        }
      }
    }
    else
    {
      // Underconsistent: raise u and repair the predecessors that relied on it, and u itself.
      const double g_old = g(u);
      g_.set(u, kInf);
      for (int k = -1; k < 8; ++k)
      {
        const Tile st = k < 0 ? ut : ut + kNeighbourOffsets[k];
        if (!m.contains(st))
          continue;
        const int s = m.index(st);
        if (s != goal_)
        {
          const double c = k < 0 ? 0.0 : edgeCost(m, ut, kNeighbourOffsets[k]);
          if (k < 0 || (c != kInf && rhs(s) == c + g_old))
            setRhs(s, bestSuccessor(s));
        }
        updateVertex(s);
      }
    }
  }
  stats.peak_held = std::max(stats.peak_held, touched_);
}

void DStarLitePlanner::rejected(PlanStatus status)
{
  if (status == PlanStatus::kInvalidGoal)
    reset();  // the search kept for that goal is of no use any more
}

void DStarLitePlanner::search(const CoverageModel& m, const Tile& start, const Tile& goal, PlanResult& result)
{
  const int s = m.index(start);
  // A grown grid (another layout epoch) renumbers every index the search holds: start afresh.
  last_reused_ = model_ == &m && model_id_ == m.instanceId() && model_epoch_ == m.layoutEpoch() &&
                 goal_ == m.index(goal) && start_ >= 0 && journal_cursor_ <= m.journal().size();
  if (!last_reused_)
  {
    start_ = s;
    startSearch(m, goal);
  }
  else
  {
    // Same goal: keep the search, move the start (km) and repair the edges that changed.
    km_ += octileDistance(m.tileAt(start_), start);
    start_ = s;
    const auto& journal = m.journal();
    for (; journal_cursor_ < journal.size(); ++journal_cursor_)
    {
      const TileChange& change = journal[journal_cursor_];
      if (isTraversable(change.before) == isTraversable(change.after))
        continue;
      const Tile c = m.tileAt(change.index);
      for (int k = -1; k < 8; ++k)
      {
        const Tile v = k < 0 ? c : c + kNeighbourOffsets[k];
        if (!m.contains(v))
          continue;
        const int vi = m.index(v);
        if (vi != goal_)
        {
          double best = kInf;
          for (const Tile& d : kNeighbourOffsets)
          {
            const double cost = edgeCost(m, v, d);
            if (cost < kInf)
              best = std::min(best, cost + g(m.index(v + d)));
          }
          if (!rhs_.has(vi) && !g_.has(vi))
            ++touched_;
          rhs_.set(vi, best);
        }
        updateVertex(vi);
      }
    }
  }
  computeShortestPath(result.stats);

  if (g(s) == kInf && rhs(s) == kInf)
  {
    result.status = PlanStatus::kNoPath;
    return;
  }
  // Follow the cheapest successor from the start to the goal.
  std::vector<Tile> path{ start };
  int cur = s;
  const std::size_t limit = m.size();
  while (cur != goal_ && path.size() <= limit)
  {
    const Tile ct = m.tileAt(cur);
    double best = kInf;
    int next = -1;
    for (const Tile& d : kNeighbourOffsets)
    {
      const double c = edgeCost(m, ct, d);
      if (c == kInf)
        continue;
      const int ni = m.index(ct + d);
      const double v = c + g(ni);
      if (v < best)
      {
        best = v;
        next = ni;
      }
    }
    if (next < 0 || best == kInf)
      break;
    cur = next;
    path.push_back(m.tileAt(cur));
  }
  if (cur != goal_)
  {
    result.status = PlanStatus::kNoPath;
    reset();
    return;
  }
  result.waypoints = std::move(path);
  result.length = polylineLength(result.waypoints);
  result.status = PlanStatus::kSolved;
}

}  // namespace online_coverage
