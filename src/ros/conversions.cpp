#include <online_coverage/ros/conversions.h>

#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace online_coverage
{
geometry_msgs::TransformStamped makeTransform(const std::string& parent, const std::string& child,
                                              const ros::Time& stamp, double x, double y, double z, double yaw)
{
  geometry_msgs::TransformStamped tf;
  tf.header.frame_id = parent;
  tf.header.stamp = stamp;
  tf.child_frame_id = child;
  tf.transform.translation.x = x;
  tf.transform.translation.y = y;
  tf.transform.translation.z = z;
  tf.transform.rotation.z = std::sin(yaw / 2.0);
  tf.transform.rotation.w = std::cos(yaw / 2.0);
  return tf;
}

Eigen::Isometry3d toEigen(const geometry_msgs::TransformStamped& tf)
{
  const auto& q = tf.transform.rotation;
  const auto& t = tf.transform.translation;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  return T;
}

std::optional<mapping::LaserScan> toLaserScan(const sensor_msgs::LaserScan& msg,
                                              const geometry_msgs::TransformStamped& tf, std::string* why)
{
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
    if (why)
    {
      std::ostringstream s;
      s << msg.ranges.size() << " beams from angle_min " << msg.angle_min << " by " << msg.angle_increment
        << " rad end at " << span << ", not at angle_max " << msg.angle_max;
      *why = s.str();
    }
    return std::nullopt;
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
  return scan;
}

ScanEnds scanEndPoints(const mapping::LaserScan& scan)
{
  ScanEnds out;
  out.points.reserve(scan.ranges.size());
  out.hits.reserve(scan.ranges.size());
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)
  {
    const double r = scan.ranges[k];
    if (!std::isfinite(r) || r < scan.min_range || r > scan.max_range)
      continue;
    out.points.push_back(scan.pointInMap(k).head<2>());
    out.hits.push_back(r < scan.max_range ? 1 : 0);
  }
  return out;
}

CloudPoints toCloudPoints(const sensor_msgs::PointCloud2& msg, const Eigen::Isometry3d& T)
{
  CloudPoints out;
  out.points.reserve(static_cast<std::size_t>(msg.width) * msg.height);
  for (sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z"); x != x.end(); ++x, ++y, ++z)
  {
    const Eigen::Vector3d p(*x, *y, *z);
    if (!p.allFinite())
    {
      ++out.invalid;
      continue;
    }
    out.points.push_back(T * p);
  }
  return out;
}

std::vector<Eigen::Vector2d> transformPolygon(const geometry_msgs::Polygon& polygon,
                                              const geometry_msgs::TransformStamped& tf)
{
  std::vector<Eigen::Vector2d> vertices;
  vertices.reserve(polygon.points.size());
  for (const geometry_msgs::Point32& p : polygon.points)
  {
    geometry_msgs::Point in, out;
    in.x = p.x;
    in.y = p.y;
    in.z = p.z;
    tf2::doTransform(in, out, tf);
    vertices.emplace_back(out.x, out.y);
  }
  return vertices;
}

bool priorConsistent(const nav_msgs::OccupancyGrid& grid)
{
  return grid.info.resolution > 0 && grid.data.size() == static_cast<std::size_t>(grid.info.width) * grid.info.height;
}

std::size_t applyPrior(const nav_msgs::OccupancyGrid& grid, CoverageModel& model)
{
  if (!priorConsistent(grid))
    throw std::invalid_argument("prior occupancy grid: inconsistent size or resolution");
  // A tile takes the prior's verdict when every prior cell centred in it agrees it is free, or one is occupied.
  const double res = grid.info.resolution;
  const Eigen::Vector2d o(grid.info.origin.position.x, grid.info.origin.position.y);
  std::vector<int> free_cells(model.size(), 0), cells(model.size(), 0), occupied(model.size(), 0);
  for (unsigned r = 0; r < grid.info.height; ++r)
    for (unsigned c = 0; c < grid.info.width; ++c)
    {
      const auto t = model.worldToTile(o + Eigen::Vector2d((c + 0.5) * res, (r + 0.5) * res));
      if (!t)
        continue;
      const int k = model.index(*t);
      const int8_t v = grid.data[static_cast<std::size_t>(r) * grid.info.width + c];
      ++cells[k];
      free_cells[k] += v == 0;
      occupied[k] += v >= 65;
    }
  std::size_t applied = 0;
  for (std::size_t k = 0; k < model.size(); ++k)
  {
    const Tile t = model.tileAt(static_cast<int>(k));
    if (occupied[k] > 0)
      applied += model.observe(t, Observation::kObstacle);
    else if (cells[k] > 0 && free_cells[k] == cells[k])
      applied += model.observe(t, Observation::kFree);
  }
  return applied;
}

std::string statusState(ExecutionState state)
{
  switch (state)
  {
    case ExecutionState::kWaiting:
      return online_coverage::CoverageStatus::WAITING;
    case ExecutionState::kExploring:
      return online_coverage::CoverageStatus::EXPLORING;
    case ExecutionState::kBacktracking:
      return online_coverage::CoverageStatus::BACKTRACKING;
    case ExecutionState::kPaused:
      return online_coverage::CoverageStatus::PAUSED;
    case ExecutionState::kStopped:
      return online_coverage::CoverageStatus::STOPPED;
    case ExecutionState::kComplete:
      return online_coverage::CoverageStatus::COMPLETE;
  }
  return online_coverage::CoverageStatus::WAITING;
}

}  // namespace online_coverage
