// Shared machinery of the grid planners: legal moves, stamped per-tile storage, disc-swept line of sight.
#pragma once

#include <online_coverage/core/coverage_model.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace online_coverage
{
constexpr double kSqrt2 = 1.4142135623730951;

/// Whether the robot may step from a to its 8-neighbour a + d: the target is traversable and, for a
/// diagonal step, both orthogonal neighbours it passes are traversable too.
inline bool canStep(const CoverageModel& m, const Tile& a, const Tile& d)
{
  const Tile b = a + d;
  if (!m.traversable(b))
    return false;
  if (d.i != 0 && d.j != 0)
    return m.traversable({ a.i + d.i, a.j }) && m.traversable({ a.i, a.j + d.j });
  return true;
}

inline double stepCost(const Tile& d) { return (d.i != 0 && d.j != 0) ? kSqrt2 : 1.0; }

/// Octile distance: the exact 8-connected cost on an empty grid; an admissible, consistent heuristic.
inline double octileDistance(const Tile& a, const Tile& b)
{
  const double dx = std::abs(a.i - b.i), dy = std::abs(a.j - b.j);
  return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
}

inline double euclidean(const Tile& a, const Tile& b) { return std::sqrt(static_cast<double>(squaredDistance(a, b))); }

/// Length of a polyline through tile centres [tiles].
double polylineLength(const std::vector<Tile>& path);

/**
 * Per-tile values that are reset in O(1) between queries: a value is valid only while its stamp matches
 * the current generation. Sized lazily to the model.
 */
template <typename T>
class StampedArray
{
public:
  explicit StampedArray(T fallback = T()) : fallback_(fallback) {}

  /// Starts a new generation for a grid of n tiles: every value reads as the fallback again.
  void reset(std::size_t n)
  {
    if (values_.size() != n)
    {
      values_.assign(n, fallback_);
      stamps_.assign(n, 0);
      generation_ = 0;
    }
    if (++generation_ == 0)
    {
      std::fill(stamps_.begin(), stamps_.end(), 0);
      generation_ = 1;
    }
  }
  bool has(std::size_t k) const { return stamps_[k] == generation_; }
  T get(std::size_t k) const { return has(k) ? values_[k] : fallback_; }
  void set(std::size_t k, T v)
  {
    values_[k] = v;
    stamps_[k] = generation_;
  }

private:
  T fallback_;
  std::vector<T> values_;
  std::vector<std::uint32_t> stamps_;
  std::uint32_t generation_ = 0;
};

/**
 * Whether a disc of the given radius swept along the segment p-q stays out of the interior of every
 * blocked (not traversable) tile. Coordinates are in tile units: tile (i, j) is [i, i+1] x [j, j+1] and
 * its centre (i + 0.5, j + 0.5). Touching a blocked tile's boundary is allowed.
 */
bool segmentClear(const CoverageModel& m, const Eigen::Vector2d& p, const Eigen::Vector2d& q, double radius);

/// Distance between the segment p-q and the closed box [lo, hi] (0 when they meet).
double segmentBoxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& lo,
                          const Eigen::Vector2d& hi);

/**
 * Line-of-sight smoothing (Viet et al.'s A*SPT, the paper's TWPS post-processing): from each kept
 * waypoint, jump to the farthest later waypoint whose segment is clear for the disc (segmentClear).
 * @param radius disc radius [tiles]; robot radius / tile size, 0.5 when tiles are robot-size
 */
std::vector<Tile> smoothPath(const CoverageModel& m, const std::vector<Tile>& path, double radius);

/// The disc radius in tile units for a model: robot radius / tile size = 0.5.
constexpr double kRobotRadiusInTiles = 0.5;

}  // namespace online_coverage
