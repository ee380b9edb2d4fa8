// CoverageRos: range data (the tf filter, the mapping queue and thread, scans and clouds into the OctoMap),
// the prior map and the coverage area.
#include <online_coverage/ros/coverage_ros.h>

#include "coverage_ros_common.h"

#include <online_coverage/core/cpu_time.h>
#include <online_coverage/mapping/octomap_io.h>
#include <online_coverage/ros/callback_guard.h>
#include <online_coverage/ros/conversions.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <utility>

namespace online_coverage
{
using coverage_ros_detail::kLogger;
using coverage_ros_detail::SteadyClock;

void CoverageRos::afterInsert(const SenseResult& result, const ros::Time& stamp, double wall_seconds,
                              double cpu_seconds)
{
  warnGrowthStopped();
  ++scans_inserted_;
  if (executor_)
    executor_->scanInserted();
  readings_skipped_ += result.skipped_readings;
  last_scan_seconds_ = cpu_seconds;
  last_scan_wall_seconds_ = wall_seconds;
  max_scan_seconds_ = std::max(max_scan_seconds_, cpu_seconds);
  last_latency_ = (ros::Time::now() - stamp).toSec();
  if (result.skipped_readings > 0)
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, kLogger,
                                   result.skipped_readings
                                       << " invalid readings (NaN, infinite or out of range) skipped "
                                          "in the last scan; "
                                       << readings_skipped_ << " in all");
  if (mapper_->map().memoryFull() && !memory_warned_)
  {
    memory_warned_ = true;
    ROS_ERROR_STREAM_NAMED(kLogger, "the OctoMap reached "
                                        << mapper_->map().memoryBytes() / (1024.0 * 1024.0)
                                        << " MiB, the bound ~max_octree_mb = " << params_.max_octree_mb
                                        << ": later scans are dropped (counted in ~status "
                                           "scans_dropped), the map so far is kept. Raise "
                                           "~max_octree_mb, or lower ~grid_size or raise "
                                           "~octomap_resolution.");
  }
}

std::optional<geometry_msgs::TransformStamped> CoverageRos::sensorTransform(const std_msgs::Header& header,
                                                                            const char* what)
{
  try
  {
    return tf_buffer_.lookupTransform(params_.map_frame, header.frame_id, header.stamp);
  }
  catch (const tf2::TransformException& e)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, what << " rejected: " << e.what());
    return std::nullopt;
  }
}

void CoverageRos::onFilterFailure(const std_msgs::Header& header, const char* what,
                                  tf2_ros::filter_failure_reasons::FilterFailureReason reason)
{
  guardCallback(kLogger, "the tf filter's failure callback", [&] {
    ++scans_rejected_;
    const char* why = "its transform did not arrive before newer messages pushed it out of the tf filter's queue";
    if (reason == tf2_ros::filter_failure_reasons::OutTheBack)
      why = "it is older than the tf buffer holds";
    else if (reason == tf2_ros::filter_failure_reasons::EmptyFrameID)
      why = "its frame_id is empty";
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger,
                                   what << " at " << header.stamp << " in frame '" << header.frame_id
                                        << "' rejected (no transform to " << params_.map_frame << "): " << why << "; "
                                        << scans_rejected_.load() << " rejected in all");
  });
}

void CoverageRos::onScan(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  guardCallback(kLogger, "the scan callback", [&] {
    auto tf = sensorTransform(msg->header, "scan");
    if (tf)
      enqueue({ msg, nullptr, std::move(*tf), msg->header.stamp });
  });
}

void CoverageRos::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg)
{
  guardCallback(kLogger, "the cloud callback", [&] {
    auto tf = sensorTransform(msg->header, "cloud");
    if (tf)
      enqueue({ nullptr, msg, std::move(*tf), msg->header.stamp });
  });
}

void CoverageRos::enqueue(PendingScan item)
{
  std::size_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    // Stamp order: the filter's callbacks may run on several threads of the manager.
    auto at = queue_.end();
    while (at != queue_.begin() && std::prev(at)->stamp > item.stamp)
      --at;
    queue_.insert(at, std::move(item));
    if (queue_.size() > static_cast<std::size_t>(params_.scan_queue_size))
    {
      queue_.pop_front();
      dropped = ++scans_dropped_;
    }
    queue_peak_ = std::max(queue_peak_, queue_.size());
  }
  queue_cv_.notify_one();
  if (dropped == 1)
    ROS_WARN_STREAM_NAMED(kLogger,
                          "the mapping cannot keep up with the range data: the oldest waiting message was "
                          "dropped (~scan_queue_size = "
                              << params_.scan_queue_size
                              << " full). Dropped messages are counted in ~status scans_dropped; lower "
                                 "~max_range or raise ~octomap_resolution to map faster.");
  else if (dropped > 1)
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, kLogger,
                                   dropped << " range messages dropped so far: the mapping cannot keep up");
}

void CoverageRos::mappingLoop()
{
  for (;;)
  {
    PendingScan item;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_)
        return;
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    try
    {
      if (item.scan)
        insertScan(*item.scan, item.tf);
      else if (item.cloud)
        insertCloud(*item.cloud, item.tf);
    }
    catch (const std::exception& e)
    {
      ++scans_rejected_;
      ROS_ERROR_STREAM_THROTTLE_NAMED(5.0, kLogger, "range message at " << item.stamp << " rejected: " << e.what());
    }
  }
}

void CoverageRos::insertScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::TransformStamped& tf)
{
  const auto t0 = SteadyClock::now();
  const double c0 = threadCpuSeconds();
  std::string why;
  const std::optional<mapping::LaserScan> converted = toLaserScan(msg, tf, &why);
  if (!converted)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "scan at " << msg.header.stamp << " rejected: " << why);
    return;
  }
  const mapping::LaserScan& scan = *converted;
  // The executor watches the corridor ahead with every scan's end points in the map frame (the transform the scan
  // is inserted with), whatever the mapping does with the scan (a motion filter, a full queue).
  if (executor_ && params_.drive)
  {
    ScanEnds ends = scanEndPoints(scan);
    executor_->setRangeNoise(mapper_->map().rangeNoiseSigma());  // estimated up to the previous scan
    executor_->observeScan({ scan.pose.x, scan.pose.y }, std::move(ends.points), std::move(ends.hits),
                           msg.header.stamp.toSec());
  }
  const std::size_t dropped_before = mapper_->stats().dropped_scans;
  const SenseResult result = mapper_->insertScan(scan, *model_);
  if (mapper_->stats().dropped_scans != dropped_before)
  {
    ++scans_dropped_;
    return;
  }
  if (result.skipped_readings == msg.ranges.size() && !msg.ranges.empty())
    ++scans_rejected_;
  afterInsert(result, msg.header.stamp, std::chrono::duration<double>(SteadyClock::now() - t0).count(),
              threadCpuSeconds() - c0);
}

void CoverageRos::insertCloud(const sensor_msgs::PointCloud2& msg, const geometry_msgs::TransformStamped& tf)
{
  const auto t0 = SteadyClock::now();
  const double c0 = threadCpuSeconds();
  const Eigen::Isometry3d T = toEigen(tf);
  CloudPoints cloud;
  try
  {
    cloud = toCloudPoints(msg, T);
  }
  catch (const std::exception& e)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "cloud without float x, y, z fields dropped: " << e.what());
    return;
  }
  const std::size_t dropped_before = mapper_->stats().dropped_scans;
  SenseResult result = mapper_->insertCloud(T.translation(), cloud.points, params_.max_range, *model_);
  if (mapper_->stats().dropped_scans != dropped_before)
  {
    ++scans_dropped_;
    return;
  }
  result.skipped_readings += cloud.invalid;
  afterInsert(result, msg.header.stamp, std::chrono::duration<double>(SteadyClock::now() - t0).count(),
              threadCpuSeconds() - c0);
}

void CoverageRos::onPrior(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  guardCallback(kLogger, "the prior callback", [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!priorConsistent(*msg))
    {
      ROS_WARN_NAMED(kLogger, "prior occupancy grid ignored: inconsistent size or resolution");
      return;
    }
    if (params_.growing())
    {
      // A growing grid takes the prior's extent in (up to ~max_grid_tiles).
      const Eigen::Vector2d o(msg->info.origin.position.x, msg->info.origin.position.y);
      model_->growToInclude(o, o + Eigen::Vector2d(msg->info.width, msg->info.height) * msg->info.resolution);
      warnGrowthStopped();
    }
    std::size_t applied = applyPrior(*msg, *model_);
    if (area_)
      applied += area_->apply(*model_);
    ROS_INFO_STREAM_NAMED(kLogger, "prior occupancy grid applied to " << applied << " tiles");
  });
}

void CoverageRos::onArea(const geometry_msgs::PolygonStamped::ConstPtr& msg)
{
  guardCallback(kLogger, "the ~coverage_area callback", [&] {
    const std::string frame = msg->header.frame_id.empty() ? params_.map_frame : msg->header.frame_id;
    std::vector<Eigen::Vector2d> vertices;
    try
    {
      const geometry_msgs::TransformStamped tf = tf_buffer_.lookupTransform(params_.map_frame, frame, ros::Time(0));
      vertices = transformPolygon(msg->polygon, tf);
    }
    catch (const tf2::TransformException& e)
    {
      ROS_WARN_STREAM_NAMED(kLogger, "~coverage_area ignored (the area so far is kept): no transform "
                                         << params_.map_frame << " <- " << frame << ": " << e.what());
      return;
    }
    std::optional<CoverageArea> area;
    try
    {
      area.emplace(vertices, "topic ~coverage_area");
    }
    catch (const std::invalid_argument& e)
    {
      ROS_WARN_STREAM_NAMED(kLogger, e.what() << "; ignored, the area so far is kept");
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (engine_ && engine_->started() && !area->contains(last_robot_))
      ROS_WARN_STREAM_NAMED(kLogger, "topic ~coverage_area: the robot at (" << last_robot_.x() << ", "
                                                                            << last_robot_.y()
                                                                            << ") is outside the new area; it will not "
                                                                               "start (or go on) until it is inside");
    area_ = area;
    mapper_->setArea(area_);
    const std::size_t changed = area_->apply(*model_);
    if (executor_)
      executor_->scanInserted();
    ROS_INFO_STREAM_NAMED(kLogger, "coverage area of " << vertices.size() << " vertices, " << area_->area()
                                                       << " m^2: " << changed << " known tiles outside it excluded");
  });
}

}  // namespace online_coverage
