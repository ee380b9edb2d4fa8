// OnlineMap's insertion of a scan's beams: the window of marks, the planar ray walk, the noise vote and the
// updates of the OcTree (online_map.h).
#include <online_coverage/mapping/online_map.h>

#include <online_coverage/mapping/planar_ray.h>

#include "octree_access.h"

#include <algorithm>

namespace online_coverage
{
namespace mapping
{
// The per-key marks of a scan, called once per voxel a beam passes (inline: only castBeams calls them).

inline bool OnlineMap::markFree(const octomap::OcTreeKey& k)
{
  if (!windowed_)
    return free_keys_.insert(k).second;
  std::uint32_t& m = marks_[markIndex(k)];
  if (m >= 2 * generation_)
    return false;
  m = 2 * generation_;
  return true;
}

inline bool OnlineMap::markHit(const octomap::OcTreeKey& k)
{
  if (!windowed_)
    return hit_keys_.insert(k).second;
  std::uint32_t& m = marks_[markIndex(k)];
  if (m == 2 * generation_ + 1)
    return false;
  m = 2 * generation_ + 1;
  return true;
}

inline bool OnlineMap::isHit(const octomap::OcTreeKey& k) const
{
  if (!windowed_)
    return hit_keys_.count(k) > 0;
  return marks_[markIndex(k)] == 2 * generation_ + 1;
}

void OnlineMap::openWindow(unsigned lo[3], unsigned hi[3])
{
  constexpr std::size_t kMaxWindow = std::size_t(1) << 24;  // 16 M marks, 64 MiB
  windowed_ = false;
  if (!beams_.empty() && lo[0] <= hi[0])
  {
    for (int a = 0; a < 3; ++a)  // one key of margin against rounding at a ray's ends
    {
      lo[a] = lo[a] > 0 ? lo[a] - 1 : 0;
      hi[a] = hi[a] < 65535 ? hi[a] + 1 : 65535;
    }
    const std::size_t dx = hi[0] - lo[0] + 1, dy = hi[1] - lo[1] + 1, dz = hi[2] - lo[2] + 1;
    if (dx * dy <= kMaxWindow && dx * dy * dz <= kMaxWindow)
    {
      windowed_ = true;
      win_lo_ = octomap::OcTreeKey(lo[0], lo[1], lo[2]);
      win_dx_ = dx;
      win_dy_ = dy;
      win_dz_ = dz;
      if (marks_.size() < dx * dy * dz)
        marks_.resize(dx * dy * dz, 0);
      if (vote_ && crossed_.size() < marks_.size())
      {
        crossed_.resize(marks_.size(), 0);
        ended_.resize(marks_.size(), 0);
      }
      if (++generation_ >= (1u << 31))  // 2 gen + 1 must fit: start again from a cleared window
      {
        std::fill(marks_.begin(), marks_.end(), 0);
        generation_ = 1;
      }
    }
  }
}

void OnlineMap::castBeams(const octomap::point3d& origin, InsertStats& st)
{
  // The beams to cast, clipped to the extent (a beam wholly outside is dropped), and the key box that holds
  // them: a ray's keys lie in the box of its end points' keys.
  unsigned lo[3] = { 65535, 65535, 65535 }, hi[3] = { 0, 0, 0 };
  const std::size_t beams = beams_.size();  // counted as inserted rays, clipped away or not (as before)
  std::size_t kept = 0;
  octomap::OcTreeKey origin_key;
  const bool origin_keyed = tree_->coordToKeyChecked(origin, origin_key);
  for (Beam& b : beams_)
  {
    b.start = origin;
    if (config_.extent)
    {
      const bool was_hit = b.hit;
      const octomap::point3d was_end = b.end;
      if (!clipToExtent(origin, b.start, b.end, b.hit))
      {
        ++st.clipped;
        continue;
      }
      st.clipped += (was_hit != b.hit || !(was_end == b.end) || !(b.start == origin)) ? 1 : 0;
    }
    Beam& kept_beam = beams_[kept++];
    kept_beam = b;
    const octomap::OcTreeKey& ks = kept_beam.key_start;
    const octomap::OcTreeKey& ke = kept_beam.key_end;
    // The origin's key once per scan: every beam starts there unless the extent clipped it.
    bool start_keyed = origin_keyed;
    if (b.start == origin)
      kept_beam.key_start = origin_key;
    else
      start_keyed = tree_->coordToKeyChecked(b.start, kept_beam.key_start);
    kept_beam.keyed = start_keyed && tree_->coordToKeyChecked(b.end, kept_beam.key_end);
    if (!kept_beam.keyed)
    {
      lo[0] = 0;  // outside the key range: no window (computeRayKeys refuses such rays anyway)
      hi[0] = 65535;
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min<unsigned>(lo[a], std::min(ks[a], ke[a]));
      hi[a] = std::max<unsigned>(hi[a], std::max(ks[a], ke[a]));
    }
  }
  beams_.resize(kept);
  vote_ = config_.noise_vote > 0.0 && rangeNoiseSigma() > 0.0;
  openWindow(lo, hi);
  vote_ = vote_ && windowed_;
  free_keys_.clear();
  hit_keys_.clear();
  free_list_.clear();
  hit_list_.clear();
  // A planar beam's keys are walked and marked in the window in one pass (the same keys as computeRayKeys,
  // planar_ray.h): no KeyRay, no call per key.
  const std::uint32_t cleared = 2 * generation_;
  std::size_t plane = 0;  // the offset of the beam's z level in the window
  // A block of keys all clamped free is crossed without a mark: a miss would change none of them.
  const auto block_at_min = [&](const octomap::OcTreeKey& k) { return clamped_.blockAtMin(k); };
  const auto mark_planar = [&](const octomap::OcTreeKey& k) {
    const std::size_t at = plane + static_cast<std::size_t>(k[1] - win_lo_[1]) * win_dx_ + (k[0] - win_lo_[0]);
    std::uint32_t& m = marks_[at];
    if (m < cleared)
    {
      m = cleared;
      free_list_.push_back(k);
      if (vote_)
        crossed_[at] = 1;
    }
    else if (vote_ && crossed_[at] < 65535)
      ++crossed_[at];
  };
  for (const Beam& b : beams_)
  {
    bool walked = false;
    if (windowed_ && b.keyed && b.start.z() == b.end.z())
    {
      plane = static_cast<std::size_t>(b.key_start[2] - win_lo_[2]) * win_dy_ * win_dx_;
      walked = forEachPlanarRayKeySkipping<ClampIndex::kBlockBits>(*tree_, b.start, b.end, b.key_start, b.key_end,
                                                                   ray_times_, block_at_min, mark_planar);
    }
    if (!walked && tree_->computeRayKeys(b.start, b.end, ray_))
      for (const octomap::OcTreeKey& k : ray_)
      {
        const bool first = markFree(k);
        if (first)
          free_list_.push_back(k);
        if (vote_)
        {
          std::uint16_t& c = crossed_[markIndex(k)];
          c = first ? 1 : static_cast<std::uint16_t>(std::min(65535, c + 1));
        }
      }
    octomap::OcTreeKey key;  // (an end may lie in the key range though its beam's start does not)
    if (b.hit && (b.keyed || tree_->coordToKeyChecked(b.end, key)))
      hit_list_.push_back(b.keyed ? b.key_end : key);
  }
  // Hits after the clearing marks: a hit mark replaces a free one (then the key is not cleared).
  const std::size_t voted_before = voted_free_;
  markHits(cleared);
  st.voted_free = voted_free_ - voted_before;
  updateTree();
  ++scans_;
  rays_ += beams;
  refreshMemory(false);
}

void OnlineMap::updateTree()
{
  // OctoMap's rule: a voxel that holds a hit of this scan is not also cleared by it. An update towards the
  // bound a voxel is at changes nothing (updateNode's own early abort): the ClampIndex skips it unsearched, and
  // the others are updated without that search and lazily (octree_access::updateLazy), their ancestors after
  // all of them.
  touched_.clear();
  updated_.clear();
  const float min_log = tree_->getClampingThresMinLog(), max_log = tree_->getClampingThresMaxLog();
  const float miss = tree_->getProbMissLog(), hit = tree_->getProbHitLog();
  // The z keys of the updates bound those the tree's leaves cover: a leaf is an updated voxel, a copy made by
  // expanding a pruned parent (at its z), or a parent pruned from 8 such children.
  const auto cover = [this](const octomap::OcTreeKey& k) {
    z_lo_ = std::min<unsigned>(z_lo_, k[2]);
    z_hi_ = std::max<unsigned>(z_hi_, k[2]);
  };
  for (const octomap::OcTreeKey& k : free_list_)
    if (!isHit(k))
    {
      touched_.push_back(k);
      cover(k);
      if (clamped_.get(k) == ClampIndex::kAtMin)
      {
        ++skipped_updates_;
        continue;
      }
      const octomap::OcTreeNode* n = octree_access::updateLazy(*tree_, k, miss);
      updated_.push_back(k);
      clamped_.set(k, n && n->getLogOdds() <= min_log ? ClampIndex::kAtMin : ClampIndex::kUnknown);
    }
  for (const octomap::OcTreeKey& k : hit_list_)
  {
    touched_.push_back(k);  // lastRayKeys(): every voxel this scan touched
    cover(k);
    if (clamped_.get(k) == ClampIndex::kAtMax)
    {
      ++skipped_updates_;
      continue;
    }
    const octomap::OcTreeNode* n = octree_access::updateLazy(*tree_, k, hit);
    updated_.push_back(k);
    clamped_.set(k, n && n->getLogOdds() >= max_log ? ClampIndex::kAtMax : ClampIndex::kUnknown);
  }
  // The voxels' ancestors once each, as the updates one by one would have left them (pruned or their children's
  // maximum): OctoMap's way back up costs 16 levels per update, most of them shared by the scan's updates.
  octree_access::updateAncestors(*tree_, updated_);
}

void OnlineMap::markHits(std::uint32_t cleared)
{
  std::size_t hits = 0;
  if (!vote_)
  {
    for (const octomap::OcTreeKey& k : hit_list_)
      if (markHit(k))
        hit_list_[hits++] = k;
    hit_list_.resize(hits);
    return;
  }
  // The beams ending in each voxel, and the crossings of the voxels hit (a voxel no beam crossed has none).
  for (const octomap::OcTreeKey& k : hit_list_)
  {
    const std::size_t at = markIndex(k);
    std::uint32_t& m = marks_[at];
    if (m == cleared + 1)
    {
      ended_[at] = static_cast<std::uint16_t>(std::min(65535, ended_[at] + 1));
      continue;
    }
    if (m != cleared)
      crossed_[at] = 0;  // not crossed by this scan: the count is an older scan's
    m = cleared + 1;
    ended_[at] = 1;
    hit_list_[hits++] = k;
  }
  hit_list_.resize(hits);
  // A voxel crossed noise_vote times as often as hit goes back to cleared: it is in free_list_ already (crossed).
  hits = 0;
  for (const octomap::OcTreeKey& k : hit_list_)
  {
    const std::size_t at = markIndex(k);
    if (crossed_[at] > 0 && crossed_[at] >= config_.noise_vote * ended_[at])
    {
      marks_[at] = cleared;
      ++voted_free_;
      continue;
    }
    hit_list_[hits++] = k;
  }
  hit_list_.resize(hits);
}

}  // namespace mapping
}  // namespace online_coverage
