#include "offline_detail.h"

#include <online_coverage/core/grid_search.h>

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace online_coverage
{
namespace offline_detail
{
Tour bestWays(const TourProblem& p, const std::vector<int>& order)
{
  const std::size_t n = order.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::array<double, 4>> f(n);
  std::vector<std::array<int, 4>> from(n);
  const std::size_t start = 4 * p.cells;
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto c = static_cast<std::size_t>(order[i]);
    for (int k = 0; k < 4; ++k)
    {
      const std::size_t in = 4 * c + p.entry[c][k];
      double best = kInf;
      int arg = 0;
      if (i == 0)
        best = p.d(start, in);
      else
      {
        const auto b = static_cast<std::size_t>(order[i - 1]);
        for (int q = 0; q < 4; ++q)
        {
          const double v = f[i - 1][q] + p.d(4 * b + p.exit[b][q], in);
          if (v < best)
          {
            best = v;
            arg = q;
          }
        }
      }
      f[i][k] = best + p.sweep[c][k];
      from[i][k] = arg;
    }
  }
  Tour t;
  t.order = order;
  t.way.assign(n, 0);
  if (n == 0)
    return t;
  int k = static_cast<int>(std::min_element(f[n - 1].begin(), f[n - 1].end()) - f[n - 1].begin());
  t.cost = f[n - 1][k];
  for (std::size_t i = n; i-- > 0;)
  {
    t.way[i] = k;
    k = from[i][k];
  }
  return t;
}

Tour improveTour(const TourProblem& p, std::vector<int> order, std::size_t budget)
{
  Tour best = bestWays(p, order);
  const std::size_t n = order.size();
  std::size_t spent = n;
  auto consider = [&](std::vector<int>&& candidate) {
    spent += n;
    Tour t = bestWays(p, candidate);
    if (t.cost < best.cost - 1e-9)
    {
      best = std::move(t);
      return true;
    }
    return false;
  };
  bool improved = true;
  while (improved && spent < budget)
  {
    improved = false;
    // A stretch [i, j] reversed.
    for (std::size_t i = 0; i + 1 < n && spent < budget; ++i)
      for (std::size_t j = i + 1; j < n && spent < budget; ++j)
      {
        std::vector<int> c = best.order;
        std::reverse(c.begin() + i, c.begin() + j + 1);
        improved |= consider(std::move(c));
      }
    // A block of 1-3 cells [i, i + len) moved to before position t of what is left.
    for (std::size_t len = 1; len <= 3 && spent < budget; ++len)
      for (std::size_t i = 0; i + len <= n && spent < budget; ++i)
        for (std::size_t t = 0; t + len <= n && spent < budget; ++t)
        {
          if (t == i)
            continue;
          std::vector<int> rest = best.order;
          const std::vector<int> block(rest.begin() + i, rest.begin() + i + len);
          rest.erase(rest.begin() + i, rest.begin() + i + len);
          rest.insert(rest.begin() + std::min(t, rest.size()), block.begin(), block.end());
          improved |= consider(std::move(rest));
        }
  }
  return best;
}

void splitPath(const std::vector<Tile>& path, const std::vector<std::uint8_t>& lane, std::vector<Region>& regions,
               std::vector<Backtrack>& backtracks)
{
  regions.assign(1, Region{});
  regions.back().index = 1;
  regions.back().tiles.push_back(path.front());
  bool in_backtrack = false;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const Tile& a = path[k - 1];
    const Tile& b = path[k];
    const bool four = std::abs(a.i - b.i) + std::abs(a.j - b.j) == 1;
    if (four && !in_backtrack)
    {
      regions.back().tiles.push_back(b);
      continue;
    }
    if (!in_backtrack)
    {
      backtracks.push_back(Backtrack{});
      backtracks.back().waypoints.push_back(a);
      in_backtrack = true;
    }
    if (!four)  // a 4-neighbour step ends the backtrack at a (its last waypoint); the next region starts there
      backtracks.back().waypoints.push_back(b);
    if (four || lane[k] || k + 1 == path.size())
    {
      Region next;
      next.index = static_cast<int>(regions.size()) + 1;
      next.tiles.push_back(backtracks.back().waypoints.back());
      if (four)
        next.tiles.push_back(b);
      regions.push_back(std::move(next));
      in_backtrack = false;
    }
  }
  for (Region& r : regions)
  {
    r.start = r.tiles.front();
    r.end = r.tiles.back();
  }
  for (std::size_t k = 0; k < backtracks.size(); ++k)
  {
    Backtrack& b = backtracks[k];
    b.from = b.waypoints.front();
    b.to = b.waypoints.back();
    b.length = polylineLength(b.waypoints);
  }
}

}  // namespace offline_detail
}  // namespace online_coverage
