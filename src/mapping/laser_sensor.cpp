#include <online_coverage/mapping/laser_sensor.h>

#include <online_coverage/core/cpu_time.h>
#include <online_coverage/core/stopwatch.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace mapping
{
void LaserSensorConfig::validate() const
{
  laser.validate();
  map.validate();
  projection.validate();
  if (!(linear_update >= 0.0) || !std::isfinite(linear_update) || !(angular_update >= 0.0) ||
      !std::isfinite(angular_update))
    throw std::invalid_argument("laser: the motion filter's linear_update " + std::to_string(linear_update) +
                                " m and angular_update " + std::to_string(angular_update) +
                                " rad must be finite and >= 0 (0: no filter)");
  if (laser.mount_height < projection.z_min || laser.mount_height > projection.z_max)
    throw std::invalid_argument("laser: mount height " + std::to_string(laser.mount_height) +
                                " m lies outside the height band [" + std::to_string(projection.z_min) + ", " +
                                std::to_string(projection.z_max) + "] m: no beam would reach the projection");
}

namespace
{
ScanMapperConfig mapperConfig(const LaserSensorConfig& c, const Eigen::Vector2d& origin, double tile_size)
{
  ScanMapperConfig m;
  m.map = c.map;
  m.projection = c.projection;
  m.clear_obstacles = c.clear_obstacles;
  m.confirm_scans = c.confirm_scans;
  m.confirm_dense_scans = c.confirm_dense_scans;
  m.linear_update = c.linear_update;
  m.angular_update = c.angular_update;
  if (c.align_voxels)
    m.frame_shift = voxelFrameShift(origin, tile_size, c.map.resolution);
  return m;
}
}  // namespace

LaserSensor::LaserSensor(const GroundTruth& truth, const LaserSensorConfig& config)
  : config_((config.validate(), config)),
    laser_(truth, config.laser),
    mapper_(truth.cols, truth.rows, truth.origin, truth.tile_size, mapperConfig(config, truth.origin, truth.tile_size))
{}

LaserSensor::LaserSensor(const GroundTruth& truth, const CoverageModel& grid, const LaserSensorConfig& config)
  : config_((config.validate(), config)),
    laser_(truth, config.laser),
    mapper_(grid, mapperConfig(config, grid.origin(), grid.tileSize()))
{}

SenseResult LaserSensor::sense(const Pose2D& pose, CoverageModel& model)
{
  const bool finite = std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.yaw);
  if (finite && model.growthPolicy().enabled && laser_.grid().inside(pose.x, pose.y))
    model.growToInclude(Eigen::Vector2d(pose.x, pose.y), Eigen::Vector2d(pose.x, pose.y));  // a growing grid
  if (!finite || !model.worldToTile(Eigen::Vector2d(pose.x, pose.y)) || !laser_.grid().inside(pose.x, pose.y))
  {
    ++pose_rejections_;
    SenseResult r;
    r.skipped_readings = 1;
    return r;
  }
  // The motion filter: no rays cast for a scan that is left out. Never with moving obstacles: the executor
  // watches every scan for them (lastScan()).
  if (dynamic_.empty() && mapper_.filterScan(pose, model))
    return {};
  const Stopwatch timer;
  const double c0 = processCpuSeconds();
  last_scan_ = dynamic_.empty() ? laser_.scan(pose) : laser_.scan(pose, dynamic_);
  raycast_cpu_seconds_ += processCpuSeconds() - c0;
  raycast_seconds_ += timer.seconds();
  return insertScan(last_scan_, model);
}

SenseResult LaserSensor::insertScan(const LaserScan& scan, CoverageModel& model)
{
  const Stopwatch timer;
  const double c0 = processCpuSeconds();
  SenseResult r = mapper_.insertScan(scan, model);
  mapping_cpu_seconds_ += processCpuSeconds() - c0;
  mapping_seconds_ += timer.seconds();
  return r;
}

LaserSensorStats LaserSensor::stats() const
{
  const ScanMapperStats& m = mapper_.stats();
  LaserSensorStats s;
  s.scans = m.scans + pose_rejections_;
  s.rejected_scans = m.rejected_scans + pose_rejections_;
  s.skipped_readings = m.skipped_readings + pose_rejections_;
  s.rays = m.rays;
  s.tile_changes = m.tile_changes;
  s.suppressed_obstacles = m.suppressed_obstacles;
  s.kept_obstacles = m.kept_obstacles;
  s.filtered_scans = m.filtered_scans;
  s.raycast_seconds = raycast_seconds_;
  s.raycast_cpu_seconds = raycast_cpu_seconds_;
  s.mapping_seconds = mapping_seconds_;
  s.mapping_cpu_seconds = mapping_cpu_seconds_;
  s.insert_seconds = m.insert_seconds;
  s.projection_seconds = m.projection_seconds;
  return s;
}

}  // namespace mapping
}  // namespace online_coverage
