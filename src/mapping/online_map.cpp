#include <online_coverage/mapping/online_map.h>

#include "octree_access.h"

#include <algorithm>
#include <cmath>
#include <cstring>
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

void ClampIndex::set(const octomap::OcTreeKey& k, State s)
{
  const std::uint64_t key = pageKey(k);
  std::uint8_t* page = find(key);
  if (!page)
  {
    if (s == kUnknown)
      return;                                                          // an absent page already says kUnknown
    auto fresh = std::make_unique<std::uint8_t[]>(kCounts + kBlocks);  // value-initialised: kUnknown, counts 0
    page = fresh.get();
    pages_.emplace(key, std::move(fresh));
    slots_[slotOf(key)] = Slot{ key, page };  // it may have cached the page's absence
  }
  std::uint8_t& state = page[offset(k)];
  if (state == s)
    return;
  if (state == kAtMin)
    --page[kCounts + blockOf(k)];
  if (s == kAtMin)
    ++page[kCounts + blockOf(k)];
  state = s;
}

void ClampIndex::clear()
{
  pages_.clear();
  slots_.fill(Slot{});
}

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
  if (!(max_range > 0.0))
    bad("range limit " + std::to_string(max_range) + " m must be positive (infinity: none)");
  if (extent && (!extent->min().allFinite() || !extent->max().allFinite() || !(extent->min().x() < extent->max().x()) ||
                 !(extent->min().y() < extent->max().y())))
    bad("extent must be a finite box with min < max");
  if (!(max_memory_mb > 0.0))
    bad("memory bound " + std::to_string(max_memory_mb) + " MiB must be positive (infinity: none)");
  if (!(hit_offset >= 0.0 && hit_offset <= 1.0))
    bad("hit offset " + std::to_string(hit_offset) + " m must be in [0, 1]");
  if (!(noise_offset >= 0.0 && noise_offset <= 10.0))
    bad("noise offset " + std::to_string(noise_offset) + " (range noise deviations) must be in [0, 10]");
  if (!(noise_vote >= 0.0 && noise_vote <= 1000.0))
    bad("noise vote " + std::to_string(noise_vote) + " (crossings per hit) must be in [0, 1000] (0: off)");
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
  const double limit = std::min(config_.max_range, scan.max_range);
  const bool pose_ok = std::isfinite(scan.pose.x) && std::isfinite(scan.pose.y) && std::isfinite(scan.pose.yaw) &&
                       std::isfinite(scan.mount_height);
  const bool range_ok = std::isfinite(scan.min_range) && scan.min_range >= 0.0 && std::isfinite(scan.max_range) &&
                        scan.max_range > scan.min_range;
  if (!pose_ok || !range_ok || scan.ranges.empty() || scan.angles.size() != scan.ranges.size() ||
      std::abs(scan.pose.x) + limit > half_extent || std::abs(scan.pose.y) + limit > half_extent ||
      std::abs(scan.mount_height) > half_extent)
  {
    st.scan_rejected = true;
    st.skipped = scan.ranges.empty() ? 1 : scan.ranges.size();
    return st;
  }
  if (memory_full_)
  {
    st.memory_full = true;
    return st;
  }
  const octomap::point3d origin(static_cast<float>(scan.pose.x), static_cast<float>(scan.pose.y),
                                static_cast<float>(scan.mount_height));
  // Each beam's direction in the map frame, once: for the noise estimate and for the end points. A robot on a
  // lane keeps its heading from scan to scan, so they are computed again only when the yaw or the beam angles
  // change (compared bit for bit: the same inputs give the same sines and cosines; they were 5 % of a laser run).
  const auto same_bits = [](const double* a, const double* b, std::size_t n) {
    return std::memcmp(a, b, n * sizeof(double)) == 0;
  };
  if (directions_.size() != scan.ranges.size() || direction_angles_.size() != scan.angles.size() ||
      !same_bits(&direction_yaw_, &scan.pose.yaw, 1) ||
      !same_bits(direction_angles_.data(), scan.angles.data(), scan.angles.size()))
  {
    direction_yaw_ = scan.pose.yaw;
    direction_angles_ = scan.angles;
    directions_.resize(scan.ranges.size());
    for (std::size_t k = 0; k < scan.ranges.size(); ++k)
    {
      const double a = scan.pose.yaw + scan.angles[k];
      directions_[k] = Eigen::Vector2d(std::cos(a), std::sin(a));
    }
  }
  if (config_.noise_offset > 0.0)
    noise_.add(scan, directions_);
  st.hit_offset = hitOffset();
  beams_.clear();
  beams_.reserve(scan.ranges.size());
  const double beyond = 1.5 * scan.max_range;  // a no-return beam's direction point; it is cut to the limit below
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)
  {
    const double r = scan.ranges[k];
    const double a = scan.pose.yaw + scan.angles[k];
    if (!std::isfinite(r) || !std::isfinite(a) || r < scan.min_range || r > scan.max_range)
    {
      ++st.skipped;
      continue;
    }
    const bool no_return = r == scan.max_range;
    const double d = no_return ? beyond : r + st.hit_offset;
    if (no_return)
      ++st.no_returns;
    else
      ++st.hits;
    const octomap::point3d p(static_cast<float>(scan.pose.x + d * directions_[k].x()),
                             static_cast<float>(scan.pose.y + d * directions_[k].y()),
                             static_cast<float>(scan.mount_height));
    // As insertPointCloud with maxrange: a point farther than the limit clears space up to the limit only.
    if (static_cast<double>((p - origin).norm()) <= limit)
      beams_.push_back({ p, true });
    else
    {
      if (!no_return)
        ++st.clipped;
      beams_.push_back({ origin + (p - origin).normalized() * static_cast<float>(limit), false });
    }
  }
  if (!beams_.empty())
    castBeams(origin, st);
  st.changed_voxels = tree_->numChangesDetected();
  return st;
}

InsertStats OnlineMap::insertPoints(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                                    double max_range)
{
  InsertStats st;
  const double half_extent = 32767.0 * config_.resolution - 2.0 * config_.resolution;
  const double limit = std::min(max_range, config_.max_range);
  if (!origin.allFinite() || !std::isfinite(max_range) || !(max_range > 0.0) ||
      origin.cwiseAbs().maxCoeff() + limit > half_extent)
  {
    st.scan_rejected = true;
    st.skipped = points.empty() ? 1 : points.size();
    return st;
  }
  if (memory_full_)
  {
    st.memory_full = true;
    return st;
  }
  const octomap::point3d o(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                           static_cast<float>(origin.z()));
  beams_.clear();
  beams_.reserve(points.size());
  for (const Eigen::Vector3d& q : points)
  {
    if (!q.allFinite() || (q - origin).cwiseAbs().maxCoeff() > half_extent / 2)
    {
      ++st.skipped;
      continue;
    }
    const octomap::point3d p(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
    if (static_cast<double>((p - o).norm()) <= limit)
    {
      ++st.hits;
      beams_.push_back({ p, true });
    }
    else
    {
      ++st.no_returns;
      beams_.push_back({ o + (p - o).normalized() * static_cast<float>(limit), false });
    }
  }
  if (!beams_.empty())
    castBeams(o, st);
  st.changed_voxels = tree_->numChangesDetected();
  return st;
}

double OnlineMap::rangeNoiseSigma() const
{
  // Below 1 mm the estimate is no laser's noise but the rounding of simulated ranges (5e-8 m on map1) or the pixel
  // steps of a simulated world's round walls (2e-4 m on map8): none, so a noise-free run is the run without it.
  const double sigma = noise_.sigma();
  return sigma < kNoNoise ? 0.0 : sigma;
}

double OnlineMap::noiseOffset() const
{
  return std::min(config_.noise_offset * rangeNoiseSigma(), 0.5 * config_.resolution);
}

bool OnlineMap::clipToExtent(const octomap::point3d& origin, octomap::point3d& start, octomap::point3d& end,
                             bool& hit) const
{
  // Liang-Barsky in (x, y): the part [t0, t1] of origin + t (end - origin), t in [0, 1], inside the box.
  const Eigen::AlignedBox2d& box = *config_.extent;
  const double o[2] = { origin.x(), origin.y() };
  const double d[2] = { static_cast<double>(end.x()) - o[0], static_cast<double>(end.y()) - o[1] };
  double t0 = 0.0, t1 = 1.0;
  for (int a = 0; a < 2; ++a)
  {
    const double lo = box.min()[a], hi = box.max()[a];
    if (d[a] == 0.0)
    {
      if (o[a] < lo || o[a] > hi)
        return false;
      continue;
    }
    double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1)
      return false;
  }
  const octomap::point3d dir = end - origin;
  start = t0 > 0.0 ? origin + dir * static_cast<float>(t0) : origin;  // a sensor outside the box
  if (t1 < 1.0)
  {
    end = origin + dir * static_cast<float>(t1);
    hit = false;
  }
  return true;
}

void OnlineMap::refreshMemory(bool force)
{
  // OcTree::memoryUsage() walks the whole tree (it counts the leaves): on a 30 MiB tree that is a scan's time.
  // Between exact counts the bytes per node of the last count are used; the count is redone when the tree has
  // doubled or halved, and at every 1/16 of growth once the estimate is within 3/4 of the bound.
  const std::size_t n = tree_->size();
  const double bound = config_.max_memory_mb * 1024.0 * 1024.0;
  const bool near_bound = static_cast<double>(memory_bytes_) >= 0.75 * bound;
  const std::size_t step = near_bound ? counted_size_ / 16 : counted_size_;
  if (force || counted_size_ == 0 || n > counted_size_ + step || n < counted_size_ / 2)
  {
    memory_bytes_ = tree_->memoryUsage();
    counted_size_ = n;
    counted_bytes_ = memory_bytes_;
  }
  else if (n != counted_size_)
    memory_bytes_ = static_cast<std::size_t>(static_cast<double>(counted_bytes_) * static_cast<double>(n) /
                                             static_cast<double>(counted_size_));
  if (static_cast<double>(memory_bytes_) >= bound)
  {
    if (!force && memory_bytes_ != counted_bytes_)
      return refreshMemory(true);  // an estimate says full: count exactly before refusing scans
    memory_full_ = true;
  }
}

std::vector<octomap::OcTreeKey> OnlineMap::takeChangedKeys()
{
  octomap::KeyBoolMap& changed = octree_access::changedKeys(*tree_);
  std::vector<octomap::OcTreeKey> keys;
  keys.reserve(changed.size());
  for (const auto& k : changed)
    keys.push_back(k.first);
  // Not resetChangeDetection(): it clears the map, whose buckets stay as many as the most changes a scan ever
  // made (the first scans: thousands), and clear() walks them all, in every later scan (perf: 3-6 % of a laser
  // run). A fresh map starts small. The keys are the same; their order was the hash map's and is not used.
  octomap::KeyBoolMap().swap(changed);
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
  clamped_.clear();  // it described the old tree
  // The z keys its leaves cover: a leaf at depth d spans 2^(16 - d) keys around the key the iterator gives.
  z_lo_ = 65536;
  z_hi_ = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
  {
    const unsigned z = it.getKey()[2], half = 1u << (tree_->getTreeDepth() - it.getDepth());
    z_lo_ = std::min(z_lo_, z > half ? z - half : 0u);
    z_hi_ = std::max(z_hi_, std::min(z + half, 65535u));
  }
}

}  // namespace mapping
}  // namespace online_coverage
