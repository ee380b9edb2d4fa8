#include <online_coverage/mapping/laser_scanner.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace mapping
{
namespace
{
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
/// How far inside the first blocked pixel a hit is reported [m].
constexpr double kHitDepth = 1e-4;

bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

void LaserConfig::validate() const
{
  auto bad = [](const std::string& what) { throw std::invalid_argument("laser: " + what); };
  if (beams < 1)
    bad("beams = " + std::to_string(beams) + " must be at least 1");
  if (!(fov > 0.0) || !(fov <= kTwoPi + 1e-9))
    bad("field of view " + std::to_string(fov) + " rad must be in (0, 2 pi]");
  if (!finiteNonNegative(min_range))
    bad("min range " + std::to_string(min_range) + " m must be finite and >= 0");
  if (!std::isfinite(max_range) || !(max_range > min_range))
    bad("max range " + std::to_string(max_range) + " m must be finite and above the min range");
  if (!finiteNonNegative(angular_noise))
    bad("angular noise " + std::to_string(angular_noise) + " rad must be finite and >= 0");
  if (!finiteNonNegative(range_noise))
    bad("range noise " + std::to_string(range_noise) + " m must be finite and >= 0");
  if (!std::isfinite(mount_height))
    bad("mount height must be finite");
  if (!mount_offset.allFinite() || mount_offset.norm() > 1.0)
    bad("mount offset (" + std::to_string(mount_offset.x()) + ", " + std::to_string(mount_offset.y()) +
        ") m must be finite and within 1 m of the robot's centre");
}

double LaserConfig::beamAngle(int k) const
{
  if (fov >= kTwoPi - 1e-9)
    return -kTwoPi / 2.0 + kTwoPi * k / beams;
  if (beams == 1)
    return 0.0;
  return -fov / 2.0 + fov * k / (beams - 1);
}

Eigen::Vector3d LaserScan::pointInSensor(std::size_t k) const
{
  return { ranges[k] * std::cos(angles[k]), ranges[k] * std::sin(angles[k]), 0.0 };
}

Eigen::Vector3d LaserScan::pointInMap(std::size_t k) const
{
  const double a = pose.yaw + angles[k];
  return { pose.x + ranges[k] * std::cos(a), pose.y + ranges[k] * std::sin(a), mount_height };
}

RayCastGrid::RayCastGrid(const GroundTruth& truth)
  : width_(truth.image.width),
    height_(truth.image.height),
    resolution_(truth.metadata.resolution),
    origin_(truth.metadata.origin.head<2>())
{
  if (width_ <= 0 || height_ <= 0 || !(resolution_ > 0.0))
    throw std::invalid_argument("laser: the ground truth has no occupancy image to cast rays against");
  blocked_.assign(static_cast<std::size_t>(width_ + 2) * static_cast<std::size_t>(height_ + 2), 1);
  for (int r = 0; r < height_; ++r)
  {
    const int image_row = height_ - 1 - r;  // image row 0 is the north
    for (int c = 0; c < width_; ++c)
      blocked_[paddedIndex(c, r)] = truth.image.isFree(c, image_row) ? 0 : 1;
  }
}

void RayCastGrid::pad(const std::vector<std::uint8_t>& unpadded)
{
  blocked_.assign(static_cast<std::size_t>(width_ + 2) * static_cast<std::size_t>(height_ + 2), 1);
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
      blocked_[paddedIndex(c, r)] = unpadded[static_cast<std::size_t>(r) * width_ + c] != 0 ? 1 : 0;
}

RayCastGrid::RayCastGrid(int width, int height, double resolution, const Eigen::Vector2d& origin,
                         std::vector<std::uint8_t> blocked)
  : width_(width), height_(height), resolution_(resolution), origin_(origin)
{
  if (width_ <= 0 || height_ <= 0 || !(resolution_ > 0.0) ||
      blocked.size() != static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_))
    throw std::invalid_argument("laser: ray-cast grid size does not match its bitmap");
  pad(blocked);
}

bool RayCastGrid::inside(double x, double y) const
{
  const double px = (x - origin_.x()) / resolution_, py = (y - origin_.y()) / resolution_;
  return px >= 0.0 && py >= 0.0 && px < width_ && py < height_;
}

bool RayCastGrid::blocked(double x, double y) const
{
  if (!inside(x, y))
    return true;
  return blockedPixel(static_cast<int>(std::floor((x - origin_.x()) / resolution_)),
                      static_cast<int>(std::floor((y - origin_.y()) / resolution_)));
}

double RayCastGrid::castRay(double x, double y, double angle, double max_range) const
{
  return castRay(x, y, Eigen::Vector2d(std::cos(angle), std::sin(angle)), max_range);
}

double RayCastGrid::castRay(double x, double y, const Eigen::Vector2d& direction, double max_range) const
{
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double px = (x - origin_.x()) / resolution_, py = (y - origin_.y()) / resolution_;
  if (!std::isfinite(px) || !std::isfinite(py))
    return kInf;
  int c = static_cast<int>(std::floor(px)), r = static_cast<int>(std::floor(py));
  if (blockedPixel(c, r))
    return 0.0;
  const double dx = direction.x(), dy = direction.y();
  const int step_c = dx > 0 ? 1 : -1, step_r = dy > 0 ? 1 : -1;
  double t_max_c = dx > 0 ? (c + 1 - px) / dx : (dx < 0 ? (px - c) / -dx : kInf);
  double t_max_r = dy > 0 ? (r + 1 - py) / dy : (dy < 0 ? (py - r) / -dy : kInf);
  const double t_delta_c = dx != 0 ? 1.0 / std::abs(dx) : kInf;
  const double t_delta_r = dy != 0 ? 1.0 / std::abs(dy) : kInf;
  const double t_end = max_range / resolution_;  // [pixels]
  // (c, r) is on the grid: the walk moves an index into the padded bitmap, whose ring stops it at the border.
  const std::ptrdiff_t step_at_c = step_c, step_at_r = step_r * static_cast<std::ptrdiff_t>(width_ + 2);
  const std::uint8_t* at = blocked_.data() + paddedIndex(c, r);
  while (true)
  {
    double t;
    if (t_max_c < t_max_r)
    {
      t = t_max_c;
      at += step_at_c;
      t_max_c += t_delta_c;
    }
    else
    {
      t = t_max_r;
      at += step_at_r;
      t_max_r += t_delta_r;
    }
    if (t > t_end)
      return kInf;
    if (*at != 0)
      return t * resolution_;
  }
}

SimulatedLaser::SimulatedLaser(const GroundTruth& truth, const LaserConfig& config)
  : SimulatedLaser(RayCastGrid(truth), config)
{}

SimulatedLaser::SimulatedLaser(RayCastGrid grid, const LaserConfig& config)
  : grid_(std::move(grid)), config_(config), rng_(config.seed)
{
  config_.validate();
  angles_.resize(static_cast<std::size_t>(config_.beams));
  for (int k = 0; k < config_.beams; ++k)
    angles_[k] = config_.beamAngle(k);
}

LaserScan SimulatedLaser::scan(const Pose2D& pose) { return cast(pose, nullptr); }

LaserScan SimulatedLaser::scan(const Pose2D& pose, const ObstacleSnapshot& dynamic)
{
  return cast(pose, dynamic.empty() ? nullptr : &dynamic);
}

LaserScan SimulatedLaser::cast(const Pose2D& robot, const ObstacleSnapshot* dynamic)
{
  LaserScan s;
  Pose2D pose = robot;  // the scanner's
  if (!config_.mount_offset.isZero())
  {
    const double c = std::cos(robot.yaw), sn = std::sin(robot.yaw);
    pose.x += c * config_.mount_offset.x() - sn * config_.mount_offset.y();
    pose.y += sn * config_.mount_offset.x() + c * config_.mount_offset.y();
  }
  s.pose = pose;
  s.mount_height = config_.mount_height;
  s.min_range = config_.min_range;
  s.max_range = config_.max_range;
  s.angles = angles_;
  s.ranges.resize(angles_.size());
  // Without angular noise each beam's direction depends on the yaw alone, which a robot on a lane keeps: the
  // sines and cosines are computed again only when it changes (bit for bit; the same inputs, the same values).
  const bool noiseless = config_.angular_noise == 0.0;
  if (noiseless && (directions_.empty() || std::memcmp(&directions_yaw_, &pose.yaw, sizeof(double)) != 0))
  {
    directions_yaw_ = pose.yaw;
    directions_.resize(angles_.size());
    for (std::size_t k = 0; k < angles_.size(); ++k)
    {
      const double a = pose.yaw + angles_[k];
      directions_[k] = Eigen::Vector2d(std::cos(a), std::sin(a));
    }
  }
  for (std::size_t k = 0; k < angles_.size(); ++k)
  {
    double a = pose.yaw + angles_[k];
    if (!noiseless)
      a += config_.angular_noise * unit_(rng_);
    double range = noiseless ? grid_.castRay(pose.x, pose.y, directions_[k], config_.max_range)
                             : grid_.castRay(pose.x, pose.y, a, config_.max_range);
    if (dynamic)  // the static map's path stays one branch per beam
      range = std::min(range, dynamic->castRay(pose.x, pose.y, a, std::min(range, config_.max_range)));
    if (std::isfinite(range))
    {
      range += kHitDepth;
      if (config_.range_noise > 0.0)
        range += config_.range_noise * unit_(rng_);
      // A noisy hit may land beyond max_range: it stays there, an invalid reading the mapper skips,
      // never a no-return beam that would clear space through the obstacle.
    }
    else
      range = config_.max_range;
    s.ranges[k] = range;
  }
  rays_ += angles_.size();
  return s;
}

}  // namespace mapping
}  // namespace online_coverage
