// CoverageRos: range data (the tf filter, the mapping queue and thread, scans and clouds into the OctoMap),
// the prior map and the coverage area.
#include <online_coverage/ros/coverage_ros.h>

#include "coverage_ros_common.h"

#include <online_coverage/core/cpu_time.h>
#include <online_coverage/mapping/octomap_io.h>

#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <utility>

namespace online_coverage
{
using coverage_ros_detail::kLogger;
using coverage_ros_detail::SteadyClock;

namespace
{
Eigen::Isometry3d toEigen(const geometry_msgs::TransformStamped& tf)
{
  const auto& q = tf.transform.rotation;
  const auto& t = tf.transform.translation;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  return T;
}
}  // namespace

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
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, kLogger, result.skipped_readings
                                                      << " invalid readings (NaN, infinite or out of range) skipped "
                                                         "in the last scan; "
                                                      << readings_skipped_ << " in all");
  if (mapper_->map().memoryFull() && !memory_warned_)
  {
    memory_warned_ = true;
    ROS_ERROR_STREAM_NAMED(kLogger, "the OctoMap reached " << mapper_->map().memoryBytes() / (1024.0 * 1024.0)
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
  ++scans_rejected_;
  const char* why = "its transform did not arrive before newer messages pushed it out of the tf filter's queue";
  if (reason == tf2_ros::filter_failure_reasons::OutTheBack)
    why = "it is older than the tf buffer holds";
  else if (reason == tf2_ros::filter_failure_reasons::EmptyFrameID)
    why = "its frame_id is empty";
  ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, what << " at " << header.stamp << " in frame '" << header.frame_id
                                                    << "' rejected (no transform to " << params_.map_frame
                                                    << "): " << why << "; " << scans_rejected_.load() << " rejected in all");
}

void CoverageRos::onScan(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  auto tf = sensorTransform(msg->header, "scan");
  if (tf)
    enqueue({ msg, nullptr, std::move(*tf), msg->header.stamp });
}

void CoverageRos::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg)
{
  auto tf = sensorTransform(msg->header, "cloud");
  if (tf)
    enqueue({ nullptr, msg, std::move(*tf), msg->header.stamp });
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
    ROS_WARN_STREAM_NAMED(kLogger, "the mapping cannot keep up with the range data: the oldest waiting message was "
                                   "dropped (~scan_queue_size = "
                                       << params_.scan_queue_size
                                       << " full). Dropped messages are counted in ~status scans_dropped; lower "
                                          "~max_range or raise ~octomap_resolution to map faster.");
  else if (dropped > 1)
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, kLogger, dropped << " range messages dropped so far: the mapping cannot keep up");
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
  mapping::LaserScan scan;
  scan.pose.x = tf.transform.translation.x;
  scan.pose.y = tf.transform.translation.y;
  scan.pose.yaw = tf2::getYaw(tf.transform.rotation);
  scan.mount_height = tf.transform.translation.z;
  scan.min_range = msg.range_min;
  scan.max_range = msg.range_max;
  // A beam count the angles cannot hold (angle_min + k increment beyond angle_max) is a broken message.
  const double span = msg.angle_min + (msg.ranges.empty() ? 0.0 : (msg.ranges.size() - 1.0) * msg.angle_increment);
  if (!msg.ranges.empty() && std::abs(msg.angle_increment) > 0 && std::isfinite(msg.angle_max) &&
      std::abs(span - msg.angle_max) > std::abs(msg.angle_increment) * 1.5 + 1e-6)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "scan at " << msg.header.stamp << " rejected: " << msg.ranges.size()
                                                            << " beams from angle_min " << msg.angle_min << " by "
                                                            << msg.angle_increment << " rad end at " << span
                                                            << ", not at angle_max " << msg.angle_max);
    return;
  }
  scan.angles.reserve(msg.ranges.size());
  scan.ranges.reserve(msg.ranges.size());
  for (std::size_t k = 0; k < msg.ranges.size(); ++k)
  {
    scan.angles.push_back(msg.angle_min + static_cast<double>(k) * msg.angle_increment);
    double r = msg.ranges[k];
    // REP 117: +inf is "no return"; the mapper reads a beam of exactly max_range as one.
    if (std::isinf(r) && r > 0)
      r = scan.max_range;
    scan.ranges.push_back(r);
  }
  // The executor watches the corridor ahead with every scan's end points in the map frame (the transform the scan
  // is inserted with), whatever the mapping does with the scan (a motion filter, a full queue).
  if (executor_ && params_.drive)
  {
    std::vector<Eigen::Vector2d> ends;
    std::vector<std::uint8_t> hits;
    ends.reserve(scan.ranges.size());
    hits.reserve(scan.ranges.size());
    for (std::size_t k = 0; k < scan.ranges.size(); ++k)
    {
      const double r = scan.ranges[k];
      if (!std::isfinite(r) || r < scan.min_range || r > scan.max_range)
        continue;
      ends.push_back(scan.pointInMap(k).head<2>());
      hits.push_back(r < scan.max_range ? 1 : 0);
    }
    executor_->observeScan({ scan.pose.x, scan.pose.y }, std::move(ends), std::move(hits), msg.header.stamp.toSec());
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
  std::vector<Eigen::Vector3d> points;
  std::size_t invalid = 0;
  try
  {
    points.reserve(static_cast<std::size_t>(msg.width) * msg.height);
    for (sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z"); x != x.end();
         ++x, ++y, ++z)
    {
      const Eigen::Vector3d p(*x, *y, *z);
      if (!p.allFinite())
      {
        ++invalid;
        continue;
      }
      points.push_back(T * p);
    }
  }
  catch (const std::exception& e)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "cloud without float x, y, z fields dropped: " << e.what());
    return;
  }
  const std::size_t dropped_before = mapper_->stats().dropped_scans;
  SenseResult result = mapper_->insertCloud(T.translation(), points, params_.max_range, *model_);
  if (mapper_->stats().dropped_scans != dropped_before)
  {
    ++scans_dropped_;
    return;
  }
  result.skipped_readings += invalid;
  afterInsert(result, msg.header.stamp, std::chrono::duration<double>(SteadyClock::now() - t0).count(),
              threadCpuSeconds() - c0);
}

void CoverageRos::onPrior(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->info.resolution <= 0 || msg->data.size() != static_cast<std::size_t>(msg->info.width) * msg->info.height)
  {
    ROS_WARN_NAMED(kLogger, "prior occupancy grid ignored: inconsistent size or resolution");
    return;
  }
  // A tile takes the prior's verdict when every prior cell centred in it agrees it is free, or one is occupied.
  const double res = msg->info.resolution;
  const Eigen::Vector2d o(msg->info.origin.position.x, msg->info.origin.position.y);
  if (params_.growing())
  {
    // A growing grid takes the prior's extent in (up to ~max_grid_tiles).
    model_->growToInclude(o, o + Eigen::Vector2d(msg->info.width, msg->info.height) * res);
    warnGrowthStopped();
  }
  std::vector<int> free_cells(model_->size(), 0), cells(model_->size(), 0), occupied(model_->size(), 0);
  for (unsigned r = 0; r < msg->info.height; ++r)
    for (unsigned c = 0; c < msg->info.width; ++c)
    {
      const auto t = model_->worldToTile(o + Eigen::Vector2d((c + 0.5) * res, (r + 0.5) * res));
      if (!t)
        continue;
      const int k = model_->index(*t);
      const int8_t v = msg->data[static_cast<std::size_t>(r) * msg->info.width + c];
      ++cells[k];
      free_cells[k] += v == 0;
      occupied[k] += v >= 65;
    }
  std::size_t applied = 0;
  for (std::size_t k = 0; k < model_->size(); ++k)
  {
    const Tile t = model_->tileAt(static_cast<int>(k));
    if (occupied[k] > 0)
      applied += model_->observe(t, Observation::kObstacle);
    else if (cells[k] > 0 && free_cells[k] == cells[k])
      applied += model_->observe(t, Observation::kFree);
  }
  if (area_)
    applied += area_->apply(*model_);
  ROS_INFO_STREAM_NAMED(kLogger, "prior occupancy grid applied to " << applied << " tiles");
}

void CoverageRos::onArea(const geometry_msgs::PolygonStamped::ConstPtr& msg)
{
  const std::string frame = msg->header.frame_id.empty() ? params_.map_frame : msg->header.frame_id;
  std::vector<Eigen::Vector2d> vertices;
  try
  {
    const geometry_msgs::TransformStamped tf = tf_buffer_.lookupTransform(params_.map_frame, frame, ros::Time(0));
    for (const geometry_msgs::Point32& p : msg->polygon.points)
    {
      geometry_msgs::Point in, out;
      in.x = p.x;
      in.y = p.y;
      in.z = p.z;
      tf2::doTransform(in, out, tf);
      vertices.emplace_back(out.x, out.y);
    }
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
    ROS_WARN_STREAM_NAMED(kLogger, "topic ~coverage_area: the robot at (" << last_robot_.x() << ", " << last_robot_.y()
                                                                          << ") is outside the new area; it will not "
                                                                             "start (or go on) until it is inside");
  area_ = area;
  mapper_->setArea(area_);
  const std::size_t changed = area_->apply(*model_);
  if (executor_)
    executor_->scanInserted();
  ROS_INFO_STREAM_NAMED(kLogger, "coverage area of " << vertices.size() << " vertices, " << area_->area()
                                                      << " m^2: " << changed << " known tiles outside it excluded");
}

}  // namespace online_coverage
