// Basic types of the coverage core: tiles, tile states, the 8-neighbourhood.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace online_coverage
{
/// A tile of the coverage model M, addressed by [column, row]. Column i grows east (+x),
/// row j grows north (+y); tile (0, 0) has its lower-left corner at the grid origin.
struct Tile
{
  int i = 0;  //!< column
  int j = 0;  //!< row

  constexpr bool operator==(const Tile& o) const { return i == o.i && j == o.j; }
  constexpr bool operator!=(const Tile& o) const { return !(*this == o); }
  constexpr Tile operator+(const Tile& o) const { return { i + o.i, j + o.j }; }
};

/// Squared Euclidean distance between tile centres [tiles^2]; exact in integers.
constexpr long long squaredDistance(const Tile& a, const Tile& b)
{
  const long long di = a.i - b.i;
  const long long dj = a.j - b.j;
  return di * di + dj * dj;
}

/// State of a tile in M (paper-notes: unknown / free / covered / obstacle).
enum class TileState : std::uint8_t
{
  kUnknown = 0,   //!< never sensed
  kFree = 1,      //!< sensed free, not yet covered
  kCovered = 2,   //!< covered by a boustrophedon motion
  kObstacle = 3,  //!< sensed occupied, or outside the workspace
  /// Sensed free, but the robot failed to reach it (twice); offered again when new sensing changes its
  /// neighbourhood, or once more before the coverage is declared complete. Not traversable, not free.
  kUnreachable = 4,
};

/// Number of TileState values.
constexpr std::size_t kTileStateCount = 5;

/// Name of a state ("unknown", "free", "covered", "obstacle", "unreachable").
const char* toString(TileState state);

/// Backtracking paths may cross free and covered tiles, never obstacle or unknown ones.
constexpr bool isTraversable(TileState s) { return s == TileState::kFree || s == TileState::kCovered; }

/// "Blocked" in the paper's tau function: obstacle or covered (unknown is neither free nor blocked). An
/// unreachable tile counts as blocked, like an obstacle, while it is marked.
constexpr bool isBlockedForTau(TileState s)
{
  return s == TileState::kObstacle || s == TileState::kCovered || s == TileState::kUnreachable;
}

/// The 8-neighbourhood, counter-clockwise from east (Viet et al.'s Fig. 1):
///   v4 v3 v2
///   v5 v  v1
///   v6 v7 v8
/// kNeighbourOffsets[k - 1] is the offset of v_k.
constexpr std::array<Tile, 8> kNeighbourOffsets = { { { 1, 0 },       // v1 E
                                                      { 1, 1 },       // v2 NE
                                                      { 0, 1 },       // v3 N
                                                      { -1, 1 },      // v4 NW
                                                      { -1, 0 },      // v5 W
                                                      { -1, -1 },     // v6 SW
                                                      { 0, -1 },      // v7 S
                                                      { 1, -1 } } };  // v8 SE

/// Boustrophedon motion priority (Algorithm 1): north, south, east, west.
constexpr std::array<Tile, 4> kBoustrophedonOrder = { { { 0, 1 }, { 0, -1 }, { 1, 0 }, { -1, 0 } } };

/// A planar pose in the map frame [m, m, rad].
struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

}  // namespace online_coverage

template <>
struct std::hash<online_coverage::Tile>
{
  std::size_t operator()(const online_coverage::Tile& t) const noexcept
  {
    return std::hash<long long>()((static_cast<long long>(t.i) << 32) ^ static_cast<unsigned int>(t.j));
  }
};
