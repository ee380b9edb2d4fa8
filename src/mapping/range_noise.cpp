#include <online_coverage/mapping/range_noise.h>

#include <algorithm>
#include <cmath>

namespace online_coverage
{
namespace mapping
{
bool RangeNoiseEstimator::add(const LaserScan& scan)
{
  directions_.resize(std::min(scan.ranges.size(), scan.angles.size()));
  for (std::size_t k = 0; k < directions_.size(); ++k)
    directions_[k] = Eigen::Vector2d(std::cos(scan.angles[k]), std::sin(scan.angles[k]));
  return add(scan, directions_);
}

bool RangeNoiseEstimator::add(const LaserScan& scan, const std::vector<Eigen::Vector2d>& directions)
{
  const std::size_t n = std::min({ scan.ranges.size(), scan.angles.size(), directions.size() });
  const auto isHit = [&](std::size_t k) {
    const double r = scan.ranges[k];
    return std::isfinite(r) && directions[k].allFinite() && r >= scan.min_range && r < scan.max_range;
  };
  residuals_.clear();
  const double cos_limit = 0.5;  // beams at most 60 degrees off the surface's normal
  const auto point = [&](std::size_t j) { return Eigen::Vector2d(scan.ranges[j] * directions[j]); };
  for (std::size_t k = 1; k + 1 < n; ++k)
  {
    if (!isHit(k - 1) || !isHit(k) || !isHit(k + 1))
      continue;
    const Eigen::Vector2d a = point(k - 1), p = point(k), b = point(k + 1);
    const Eigen::Vector2d ab = b - a;
    const double len = ab.norm();
    if (!(len > 1e-9) || len > max_gap)
      continue;
    const Eigen::Vector2d normal(-ab.y() / len, ab.x() / len);
    const double along = p.norm();
    if (!(along > 0.0))
      continue;
    const double cos_incidence = std::abs(normal.dot(p)) / along;
    if (cos_incidence < cos_limit)
      continue;
    residuals_.push_back(std::abs(normal.dot(p - a)) / cos_incidence);
  }
  if (residuals_.size() < kMinTriples)
    return false;
  // A scan with kExactShare of its triples collinear to within kExact comes from a noise-free laser on flat faces:
  // range noise of 0.1 mm leaves under 1 % of the triples that close, so the scan counts 0. Its other triples
  // are pixel steps (round obstacles drawn in pixels), not noise.
  const auto exact = static_cast<std::size_t>(
      std::count_if(residuals_.begin(), residuals_.end(), [](double r) { return r < kExact; }));
  if (static_cast<double>(exact) >= kExactShare * static_cast<double>(residuals_.size()))
  {
    ++scans_;
    return true;
  }
  const auto quartile = residuals_.begin() + static_cast<std::ptrdiff_t>(residuals_.size() / 4);
  std::nth_element(residuals_.begin(), quartile, residuals_.end());
  sum_ += *quartile;
  ++scans_;
  return true;
}

}  // namespace mapping
}  // namespace online_coverage
