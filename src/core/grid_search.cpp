#include <online_coverage/core/grid_search.h>

#include <algorithm>

namespace online_coverage
{
namespace
{
// Tolerance of the clearance test [tiles]: a disc exactly touching a blocked tile is clear.
constexpr double kClearanceEpsilon = 1e-9;

double pointBoxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi)
{
  const double dx = std::max({ lo.x() - p.x(), 0.0, p.x() - hi.x() });
  const double dy = std::max({ lo.y() - p.y(), 0.0, p.y() - hi.y() });
  return std::hypot(dx, dy);
}

double pointSegmentDistance(const Eigen::Vector2d& c, const Eigen::Vector2d& p, const Eigen::Vector2d& q)
{
  const Eigen::Vector2d v = q - p;
  const double l2 = v.squaredNorm();
  const double t = l2 == 0.0 ? 0.0 : std::clamp((c - p).dot(v) / l2, 0.0, 1.0);
  return (p + t * v - c).norm();
}

// Liang-Barsky: does the segment meet the closed box?
bool segmentMeetsBox(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& lo,
                     const Eigen::Vector2d& hi)
{
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = q - p;
  const double pk[4] = { -d.x(), d.x(), -d.y(), d.y() };
  const double qk[4] = { p.x() - lo.x(), hi.x() - p.x(), p.y() - lo.y(), hi.y() - p.y() };
  for (int k = 0; k < 4; ++k)
  {
    if (pk[k] == 0.0)
    {
      if (qk[k] < 0.0)
        return false;
      continue;
    }
    const double t = qk[k] / pk[k];
    if (pk[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1)
      return false;
  }
  return true;
}

}  // namespace

double polylineLength(const std::vector<Tile>& path)
{
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
    length += euclidean(path[k - 1], path[k]);
  return length;
}

double segmentBoxDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& lo,
                          const Eigen::Vector2d& hi)
{
  if (segmentMeetsBox(p, q, lo, hi))
    return 0.0;
  // Disjoint convex sets in the plane: the closest pair involves an endpoint or a box corner.
  double d = std::min(pointBoxDistance(p, lo, hi), pointBoxDistance(q, lo, hi));
  const Eigen::Vector2d corners[4] = { lo, { hi.x(), lo.y() }, hi, { lo.x(), hi.y() } };
  for (const auto& c : corners)
    d = std::min(d, pointSegmentDistance(c, p, q));
  return d;
}

bool segmentClear(const CoverageModel& m, const Eigen::Vector2d& p, const Eigen::Vector2d& q, double radius)
{
  const double r = radius;
  const double dx = q.x() - p.x();
  const int x_first = static_cast<int>(std::floor(std::min(p.x(), q.x()) - r));
  const int x_last = static_cast<int>(std::floor(std::max(p.x(), q.x()) + r));
  for (int x = x_first; x <= x_last; ++x)
  {
    // The part of the segment whose disc can reach column [x, x + 1].
    double t0 = 0.0, t1 = 1.0;
    const double a = x - r, b = x + 1 + r;
    if (dx == 0.0)
    {
      if (p.x() < a || p.x() > b)
        continue;
    }
    else
    {
      double ta = (a - p.x()) / dx, tb = (b - p.x()) / dx;
      if (ta > tb)
        std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1)
        continue;
    }
    const double y0 = p.y() + t0 * (q.y() - p.y());
    const double y1 = p.y() + t1 * (q.y() - p.y());
    const int y_first = static_cast<int>(std::floor(std::min(y0, y1) - r));
    const int y_last = static_cast<int>(std::floor(std::max(y0, y1) + r));
    for (int y = y_first; y <= y_last; ++y)
    {
      if (m.traversable({ x, y }))
        continue;
      const Eigen::Vector2d lo(x, y), hi(x + 1, y + 1);
      if (segmentBoxDistance(p, q, lo, hi) < r - kClearanceEpsilon)
        return false;
    }
  }
  return true;
}

std::vector<Tile> smoothPath(const CoverageModel& m, const std::vector<Tile>& path, double radius)
{
  if (path.size() <= 2)
    return path;
  auto centre = [](const Tile& t) { return Eigen::Vector2d(t.i + 0.5, t.j + 0.5); };
  std::vector<Tile> out{ path.front() };
  std::size_t i = 0;
  while (i + 1 < path.size())
  {
    std::size_t next = i + 1;
    for (std::size_t j = path.size() - 1; j > i + 1; --j)
    {
      if (segmentClear(m, centre(path[i]), centre(path[j]), radius))
      {
        next = j;
        break;
      }
    }
    out.push_back(path[next]);
    i = next;
  }
  return out;
}

}  // namespace online_coverage
