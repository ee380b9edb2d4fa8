// The laser sensor of the coverage loop: simulated scans -> online OcTree -> incremental tile projection -> M.
#pragma once

#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_scanner.h>
#include <online_coverage/mapping/online_map.h>
#include <online_coverage/mapping/scan_mapper.h>
#include <online_coverage/mapping/tile_projection.h>

#include <cstddef>

namespace online_coverage
{
namespace mapping
{
/// Everything the laser sensor is configured with.
struct LaserSensorConfig
{
  LaserConfig laser;
  OnlineMapConfig map;
  ProjectionConfig projection;
  /// Whether a tile of M that is an obstacle becomes free again when its voxels are all cleared by later
  /// beams. Off by default: a hit always lies in an obstacle pixel, and an obstacle thinner than a voxel
  /// (a 2 cm sliver in a 5 cm voxel) is both hit and passed by beams, so its voxel's log-odds swing
  /// between occupied and free; clearing would let the robot into that tile. Turn it on for noisy ranges
  /// (false obstacles near walls then heal) at that risk.
  bool clear_obstacles = false;
  int confirm_scans = 0;  //!< ScanMapperConfig::confirm_scans: stray hits heal unless hit in this many scans
  /// ScanMapperConfig::confirm_dense_scans: with noise and this many scans per tile travelled, only hits at the
  /// clamping maximum confirm
  double confirm_dense_scans = ScanMapperConfig().confirm_dense_scans;
  /// The mapper's motion filter (ScanMapperConfig::linear_update, angular_update): no scan is simulated
  /// while the robot has moved less than this since the last one inserted and its 3 x 3 tiles are covered.
  double linear_update = 0.0;
  double angular_update = 0.0;
  /// Whether the OcTree is kept in a frame whose voxel lattice meets the tile grid's origin, when the origin is off
  /// it (a map_server map's origin, fcpp_basement's -24.025): ScanMapperConfig::frame_shift = voxelFrameShift().
  /// The simulation is the same world moved by less than half a voxel; M, the poses and the scans stay in the map
  /// frame. false: the tree in the map frame, as the nodelet keeps it (which warns about such an origin instead).
  bool align_voxels = true;

  /// @throws std::invalid_argument naming the field at fault (also when the scan plane is outside the band)
  void validate() const;
};

/// Counters of a laser sensor over its lifetime; what a run reports next to its metrics.
struct LaserSensorStats
{
  std::size_t scans = 0;                 //!< scans taken (simulated or given)
  std::size_t rejected_scans = 0;        //!< scans rejected whole (pose outside the map, bad scan)
  std::size_t skipped_readings = 0;      //!< beams skipped as invalid, plus one per rejected scan without beams
  std::size_t rays = 0;                  //!< beams inserted into the OcTree
  std::size_t tile_changes = 0;          //!< projected tile classes that changed
  std::size_t suppressed_obstacles = 0;  //!< obstacle projections not applied to covered tiles (see the policy)
  std::size_t kept_obstacles = 0;        //!< free projections not applied to obstacle tiles (clear_obstacles off)
  std::size_t filtered_scans = 0;        //!< scans the motion filter left out (not simulated, not inserted)
  double raycast_seconds = 0.0;          //!< simulating the scans [s]
  double insert_seconds = 0.0;           //!< OcTree insertion [s]
  double projection_seconds = 0.0;       //!< incremental projection and model update [s]
  // CPU time beside the wall times above, which move with the machine's load: the process's CPU time (all
  // its threads) over each call, so that work handed to other threads counts too.
  double raycast_cpu_seconds = 0.0;  //!< simulating the scans, CPU [s]
  double mapping_seconds = 0.0;      //!< insertScan() whole: insertion + projection + model update [s]
  double mapping_cpu_seconds = 0.0;  //!< the same, CPU [s]
};

/**
 * The range sensor behind the Sensor interface: sense() takes a simulated scan at the pose and hands it
 * to a ScanMapper (scan_mapper.h), which inserts it into the online OcTree, re-projects the tiles whose
 * voxels changed and applies them to M under its policy for noisy readings.
 * A pose outside the map (or not finite) is a rejected scan: counted, nothing inserted, M unchanged.
 */
class LaserSensor final : public Sensor
{
public:
  /// The ground truth must outlive the sensor; the projection uses its tile grid.
  /// @throws std::invalid_argument on an invalid config
  LaserSensor(const GroundTruth& truth, const LaserSensorConfig& config = {});
  /// The same on the grid of a model (one that grows): the projection starts on that grid and
  /// follows its growth. @throws std::invalid_argument on an invalid config
  LaserSensor(const GroundTruth& truth, const CoverageModel& grid, const LaserSensorConfig& config);

  SenseResult sense(const Pose2D& pose, CoverageModel& model) override;
  const char* name() const override { return "laser"; }

  /// The moving obstacles and furniture the next sense() calls see besides the map; an empty
  /// snapshot (the default) is the static map alone.
  void setDynamicObstacles(ObstacleSnapshot snapshot) { dynamic_ = std::move(snapshot); }
  /// The last scan sense() took (empty before the first).
  const LaserScan& lastScan() const { return last_scan_; }

  /// Inserts a given scan (a real or hand-made one) and applies the projection to the model.
  /// @throws std::invalid_argument when the model's grid is not the projection's
  SenseResult insertScan(const LaserScan& scan, CoverageModel& model);

  const OnlineMap& map() const { return mapper_.map(); }
  const TileProjection& projection() const { return mapper_.projection(); }
  const ScanMapper& mapper() const { return mapper_; }
  const SimulatedLaser& laser() const { return laser_; }
  /// The mapper's counters plus the simulation's.
  LaserSensorStats stats() const;
  const LaserSensorConfig& config() const { return config_; }

private:
  LaserSensorConfig config_;
  SimulatedLaser laser_;
  ScanMapper mapper_;
  ObstacleSnapshot dynamic_;
  LaserScan last_scan_;
  std::size_t pose_rejections_ = 0;  //!< scans not taken: pose outside the map
  double raycast_seconds_ = 0.0;
  double raycast_cpu_seconds_ = 0.0;
  double mapping_seconds_ = 0.0;
  double mapping_cpu_seconds_ = 0.0;
};

}  // namespace mapping
}  // namespace online_coverage
