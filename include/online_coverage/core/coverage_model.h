// The coverage model M: a grid of robot-size tiles with their sensed states.
#pragma once

#include <online_coverage/core/types.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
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

/**
 * How the grid changed in one growth: every tile (i, j) held before is (i + di, j + dj) after, and a linear
 * index k of the old grid is applyIndex(k) in the new one. Holders of tiles or indices apply it once, when
 * CoverageModel::grow() notifies them (GridListener).
 */
struct GridShift
{
  int di = 0;        //!< columns added on the west (-x) side
  int dj = 0;        //!< rows added on the south (-y) side
  int old_cols = 0;  //!< the grid before
  int old_rows = 0;
  int cols = 0;  //!< the grid after
  int rows = 0;

  Tile apply(const Tile& t) const { return { t.i + di, t.j + dj }; }
  int applyIndex(int k) const { return (k / old_cols + dj) * cols + k % old_cols + di; }
};

/// Something that holds tiles or linear indices of a model and must follow its growth.
class GridListener
{
public:
  virtual ~GridListener() = default;
  /// Called by CoverageModel::grow() after the model changed, in the order of registration.
  virtual void gridShifted(const GridShift& shift) = 0;
};

/**
 * Whether and how far a model grows (growToInclude). The default is a fixed grid: it never grows, as on
 * a map or with an explicit ~grid_size.
 */
struct GrowthPolicy
{
  bool enabled = false;
  /// Least growth of a side [tiles], > 0; a side grows by at least half the grid's extent along that axis
  /// too, so that the copies of n growths cost O(final size) in all (amortised, like std::vector).
  int chunk = 32;
  /// Tile budget: the grid never grows beyond this many tiles (0: loadLimits().max_tiles).
  std::uint64_t max_tiles = 0;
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

  // ---- Growth: a grid that grows as the map grows ----

  /// Enables or disables growth. @throws std::invalid_argument on a chunk <= 0
  void setGrowthPolicy(const GrowthPolicy& policy);
  const GrowthPolicy& growthPolicy() const { return growth_; }

  /**
   * Grows the grid so that the tiles [lo, hi] (current coordinates, may lie outside the grid) and one ring of
   * tiles around them are in it (a sensed tile then never borders the outside of the grid, which reads as
   * obstacle, so growth does not change which tiles are backtracking points): each
   * side that must grow grows by max(what is needed, chunk, half the extent along its axis). A model in which
   * nothing has been sensed yet (empty journal) moves instead, to a chunk around the box. Tile (0, 0) stays
   * at origin(): growth on the west or south side moves the origin and shifts every tile (GridShift), and
   * the journal's indices are rewritten to the new grid. Listeners are notified after the change.
   * When the growth would exceed the tile budget, the grid grows only by what is needed; when even that
   * exceeds it, growth stops for good (growthStopped(), growthWarning() says why) and the grid is kept.
   * @return the shift applied, or nothing (growth disabled or stopped, or the box is already inside)
   */
  std::optional<GridShift> growToInclude(const Tile& lo, const Tile& hi);
  /// growToInclude for the tiles of a map-frame box [m] (NaN/inf coordinates: nothing).
  std::optional<GridShift> growToInclude(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

  /// Grows by exact amounts per side [tiles, >= 0], ignoring the policy's chunk and budget (tests, restore).
  /// @throws std::invalid_argument on a negative amount or a grid beyond loadLimits().max_tiles
  GridShift grow(int west, int south, int east, int north);

  bool growthStopped() const { return growth_stopped_; }
  /// Why growth stopped ("" while it has not), one sentence naming the budget.
  const std::string& growthWarning() const { return growth_warning_; }
  /// Growths (and moves) so far; planners that keep indices between queries (D* Lite) compare it.
  std::uint64_t layoutEpoch() const { return epoch_; }
  /// Tile states copied by growth in all (the cost of growing; amortised O(final size)).
  std::size_t tilesCopied() const { return tiles_copied_; }
  /// Journal entries re-indexed by growth in all.
  std::size_t journalRewritten() const { return journal_rewritten_; }

  /// Registers a holder of tiles to follow growth; it must stay alive or be removed. Copies of the model
  /// start without listeners.
  /// Const: a listener is bookkeeping, not part of the model's state (holders keep a const reference).
  void addListener(GridListener* listener) const;
  void removeListener(GridListener* listener) const;

  /// Every state change since construction, in order.
  const std::vector<TileChange>& journal() const { return journal_; }

  std::size_t count(TileState s) const { return counts_[static_cast<std::size_t>(s)]; }

  /// An identity unique to this object in the process; a copy gets a new one. Planners that keep state
  /// between queries (D* Lite) use it to recognise the model they searched.
  std::uint64_t instanceId() const { return id_.value; }

private:
  bool apply(int index, TileState s);
  GridShift relayout(int west, int south, int east, int north, bool keep_states);

  int cols_;
  int rows_;
  Eigen::Vector2d origin_;
  double tile_size_;
  std::vector<TileState> states_;
  std::vector<TileChange> journal_;
  std::array<std::size_t, kTileStateCount> counts_{};
  GrowthPolicy growth_;
  bool growth_stopped_ = false;
  std::string growth_warning_;
  std::uint64_t epoch_ = 0;
  std::size_t tiles_copied_ = 0;
  std::size_t journal_rewritten_ = 0;

  /// Listeners belong to one object: a copy starts with none, an assignment keeps the target's.
  struct Listeners
  {
    Listeners() = default;
    Listeners(const Listeners&) {}
    Listeners& operator=(const Listeners&) { return *this; }
    std::vector<GridListener*> list;
  };
  mutable Listeners listeners_;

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
