// An online estimate of a laser's range noise from the scans themselves, for the hit offset.
#pragma once

#include <online_coverage/mapping/laser_scanner.h>

#include <cstddef>
#include <vector>

namespace online_coverage
{
namespace mapping
{
/**
 * Estimates the range noise of a planar laser (one standard deviation along the beam [m]) from the scans:
 * three neighbouring hits on one surface lie on a line but for noise, so the middle one's distance from the
 * line through the outer two measures it. Per scan, the lower quartile of those distances over every triple of
 * neighbouring hits (on one surface: the outer two less than max_gap apart, the beams at most 60 degrees off
 * the surface's normal), each divided by the cosine of that angle (the distance is the noise's component along
 * the normal), is a robust value for the scan: corners, depth jumps and the steps of pixelised round walls are a
 * minority of the triples, and their large distances do not move a quartile (the median did: 5 mm on map8's
 * noise-free round obstacles, 0.2 mm with the quartile). For Gaussian range noise of deviation s on a flat
 * surface the middle hit's distance from the outer two's line has the deviation s x sqrt(1.5), whose absolute
 * value's lower quartile is 0.390 s; the estimate is the mean of the scans' quartiles over 0.390. Direction
 * noise adds its share along the normal, which is what puts hits in front of a surface too. A noise-free laser
 * on straight walls gives 0. A scan in which at least kExactShare of the triples are collinear (kExact) counts 0
 * as well: only a noise-free laser hits flat faces that exactly, and its other triples are the pixel steps of
 * round obstacles, which gave 0.5-1.1 mm (nav2's 100by100_10 map: 1.1 mm, above OnlineMap::kNoNoise, and hits
 * moved out of their pixel by the offset). Deterministic: it depends only on the scans and their order.
 */
class RangeNoiseEstimator
{
public:
  /// Scans with fewer usable triples than this add nothing.
  static constexpr std::size_t kMinTriples = 20;
  /// A triple whose middle hit is this close to the outer two's line is collinear [m] (a noise-free laser's
  /// rounding is under 1e-9 m).
  static constexpr double kExact = 1e-6;
  /// A scan with at least this share of collinear triples counts 0 (a noise-free laser: the rest are pixel
  /// steps, not noise). Gaussian noise of 0.1 mm makes about 0.6 % of the triples collinear, 1 mm 0.05 %.
  static constexpr double kExactShare = 0.05;

  /// Adds one scan (sensor-frame ranges and angles; the mapper's reading convention); @return whether it counted.
  bool add(const LaserScan& scan);
  /// The same with each beam's unit direction given (directions[k] for beam k, in any frame that is the sensor
  /// frame rotated: the distances do not change), so that a caller that has them computes no cosine again.
  bool add(const LaserScan& scan, const std::vector<Eigen::Vector2d>& directions);
  /// The estimated range noise [m]; 0 before any scan counted.
  double sigma() const { return scans_ ? sum_ / static_cast<double>(scans_) / kQuartileAbs : 0.0; }
  /// Scans that counted.
  std::size_t scans() const { return scans_; }

  /// Outer hits of a triple at most this far apart [m] count as one surface.
  double max_gap = 0.3;

private:
  static constexpr double kQuartileAbs = 0.3902;  // lower quartile of |N(0, 1.5)| = 0.3186 x sqrt(1.5)
  std::vector<double> residuals_;                 // scratch
  std::vector<Eigen::Vector2d> directions_;       // scratch of add(scan)
  double sum_ = 0.0;
  std::size_t scans_ = 0;
};

}  // namespace mapping
}  // namespace online_coverage
