// Range data -> online OcTree -> incremental tile projection -> the coverage model M. Shared by the
// simulated laser sensor (coverage_bench) and the ROS layer (real LaserScan / PointCloud2 messages).
#pragma once

#include <online_coverage/core/coverage_area.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_scanner.h>
#include <online_coverage/mapping/online_map.h>
#include <online_coverage/mapping/tile_projection.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace online_coverage
{
namespace mapping
{
/// The OcTree, the projection rule, and the policy for applying it to M.
struct ScanMapperConfig
{
  OnlineMapConfig map;
  ProjectionConfig projection;
  /// Whether a tile of M that is an obstacle becomes free again when its voxels are all cleared by later
  /// beams. Off by default: a hit always lies in an obstacle pixel, and an obstacle thinner than a voxel
  /// (a 2 cm sliver in a 5 cm voxel) is both hit and passed by beams, so its voxel's log-odds swing
  /// between occupied and free; clearing would let the robot into that tile. Turn it on for noisy ranges
  /// (false obstacles near walls then heal) at that risk.
  bool clear_obstacles = false;
  /// Hysteresis of clear_obstacles: an obstacle tile of M becomes free only when every known voxel of its
  /// band is at most this occupancy probability, in (0, the tree's occupancy threshold). The default 0.2
  /// takes about 6 clearing beams after one hit and 12 after a clamped wall voxel.
  double reopen_probability = 0.2;
  /// Stray hits (range noise in front of a wall): an obstacle tile of M whose voxels were hit in fewer than
  /// confirm_scans scans becomes free again, as with clear_obstacles (the same reopen_probability hysteresis),
  /// even with clear_obstacles off; once hit in confirm_scans scans it is a confirmed obstacle and stays one.
  /// A wall is hit in nearly every scan that sees it, a noisy reading lands in front of it now and then.
  /// 0 (the default): off, obstacle tiles stay obstacles unless clear_obstacles is set.
  int confirm_scans = 0;
  /// With range noise (OnlineMap::rangeNoiseSigma() > 0) and a laser that looks at the same place often, every
  /// tile in front of a wall is hit by the noise in confirm_scans scans sooner or later: a 10 Hz laser lost the
  /// ring of tiles along every wall of u_trap (README "Running on a robot"). So while the mapper inserts at least
  /// confirm_dense_scans scans per tile the sensor travels (measured over about the last 5 scans; a 10 Hz laser at
  /// 0.5 m/s on 0.2 m tiles inserts 4, a robot standing still any number), a scan confirms a tile only when one
  /// of its hits leaves a voxel of the tile at the tree's clamping maximum: a surface is hit in nearly every
  /// look, the noise in front of it is cleared by the beams that reach the surface. At a sparser rate (one scan
  /// per tile, as coverage_bench's sensors take them) a surface in a corner of a voxel is hit from some places
  /// only and never reaches the maximum, so every hit counts, as without noise. 0: every hit counts always.
  double confirm_dense_scans = 3.0;
  /// The area to cover (none: everywhere). A tile whose centre lies outside is made an obstacle as soon as the
  /// projection knows it (free or obstacle), so that it is never planned, covered or crossed.
  std::optional<CoverageArea> area;
  /// The motion filter of planar scans, as gmapping's linearUpdate / angularUpdate: a scan is inserted only
  /// when the sensor has travelled at least linear_update [m] or turned at least angular_update [rad] since
  /// the last scan inserted (a threshold of 0 is no trigger: linear_update alone suits a 360-degree laser), or
  /// when a tile of the 3 x 3 tiles around the robot is neither covered nor an obstacle: the filter acts only
  /// where the robot has been (backtracks through covered space). A free tile not covered yet is where the
  /// robot may step next, and a nearer scan may still find an obstacle in it (filtering everywhere let the
  /// robot into three ground-truth obstacle tiles of map3). Both 0 (the default): every scan is inserted. A scan
  /// filtered out is counted (ScanMapperStats::filtered_scans) and changes nothing. Point clouds are never filtered.
  double linear_update = 0.0;
  double angular_update = 0.0;
  /// [m] The OcTree's frame is the map frame moved by -frame_shift: scans and clouds are inserted from their pose
  /// minus the shift, and the projection's tiles lie at the grid origin minus the shift (voxelFrameShift(): a grid
  /// origin off the voxel lattice lands on it, so that no voxel straddles two tiles). M, the poses and every result
  /// stay in the map frame; the tree itself (map(), a saved .bt) is in the shifted frame. 0 (the default): none.
  Eigen::Vector2d frame_shift{ 0.0, 0.0 };

  /// @throws std::invalid_argument naming the field at fault
  void validate() const;
};

/// Counters of a mapper over its lifetime.
struct ScanMapperStats
{
  std::size_t scans = 0;                 //!< scans and clouds given
  std::size_t rejected_scans = 0;        //!< rejected whole (bad pose, no beams, size mismatch)
  std::size_t dropped_scans = 0;         //!< valid but not inserted: the OcTree reached its memory bound
  std::size_t clipped_beams = 0;         //!< beams cut short by the range limit or the extent
  std::size_t skipped_readings = 0;      //!< beams or points skipped as invalid, plus one per rejected empty scan
  std::size_t rays = 0;                  //!< beams inserted into the OcTree
  std::size_t tile_changes = 0;          //!< projected tile classes that changed
  std::size_t suppressed_obstacles = 0;  //!< obstacle projections not applied to covered tiles (see the policy)
  std::size_t kept_obstacles = 0;        //!< free projections not applied to obstacle tiles (off, or not yet clear)
  std::size_t reopened_obstacles = 0;    //!< obstacle tiles of M made free again (clear_obstacles)
  std::size_t outside_area = 0;          //!< known tiles outside the coverage area, made obstacles
  std::size_t filtered_scans = 0;        //!< planar scans left out by the motion filter (linear/angular_update)
  double insert_seconds = 0.0;           //!< OcTree insertion [s]
  double projection_seconds = 0.0;       //!< incremental projection and model update [s]
};

/**
 * Inserts range data into the online OcTree, re-projects the tiles whose voxels changed, and applies the
 * tiles whose projected class changed to M with CoverageModel::observe().
 *
 * Policy for noisy readings (the OcTree's occupancy threshold is the only obstacle evidence):
 *   - projected obstacle: observe(kObstacle), except on a covered tile: the robot's own disc has been
 *     there, so the cell is known traversable and the reading is counted in suppressed_obstacles instead
 *     (this also keeps the tile the robot stands on traversable);
 *   - projected free: observe(kFree) on an unknown tile; an obstacle tile stays an obstacle (counted in
 *     kept_obstacles) unless clear_obstacles is set and all its band voxels have fallen to
 *     reopen_probability (hysteresis: such tiles are re-checked whenever a later scan passes them,
 *     since a voxel growing more certainly free is no OctoMap change); a covered tile stays covered;
 *   - projected unknown: nothing (M has no "unobserve"; a tile keeps its last sensed state).
 * Invalid readings are skipped and counted; a rejected scan leaves the tree and M untouched.
 */
class ScanMapper
{
public:
  /// The projection uses this tile grid (it must be the grid of the models given later).
  /// @throws std::invalid_argument on an invalid config or grid
  ScanMapper(int cols, int rows, const Eigen::Vector2d& origin, double tile_size, const ScanMapperConfig& config);
  /// The same, with the grid of a model.
  ScanMapper(const CoverageModel& grid, const ScanMapperConfig& config);

  /// A planar scan (see LaserScan for the range conventions), unless the motion filter leaves it out.
  /// @throws std::invalid_argument when the model's grid is not the projection's
  SenseResult insertScan(const LaserScan& scan, CoverageModel& model);

  /// Whether the motion filter (ScanMapperConfig::linear_update) leaves out a scan taken at `pose`; when it
  /// does, the scan is counted as filtered. A simulated sensor asks before it casts the scan's rays.
  bool filterScan(const Pose2D& pose, const CoverageModel& model);

  /**
   * A point cloud in the map frame from a sensor at `origin`: free space along every ray, the end point
   * occupied; points farther than max_range clear space up to max_range only. Non-finite points are
   * skipped and counted. @throws std::invalid_argument when the model's grid is not the projection's
   */
  SenseResult insertCloud(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points, double max_range,
                          CoverageModel& model);

  const OnlineMap& map() const { return map_; }
  const TileProjection& projection() const { return projection_; }
  const ScanMapperStats& stats() const { return stats_; }
  const ScanMapperConfig& config() const { return config_; }
  /// Replaces the coverage area (ScanMapperConfig::area) for the tiles the projection changes from now on;
  /// CoverageArea::apply() takes care of the tiles known already.
  void setArea(std::optional<CoverageArea> area) { config_.area = std::move(area); }

private:
  /// Follows the model's grid: the same, or the projection's grid moved by whole tiles (it grew).
  /// @throws std::invalid_argument when the model's grid is neither
  void followGrid(const CoverageModel& model);
  SenseResult apply(const InsertStats& inserted, double insert_seconds, CoverageModel& model);
  /// clear_obstacles: whether an obstacle tile of M may become free now; observes it if so.
  bool reopen(int index, CoverageModel& model);
  /// Whether an obstacle tile of M may be re-opened at all: clear_obstacles, or an unconfirmed stray hit.
  bool mayReopen(int index) const;
  /// Counts the scan's hits per tile (confirm_scans).
  void countHits();
  /// Follows the sensor's travel between inserted scans (confirm_dense_scans).
  void followSensor(double x, double y);
  /// Whether the laser looks often enough for the dense rule of confirm_scans (confirm_dense_scans, with noise).
  bool denseLooks() const;
  /// Re-checks the pending obstacle tiles the last scan passed.
  std::size_t recheckPending(CoverageModel& model);

  ScanMapperConfig config_;
  OnlineMap map_;
  TileProjection projection_;
  ScanMapperStats stats_;
  std::vector<std::uint8_t> pending_;  //!< per tile: an obstacle of M the projection calls free
  std::size_t pending_count_ = 0;
  std::vector<std::uint8_t> hit_scans_;         //!< per tile: scans that hit it, saturating (confirm_scans)
  std::vector<int> hit_tiles_;                  //!< scratch
  std::vector<octomap::OcTreeKey> confirming_;  //!< scratch: the hits of a scan that count (confirm_scans)
  std::optional<Pose2D> last_sensor_;    //!< where the last scan or cloud was inserted from (confirm_dense_scans)
  double step_tiles_ = 0.0;              //!< mean travel between inserted scans [tiles] (confirm_dense_scans)
  std::vector<int> touched_;             //!< scratch
  std::optional<Pose2D> last_inserted_;  //!< the pose of the last planar scan inserted (motion filter)
  std::uint64_t followed_model_ = 0;     //!< CoverageModel::instanceId() of the model the projection follows
  std::uint64_t followed_epoch_ = 0;     //!< its layoutEpoch() when the projection last matched its grid
};

}  // namespace mapping
}  // namespace online_coverage
