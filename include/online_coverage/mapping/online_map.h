// The online OctoMap: laser scans go into an octomap::OcTree with ray casting and change detection.
#pragma once

#include <online_coverage/mapping/laser_scanner.h>
#include <online_coverage/mapping/planar_ray.h>
#include <online_coverage/mapping/range_noise.h>
#include <online_coverage/mapping/tile_projection.h>

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace online_coverage
{
namespace mapping
{
/// The OcTree's sensor model (OctoMap's defaults) and its resolution.
struct OnlineMapConfig
{
  double resolution = 0.05;      //!< voxel side [m], > 0, independent of the tile size
  double prob_hit = 0.7;         //!< occupancy probability of a hit, in (0.5, 1)
  double prob_miss = 0.4;        //!< occupancy probability of a traversed voxel, in (0, 0.5)
  double occupancy_thres = 0.5;  //!< a voxel is occupied above this probability, in (0, 1)
  double clamp_min = 0.1192;     //!< lower clamping bound, in (0, occupancy_thres)
  double clamp_max = 0.971;      //!< upper clamping bound, in (occupancy_thres, 1)

  // Range and memory limits (octomap_server's sensor_model/max_range, plus a bounded extent).
  /// Clearing and insertion limit of every beam [m], > 0: a hit farther than this clears space up to it
  /// and marks nothing occupied; a no-return beam clears only up to min(max_range, the scan's max_range).
  /// Infinity: the scan's own max_range (the simulated laser's behaviour).
  double max_range = std::numeric_limits<double>::infinity();
  /// The map-frame (x, y) box the tree may hold [m]; rays are clipped to it, so the tree never grows
  /// beyond it (a beam leaving the box clears space up to its border and marks nothing). Unset: unbounded.
  std::optional<Eigen::AlignedBox2d> extent;
  /// Memory bound of the tree [MiB], > 0 (OcTree::memoryUsage()); once reached, further scans are not
  /// inserted (InsertStats::memory_full), the tree is kept. Infinity: no bound.
  double max_memory_mb = std::numeric_limits<double>::infinity();
  /// [m], >= 0: a hit's end point is moved this far on along its beam before it is inserted, so that range noise
  /// of about half of it puts the occupied voxel behind the surface instead of in front of it half of the time
  /// (a wall face on a tile edge otherwise marks the free tile in front of it). 0: the measured point.
  double hit_offset = 0.0;
  /// >= 0: a scan's hits are moved on by a further noise_offset x the range noise estimated from the scans so far
  /// (RangeNoiseEstimator; none for an estimate under 1 mm, a noise-free simulated laser's, nor for point clouds), at
  /// most half a voxel.
  /// The offset then follows the laser's own noise instead of a value chosen for it. 0: off. 2 (the default):
  /// with 1 cm range and 0.1 degree direction noise map1-8 keep 99.1-99.9 % of their tiles (README "Range
  /// sensing"); 2.25 and more let single obstacle pixels through on map8.
  double noise_offset = 2.0;
  /// >= 0: with range noise estimated (rangeNoiseSigma() > 0), a voxel that a scan's beams end in h times and cross
  /// c times, with c >= noise_vote x h, is cleared by that scan instead of marked occupied: a reading in front of a
  /// wall that the scan's other beams pass through is the noise, not an obstacle. OctoMap lets one hit of a scan
  /// win over any number of its misses; close to a wall a 10 Hz laser crosses a voxel with tens of beams and
  /// its noise lands one of them short now and then, so the voxels in front of walls filled up while the robot
  /// drove along them (README "Running on a robot", a noisy laser). A surface in the voxel ends a larger share of
  /// the beams that reach it: 16 % when it lies one deviation in front of the voxel's far face, 2 % and less
  /// for the noise of a wall behind that face. 0: off (OctoMap's rule); none without noise.
  double noise_vote = 10.0;

  /// @throws std::invalid_argument naming the field at fault
  void validate() const;
};

/// What one insertion did.
struct InsertStats
{
  std::size_t hits = 0;            //!< beams inserted with an occupied end point
  std::size_t no_returns = 0;      //!< max-range beams inserted as free space only
  std::size_t skipped = 0;         //!< invalid readings skipped (NaN, inf, out of [min, max] range, bad scan)
  bool scan_rejected = false;      //!< the whole scan was rejected (zero beams, non-finite pose, size mismatch)
  std::size_t changed_voxels = 0;  //!< voxels created or flipped between free and occupied
  std::size_t clipped = 0;         //!< beams cut short by max_range or the extent (free space only)
  bool memory_full = false;        //!< not inserted: the tree had reached max_memory_mb
  double hit_offset = 0.0;         //!< [m] the offset the scan's hits were moved by (hit_offset + the noise's share)
  std::size_t voted_free = 0;      //!< voxels hit but cleared by the scan's other beams (noise_vote)
};

/**
 * Which voxels (finest keys) are known to sit at a clamping bound of the tree. OctoMap's updateNode() aborts
 * early when an update points towards the bound a voxel is already at (nothing would change), but it finds
 * that out with a search from the root; this index answers the same question with one array read, so a
 * beam through space that is already clamped free costs no tree descent. The index is only a cache: a voxel
 * it does not know (state kUnknown) is updated through the tree as before.
 * Voxels are held in pages of 64 x 64 keys of one z level, allocated when a voxel of the page is set.
 */
class ClampIndex
{
public:
  enum State : std::uint8_t
  {
    kUnknown = 0,  //!< not at a bound, or not known to be
    kAtMin = 1,    //!< log-odds <= clamping_thres_min: a miss changes nothing
    kAtMax = 2,    //!< log-odds >= clamping_thres_max: a hit changes nothing
  };
  State get(const octomap::OcTreeKey& k) const
  {
    const std::uint8_t* page = find(pageKey(k));
    return page ? static_cast<State>(page[offset(k)]) : kUnknown;
  }
  void set(const octomap::OcTreeKey& k, State s);
  /// Whether every voxel of k's block (the 8 x 8 keys of one z level holding k) is kAtMin: a beam through the
  /// block changes none of them, so the planar walk need not mark them.
  bool blockAtMin(const octomap::OcTreeKey& k) const
  {
    const std::uint8_t* page = find(pageKey(k));
    return page && page[kCounts + blockOf(k)] == kBlock * kBlock;
  }
  void clear();
  /// log2 of a block's side in keys (blockAtMin).
  static constexpr unsigned kBlockBits = 3;
  std::size_t pages() const { return pages_.size(); }
  std::size_t bytes() const { return pages_.size() * (kCounts + kBlocks + 48); }

private:
  static constexpr unsigned kBits = 6;
  static constexpr unsigned kSide = 1u << kBits;
  // A page holds kSide x kSide states, then one count of kAtMin states per block of kBlock x kBlock keys.
  static constexpr unsigned kBlock = 1u << kBlockBits;
  static constexpr unsigned kCounts = kSide * kSide;
  static constexpr unsigned kBlocks = (kSide / kBlock) * (kSide / kBlock);
  static std::size_t blockOf(const octomap::OcTreeKey& k)
  {
    return (((k[1] & (kSide - 1)) >> kBlockBits) << (kBits - kBlockBits)) | ((k[0] & (kSide - 1)) >> kBlockBits);
  }
  static std::uint64_t pageKey(const octomap::OcTreeKey& k)
  {
    return (static_cast<std::uint64_t>(k[2]) << 32) | (static_cast<std::uint64_t>(k[1] >> kBits) << 16) |
           static_cast<std::uint64_t>(k[0] >> kBits);
  }
  static std::size_t offset(const octomap::OcTreeKey& k)
  {
    return ((k[1] & (kSide - 1)) << kBits) | (k[0] & (kSide - 1));
  }
  // The pages last asked for, absent ones too, in a direct-mapped cache of kSlots (8 x 8 pages of a z level in
  // distinct slots): a scan's beams cross a few pages each, and a hash lookup per page crossed was a tenth of
  // a laser run. set() keeps the cache right when it adds a page, clear() empties it.
  static constexpr unsigned kSlots = 64;
  static unsigned slotOf(std::uint64_t key)
  {
    const auto x = static_cast<unsigned>(key), y = static_cast<unsigned>(key >> 16),
               z = static_cast<unsigned>(key >> 32);
    return ((x ^ (z * 5u)) & 7u) | ((y & 7u) << 3);
  }
  std::uint8_t* find(std::uint64_t key) const  // a page found is writable (set() uses it)
  {
    Slot& slot = slots_[slotOf(key)];
    if (slot.key != key)
    {
      const auto it = pages_.find(key);
      slot.key = key;
      slot.page = it == pages_.end() ? nullptr : it->second.get();
    }
    return slot.page;
  }
  struct Slot
  {
    std::uint64_t key = ~std::uint64_t(0);  // no page key: x and y pages fit in 10 bits, z in 16
    std::uint8_t* page = nullptr;
  };
  std::unordered_map<std::uint64_t, std::unique_ptr<std::uint8_t[]>> pages_;
  mutable std::array<Slot, kSlots> slots_{};
};

/**
 * Owns the OcTree built online. insertScan() validates a scan, then inserts its valid beams with
 * OctoMap's ray casting (OcTree::computeRayKeys, OcTree::updateNode, as OcTree::insertPointCloud does):
 * free space along every beam, the end voxel occupied for a hit; a no-return beam (range exactly the
 * scan's max_range) clears space up to the range limit and marks nothing occupied. The range limit is
 * min(config max_range, the scan's max_range); a hit beyond it is cut to it like a no-return beam, and
 * so is a beam leaving the config's extent (at the border). Within a scan a voxel that holds a hit is
 * never also cleared (OctoMap's rule).
 * Change detection is on: the keys of voxels that were created or flipped between free and occupied
 * since the last takeChangedKeys() are available to the tile projection.
 * A ClampIndex remembers the voxels at a clamping bound, so that the updates OctoMap would abort early
 * (a miss on a voxel at clamping_thres_min, a hit at clamping_thres_max) are skipped without a tree search;
 * the tree is the same as with every update made.
 *
 * Invalid readings are skipped and counted, never inserted; a rejected scan leaves the tree untouched.
 */
class OnlineMap
{
public:
  /// @throws std::invalid_argument on an invalid config
  explicit OnlineMap(const OnlineMapConfig& config = {});

  /// Inserts one scan (see the class comment for the validity rules).
  InsertStats insertScan(const LaserScan& scan);

  /**
   * Inserts a point cloud (map frame) from a sensor at `origin` with the same ray casting: free space along
   * every ray, the end voxel occupied; points farther than max_range clear space up to max_range and mark
   * nothing. Non-finite points are skipped and counted; a non-finite origin or max_range rejects the cloud.
   */
  InsertStats insertPoints(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points, double max_range);

  /// The changed voxel keys (finest depth) since the last call, and resets the change detection.
  std::vector<octomap::OcTreeKey> takeChangedKeys();

  const octomap::OcTree& tree() const { return *tree_; }
  const OnlineMapConfig& config() const { return config_; }
  /// The tree's memory [bytes]: OcTree::memoryUsage() when the tree has doubled or halved since the last count
  /// (every 1/16 of growth within 3/4 of the bound, and before the bound is declared reached), in between
  /// scaled by the node count.
  std::size_t memoryBytes() const { return memory_bytes_; }
  /// The voxels the last inserted scan or cloud cleared or hit (finest keys; until the next insertion), but for
  /// those a planar beam crossed in a block the ClampIndex knows clamped free (ClampIndex::blockAtMin): nothing
  /// about them changed.
  const std::vector<octomap::OcTreeKey>& lastRayKeys() const { return touched_; }
  /// The key box [lo, hi] of the last scan's window of marks; false when the scan used key sets instead (a scan
  /// too wide for the window) or none was inserted: then only lastRayKeys() tells what it touched.
  bool lastWindow(octomap::OcTreeKey& lo, octomap::OcTreeKey& hi) const
  {
    if (!windowed_)
      return false;
    lo = win_lo_;
    hi = octomap::OcTreeKey(static_cast<octomap::key_type>(win_lo_[0] + win_dx_ - 1),
                            static_cast<octomap::key_type>(win_lo_[1] + win_dy_ - 1),
                            static_cast<octomap::key_type>(win_lo_[2] + win_dz_ - 1));
    return true;
  }
  /// Whether the last scan cleared or hit voxel k (k is in lastRayKeys()); k inside lastWindow()'s box.
  bool touchedLast(const octomap::OcTreeKey& k) const { return marks_[markIndex(k)] >= 2 * generation_; }
  /// The voxels the last scan marked occupied (each once).
  const std::vector<octomap::OcTreeKey>& lastHitKeys() const { return hit_list_; }
  /// Whether voxel k sits at the tree's upper clamping bound, as the ClampIndex knows it: exact for the keys of
  /// lastHitKeys(), whose update (or skipped update) has just set their state; else it may say no for a voxel at
  /// the bound.
  bool atClampMax(const octomap::OcTreeKey& k) const { return clamped_.get(k) == ClampIndex::kAtMax; }
  /// Whether max_memory_mb has been reached (then no scan is inserted any more).
  bool memoryFull() const { return memory_full_; }
  std::size_t scansInserted() const { return scans_; }
  std::size_t raysInserted() const { return rays_; }
  /// Voxel updates skipped because the ClampIndex knew the voxel was at the bound the update points to (not
  /// counted: the keys a planar beam crosses in a block all clamped free, which are never marked).
  std::size_t skippedUpdates() const { return skipped_updates_; }
  /// Hits cleared by the noise vote so far (OnlineMapConfig::noise_vote).
  std::size_t votedFree() const { return voted_free_; }
  /// The range noise estimated from the scans inserted so far (config noise_offset > 0 only).
  const RangeNoiseEstimator& rangeNoise() const { return noise_; }
  /// The range noise as the mapping uses it [m]: rangeNoise()'s estimate, 0 under kNoNoise (a noise-free simulated
  /// laser's rounding and pixel steps).
  double rangeNoiseSigma() const;
  /// The share of the hit offset the noise estimate gives now [m]: noise_offset x rangeNoiseSigma(), at most half
  /// a voxel.
  double noiseOffset() const;
  /// The offset the next scan's hits get [m]: config hit_offset + noiseOffset().
  double hitOffset() const { return config_.hit_offset + noiseOffset(); }
  /// [m] a range noise estimate below this gives no offset.
  static constexpr double kNoNoise = 1e-3;
  /// Which voxels of tree() sit at a clamping bound (valid with tree(); cleared when the tree is replaced).
  const ClampIndex& clampIndex() const { return clamped_; }
  /// What the map knows of tree() for the tile projection: its ClampIndex and the z keys its nodes cover.
  TreeHints hints() const { return { &clamped_, z_lo_, z_hi_ }; }
  /// The ClampIndex's memory [bytes] (not part of memoryBytes(), which is the tree's).
  std::size_t clampIndexBytes() const { return clamped_.bytes(); }

  /**
   * Writes the tree as a binary OctoMap (.bt, maximum likelihood free/occupied), readable by octovis and
   * the octomap tools. @throws std::runtime_error naming the file
   */
  void writeBinary(const std::string& path) const;

  /**
   * Replaces the tree with one read back from a file (readOcTree; a resumed run): the config's sensor model is
   * applied to it and change detection starts empty. The scan and ray counters are kept.
   * @throws std::invalid_argument when the tree is null or its resolution is not the config's
   */
  void restoreTree(std::unique_ptr<octomap::OcTree> tree);

private:
  OnlineMapConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  /// One beam: from origin towards end; a hit marks end occupied, otherwise space is cleared up to end only.
  struct Beam
  {
    octomap::point3d end;
    bool hit;
    octomap::point3d start{};               //!< where casting starts: the origin, or where the beam enters the extent
    octomap::OcTreeKey key_start, key_end;  //!< their keys, when keyed
    bool keyed = false;                     //!< both lie in the tree's key range
  };
  /// Casts the beams from origin into the tree (free space first, hits win) and counts the memory.
  void castBeams(const octomap::point3d& origin, InsertStats& st);
  /// Sets up the window of marks over the key box [lo, hi] of a scan's beams (windowed_ false when too large).
  void openWindow(unsigned lo[3], unsigned hi[3]);
  /// Cuts the segment origin -> end to the extent (start: where it enters, end: where it leaves, then no
  /// hit); false when nothing of it lies inside.
  bool clipToExtent(const octomap::point3d& origin, octomap::point3d& start, octomap::point3d& end, bool& hit) const;
  void refreshMemory(bool force);
  /// De-duplicates hit_list_ into hit marks, then (vote_) applies the noise vote.
  void markHits(std::uint32_t cleared);
  /// Applies the scan's marks to the tree: a miss to every voxel cleared and not hit, a hit to every voxel hit.
  void updateTree();

  std::vector<Beam> beams_;                  //!< scratch: the valid beams of a scan
  std::vector<Eigen::Vector2d> directions_;  //!< each beam's direction (cos, sin) in the map frame, for:
  double direction_yaw_ = 0.0;               //!< the scan yaw and
  std::vector<double> direction_angles_;     //!< the beam angles they were computed from
  /// Marks a key of this scan in marks_ (the window) or the key sets; @return false when it was marked before.
  bool markFree(const octomap::OcTreeKey& k);
  bool markHit(const octomap::OcTreeKey& k);
  bool isHit(const octomap::OcTreeKey& k) const;
  std::size_t markIndex(const octomap::OcTreeKey& k) const  //!< k's place in marks_ (windowed_ only)
  {
    return (static_cast<std::size_t>(k[2] - win_lo_[2]) * win_dy_ + (k[1] - win_lo_[1])) * win_dx_ +
           (k[0] - win_lo_[0]);
  }

  // Scratch of castBeams. A scan's keys are de-duplicated in a flat window over their bounding box when it is
  // small enough (a planar scan: (2 x range / voxel)^2 cells), marked with the scan's generation (2 gen: cleared,
  // 2 gen + 1: hit) so that the window is never cleared; else in hash sets, as OctoMap does.
  std::vector<std::uint32_t> marks_;
  PlanarRayTimes ray_times_;  //!< the planar walk's crossing times
  /// With the noise vote (OnlineMapConfig::noise_vote): per window cell, the beams of this scan that crossed it
  /// (valid while its mark is this scan's) and, at the hits, the beams that ended in it.
  std::vector<std::uint16_t> crossed_, ended_;
  bool vote_ = false;  //!< this scan counts crossings for the noise vote
  std::uint32_t generation_ = 0;
  bool windowed_ = false;
  octomap::OcTreeKey win_lo_;
  std::size_t win_dx_ = 0, win_dy_ = 0, win_dz_ = 0;
  octomap::KeySet free_keys_, hit_keys_;
  std::vector<octomap::OcTreeKey> free_list_, hit_list_, touched_, updated_;
  RangeNoiseEstimator noise_;
  unsigned z_lo_ = 65536, z_hi_ = 0;  //!< the z keys the tree's leaves cover (none: lo > hi); see hints()
  ClampIndex clamped_;                //!< the voxels at a clamping bound (see ClampIndex); cleared with the tree
  std::size_t skipped_updates_ = 0;
  std::size_t voted_free_ = 0;
  octomap::KeyRay ray_;
  std::size_t memory_bytes_ = 0;
  std::size_t counted_size_ = 0;   //!< tree size at the last memory count
  std::size_t counted_bytes_ = 0;  //!< memoryUsage() at the last count
  bool memory_full_ = false;
  std::size_t scans_ = 0;
  std::size_t rays_ = 0;
};

}  // namespace mapping
}  // namespace online_coverage
