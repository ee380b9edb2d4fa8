#include <online_coverage/mapping/online_map.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace mapping
{
namespace
{
bool openUnit(double p) { return p > 0.0 && p < 1.0; }
}  // namespace

void OnlineMapConfig::validate() const
{
  auto bad = [](const std::string& what) { throw std::invalid_argument("octomap: " + what); };
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    bad("voxel resolution " + std::to_string(resolution) + " m must be positive");
  if (!(prob_hit > 0.5 && prob_hit < 1.0))
    bad("prob_hit must be in (0.5, 1)");
  if (!(prob_miss > 0.0 && prob_miss < 0.5))
    bad("prob_miss must be in (0, 0.5)");
  if (!openUnit(occupancy_thres))
    bad("occupancy threshold must be in (0, 1)");
  if (!(clamp_min > 0.0 && clamp_min < occupancy_thres) || !(clamp_max > occupancy_thres && clamp_max < 1.0))
    bad("clamping bounds must satisfy 0 < min < threshold < max < 1");
}

OnlineMap::OnlineMap(const OnlineMapConfig& config) : config_(config)
{
  config_.validate();
  tree_ = std::make_unique<octomap::OcTree>(config_.resolution);
  tree_->setProbHit(config_.prob_hit);
  tree_->setProbMiss(config_.prob_miss);
  tree_->setOccupancyThres(config_.occupancy_thres);
  tree_->setClampingThresMin(config_.clamp_min);
  tree_->setClampingThresMax(config_.clamp_max);
  tree_->enableChangeDetection(true);
}

InsertStats OnlineMap::insertScan(const LaserScan& scan)
{
  InsertStats st;
  // The tree addresses +-2^15 voxels around the origin; keep every beam inside with a margin.
  const double half_extent = 32767.0 * config_.resolution - 2.0 * config_.resolution;
  const bool pose_ok = std::isfinite(scan.pose.x) && std::isfinite(scan.pose.y) && std::isfinite(scan.pose.yaw) &&
                       std::isfinite(scan.mount_height);
  const bool range_ok = std::isfinite(scan.min_range) && scan.min_range >= 0.0 && std::isfinite(scan.max_range) &&
                        scan.max_range > scan.min_range;
  if (!pose_ok || !range_ok || scan.ranges.empty() || scan.angles.size() != scan.ranges.size() ||
      std::abs(scan.pose.x) + scan.max_range > half_extent || std::abs(scan.pose.y) + scan.max_range > half_extent ||
      std::abs(scan.mount_height) > half_extent)
  {
    st.scan_rejected = true;
    st.skipped = scan.ranges.empty() ? 1 : scan.ranges.size();
    return st;
  }
  cloud_.clear();
  cloud_.reserve(scan.ranges.size());
  const double beyond = 1.5 * scan.max_range;  // where a no-return beam is put: insertPointCloud clears it to max_range
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)
  {
    const double r = scan.ranges[k];
    const double a = scan.pose.yaw + scan.angles[k];
    if (!std::isfinite(r) || !std::isfinite(a) || r < scan.min_range || r > scan.max_range)
    {
      ++st.skipped;
      continue;
    }
    const double d = (r == scan.max_range) ? beyond : r;
    if (r == scan.max_range)
      ++st.no_returns;
    else
      ++st.hits;
    cloud_.push_back(static_cast<float>(scan.pose.x + d * std::cos(a)), static_cast<float>(scan.pose.y + d * std::sin(a)),
                     static_cast<float>(scan.mount_height));
  }
  if (cloud_.size() > 0)
  {
    const octomap::point3d origin(static_cast<float>(scan.pose.x), static_cast<float>(scan.pose.y),
                                  static_cast<float>(scan.mount_height));
    tree_->insertPointCloud(cloud_, origin, scan.max_range, /*lazy_eval=*/false, /*discretize=*/false);
    ++scans_;
    rays_ += cloud_.size();
  }
  st.changed_voxels = tree_->numChangesDetected();
  return st;
}

InsertStats OnlineMap::insertPoints(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                                    double max_range)
{
  InsertStats st;
  const double half_extent = 32767.0 * config_.resolution - 2.0 * config_.resolution;
  if (!origin.allFinite() || !std::isfinite(max_range) || !(max_range > 0.0) ||
      origin.cwiseAbs().maxCoeff() + max_range > half_extent)
  {
    st.scan_rejected = true;
    st.skipped = points.empty() ? 1 : points.size();
    return st;
  }
  cloud_.clear();
  cloud_.reserve(points.size());
  for (const Eigen::Vector3d& p : points)
  {
    if (!p.allFinite() || (p - origin).cwiseAbs().maxCoeff() > half_extent / 2)
    {
      ++st.skipped;
      continue;
    }
    if ((p - origin).norm() > max_range)
      ++st.no_returns;
    else
      ++st.hits;
    cloud_.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  if (cloud_.size() > 0)
  {
    const octomap::point3d o(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                             static_cast<float>(origin.z()));
    tree_->insertPointCloud(cloud_, o, max_range, /*lazy_eval=*/false, /*discretize=*/false);
    ++scans_;
    rays_ += cloud_.size();
  }
  st.changed_voxels = tree_->numChangesDetected();
  return st;
}

std::vector<octomap::OcTreeKey> OnlineMap::takeChangedKeys()
{
  std::vector<octomap::OcTreeKey> keys;
  keys.reserve(tree_->numChangesDetected());
  for (auto it = tree_->changedKeysBegin(); it != tree_->changedKeysEnd(); ++it)
    keys.push_back(it->first);
  tree_->resetChangeDetection();
  return keys;
}

void OnlineMap::writeBinary(const std::string& path) const
{
  std::ofstream f(path, std::ios::binary);
  if (!f)
    throw std::runtime_error(path + ": cannot open for writing");
  if (!tree_->writeBinaryConst(f) || !f)
    throw std::runtime_error(path + ": writing the OctoMap failed");
}

void OnlineMap::restoreTree(std::unique_ptr<octomap::OcTree> tree)
{
  if (!tree)
    throw std::invalid_argument("online map: restoreTree() needs a tree");
  if (std::abs(tree->getResolution() - config_.resolution) > 1e-9 * config_.resolution)
    throw std::invalid_argument("online map: the restored OctoMap has " + std::to_string(tree->getResolution()) +
                                " m voxels, the map " + std::to_string(config_.resolution) + " m");
  tree->setProbHit(config_.prob_hit);
  tree->setProbMiss(config_.prob_miss);
  tree->setOccupancyThres(config_.occupancy_thres);
  tree->setClampingThresMin(config_.clamp_min);
  tree->setClampingThresMax(config_.clamp_max);
  tree->enableChangeDetection(true);
  tree->resetChangeDetection();
  tree_ = std::move(tree);
}

}  // namespace mapping
}  // namespace online_coverage
