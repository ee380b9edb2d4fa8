// The offline reference (offline_reference.h): boustrophedon cells of the known map, ordered greedily by path.
#include <online_coverage/core/offline_reference.h>

#include "offline_detail.h"

#include <online_coverage/core/coverage.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/stopwatch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <utility>

namespace online_coverage
{
const char* toString(LaneAxis axis) { return axis == LaneAxis::kNorthSouth ? "north-south" : "east-west"; }

namespace
{
/// The reachable tiles of one lane (column i of the planning model), rows lo..hi.
struct Interval
{
  int lane = 0;
  int lo = 0;
  int hi = 0;
};

/// A boustrophedon cell: intervals of consecutive lanes, in lane order (indices into the intervals).
using Cell = std::vector<int>;

/// Every lane's intervals, lane by lane and bottom to top; lane_begin[i] is the first of lane i.
std::vector<Interval> laneIntervals(const CoverageModel& m, std::vector<int>& lane_begin)
{
  std::vector<Interval> out;
  lane_begin.assign(static_cast<std::size_t>(m.cols()) + 1, 0);
  for (int i = 0; i < m.cols(); ++i)
  {
    lane_begin[i] = static_cast<int>(out.size());
    for (int j = 0; j < m.rows(); ++j)
    {
      if (!m.traversable({ i, j }))
        continue;
      const int lo = j;
      while (m.traversable({ i, j + 1 }))
        ++j;
      out.push_back({ i, lo, j });
    }
  }
  lane_begin[m.cols()] = static_cast<int>(out.size());
  return out;
}

/// The cells: an interval continues its left neighbour's cell when each is the other's only overlap.
std::vector<Cell> decompose(const std::vector<Interval>& iv, const std::vector<int>& lane_begin)
{
  const std::size_t n = iv.size();
  std::vector<int> left_count(n, 0), right_count(n, 0), left_partner(n, -1), cell_of(n, -1);
  for (std::size_t i = 0; i + 2 < lane_begin.size(); ++i)
  {
    int p = lane_begin[i], q = lane_begin[i + 1];
    const int p_end = lane_begin[i + 1], q_end = lane_begin[i + 2];
    while (p < p_end && q < q_end)
    {
      if (iv[p].lo <= iv[q].hi && iv[q].lo <= iv[p].hi)
      {
        ++right_count[p];
        ++left_count[q];
        left_partner[q] = p;
      }
      const int ph = iv[p].hi, qh = iv[q].hi;
      if (ph <= qh)
        ++p;
      if (qh <= ph)
        ++q;
    }
  }
  std::vector<Cell> cells;
  for (std::size_t k = 0; k < n; ++k)
  {
    const int p = left_partner[k];
    if (left_count[k] == 1 && right_count[p] == 1)
      cell_of[k] = cell_of[p];
    else
    {
      cell_of[k] = static_cast<int>(cells.size());
      cells.emplace_back();
    }
    cells[cell_of[k]].push_back(static_cast<int>(k));
  }
  return cells;
}

/// One way through a cell: from its first or last lane, the first lane upwards or downwards.
struct Corner
{
  bool from_first = true;
  bool up = true;
};
constexpr std::array<Corner, 4> kCorners = { { { true, true }, { true, false }, { false, true }, { false, false } } };

/// The greedy tour over the cells of one planning model (lanes along its columns).
class CellTour
{
public:
  CellTour(const CoverageModel& m, std::vector<Interval> iv, std::vector<Cell> cells, const OfflineOptions& o)
    : o_(o), m_(m), iv_(std::move(iv)), cells_(std::move(cells)), entry_head_(m.size(), -1)
  {
    // Pushed to the front of each tile's list in reverse, so that a tile's list runs by cell, then corner.
    for (std::size_t c = cells_.size(); c-- > 0;)
      for (std::size_t k = kCorners.size(); k-- > 0;)
      {
        int& head = entry_head_[m.index(entryOf(c, k))];
        entries_.push_back({ static_cast<int>(c), static_cast<int>(k), head });
        head = static_cast<int>(entries_.size()) - 1;
      }
  }

  /**
   * The whole path from start: every cell once. First greedily (the cell whose corner is nearest by path next);
   * then (OfflineOptions) that order improved by improveTour on the distances between the corners and followed;
   * the shorter of the two paths is kept.
   */
  void run(const Tile& start, std::vector<Tile>& path, std::vector<std::uint8_t>& lane)
  {
    path_ = &path;
    lane_ = &lane;
    path.assign(1, start);
    lane.assign(1, 0);
    std::vector<std::uint8_t> done(cells_.size(), 0);
    std::vector<int> order;
    for (std::size_t left = cells_.size(); left > 0; --left)
    {
      int chosen = -1;
      const std::vector<Tile> raw = nearest(path.back(), [&](int index) {
        for (int e = entry_head_[index]; e >= 0; e = entries_[e].next)
          if (!done[entries_[e].cell])
          {
            chosen = e;
            return true;
          }
        return false;
      });
      if (chosen < 0)
        throw std::logic_error("offline reference: a cell is not connected to the start");
      done[entries_[chosen].cell] = 1;
      order.push_back(entries_[chosen].cell);
      transit(raw);
      sweep(entries_[chosen].cell, kCorners[entries_[chosen].corner]);
    }
    if (!o_.improve || cells_.size() < 2 || 4 * cells_.size() + 1 > o_.max_corners)
      return;
    const offline_detail::Tour tour =
        offline_detail::improveTour(problem(start), order, o_.tour_budget, o_.tour_window);
    std::vector<Tile> other_path{ start };
    std::vector<std::uint8_t> other_lane{ 0 };
    path_ = &other_path;
    lane_ = &other_lane;
    for (std::size_t n = 0; n < tour.order.size(); ++n)
    {
      const Tile entry = cornerTile(tour.order[n], tour.way[n]);
      if (other_path.back() != entry)
        transit(nearest(other_path.back(), [&](int index) { return index == m_.index(entry); }));
      sweep(tour.order[n], kCorners[tour.way[n]]);
    }
    if (polylineLength(other_path) < polylineLength(path) - 1e-9)
    {
      path.swap(other_path);
      lane.swap(other_lane);
    }
  }

private:
  struct Entry
  {
    int cell, corner, next;  //!< next: the next entry at the same tile, -1 at the end
  };

  Tile entryOf(std::size_t c, std::size_t k) const
  {
    const Interval& l = iv_[kCorners[k].from_first ? cells_[c].front() : cells_[c].back()];
    return { l.lane, kCorners[k].up ? l.lo : l.hi };
  }

  /// Corner q of cell c: 0 the first lane's bottom, 1 its top, 2 the last lane's bottom, 3 its top.
  Tile cornerTile(int c, int q) const
  {
    const Interval& l = iv_[q < 2 ? cells_[c].front() : cells_[c].back()];
    return { l.lane, q % 2 == 0 ? l.lo : l.hi };
  }

  /// Length of the shortest smoothed transit from a to b.
  double transitLength(const Tile& a, const Tile& b)
  {
    return polylineLength(
        smoothPath(m_, nearest(a, [&](int index) { return index == m_.index(b); }), kRobotRadiusInTiles));
  }

  /// The tour problem: grid distances between every two corners and from the start, each cell's own length per way.
  offline_detail::TourProblem problem(const Tile& start)
  {
    offline_detail::TourProblem p;
    const std::size_t n = cells_.size(), points = 4 * n + 1;
    p.cells = n;
    std::vector<Tile> at(points, start);
    for (std::size_t c = 0; c < n; ++c)
      for (int q = 0; q < 4; ++q)
        at[4 * c + q] = cornerTile(static_cast<int>(c), q);
    p.dist.assign(points * points, 0.0);
    // One Dijkstra per distinct corner tile (a one-lane cell's corners coincide): cost_ holds its distances.
    const bool whole = points * m_.size() <= o_.matrix_budget;
    std::vector<std::uint16_t> corners_at(m_.size(), 0);
    for (const Tile& t : at)
      ++corners_at[m_.index(t)];
    std::vector<std::size_t> by_tile(points);
    std::iota(by_tile.begin(), by_tile.end(), std::size_t{ 0 });
    std::stable_sort(by_tile.begin(), by_tile.end(),
                     [&](std::size_t a, std::size_t b) { return m_.index(at[a]) < m_.index(at[b]); });
    for (std::size_t r = 0; r < points; ++r)
    {
      const std::size_t a = by_tile[r];
      if (r > 0 && at[by_tile[r - 1]] == at[a])
      {
        std::copy_n(p.dist.begin() + by_tile[r - 1] * points, points, p.dist.begin() + a * points);
        continue;
      }
      std::size_t settled = 0;
      nearest(at[a], [&](int index) { return !whole && (settled += corners_at[index]) >= o_.near_corners; });
      for (std::size_t b = 0; b < points; ++b)
      {
        const double d = cost_.get(m_.index(at[b]));  // exact once settled, else the length of a path found
        p.dist[a * points + b] = std::isfinite(d) ? d : o_.far_factor * octileDistance(at[a], at[b]);
      }
    }
    p.sweep.resize(n);
    p.entry.resize(n);
    p.exit.resize(n);
    for (std::size_t c = 0; c < n; ++c)
    {
      const Cell& cell = cells_[c];
      const std::size_t lanes = cell.size();
      std::vector<double> top(lanes, 0.0), bottom(lanes, 0.0);  // between lane k and k + 1
      for (std::size_t k = 0; k + 1 < lanes; ++k)
      {
        const Interval &x = iv_[cell[k]], &y = iv_[cell[k + 1]];
        top[k] = transitLength({ x.lane, x.hi }, { y.lane, y.hi });
        bottom[k] = transitLength({ x.lane, x.lo }, { y.lane, y.lo });
      }
      for (int w = 0; w < 4; ++w)
      {
        const Corner& k = kCorners[w];
        const bool up_last = k.up != ((lanes - 1) % 2 == 1);
        p.entry[c][w] = w;
        p.exit[c][w] = k.from_first ? (up_last ? 3 : 2) : (up_last ? 1 : 0);
        double own = 0.0;
        for (std::size_t m = 0; m + 1 < lanes; ++m)  // the m-th lane change of the sweep
        {
          const bool up = k.up != (m % 2 == 1);
          const std::size_t change = k.from_first ? m : lanes - 2 - m;
          own += up ? top[change] : bottom[change];
        }
        p.sweep[c][w] = own;
      }
    }
    return p;
  }

  /// Covers cell c lane by lane from the corner; between two lanes the shortest smoothed transit.
  void sweep(int c, const Corner& corner)
  {
    const Cell& cell = cells_[c];
    bool up = corner.up;
    for (std::size_t n = 0; n < cell.size(); ++n, up = !up)
    {
      const Interval& l = iv_[corner.from_first ? cell[n] : cell[cell.size() - 1 - n]];
      const Tile first{ l.lane, up ? l.lo : l.hi };
      if (path_->back() != first)
        transit(nearest(path_->back(), [&](int index) { return index == m_.index(first); }));
      lane_->back() = 1;
      const int step = up ? 1 : -1;
      for (int j = first.j + step; up ? j <= l.hi : j >= l.lo; j += step)
      {
        path_->push_back({ l.lane, j });
        lane_->push_back(1);
      }
    }
  }

  /// Appends a grid path (from the path's last vertex) smoothed with the robot's disc.
  void transit(const std::vector<Tile>& raw)
  {
    const std::vector<Tile> smooth = smoothPath(m_, raw, kRobotRadiusInTiles);
    for (std::size_t k = 1; k < smooth.size(); ++k)
    {
      path_->push_back(smooth[k]);
      lane_->push_back(0);
    }
  }

  /// Dijkstra from `from` to the first settled tile that is_target accepts (8-connected, canStep, steps 1 and
  /// sqrt 2; ties by tile index): the grid path there, both ends included.
  std::vector<Tile> nearest(const Tile& from, const std::function<bool(int)>& is_target)
  {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    cost_.reset(m_.size());
    parent_.reset(m_.size());
    closed_.reset(m_.size());
    cost_.set(m_.index(from), 0.0);
    open.push({ 0.0, m_.index(from) });
    while (!open.empty())
    {
      const auto [g, k] = open.top();
      open.pop();
      if (closed_.get(k))
        continue;
      closed_.set(k, 1);
      if (is_target(k))
      {
        std::vector<Tile> raw;
        for (int t = k; t >= 0; t = parent_.get(t))
          raw.push_back(m_.tileAt(t));
        std::reverse(raw.begin(), raw.end());
        return raw;
      }
      const Tile t = m_.tileAt(k);
      for (const Tile& d : kNeighbourOffsets)
      {
        if (!canStep(m_, t, d))
          continue;
        const int n = m_.index(t + d);
        const double c = g + stepCost(d);
        if (!closed_.get(n) && c < cost_.get(n))
        {
          cost_.set(n, c);
          parent_.set(n, k);
          open.push({ c, n });
        }
      }
    }
    return {};
  }

  const OfflineOptions& o_;
  const CoverageModel& m_;
  std::vector<Interval> iv_;
  std::vector<Cell> cells_;
  std::vector<Entry> entries_;
  std::vector<int> entry_head_;  //!< per tile index: its first entry, -1 for none
  std::vector<Tile>* path_ = nullptr;
  std::vector<std::uint8_t>* lane_ = nullptr;
  StampedArray<double> cost_{ std::numeric_limits<double>::infinity() };
  StampedArray<int> parent_{ -1 };
  StampedArray<std::uint8_t> closed_{ 0 };
};

Tile swapped(const Tile& t) { return { t.j, t.i }; }

}  // namespace

CoverageModel reachableModel(const GroundTruth& truth, const Tile& start)
{
  CoverageModel m(truth.cols, truth.rows, truth.origin, truth.tile_size);
  const std::vector<std::uint8_t> reach = reachableFrom(truth, start);
  for (std::size_t k = 0; k < reach.size(); ++k)
    m.setState(m.tileAt(static_cast<int>(k)), reach[k] ? TileState::kFree : TileState::kObstacle);
  return m;
}

OfflineCoverage planOfflineCoverage(const GroundTruth& truth, const Tile& start, LaneAxis axis,
                                    const OfflineOptions& options)
{
  if (!truth.isFree(start))
    throw std::invalid_argument("offline reference: start tile (" + std::to_string(start.i) + ", " +
                                std::to_string(start.j) + ") is not a free tile of the map");
  const Stopwatch timer;
  const bool ew = axis == LaneAxis::kEastWest;
  const CoverageModel reach = reachableModel(truth, start);
  // East-west lanes are north-south lanes of the transposed grid (a disc and a square tile are symmetric).
  CoverageModel m = ew ? CoverageModel(truth.rows, truth.cols, Eigen::Vector2d(0, 0), truth.tile_size) : reach;
  if (ew)
    for (int j = 0; j < truth.rows; ++j)
      for (int i = 0; i < truth.cols; ++i)
        m.setState({ j, i }, reach.state({ i, j }));
  std::vector<int> lane_begin;
  std::vector<Interval> iv = laneIntervals(m, lane_begin);
  std::vector<Cell> cells = decompose(iv, lane_begin);
  OfflineCoverage out;
  out.axis = axis;
  out.cells = cells.size();
  out.lanes = iv.size();
  CellTour(m, std::move(iv), std::move(cells), options).run(ew ? swapped(start) : start, out.path, out.lane);
  if (ew)
    std::transform(out.path.begin(), out.path.end(), out.path.begin(), swapped);

  CoverageMetrics& mt = out.metrics;
  mt.coverage_length = polylineLength(out.path);
  mt.turns = countTurns(out.path);
  std::vector<std::uint8_t> on_lane(reach.size(), 0);
  for (std::size_t k = 0; k < out.path.size(); ++k)
    on_lane[reach.index(out.path[k])] |= out.lane[k];
  for (std::size_t k = 0; k < reach.size(); ++k)
  {
    const bool free = reach.stateAt(static_cast<int>(k)) == TileState::kFree;
    mt.reachable_tiles += free;
    mt.covered_tiles += free && on_lane[k];
  }
  mt.coverage_rate = mt.reachable_tiles ? static_cast<double>(mt.covered_tiles) / mt.reachable_tiles : 0.0;
  std::vector<Region> regions;
  std::vector<Backtrack> backtracks;
  offline_detail::splitPath(out.path, out.lane, regions, backtracks);
  for (const Region& r : regions)
    mt.boustrophedon_length += static_cast<double>(r.tiles.size() - 1);
  for (const Backtrack& b : backtracks)
    mt.backtracking_length += b.length;
  mt.regions = regions.size();
  mt.backtracks = backtracks.size();
  out.seconds = timer.seconds();
  mt.total_seconds = out.seconds;
  return out;
}

OfflineCoverage planOfflineCoverage(const GroundTruth& truth, const Tile& start, const OfflineOptions& options)
{
  OfflineCoverage ns = planOfflineCoverage(truth, start, LaneAxis::kNorthSouth, options);
  OfflineCoverage ew = planOfflineCoverage(truth, start, LaneAxis::kEastWest, options);
  const double a = ns.metrics.coverage_length, b = ew.metrics.coverage_length;
  const bool keep_ew = b < a - 1e-9 || (b <= a + 1e-9 && ew.metrics.turns < ns.metrics.turns);
  OfflineCoverage& kept = keep_ew ? ew : ns;
  kept.seconds = ns.seconds + ew.seconds;  // both were planned
  kept.metrics.total_seconds = kept.seconds;
  return std::move(kept);
}

RunRecord offlineRunRecord(const OfflineCoverage& offline, const GroundTruth& truth, const std::string& map_name,
                           const Tile& start)
{
  RunRecord r;
  r.map = map_name;
  r.planner = "offline";
  r.sensor = "none";
  r.robot_radius = truth.tile_size / 2.0;
  r.tile_size = truth.tile_size;
  r.grid_origin = truth.origin;
  r.cols = truth.cols;
  r.rows = truth.rows;
  r.start = start;
  offline_detail::splitPath(offline.path, offline.lane, r.regions, r.backtracks);
  r.metrics = offline.metrics;
  return r;
}

}  // namespace online_coverage
