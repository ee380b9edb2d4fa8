// The offline reference: the map known in advance, covered by boustrophedon cells ordered greedily by path
// length. What the online coverage is compared against in the bench (what not knowing the map costs).
#pragma once

#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace online_coverage
{
/// The direction of the offline reference's lanes.
enum class LaneAxis
{
  kNorthSouth,  //!< lanes along columns (constant i)
  kEastWest,    //!< lanes along rows (constant j)
};

/// "north-south" or "east-west".
const char* toString(LaneAxis axis);

/// A complete covering path planned with the whole map known.
struct OfflineCoverage
{
  /// Polyline vertices (tile centres) from the start. Consecutive vertices are 4- or 8-neighbours that the
  /// robot may step between (canStep), or the ends of a straight segment that a disc of kRobotRadiusInTiles
  /// sweeps clear of every tile outside the reachable set (segmentClear). Every reachable tile is a vertex.
  std::vector<Tile> path;
  /// lane[k] != 0 when path[k] is a lane tile, the tile a lane covers (the other vertices are transits).
  std::vector<std::uint8_t> lane;
  /// coverage_length = polylineLength(path), turns = countTurns(path) (as an online run's fullPath() is
  /// counted), reachable_tiles, covered_tiles and coverage_rate (1 when every reachable tile is on the path);
  /// boustrophedon_length and backtracking_length, regions and backtracks as in offlineRunRecord.
  CoverageMetrics metrics;
  LaneAxis axis = LaneAxis::kNorthSouth;
  std::size_t cells = 0;  //!< boustrophedon cells of the decomposition
  std::size_t lanes = 0;  //!< lanes over all cells
  double seconds = 0.0;   //!< wall time of the planning [s]
};

/// How hard the offline reference works on the order of its cells (the defaults are what the bench uses).
struct OfflineOptions
{
  /// Improve the greedy order by a local search (offline_detail.h, improveTour) and keep the shorter path.
  bool improve = true;
  /// Corner-to-corner distances: exact (one whole Dijkstra per corner) while corners x tiles stay within this;
  /// beyond, each corner's Dijkstra stops once it has settled near_corners corners, and a distance it did not
  /// reach is taken as far_factor x the octile distance.
  std::size_t matrix_budget = 60000000;
  std::size_t near_corners = 64;
  double far_factor = 2.0;
  /// More corners than this (4 per cell and the start): the greedy order is kept.
  std::size_t max_corners = 4001;
  /// Cell evaluations the local search may spend, and how far (places in the order) one of its moves reaches.
  std::size_t tour_budget = 100000000;
  std::size_t tour_window = 100;
};

/**
 * Plans the offline coverage of the tiles reachable (4-connected) from `start` with lanes along `axis`:
 * - the reachable tiles of each lane (a column for north-south) form free intervals; a boustrophedon cell is
 *   a maximal run of lanes whose intervals overlap one-to-one with the next lane's;
 * - each cell is covered by back-and-forth lanes from one of its four corners (first or last lane, up or down);
 * - from the start, the next cell is always the one whose corner is nearest by path length (a Dijkstra over the
 *   reachable tiles, 8-connected, steps 1 and sqrt 2, no corner cutting; ties by settle order, then by the
 *   cell's index and corner), and every transit (to a cell, between two lanes) is that shortest grid path
 *   smoothed with the robot's disc (smoothPath with kRobotRadiusInTiles), as the online backtracks are;
 * - with options.improve, that greedy order is improved by a local search over the order of the cells and the
 *   corner each is entered at (scored on grid distances between corners and each cell's own lane changes), the
 *   improved order followed the same way, and the shorter of the two paths kept.
 * Deterministic. @throws std::invalid_argument when start is not a free tile of the ground truth
 */
OfflineCoverage planOfflineCoverage(const GroundTruth& truth, const Tile& start, LaneAxis axis,
                                    const OfflineOptions& options = {});

/// Both lane axes; keeps the shorter path (ties: fewer turns, then north-south).
OfflineCoverage planOfflineCoverage(const GroundTruth& truth, const Tile& start, const OfflineOptions& options = {});

/// The model the offline reference plans on: the tiles reachable from start are free, every other tile an obstacle.
CoverageModel reachableModel(const GroundTruth& truth, const Tile& start);

/**
 * The offline path as a run record (the run JSON, validate_run.py): the path split into regions (runs of
 * 4-neighbour steps; every lane tile lies in a region) joined by backtracks (the other segments), planner
 * "offline", sensor "none" (the map is known), robot radius truth.tile_size / 2.
 */
RunRecord offlineRunRecord(const OfflineCoverage& offline, const GroundTruth& truth, const std::string& map_name,
                           const Tile& start);

}  // namespace online_coverage
