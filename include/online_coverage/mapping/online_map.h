// The online OctoMap: laser scans go into an octomap::OcTree with ray casting and change detection.
#pragma once

#include <online_coverage/mapping/laser_scanner.h>

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <string>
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

  /// @throws std::invalid_argument naming the field at fault
  void validate() const;
};

/// What one insertion did.
struct InsertStats
{
  std::size_t hits = 0;             //!< beams inserted with an occupied end point
  std::size_t no_returns = 0;       //!< max-range beams inserted as free space only
  std::size_t skipped = 0;          //!< invalid readings skipped (NaN, inf, out of [min, max] range, bad scan)
  bool scan_rejected = false;       //!< the whole scan was rejected (zero beams, non-finite pose, size mismatch)
  std::size_t changed_voxels = 0;   //!< voxels created or flipped between free and occupied
};

/**
 * Owns the OcTree built online. insertScan() validates a scan, then inserts its valid beams with
 * OctoMap's ray casting (octomap::OcTree::insertPointCloud): free space along every beam, the end
 * voxel occupied for a hit; a no-return beam (range exactly max_range) clears space up to max_range and
 * marks nothing occupied. Within a scan a voxel that holds a hit is never also cleared (OctoMap's rule).
 * Change detection is on: the keys of voxels that were created or flipped between free and occupied
 * since the last takeChangedKeys() are available to the tile projection.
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
  std::size_t scansInserted() const { return scans_; }
  std::size_t raysInserted() const { return rays_; }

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
  octomap::Pointcloud cloud_;  //!< scratch: the valid end points of a scan
  std::size_t scans_ = 0;
  std::size_t rays_ = 0;
};

}  // namespace mapping
}  // namespace online_coverage
