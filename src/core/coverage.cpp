#include <online_coverage/core/coverage.h>

#include <online_coverage/core/grid_search.h>

#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>

namespace online_coverage
{
const char* toString(Selection s) { return s == Selection::kEuclidean ? "euclidean" : "geodesic"; }

std::optional<Selection> parseSelection(const std::string& s)
{
  if (s == "euclidean")
    return Selection::kEuclidean;
  if (s == "geodesic")
    return Selection::kGeodesic;
  return std::nullopt;
}

OnlineCoverage::OnlineCoverage(CoverageModel& model, BacktrackingPlanner& planner, CoverageOptions options)
  : model_(model), planner_(planner), options_(options), list_(model, options.criterion)
{
  model_.addListener(this);
}

OnlineCoverage::~OnlineCoverage() { model_.removeListener(this); }

void OnlineCoverage::gridShifted(const GridShift& shift)
{
  if (shift.di == 0 && shift.dj == 0)
    return;
  auto move = [&](Tile& t) { t = shift.apply(t); };
  for (Region& r : regions_)
  {
    move(r.start);
    move(r.end);
    for (Tile& t : r.tiles)
      move(t);
  }
  for (Backtrack& b : backtracks_)
  {
    move(b.from);
    move(b.to);
    for (Tile& t : b.waypoints)
      move(t);
  }
  move(robot_);
}

void OnlineCoverage::start(const Tile& s)
{
  if (started())
    throw std::logic_error("coverage: start() called twice");
  if (model_.state(s) != TileState::kFree)
    throw std::invalid_argument("coverage: start tile (" + std::to_string(s.i) + ", " + std::to_string(s.j) + ") is " +
                                toString(model_.state(s)) + ", not free");
  robot_ = s;
  beginRegion();
  model_.markCovered(s);
  regions_.push_back({ 1, s, s, { s } });
}

void OnlineCoverage::beginRegion()
{
  if (options_.strategy == Strategy::kAdaptive)
    lane_order_ = lane_chooser_.choose(model_, robot_, options_.tuning);
}

std::optional<Tile> OnlineCoverage::nextMove() const
{
  if (options_.strategy == Strategy::kAdaptive)
    return adaptiveMove(model_, robot_, lane_order_, options_.tuning);
  // Algorithm 1: the first free neighbour in the order north, south, east, west.
  for (const Tile& d : kBoustrophedonOrder)
    if (model_.state(robot_ + d) == TileState::kFree)
      return robot_ + d;
  return std::nullopt;
}

std::optional<Tile> OnlineCoverage::nextBacktrackingPoint(bool& from_fallback)
{
  from_fallback = false;
  if (options_.strategy == Strategy::kAdaptive)
  {
    const std::size_t before = selector_.expanded();
    const auto choice = selector_.select(model_, list_, robot_, options_.fallback, options_.tuning);
    selection_expanded_ += selector_.expanded() - before;
    if (!choice)
      return std::nullopt;
    from_fallback = choice->from_fallback;
    return choice->target;
  }
  if (options_.selection == Selection::kGeodesic)
    return nearestByPath(from_fallback);
  if (auto v = list_.corners().nearest(robot_))
    return v;
  if (!options_.fallback)
    return std::nullopt;
  from_fallback = true;
  return list_.fallback().nearest(robot_);
}

std::optional<Tile> OnlineCoverage::nearestByPath(bool& from_fallback)
{
  // Dijkstra over the planners' graph from the critical point; the first corner point settled wins,
  // else (with the fallback) the first fallback tile settled. Ties: settle order, then tile index.
  const bool want_fallback = options_.fallback && !list_.fallback().empty();
  if (list_.corners().empty() && !want_fallback)
    return std::nullopt;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  selection_cost_.reset(model_.size());
  selection_closed_.reset(model_.size());
  const int s = model_.index(robot_);
  selection_cost_.set(s, 0.0);
  open.push({ 0.0, s });
  std::optional<Tile> first_fallback;
  while (!open.empty())
  {
    const auto [cost, u] = open.top();
    open.pop();
    if (selection_closed_.get(u) || cost > selection_cost_.get(u))
      continue;
    selection_closed_.set(u, 1);
    ++selection_expanded_;
    if (list_.corners().contains(u))
      return model_.tileAt(u);
    if (want_fallback && !first_fallback && list_.fallback().contains(u))
    {
      first_fallback = model_.tileAt(u);
      if (list_.corners().empty())
        break;
    }
    const Tile ut = model_.tileAt(u);
    for (const Tile& d : kNeighbourOffsets)
    {
      if (!canStep(model_, ut, d))
        continue;
      const int v = model_.index(ut + d);
      const double nc = cost + stepCost(d);
      if (nc < selection_cost_.get(v))
      {
        selection_cost_.set(v, nc);
        open.push({ nc, v });
      }
    }
  }
  if (first_fallback)
    from_fallback = true;
  return first_fallback;
}

CoverageStep OnlineCoverage::step()
{
  if (!started())
    throw std::logic_error("coverage: step() before start()");
  CoverageStep out;
  out.from = robot_;
  if (complete_)
  {
    out.type = StepType::kComplete;
    out.to = robot_;
    return out;
  }
  if (!pending_lead_.empty())
  {
    // Reopened after a redirect or an abandoned backtrack had ended the coverage away from E_i: the robot is at the
    // lead's end, so no move from E_i; the next backtrack starts there, with the lead as its first part.
    const std::vector<Tile> lead = std::move(pending_lead_);
    pending_lead_.clear();
    detection_work_ += list_.update();
    return backtrackFrom(lead.back(), lead);
  }

  if (const std::optional<Tile> next = nextMove())
  {
    const Tile n = *next;
    const Tile d{ n.i - robot_.i, n.j - robot_.j };
    model_.markCovered(n);
    robot_ = n;
    heading_ = std::atan2(d.j, d.i);
    Region& region = regions_.back();
    region.tiles.push_back(n);
    region.end = n;
    ++bm_steps_;
    out.type = StepType::kMove;
    out.to = n;
    out.heading = heading_;
    return out;
  }

  // A critical point: bring the backtracking list up to date (incrementally) and pick the next start.
  detection_work_ += list_.update();
  return backtrackFrom(robot_, {});
}

std::optional<Tile> OnlineCoverage::stepOff(const Tile& origin, const std::vector<Tile>& prefix) const
{
  // A covered neighbour first (the covered tiles are the ones known connected), then the way the robot came.
  for (const Tile& d : kNeighbourOffsets)
    if (canStep(model_, origin, d) && model_.state(origin + d) == TileState::kCovered)
      return origin + d;
  for (auto it = prefix.rbegin(); it != prefix.rend(); ++it)
    if (*it != origin && model_.traversable(*it))
      return *it;
  for (const Tile& d : kNeighbourOffsets)
    if (canStep(model_, origin, d))
      return origin + d;
  return std::nullopt;
}

CoverageStep OnlineCoverage::backtrackFrom(const Tile& origin, const std::vector<Tile>& prefix)
{
  CoverageStep out;
  out.from = robot_;
  const Tile critical = robot_;
  robot_ = origin;
  // The robot may stand on a tile that the sensing has just made an obstacle (range noise in front of a wall, a
  // person at its side): no plan starts there, and every target would be dropped as unreachable, ending the
  // coverage early. Plan from the tile it steps off to instead: a traversable neighbour, or the last traversable
  // tile it came over.
  Tile from = origin;
  std::vector<Tile> lead = prefix;
  if (!model_.traversable(origin))
    if (const std::optional<Tile> off = stepOff(origin, prefix))
    {
      if (lead.empty() || lead.back() != origin)
        lead.push_back(origin);
      lead.push_back(*off);
      from = *off;
    }
  while (true)
  {
    bool from_fallback = false;
    const std::optional<Tile> target = nextBacktrackingPoint(from_fallback);
    if (!target)
    {
      // The record ends at E_i; where the robot went since is kept for a reopened completion (step()).
      pending_lead_.clear();
      if (!lead.empty() || from != critical)
      {
        pending_lead_ = lead;
        if (pending_lead_.empty() || pending_lead_.front() != critical)
          pending_lead_.insert(pending_lead_.begin(), critical);
        if (pending_lead_.back() != from)
          pending_lead_.push_back(from);
      }
      robot_ = critical;
      complete_ = true;
      out.type = StepType::kComplete;
      out.to = robot_;
      out.heading = heading_;
      return out;
    }
    PlanResult plan = planner_.plan(model_, from, *target);
    if (!plan.solved())
    {
      ++unreachable_points_;
      list_.discard(*target);
      continue;
    }
    if (from_fallback)
      ++fallback_points_;
    Backtrack bt;
    bt.from = critical;
    bt.to = *target;
    bt.waypoints = lead;
    for (const Tile& t : plan.waypoints)
      if (bt.waypoints.empty() || bt.waypoints.back() != t)
        bt.waypoints.push_back(t);
    bt.length = polylineLength(bt.waypoints);
    bt.stats = plan.stats;
    bt.fallback = from_fallback;
    if (bt.waypoints.size() >= 2)
    {
      const Tile& a = bt.waypoints[bt.waypoints.size() - 2];
      const Tile& b = bt.waypoints.back();
      heading_ = std::atan2(b.j - a.j, b.i - a.i);
    }
    return arriveAt(std::move(bt), out.from);
  }
}

CoverageStep OnlineCoverage::arriveAt(Backtrack bt, const Tile& from)
{
  robot_ = bt.to;
  backtracks_.push_back(std::move(bt));
  beginRegion();
  regions_.push_back({ static_cast<int>(regions_.size()) + 1, robot_, robot_, { robot_ } });
  CoverageStep out;
  out.type = StepType::kBacktrack;
  out.from = from;
  out.to = robot_;
  out.heading = heading_;
  out.backtrack = &backtracks_.back();
  return out;
}

std::optional<Tile> OnlineCoverage::moveAt(const Tile& p, const Tile& behind) const
{
  if (options_.strategy == Strategy::kAdaptive)
    return adaptiveMove(model_, p, lane_order_, options_.tuning, behind);
  for (const Tile& d : kBoustrophedonOrder)
  {
    const Tile n = p + d;
    if (n != behind && model_.state(n) == TileState::kFree)
      return n;
  }
  return std::nullopt;
}

std::optional<Tile> OnlineCoverage::peekMove() const
{
  if (!started() || complete_ || !pending_lead_.empty())
    return std::nullopt;
  return nextMove();
}

bool OnlineCoverage::followingBacktrack() const
{
  return !backtracks_.empty() && regions_.size() == backtracks_.size() + 1 && regions_.back().tiles.size() == 1 &&
         robot_ == regions_.back().start && !complete_;
}

void OnlineCoverage::reopenCompletion()
{
  if (!started())
    return;
  complete_ = false;
}

std::size_t OnlineCoverage::reconsiderDropped() { return started() ? list_.reconsiderAll() : 0; }

Backtrack OnlineCoverage::popLastBacktrack(const char* caller)
{
  if (!followingBacktrack())
    throw std::logic_error(std::string("coverage: ") + caller + "() is only valid while following a backtrack");
  Backtrack previous = backtracks_.back();
  backtracks_.pop_back();
  regions_.pop_back();
  if (previous.fallback)
    --fallback_points_;
  robot_ = previous.from;
  return previous;
}

CoverageStep OnlineCoverage::dropTargetAndReselect(const Tile& target, const Tile& current,
                                                   const std::vector<Tile>& traveled)
{
  ++unreachable_points_;
  list_.discard(target);
  detection_work_ += list_.update();
  return backtrackFrom(current, traveled);
}

CoverageStep OnlineCoverage::abandonBacktrack(const Tile& current, const std::vector<Tile>& traveled)
{
  const Backtrack previous = popLastBacktrack("abandonBacktrack");
  return dropTargetAndReselect(previous.to, current, traveled);
}

CoverageStep OnlineCoverage::redirect(const Tile& current, const std::vector<Tile>& traveled)
{
  const Backtrack previous = popLastBacktrack("redirect");
  // Same target first: plan it directly; otherwise the usual selection, seen from the robot's tile.
  PlanResult plan = planner_.plan(model_, current, previous.to);
  if (plan.status == PlanStatus::kInvalidStart)
  {
    // The robot's own tile became an obstacle, not the target: choose again from where it steps off to.
    detection_work_ += list_.update();
    return backtrackFrom(current, traveled);
  }
  if (plan.solved())
  {
    Backtrack bt = previous;
    bt.waypoints = traveled;
    for (const Tile& t : plan.waypoints)
      if (bt.waypoints.empty() || bt.waypoints.back() != t)
        bt.waypoints.push_back(t);
    bt.length = polylineLength(bt.waypoints);
    bt.stats.expanded += plan.stats.expanded;
    bt.stats.peak_held = std::max(bt.stats.peak_held, plan.stats.peak_held);
    bt.stats.seconds += plan.stats.seconds;
    if (bt.fallback)
      ++fallback_points_;
    return arriveAt(std::move(bt), current);
  }
  return dropTargetAndReselect(previous.to, current, traveled);
}

std::vector<Tile> OnlineCoverage::fullPath() const
{
  std::vector<Tile> path;
  auto append = [&](const std::vector<Tile>& part) {
    for (const Tile& t : part)
      if (path.empty() || path.back() != t)
        path.push_back(t);
  };
  for (std::size_t k = 0; k < regions_.size(); ++k)
  {
    append(regions_[k].tiles);
    if (k < backtracks_.size())
      append(backtracks_[k].waypoints);
  }
  return path;
}

std::size_t countTurns(const std::vector<Tile>& path)
{
  std::size_t turns = 0;
  bool have_dir = false;
  long long di = 0, dj = 0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const long long ei = path[k].i - path[k - 1].i, ej = path[k].j - path[k - 1].j;
    if (ei == 0 && ej == 0)
      continue;
    if (have_dir)
    {
      const long long cross = di * ej - dj * ei;
      const long long dot = di * ei + dj * ej;
      if (cross != 0 || dot < 0)
        ++turns;
    }
    di = ei;
    dj = ej;
    have_dir = true;
  }
  return turns;
}

}  // namespace online_coverage
