// Internal parts of the offline reference (offline_reference.cpp): the local search over the order of the cells and
// the way each is entered, and the path's split into the run JSON's regions and backtracks.
#pragma once

#include <online_coverage/core/coverage.h>
#include <online_coverage/core/types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace online_coverage
{
namespace offline_detail
{
/**
 * An open tour from a fixed start through every cell once. Points: 4 c + q is corner q of cell c (0: first
 * lane's bottom, 1: its top, 2: last lane's bottom, 3: its top), 4 n the start.
 */
struct TourProblem
{
  std::size_t cells = 0;
  std::vector<double> dist;                  //!< dist[a * (4 n + 1) + b]: path length from point a to point b
  std::vector<std::array<double, 4>> sweep;  //!< sweep[c][k]: cell c's own length entered at way k
  std::vector<std::array<int, 4>> entry;     //!< entry[c][k], exit[c][k]: the corner (0-3) cell c is entered
  std::vector<std::array<int, 4>> exit;      //!< at and left from, the way k

  double d(std::size_t a, std::size_t b) const { return dist[a * (4 * cells + 1) + b]; }
};

/// An order of the cells and the way each is swept.
struct Tour
{
  std::vector<int> order;
  std::vector<int> way;  //!< way[n]: how order[n] is swept (0-3)
  double cost = 0.0;
};

/// The best ways for a fixed order (exact, a dynamic programme over the 4 ways of each cell); ties to the lower way.
Tour bestWays(const TourProblem& p, const std::vector<int>& order);

/**
 * Improves an order by local moves within `window` places (a stretch reversed, a block of 1-3 cells moved), each
 * scored exactly over the ways (as bestWays, in time of the stretch only, from the order's forward and backward
 * costs) and kept when it saves more than 1e-9, sweep after sweep until a sweep keeps none or `budget` cell
 * evaluations are spent; then bestWays of the order.
 * Deterministic.
 */
Tour improveTour(const TourProblem& p, std::vector<int> order, std::size_t budget, std::size_t window);

/// The path split as the run JSON holds it: regions of 4-neighbour steps (every lane tile, lane[k] != 0, in one),
/// and backtracks (the other segments) between them.
void splitPath(const std::vector<Tile>& path, const std::vector<std::uint8_t>& lane, std::vector<Region>& regions,
               std::vector<Backtrack>& backtracks);

}  // namespace offline_detail
}  // namespace online_coverage
