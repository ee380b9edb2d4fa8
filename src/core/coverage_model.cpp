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
