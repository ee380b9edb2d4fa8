#include "offline_detail.h"

#include <online_coverage/core/grid_search.h>

#include <algorithm>
#include <cstddef>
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

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
using Ways = std::array<double, 4>;

/// Forward and backward costs of an order: f[i][k] up to cell i's sweep entered by way k, g[i][k] from there on.
struct Costs
{
  std::vector<Ways> f, g;
};

/// The least cost of entering cell c by each way after `before` (the ways' costs up to the previous cell b).
Ways stepForward(const TourProblem& p, const Ways* before, int b, int c)
{
  Ways out;
  const std::size_t cc = static_cast<std::size_t>(c);
  for (int k = 0; k < 4; ++k)
  {
    const std::size_t in = 4 * cc + p.entry[cc][k];
    double best = kInf;
    if (!before)
      best = p.d(4 * p.cells, in);
    else
      for (int q = 0; q < 4; ++q)
        best = std::min(best, (*before)[q] + p.d(4 * static_cast<std::size_t>(b) + p.exit[b][q], in));
    out[k] = best + p.sweep[cc][k];
  }
  return out;
}

Costs costsOf(const TourProblem& p, const std::vector<int>& o)
{
  const std::size_t n = o.size();
  Costs c{ std::vector<Ways>(n), std::vector<Ways>(n) };
  for (std::size_t i = 0; i < n; ++i)
    c.f[i] = stepForward(p, i ? &c.f[i - 1] : nullptr, i ? o[i - 1] : 0, o[i]);
  for (std::size_t i = n; i-- > 0;)
  {
    const std::size_t cc = static_cast<std::size_t>(o[i]);
    for (int k = 0; k < 4; ++k)
    {
      double rest = 0.0;
      if (i + 1 < n)
      {
        rest = kInf;
        const std::size_t next = static_cast<std::size_t>(o[i + 1]);
        for (int q = 0; q < 4; ++q)
          rest = std::min(rest, p.d(4 * cc + p.exit[cc][k], 4 * next + p.entry[next][q]) + c.g[i + 1][q]);
      }
      c.g[i][k] = p.sweep[cc][k] + rest;
    }
  }
  return c;
}

/// The cost of `o` with positions [lo, lo + span.size()) replaced by span, from the costs of o: O(span).
double spliced(const TourProblem& p, const std::vector<int>& o, const Costs& c, std::size_t lo,
               const std::vector<int>& span)
{
  Ways w = stepForward(p, lo ? &c.f[lo - 1] : nullptr, lo ? o[lo - 1] : 0, span[0]);
  for (std::size_t k = 1; k < span.size(); ++k)
    w = stepForward(p, &w, span[k - 1], span[k]);
  const std::size_t after = lo + span.size();
  if (after == o.size())
    return *std::min_element(w.begin(), w.end());
  const auto b = static_cast<std::size_t>(span.back()), next = static_cast<std::size_t>(o[after]);
  double best = kInf;
  for (int k = 0; k < 4; ++k)
    for (int q = 0; q < 4; ++q)
      best = std::min(best, w[k] + p.d(4 * b + p.exit[b][k], 4 * next + p.entry[next][q]) + c.g[after][q]);
  return best;
}
}  // namespace

Tour improveTour(const TourProblem& p, std::vector<int> order, std::size_t budget, std::size_t window)
{
  const std::size_t n = order.size();
  Costs costs = costsOf(p, order);
  double cost = n ? *std::min_element(costs.f[n - 1].begin(), costs.f[n - 1].end()) : 0.0;
  std::size_t spent = n;
  std::vector<int> span;
  // Keeps order with [lo, lo + span.size()) replaced by span when that saves more than 1e-9.
  auto consider = [&](std::size_t lo) {
    spent += span.size();
    const double c = spliced(p, order, costs, lo, span);
    if (!(c < cost - 1e-9))
      return false;
    std::copy(span.begin(), span.end(), order.begin() + static_cast<std::ptrdiff_t>(lo));
    costs = costsOf(p, order);
    cost = c;
    spent += n;
    return true;
  };
  bool improved = true;
  while (improved && spent < budget)
  {
    improved = false;
    // A stretch [i, j] reversed, j - i < window.
    for (std::size_t i = 0; i + 1 < n && spent < budget; ++i)
      for (std::size_t j = i + 1; j < n && j - i < window && spent < budget; ++j)
      {
        span.assign(order.begin() + i, order.begin() + j + 1);
        std::reverse(span.begin(), span.end());
        improved |= consider(i);
      }
    // A block of 1-3 cells [i, i + len) moved to start at t, |t - i| < window.
    for (std::size_t len = 1; len <= 3 && spent < budget; ++len)
      for (std::size_t i = 0; i + len <= n && spent < budget; ++i)
        for (std::size_t t = i > window ? i - window : 0; t + len <= n && t < i + window && spent < budget; ++t)
        {
          if (t == i)
            continue;
          const std::size_t lo = std::min(i, t), hi = std::max(i, t) + len;  // the span [lo, hi) changes
          std::vector<int> rest(order.begin() + lo, order.begin() + hi);
          const std::vector<int> block(rest.begin() + (i - lo), rest.begin() + (i - lo + len));
          rest.erase(rest.begin() + (i - lo), rest.begin() + (i - lo + len));
          rest.insert(rest.begin() + (t - lo), block.begin(), block.end());
          span = std::move(rest);
          improved |= consider(lo);
        }
  }
  return bestWays(p, order);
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
