// A simulated planar laser scanner that casts rays against a ground-truth occupancy image (ROS-free).
#pragma once

#include <online_coverage/core/map_io.h>
#include <online_coverage/core/scenario.h>
#include <online_coverage/core/types.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace online_coverage
{
namespace mapping
{
/// Parameters of the simulated scanner; defaults are the benchmark's (`coverage_bench --sensor laser`).
struct LaserConfig
{
  int beams = 360;                            //!< beams per scan, >= 1
  double fov = 2.0 * 3.14159265358979323846;  //!< field of view [rad], (0, 2 pi], centred on the heading
  double min_range = 0.05;                    //!< shortest valid range [m], >= 0
  double max_range = 8.0;                     //!< longest range [m], > min_range; no return reads exactly max_range
  double angular_noise = 0.0;                 //!< standard deviation of the beam direction error [rad], >= 0
  double range_noise = 0.0;                   //!< standard deviation of the range error of a hit [m], >= 0
  std::uint32_t seed = 1;                     //!< seed of the noise generator
  double mount_height = 0.15;                 //!< height of the scan plane above the floor [m]
  /// The scanner's position in the robot frame [m] (x forward, y left; base_link -> laser): scans are cast from
  /// the robot pose moved by it, and LaserScan::pose is the scanner's pose. At (0, 0), the default, the scanner
  /// is at the robot's centre, which the coverage puts on tile centres: on 0.02-0.05 m pixel and voxel lattices,
  /// so 45-degree beams pass exactly through pixel corners and axis-parallel beams run along pixel edges, and a
  /// few hits per thousand end in a neighbouring free pixel or voxel (README, "The simulated laser's mount").
  Eigen::Vector2d mount_offset{ 0.0, 0.0 };

  /// @throws std::invalid_argument naming the field at fault
  void validate() const;
  /// Nominal angle of beam k in the sensor frame [rad]: evenly spread over the field of view; a full
  /// circle has no duplicate beam at +-pi.
  double beamAngle(int k) const;
};

/**
 * One scan. Ranges follow the convention of the mapper (OnlineMap::insertScan): a value in
 * [min_range, max_range) is a hit, exactly max_range a beam without return (free space only), anything
 * else (NaN, +-inf, below min_range, above max_range) an invalid reading that the mapper skips and counts.
 * The sensor frame is the robot frame lifted to the mount height: x forward, y left, z up.
 */
struct LaserScan
{
  Pose2D pose;                 //!< the scanner's pose in the map frame [m, m, rad] (the robot's moved by the mount)
  double mount_height = 0.15;  //!< [m]
  double min_range = 0.05;     //!< [m]
  double max_range = 8.0;      //!< [m]
  std::vector<double> angles;  //!< beam angles in the sensor frame [rad]
  std::vector<double> ranges;  //!< measured ranges [m], one per angle

  std::size_t size() const { return ranges.size(); }
  /// End point of beam k in the sensor frame [m].
  Eigen::Vector3d pointInSensor(std::size_t k) const;
  /// End point of beam k in the map frame [m] (z = mount height).
  Eigen::Vector3d pointInMap(std::size_t k) const;
  /// The sensor origin in the map frame [m].
  Eigen::Vector3d originInMap() const { return { pose.x, pose.y, mount_height }; }
};

/**
 * A blocked/free pixel grid for ray casting, row 0 at the south (min y). A pixel is blocked unless it
 * is free in the occupancy image (unknown pixels block, as in the tiling rule of the core); everything
 * outside the image is blocked.
 */
class RayCastGrid
{
public:
  /// From a ground truth's occupancy image and metadata (resolution, origin).
  explicit RayCastGrid(const GroundTruth& truth);
  /// From an explicit bitmap, blocked[row * width + col] with row 0 south (tests).
  RayCastGrid(int width, int height, double resolution, const Eigen::Vector2d& origin,
              std::vector<std::uint8_t> blocked);

  /// Whether the map-frame point lies on the grid.
  bool inside(double x, double y) const;
  /// Whether the pixel holding the point is blocked (true outside the grid).
  bool blocked(double x, double y) const;

  /**
   * Distance from (x, y) along the direction `angle` to the first blocked pixel (Amanatides-Woo
   * traversal), or +inf when none lies within max_range. 0 when (x, y) itself is blocked.
   * @param angle map-frame direction [rad]; @param max_range [m]
   */
  double castRay(double x, double y, double angle, double max_range) const;
  /// The same along a direction given as (cos(angle), sin(angle)), computed by the caller.
  double castRay(double x, double y, const Eigen::Vector2d& direction, double max_range) const;

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }

private:
  /// The index of pixel (c, r) in blocked_, for -1 <= c <= width, -1 <= r <= height.
  std::size_t paddedIndex(int c, int r) const
  {
    return static_cast<std::size_t>(r + 1) * static_cast<std::size_t>(width_ + 2) + static_cast<std::size_t>(c + 1);
  }
  bool blockedPixel(int c, int r) const
  {
    return c < 0 || r < 0 || c >= width_ || r >= height_ || blocked_[paddedIndex(c, r)] != 0;
  }
  void pad(const std::vector<std::uint8_t>& unpadded);

  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.0;
  Eigen::Vector2d origin_{ 0, 0 };
  /// (width + 2) x (height + 2), row-major from the south-west: the grid inside a ring of blocked pixels, so
  /// that castRay's walk needs no bounds check (a ray leaving the grid stops on the ring, as it stopped outside).
  std::vector<std::uint8_t> blocked_;
};

/**
 * The simulated scanner: casts config.beams rays from the pose against the ground truth, with Gaussian
 * angular noise (the ray is cast along the perturbed direction, reported at the nominal angle) and
 * Gaussian range noise on hits. A hit is reported 0.1 mm inside the first blocked pixel, so that the
 * end point lies in the obstacle and not on its boundary. A beam with no hit within max_range reads
 * exactly max_range (no return); a noisy hit pushed to max_range or past it keeps its value (an invalid
 * reading that the mapper skips and counts, never a no-return beam that would clear space through the
 * obstacle). Deterministic for a given seed and sequence of poses.
 */
class SimulatedLaser
{
public:
  /// @throws std::invalid_argument on an invalid config
  SimulatedLaser(const GroundTruth& truth, const LaserConfig& config);
  SimulatedLaser(RayCastGrid grid, const LaserConfig& config);

  /// One scan from the robot pose (map frame).
  LaserScan scan(const Pose2D& pose);
  /// One scan that also sees the moving obstacles and furniture of `dynamic`: each beam reads the
  /// nearer of the map's first blocked pixel and the first obstacle surface (plus the same hit depth and noise).
  LaserScan scan(const Pose2D& pose, const ObstacleSnapshot& dynamic);

  const LaserConfig& config() const { return config_; }
  const RayCastGrid& grid() const { return grid_; }
  std::size_t raysCast() const { return rays_; }

private:
  LaserScan cast(const Pose2D& pose, const ObstacleSnapshot* dynamic);

  RayCastGrid grid_;
  LaserConfig config_;
  std::mt19937 rng_;
  std::normal_distribution<double> unit_{ 0.0, 1.0 };
  std::vector<double> angles_;
  double directions_yaw_ = 0.0;              //!< the yaw directions_ was computed for (none while it is empty)
  std::vector<Eigen::Vector2d> directions_;  //!< each beam's map-frame direction at that yaw, without noise
  std::size_t rays_ = 0;
};

}  // namespace mapping
}  // namespace online_coverage
