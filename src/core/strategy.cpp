#include <online_coverage/core/strategy.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

namespace online_coverage
{
const char* toString(Strategy s) { return s == Strategy::kPaper ? "paper" : "adaptive"; }

std::optional<Strategy> parseStrategy(const std::string& s)
{
  if (s == "paper")
    return Strategy::kPaper;
  if (s == "adaptive")
    return Strategy::kAdaptive;
  return std::nullopt;
}

const std::vector<std::string>& strategyNames()
{
  static const std::vector<std::string> names{ "adaptive", "paper" };
  return names;
}

namespace
{
/// Free tiles in a straight line from t (excluded) in direction d, up to limit.
int run(const CoverageModel& model, Tile t, const Tile& d, int limit)
{
  int n = 0;
  while (n < limit)
  {
    t = t + d;
    if (model.state(t) != TileState::kFree)
      break;
    ++n;
  }
  return n;
}

/// Flood fill over free tiles from `seeds`, never through `exclude`; false when it touches an unsensed tile
/// or exceeds `limit` tiles. `tiles` receives the visited free tiles (a small list: limit is small).
bool fillPocket(const CoverageModel& model, const std::vector<Tile>& seeds, const Tile& exclude, std::size_t limit,
                std::vector<Tile>& tiles, const std::optional<Tile>& also_covered = std::nullopt)
{
  tiles.clear();
  auto visited = [&](const Tile& t) { return std::find(tiles.begin(), tiles.end(), t) != tiles.end(); };
  for (const Tile& s : seeds)
    if (!visited(s))
      tiles.push_back(s);
  if (tiles.size() > limit)
    return false;
  for (std::size_t k = 0; k < tiles.size(); ++k)
  {
    const Tile t = tiles[k];
    for (const Tile& d : kBoustrophedonOrder)
    {
      const Tile n = t + d;
      if (n == exclude || n == also_covered)
        continue;
      const TileState s = model.state(n);
      if (s == TileState::kUnknown)
        return false;
      if (s != TileState::kFree || visited(n))
        continue;
      if (tiles.size() >= limit)
        return false;
      tiles.push_back(n);
    }
  }
  return true;
}

}  // namespace

LaneOrder chooseLaneOrder(const CoverageModel& model, const Tile& start, const AdaptiveTuning& tuning)
{
  LaneChooser chooser;
  return chooser.choose(model, start, tuning);
}

LaneOrder LaneChooser::choose(const CoverageModel& model, const Tile& start, const AdaptiveTuning& tuning)
{
  constexpr int kLimit = 4096;
  Tile seed = start;
  if (model.state(seed) != TileState::kFree)
  {
    const auto it = std::find_if(kBoustrophedonOrder.begin(), kBoustrophedonOrder.end(),
                                 [&](const Tile& d) { return model.state(start + d) == TileState::kFree; });
    if (it == kBoustrophedonOrder.end())
      return kNorthSouthLanes;
    seed = start + *it;
  }
  if (tuning.lane_fill_tiles > 0 && tuning.lane_fill_tiles >= tuning.lane_fill_min)
  {
    // The sensed free area around the seed, breadth first, and its lanes each way: a tile starts an east-west
    // run when its west neighbour is not in the area, a north-south run when its south neighbour is not.
    in_.reset(model.size());
    tiles_.assign(1, seed);
    in_.set(static_cast<std::size_t>(model.index(seed)), 1);
    for (std::size_t k = 0; k < tiles_.size() && tiles_.size() < tuning.lane_fill_tiles; ++k)
      for (const Tile& d : kBoustrophedonOrder)
      {
        const Tile n = tiles_[k] + d;
        if (model.state(n) != TileState::kFree || in_.has(static_cast<std::size_t>(model.index(n))))
          continue;
        in_.set(static_cast<std::size_t>(model.index(n)), 1);
        tiles_.push_back(n);
        if (tiles_.size() >= tuning.lane_fill_tiles)
          break;
      }
    if (tiles_.size() >= tuning.lane_fill_min)
    {
      const auto inside = [&](const Tile& t) {
        return model.contains(t) && in_.has(static_cast<std::size_t>(model.index(t)));
      };
      std::size_t ew_runs = 0, ns_runs = 0;
      for (const Tile& t : tiles_)
      {
        ew_runs += inside(t + Tile{ -1, 0 }) ? 0 : 1;
        ns_runs += inside(t + Tile{ 0, -1 }) ? 0 : 1;
      }
      return ew_runs < ns_runs ? kEastWestLanes : kNorthSouthLanes;
    }
  }
  const int ew = run(model, seed, { 1, 0 }, kLimit) + run(model, seed, { -1, 0 }, kLimit);
  const int ns = run(model, seed, { 0, 1 }, kLimit) + run(model, seed, { 0, -1 }, kLimit);
  return ew > tuning.lane_ratio * ns ? kEastWestLanes : kNorthSouthLanes;
}

std::optional<std::size_t> closedPocket(const CoverageModel& model, const Tile& from, const Tile& exclude,
                                        std::size_t limit)
{
  if (model.state(from) != TileState::kFree)
    return std::nullopt;
  std::vector<Tile> tiles;
  if (!fillPocket(model, { from }, exclude, limit, tiles))
    return std::nullopt;
  return tiles.size();
}

std::optional<Tile> adaptiveMove(const CoverageModel& model, const Tile& robot, const LaneOrder& order,
                                 const AdaptiveTuning& tuning, const std::optional<Tile>& also_covered)
{
  std::array<Tile, 4> free{};
  std::size_t n = 0;
  for (const Tile& d : order)
    if (model.state(robot + d) == TileState::kFree && robot + d != also_covered)
      free[n++] = robot + d;
  if (n == 0)
    return std::nullopt;
  if (n == 1 || tuning.pocket_tiles == 0)
    return free[0];
  // A small closed side pocket first: leaving it would cost a backtrack later. Only when some other free
  // neighbour lies outside it (else the robot goes on through the pocket anyway).
  std::optional<Tile> best;
  std::size_t best_size = 0;
  std::vector<Tile> tiles;
  for (std::size_t k = 0; k < n; ++k)
  {
    if (!fillPocket(model, { free[k] }, robot, tuning.pocket_tiles, tiles, also_covered))
      continue;
    bool others_outside = false;
    for (std::size_t m = 0; m < n && !others_outside; ++m)
      others_outside = m != k && std::find(tiles.begin(), tiles.end(), free[m]) == tiles.end();
    if (others_outside && (!best || tiles.size() < best_size))
    {
      best = free[k];
      best_size = tiles.size();
    }
  }
  return best ? *best : free[0];
}

double StartSelector::penalty(const CoverageModel& model, const Tile& candidate, const AdaptiveTuning& tuning,
                              double allowance)
{
  if (tuning.pocket_weight <= 0.0 || tuning.pocket_cap == 0)
    return 0.0;
  // Only pockets smaller than the allowance (what would still beat the best score) need counting: a larger
  // one scores at least as much as the cap's penalty says.
  std::size_t limit = tuning.pocket_cap;
  if (allowance / tuning.pocket_weight < static_cast<double>(limit))
    limit = static_cast<std::size_t>(std::max(0.0, std::floor(allowance / tuning.pocket_weight)));
  std::vector<Tile>& seeds = seeds_;
  seeds.clear();
  for (const Tile& d : kBoustrophedonOrder)
    if (model.state(candidate + d) == TileState::kFree)
      seeds.push_back(candidate + d);
  const std::size_t left = fillPocket(model, seeds, candidate, limit, tiles_) ? tiles_.size() : tuning.pocket_cap;
  return tuning.pocket_weight * static_cast<double>(std::min(left, tuning.pocket_cap));
}

std::optional<StartSelector::Choice> StartSelector::select(const CoverageModel& model, const BacktrackingList& list,
                                                           const Tile& from, bool fallback,
                                                           const AdaptiveTuning& tuning)
{
  const bool use_fallback = fallback && !list.fallback().empty();
  if (list.corners().empty() && !use_fallback)
    return std::nullopt;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  cost_.reset(model.size());
  closed_.reset(model.size());
  const int s = model.index(from);
  cost_.set(s, 0.0);
  open.push({ 0.0, s });
  std::optional<Choice> best;
  double best_score = std::numeric_limits<double>::infinity();
  while (!open.empty())
  {
    const auto [cost, u] = open.top();
    open.pop();
    if (cost >= best_score)
      break;
    if (closed_.get(u) || cost > cost_.get(u))
      continue;
    closed_.set(u, 1);
    ++expanded_;
    const bool corner = list.corners().contains(u);
    if (corner || (use_fallback && list.fallback().contains(u)))
    {
      const Tile t = model.tileAt(u);
      const double score = cost + penalty(model, t, tuning, best_score - cost);
      if (score < best_score)
      {
        best_score = score;
        best = Choice{ t, !corner };
      }
    }
    const Tile ut = model.tileAt(u);
    for (const Tile& d : kNeighbourOffsets)
    {
      if (!canStep(model, ut, d))
        continue;
      const int v = model.index(ut + d);
      const double nc = cost + stepCost(d);
      if (nc < cost_.get(v))
      {
        cost_.set(v, nc);
        open.push({ nc, v });
      }
    }
  }
  return best;
}

}  // namespace online_coverage
