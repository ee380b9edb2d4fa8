// Coverage strategies: how the online coverage picks its boustrophedon moves and its next start.
#pragma once

#include <online_coverage/core/backtracking_points.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
/**
 * - kPaper: the paper's Algorithm 1 (north, south, east, west) and Eq. 4/5 with the configured Selection;
 *   what Tables 1-3 use, bit for bit.
 * - kAdaptive: the package's default. Lanes along the axis that lays the sensed free area around the region's
 *   start in fewer lanes (chooseLaneOrder),
 *   dead-end and small closed side pockets covered before the lane moves on, and the next start chosen by
 *   path length plus a penalty for what is left around it (small closed pockets nearby first). Uses only
 *   sensed tiles; every step is decided from the model as it is (steppable, deterministic).
 */
enum class Strategy
{
  kPaper,
  kAdaptive,
};

const char* toString(Strategy s);
/// "paper" or "adaptive"; std::nullopt for anything else.
std::optional<Strategy> parseStrategy(const std::string& s);
/// Every strategy's name, the default first.
const std::vector<std::string>& strategyNames();
/// The default for users (the bench's --strategy and the nodelet's ~strategy).
constexpr Strategy kDefaultStrategy = Strategy::kAdaptive;

/// The order in which a boustrophedon move tries the 4 neighbours; the first two are the lane axis.
using LaneOrder = std::array<Tile, 4>;
/// Algorithm 1's order: north, south, east, west (lanes north-south).
constexpr LaneOrder kNorthSouthLanes = kBoustrophedonOrder;
/// Lanes east-west: east, west, north, south.
constexpr LaneOrder kEastWestLanes = { { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } } };

/// Tuning of the adaptive strategy (the defaults are the measured ones, README "Strategies").
struct AdaptiveTuning
{
  /// A side pocket (sensed free tiles enclosed by sensed obstacles and covered tiles) of at most this
  /// many tiles is covered before the lane goes on; 0 disables it.
  std::size_t pocket_tiles = 8;
  /// Next start: cost = path length + pocket_weight * min(tiles left around the start, pocket_cap);
  /// tiles that touch unsensed space count as pocket_cap.
  double pocket_weight = 0.5;
  std::size_t pocket_cap = 16;
  /// Lanes east-west when the sensed free run through a region's start is this much longer east-west.
  double lane_ratio = 1.0;
  /// The lane axis from the sensed free area around a region's start: the free tiles 4-connected to it, up
  /// to this many, laid in lanes both ways; the axis with fewer lanes (fewer U-turns) wins, a tie goes to
  /// north-south. 0 disables it (the run rule above alone).
  std::size_t lane_fill_tiles = 500;
  /// ... when that area has at least this many tiles; a smaller one (the neighbour sensor senses little
  /// beyond the robot) says little about the room's shape, and the run rule decides.
  std::size_t lane_fill_min = 32;
};

/**
 * The lane order for a region starting at `start` (or, when `start` is covered, at its first free 4-neighbour
 * in Algorithm 1's order):
 * - when the sensed free tiles 4-connected to it number at least tuning.lane_fill_min (counted up to
 *   tuning.lane_fill_tiles, breadth first): east-west when those tiles form fewer east-west runs than
 *   north-south runs (each run is a lane of a boustrophedon over them, each lane end two turns), else
 *   north-south;
 * - else east-west when the run of sensed free tiles through it is longer east-west than tuning.lane_ratio
 *   times its north-south run, else north-south (Algorithm 1's order).
 */
LaneOrder chooseLaneOrder(const CoverageModel& model, const Tile& start, const AdaptiveTuning& tuning);

/// chooseLaneOrder with its scratch kept from call to call (the engine chooses once per region).
class LaneChooser
{
public:
  LaneOrder choose(const CoverageModel& model, const Tile& start, const AdaptiveTuning& tuning);

private:
  StampedArray<std::uint8_t> in_{ 0 };
  std::vector<Tile> tiles_;
};

/**
 * Size of the closed pocket of free tiles reachable from `from` through free 4-neighbours (never through
 * `exclude`), or std::nullopt when it reaches an unsensed tile or has more than `limit` tiles.
 */
std::optional<std::size_t> closedPocket(const CoverageModel& model, const Tile& from, const Tile& exclude,
                                        std::size_t limit);

/**
 * The adaptive boustrophedon move from `robot`: a free 4-neighbour that is a closed pocket of at most
 * tuning.pocket_tiles tiles (the smallest, ties in lane order) when another free neighbour lies outside it,
 * else the first free neighbour in `order`; std::nullopt at a critical point. `also_covered` counts as covered
 * (an executor's lane lookahead, before the tile is credited).
 */
std::optional<Tile> adaptiveMove(const CoverageModel& model, const Tile& robot, const LaneOrder& order,
                                 const AdaptiveTuning& tuning, const std::optional<Tile>& also_covered = std::nullopt);

/**
 * The adaptive choice of the next start: a Dijkstra from `from` over sensed traversable tiles; every corner
 * point (and with `fallback` every fallback tile) it settles is scored path length + pocket penalty, the
 * least score wins (ties: settle order). Stops once no unsettled tile can score less.
 */
class StartSelector
{
public:
  struct Choice
  {
    Tile target;
    bool from_fallback = false;  //!< the target is a fallback tile, not an Eq. 2/5 corner point
  };
  std::optional<Choice> select(const CoverageModel& model, const BacktrackingList& list, const Tile& from,
                               bool fallback, const AdaptiveTuning& tuning);
  /// Tiles expanded over all calls.
  std::size_t expanded() const { return expanded_; }
  void setExpanded(std::size_t n) { expanded_ = n; }

private:
  /// pocket_weight * min(tiles left around candidate, pocket_cap); exact below `allowance`, else at least it.
  double penalty(const CoverageModel& model, const Tile& candidate, const AdaptiveTuning& tuning, double allowance);

  StampedArray<double> cost_{ std::numeric_limits<double>::infinity() };
  StampedArray<std::uint8_t> closed_{ 0 };
  std::vector<Tile> seeds_, tiles_;
  std::size_t expanded_ = 0;
};

}  // namespace online_coverage
