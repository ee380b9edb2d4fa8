#include <online_coverage/core/coverage_model.h>

#include <online_coverage/core/limits.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace online_coverage
{
const char* toString(TileState state)
{
  switch (state)
  {
    case TileState::kUnknown:
      return "unknown";
    case TileState::kFree:
      return "free";
    case TileState::kCovered:
      return "covered";
    case TileState::kObstacle:
      return "obstacle";
    case TileState::kUnreachable:
      return "unreachable";
  }
  return "invalid";
}

std::uint64_t CoverageModel::InstanceId::next()
{
  static std::atomic<std::uint64_t> counter{ 0 };
  return ++counter;
}

CoverageModel::CoverageModel(int cols, int rows, const Eigen::Vector2d& origin, double tile_size)
  : cols_(cols), rows_(rows), origin_(origin), tile_size_(tile_size)
{
  if (cols <= 0 || rows <= 0)
    throw std::invalid_argument("coverage model: grid size " + std::to_string(cols) + " x " + std::to_string(rows) +
                                " must be positive");
  if (!(tile_size > 0.0) || !std::isfinite(tile_size))
    throw std::invalid_argument("coverage model: tile size " + std::to_string(tile_size) + " must be positive");
  states_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), TileState::kUnknown);
  counts_[static_cast<std::size_t>(TileState::kUnknown)] = states_.size();
}

Eigen::Vector2d CoverageModel::tileCenter(const Tile& t) const
{
  return origin_ + Eigen::Vector2d((t.i + 0.5) * tile_size_, (t.j + 0.5) * tile_size_);
}

namespace
{
/// floor(x) saturated to +-kTileSaturation (NaN to the lower end): far outside any grid, yet small enough
/// that neighbour offsets and distances of such a tile cannot overflow an int.
constexpr int kTileSaturation = 1 << 30;

int saturatedFloor(double x)
{
  if (auto v = floorToInt(x, -kTileSaturation, kTileSaturation))
    return *v;
  return x > 0.0 ? kTileSaturation : -kTileSaturation;
}
}  // namespace

Tile CoverageModel::worldToTileUnchecked(const Eigen::Vector2d& p) const
{
  const Eigen::Vector2d q = (p - origin_) / tile_size_;
  return { saturatedFloor(q.x()), saturatedFloor(q.y()) };
}

std::optional<Tile> CoverageModel::worldToTile(const Eigen::Vector2d& p) const
{
  // The range is checked on the doubles, before any cast; NaN and inf fail it.
  const Eigen::Vector2d q = (p - origin_) / tile_size_;
  const auto i = floorToInt(q.x(), 0, cols_ - 1);
  const auto j = floorToInt(q.y(), 0, rows_ - 1);
  if (!i || !j)
    return std::nullopt;
  return Tile{ *i, *j };
}

bool CoverageModel::apply(int idx, TileState s)
{
  const TileState before = states_[idx];
  if (before == s)
    return false;
  states_[idx] = s;
  --counts_[static_cast<std::size_t>(before)];
  ++counts_[static_cast<std::size_t>(s)];
  journal_.push_back({ idx, before, s });
  return true;
}

bool CoverageModel::observe(const Tile& t, Observation o)
{
  if (!contains(t))
    return false;
  const int idx = index(t);
  if (o == Observation::kObstacle)
    return apply(idx, TileState::kObstacle);
  if (states_[idx] == TileState::kCovered || states_[idx] == TileState::kUnreachable)
    return false;
  return apply(idx, TileState::kFree);
}

bool CoverageModel::markUnreachable(const Tile& t)
{
  if (!contains(t) || states_[index(t)] != TileState::kFree)
    return false;
  return apply(index(t), TileState::kUnreachable);
}

bool CoverageModel::reopen(const Tile& t)
{
  if (!contains(t) || states_[index(t)] != TileState::kUnreachable)
    return false;
  return apply(index(t), TileState::kFree);
}

bool CoverageModel::markCovered(const Tile& t)
{
  if (!contains(t) || states_[index(t)] != TileState::kFree)
    return false;
  return apply(index(t), TileState::kCovered);
}

bool CoverageModel::setState(const Tile& t, TileState s)
{
  if (!contains(t))
    return false;
  return apply(index(t), s);
}

}  // namespace online_coverage

// ---- Growth ----
namespace online_coverage
{
void CoverageModel::setGrowthPolicy(const GrowthPolicy& policy)
{
  if (policy.chunk <= 0)
    throw std::invalid_argument("coverage model: growth chunk " + std::to_string(policy.chunk) +
                                " tiles must be positive");
  growth_ = policy;
}

void CoverageModel::addListener(GridListener* listener) const
{
  if (listener)
    listeners_.list.push_back(listener);
}

void CoverageModel::removeListener(GridListener* listener) const
{
  auto& l = listeners_.list;
  for (auto it = l.begin(); it != l.end(); ++it)
    if (*it == listener)
    {
      l.erase(it);
      return;
    }
}

GridShift CoverageModel::relayout(int west, int south, int east, int north, bool keep_states)
{
  GridShift shift;
  shift.old_cols = cols_;
  shift.old_rows = rows_;
  shift.cols = cols_ + west + east;
  shift.rows = rows_ + south + north;
  shift.di = west;
  shift.dj = south;
  if (keep_states)
  {
    std::vector<TileState> grown(static_cast<std::size_t>(shift.cols) * static_cast<std::size_t>(shift.rows),
                                 TileState::kUnknown);
    for (int j = 0; j < rows_; ++j)
      std::copy(states_.begin() + static_cast<std::ptrdiff_t>(j) * cols_,
                states_.begin() + static_cast<std::ptrdiff_t>(j + 1) * cols_,
                grown.begin() + (static_cast<std::ptrdiff_t>(j) + south) * shift.cols + west);
    tiles_copied_ += states_.size();
    counts_[static_cast<std::size_t>(TileState::kUnknown)] += grown.size() - states_.size();
    states_.swap(grown);
    for (TileChange& c : journal_)
      c.index = shift.applyIndex(c.index);
    journal_rewritten_ += journal_.size();
  }
  else
  {
    // Nothing sensed yet: every tile is unknown and the journal is empty, so the grid just moves.
    states_.assign(static_cast<std::size_t>(shift.cols) * static_cast<std::size_t>(shift.rows), TileState::kUnknown);
    counts_ = {};
    counts_[static_cast<std::size_t>(TileState::kUnknown)] = states_.size();
  }
  cols_ = shift.cols;
  rows_ = shift.rows;
  origin_ -= Eigen::Vector2d(west * tile_size_, south * tile_size_);
  ++epoch_;
  for (GridListener* l : listeners_.list)
    l->gridShifted(shift);
  return shift;
}

GridShift CoverageModel::grow(int west, int south, int east, int north)
{
  if (west < 0 || south < 0 || east < 0 || north < 0)
    throw std::invalid_argument("coverage model: growth by " + std::to_string(west) + ", " + std::to_string(south) +
                                ", " + std::to_string(east) + ", " + std::to_string(north) +
                                " tiles (west, south, east, north) must not be negative");
  const std::uint64_t c = static_cast<std::uint64_t>(cols_) + west + east;
  const std::uint64_t r = static_cast<std::uint64_t>(rows_) + south + north;
  if (c > static_cast<std::uint64_t>(kTileSaturation) || r > static_cast<std::uint64_t>(kTileSaturation) ||
      c * r > loadLimits().max_tiles)
    throw std::invalid_argument("coverage model: growth to " + std::to_string(c) + " x " + std::to_string(r) +
                                " tiles exceeds the tile limit " + std::to_string(loadLimits().max_tiles));
  return relayout(west, south, east, north, true);
}

std::optional<GridShift> CoverageModel::growToInclude(const Tile& box_lo, const Tile& box_hi)
{
  if (!growth_.enabled || growth_stopped_ || box_lo.i > box_hi.i || box_lo.j > box_hi.j)
    return std::nullopt;
  // One ring of unknown tiles around the box: a sensed tile never borders the outside of the grid (which
  // reads as obstacle), so a grown grid decides backtracking points as a grid that was large from the start.
  const Tile lo{ box_lo.i - 1, box_lo.j - 1 }, hi{ box_hi.i + 1, box_hi.j + 1 };
  const long long chunk = growth_.chunk;
  const std::uint64_t budget = growth_.max_tiles ? growth_.max_tiles : loadLimits().max_tiles;
  const bool pristine = journal_.empty();
  if (pristine && !(contains(lo) && contains(hi)))
  {
    // Move to a grid of whole chunks around the box, centred on it (the robot's first tile, or its first scan).
    const long long w =
        std::max<long long>(chunk, (static_cast<long long>(hi.i) - lo.i + 1 + chunk - 1) / chunk * chunk);
    const long long h =
        std::max<long long>(chunk, (static_cast<long long>(hi.j) - lo.j + 1 + chunk - 1) / chunk * chunk);
    const long long i0 = lo.i - (w - (static_cast<long long>(hi.i) - lo.i + 1)) / 2;
    const long long j0 = lo.j - (h - (static_cast<long long>(hi.j) - lo.j + 1)) / 2;
    if (static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) > budget || w > kTileSaturation ||
        h > kTileSaturation)
    {
      growth_stopped_ = true;
      growth_warning_ = "the tile grid would need " + std::to_string(w) + " x " + std::to_string(h) +
                        " tiles, more than the budget of " + std::to_string(budget) +
                        " tiles: it stops growing and keeps its " + std::to_string(cols_) + " x " +
                        std::to_string(rows_) + " tiles";
      return std::nullopt;
    }
    // Expressed as a growth by (-i0, -j0) on the west/south and the rest on the east/north of a 0 x 0 grid;
    // relayout() with keep_states = false only needs the shift and the new size.
    const int west = static_cast<int>(-i0), south = static_cast<int>(-j0);
    const int east = static_cast<int>(w - cols_ - west), north = static_cast<int>(h - rows_ - south);
    return relayout(west, south, east, north, false);
  }
  auto need = [](long long lo_v, long long hi_v, long long extent, long long& low, long long& high) {
    low = std::max<long long>(0, -lo_v);
    high = std::max<long long>(0, hi_v - (extent - 1));
  };
  long long nw, ne, ns, nn;
  need(lo.i, hi.i, cols_, nw, ne);
  need(lo.j, hi.j, rows_, ns, nn);
  if (nw + ne + ns + nn == 0)
    return std::nullopt;
  auto amortised = [&](long long n, long long extent) { return n == 0 ? 0 : std::max({ n, chunk, (extent + 1) / 2 }); };
  long long gw = amortised(nw, cols_), ge = amortised(ne, cols_), gs = amortised(ns, rows_), gn = amortised(nn, rows_);
  auto fits = [&](long long w, long long e, long long s, long long n) {
    const long long c = cols_ + w + e, r = rows_ + s + n;
    return c <= kTileSaturation && r <= kTileSaturation &&
           static_cast<std::uint64_t>(c) * static_cast<std::uint64_t>(r) <= budget;
  };
  if (!fits(gw, ge, gs, gn))
  {
    gw = nw, ge = ne, gs = ns, gn = nn;
    if (!fits(gw, ge, gs, gn))
    {
      growth_stopped_ = true;
      growth_warning_ = "the tile grid would grow to " + std::to_string(cols_ + gw + ge) + " x " +
                        std::to_string(rows_ + gs + gn) + " tiles, more than the budget of " + std::to_string(budget) +
                        " tiles: it stops growing and keeps its " + std::to_string(cols_) + " x " +
                        std::to_string(rows_) + " tiles";
      return std::nullopt;
    }
  }
  return relayout(static_cast<int>(gw), static_cast<int>(gs), static_cast<int>(ge), static_cast<int>(gn), true);
}

std::optional<GridShift> CoverageModel::growToInclude(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi)
{
  if (!lo.allFinite() || !hi.allFinite())
    return std::nullopt;
  return growToInclude(worldToTileUnchecked(lo), worldToTileUnchecked(hi));
}

}  // namespace online_coverage
