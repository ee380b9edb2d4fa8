// The coverage model M: a grid of robot-size tiles with their sensed states.
#pragma once

#include <online_coverage/core/types.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace online_coverage
{
/// One state change of a tile, as recorded in the model's change journal.
struct TileChange
{
  int index;         //!< linear tile index (see CoverageModel::index)
  TileState before;  //!< state before the change
  TileState after;   //!< state after the change
};

/// What a sensor saw of one tile.
enum class Observation : std::uint8_t
{
  kFree,
  kObstacle,
};

/**
 * The coverage model M of the paper: a cols x rows grid of square tiles of side 2 x robot radius.
 *
 * Tile (i, j) covers x in [ox + i*s, ox + (i+1)*s) and y in [oy + j*s, oy + (j+1)*s), where (ox, oy)
 * is the grid origin and s the tile side. Tiles outside the grid read as obstacles.
 *
 * Sensors change it only through observe(); the coverage loop changes it only through markCovered().
 * Every change is appended to a journal, so that consumers (the backtracking list, D* Lite) can
 * update incrementally from a cursor instead of rescanning the grid.
 *
 * Not thread-safe: one owner mutates it; readers must not run concurrently with writers.
 */
class CoverageModel
{
public:
  /// @param cols, rows  grid size [tiles], both > 0
  /// @param origin      map-frame position of the lower-left corner of tile (0, 0) [m]
  /// @param tile_size   side of a tile [m], > 0
  /// @throws std::invalid_argument on a non-positive size
  CoverageModel(int cols, int rows, const Eigen::Vector2d& origin, double tile_size);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  std::size_t size() const { return states_.size(); }
  double tileSize() const { return tile_size_; }
  const Eigen::Vector2d& origin() const { return origin_; }

  bool contains(const Tile& t) const { return t.i >= 0 && t.j >= 0 && t.i < cols_ && t.j < rows_; }
  int index(const Tile& t) const { return t.j * cols_ + t.i; }
  Tile tileAt(int index) const { return { index % cols_, index / cols_ }; }

  /// State of a tile; tiles outside the grid are obstacles.
  TileState state(const Tile& t) const { return contains(t) ? states_[index(t)] : TileState::kObstacle; }
  TileState stateAt(int index) const { return states_[index]; }
  bool traversable(const Tile& t) const { return isTraversable(state(t)); }

  /// Map-frame centre of a tile [m].
  Eigen::Vector2d tileCenter(const Tile& t) const;
  /// The tile that contains a map-frame point, if it lies in the grid (safe for any double, inf and NaN).
  std::optional<Tile> worldToTile(const Eigen::Vector2d& p) const;
  /// The tile that contains a map-frame point, without bounds check; coordinates beyond +-2^30 tiles saturate
  /// there (NaN to -2^30), so the result is always a defined value far outside the grid.
  Tile worldToTileUnchecked(const Eigen::Vector2d& p) const;

  /**
   * A sensor's observation of a tile. Free on an unknown or obstacle tile makes it free; free on a
   * covered tile keeps it covered, and on an unreachable tile keeps it unreachable; obstacle on any tile
   * makes it an obstacle.
   * @return true when the state changed. Tiles outside the grid are ignored (false).
   */
  bool observe(const Tile& t, Observation o);

  /// Marks a free tile covered. @return false (and changes nothing) unless the tile is free.
  bool markCovered(const Tile& t);

  /// Marks a free tile unreachable (the robot failed to get there). @return false unless it was free.
  bool markUnreachable(const Tile& t);
  /// Offers an unreachable tile again: it becomes free. @return false unless it was unreachable.
  bool reopen(const Tile& t);

  /// Sets a state directly (tests, priors). @return true when it changed.
  bool setState(const Tile& t, TileState s);

  /// Every state change since construction, in order.
  const std::vector<TileChange>& journal() const { return journal_; }

  std::size_t count(TileState s) const { return counts_[static_cast<std::size_t>(s)]; }

  /// An identity unique to this object in the process; a copy gets a new one. Planners that keep state
  /// between queries (D* Lite) use it to recognise the model they searched.
  std::uint64_t instanceId() const { return id_.value; }

private:
  bool apply(int index, TileState s);

  int cols_;
  int rows_;
  Eigen::Vector2d origin_;
  double tile_size_;
  std::vector<TileState> states_;
  std::vector<TileChange> journal_;
  std::array<std::size_t, kTileStateCount> counts_{};

  /// Fresh on construction and on copy.
  struct InstanceId
  {
    InstanceId() : value(next()) {}
    InstanceId(const InstanceId&) : value(next()) {}
    InstanceId& operator=(const InstanceId&)
    {
      value = next();
      return *this;
    }
    static std::uint64_t next();
    std::uint64_t value;
  };
  InstanceId id_;
};

}  // namespace online_coverage
