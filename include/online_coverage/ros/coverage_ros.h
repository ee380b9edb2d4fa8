// The ROS layer of the coverage: one class built from (nh, private_nh); the nodelet and the node only
// construct it. It maps range data into the online OctoMap, projects it onto the tile model, drives the
// core's coverage loop and publishes what it does.
#pragma once

#include <online_coverage/Configure.h>
#include <online_coverage/CoverageStatus.h>
#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/executor.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/mapping/scan_mapper.h>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <message_filters/subscriber.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <pluginlib/class_loader.hpp>

#include <Eigen/Core>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace online_coverage
{
/// Every parameter of the coverage nodelet, read from its private namespace (README: Parameters).
struct CoverageRosParams
{
  std::string backtracking_planner = "online_coverage/TWPS";  //!< pluginlib name of the planner
  double robot_radius = 0.1;                                  //!< [m]; tiles are 2 x robot_radius
  std::string criterion = "eq5";                              //!< eq2 | eq5
  std::string selection = "euclidean";                        //!< euclidean (Eq. 4) | geodesic
  std::string strategy = "adaptive";  //!< adaptive (the default) | paper (Algorithm 1 + Eq. 4/5, Tables 1-3)
  bool fallback = true;               //!< completeness fallback
  /// Map-frame point on a tile corner [m]: tile boundaries lie on multiples of the tile size from it ([]: the
  /// map frame's origin). With ~grid_size, the corner of tile (0, 0).
  std::vector<double> grid_origin{};
  /// Extent of a fixed tile grid [m] from ~grid_origin, a limit it never grows beyond; [] (the default): the
  /// grid starts at the robot's tile and grows as the map grows, up to ~max_grid_tiles.
  std::vector<double> grid_size{};
  int max_grid_tiles = 40000000;  //!< tile budget of a growing grid; beyond it the grid stops growing (one warning)

  bool growing() const { return grid_size.empty(); }
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  std::string scan_topic = "scan";  //!< sensor_msgs/LaserScan (empty: none)
  std::string cloud_topic = "";     //!< sensor_msgs/PointCloud2 (empty: none)
  std::string prior_topic = "";     //!< nav_msgs/OccupancyGrid prior (empty: none), e.g. "map"
  /// [m]; 0: the largest voxel of at most 0.05 m (0.025 m for tiles of 0.4 m and more) that divides the tile and puts
  /// ~grid_origin on a voxel edge (mapping::alignedVoxelSize): 0.05 m for 0.2 m tiles, 0.34 / 7 m for 0.34 m tiles
  double octomap_resolution = 0.0;
  std::string obstacle_rule = "centre";  //!< centre | overlap (mapping::ObstacleRule)
  double z_min = 0.0;                    //!< robot height band [m]
  double z_max = 0.5;                    //!< [m]
  double free_fraction = 1.0;            //!< share of a tile's cells that must be seen free
  double max_range = 8.0;                //!< clearing and insertion limit of scans and clouds [m] (see below)
  /// The OctoMap's sensor model (mapping::OnlineMapConfig, whose defaults these are: OctoMap's own), under
  /// octomap_server's names ~sensor_model/hit, miss, min, max; the occupancy threshold is
  /// ~sensor_model/occupancy_threshold. Checked together: 0 < min < threshold < max < 1, hit in (0.5, 1),
  /// miss in (0, 0.5), ~reopen_probability below the threshold.
  double sensor_hit = mapping::OnlineMapConfig().prob_hit;                  //!< occupancy probability of a hit
  double sensor_miss = mapping::OnlineMapConfig().prob_miss;                //!< ... of a voxel a beam passes
  double sensor_min = mapping::OnlineMapConfig().clamp_min;                 //!< lower clamping bound
  double sensor_max = mapping::OnlineMapConfig().clamp_max;                 //!< upper clamping bound
  double occupancy_threshold = mapping::OnlineMapConfig().occupancy_thres;  //!< occupied above this probability
  /// [m], in [0, 1]: a hit is inserted this far beyond its measured range (mapping::OnlineMapConfig::hit_offset),
  /// so that range noise does not mark the free voxel in front of a wall (README: 0.025 for 1 cm noise)
  double hit_offset = mapping::OnlineMapConfig().hit_offset;
  /// in [0, 10]: hits are moved on by a further this many range-noise deviations, estimated from the scans
  /// (mapping::OnlineMapConfig::noise_offset, at most half a voxel); 0: off
  double noise_offset = mapping::OnlineMapConfig().noise_offset;
  /// With range noise, a voxel a scan's beams cross this many times as often as they end in it is cleared by the
  /// scan, not marked occupied (mapping::OnlineMapConfig::noise_vote); 0: off (OctoMap's rule)
  double noise_vote = mapping::OnlineMapConfig().noise_vote;

  bool drive = true;           //!< false: passive (bag) mode, no goals
  bool use_move_base = false;  //!< also send goals to a move_base action server
  std::string move_base_action = "move_base";
  double goal_tolerance = 0.1;     //!< arrival at a waypoint [m], in (0, tile]; <= robot_radius sweeps its centre
  double progress_timeout = 20.0;  //!< [s] without progress towards the goal: the try failed
  bool continuous_lanes = true;    //!< one goal per lane (false: one per tile, stop and go)
  int max_reoffers = 2;            //!< how often an unreachable tile is offered again
  // A changing world: the scans' end points watch the corridor ahead (ExecutorOptions).
  double wait_for_clear = 10.0;  //!< [s] stopped for an obstacle in the way: wait this long, then replan
  double lookahead = 0.6;        //!< [m] how far ahead along the goal's path the corridor is watched
  double clearance = 0.1;        //!< [m] the watched corridor: the disc's sweep widened by this each side
  int max_redirects = 8;         //!< replans of one backtrack target before it is given up (reported blocked)
  int max_vanished = 2;          //!< arrivals that found a tile seen free an obstacle, before it is no longer selected
  double control_rate = 20.0;    //!< [Hz]
  double visualization_rate = 2.0;  //!< markers, tiles, paths [Hz]
  double plan_rate = 1.0;           //!< passive mode: plan preview [Hz]
  double tf_timeout = 0.2;          //!< [s]
  std::string output_dir = ".";     //!< ~save writes octomap.bt and run.json here, ~snapshot snapshot.png
  double snapshot_period = 0.0;     //!< [s]: write ~snapshot's PNG this often (0: only on request)
  int snapshot_width = 1200;        //!< [px]
  double autosave_period = 30.0;    //!< [s]: write the run state into output_dir this often (0: off)
  std::string resume_from = "";     //!< a run state (folder or state.json) to continue from (empty: a new run)
  std::string map_name = "";        //!< the map's name in the saved run (empty: "ros:" + the prior or scan topic)

  // Scan budget: how much the mapping may hold and wait for. ~max_range (above) caps every beam: a hit
  // farther away and a no-return beam (+inf, or a LaserScan's range_max) clear space up to it and mark
  // nothing; the OctoMap holds only the tile grid's extent (plus one tile).
  double max_octree_mb = 512.0;  //!< memory bound of the OctoMap [MiB]; once reached, scans are dropped
  int scan_queue_size = 10;      //!< scans and clouds waiting for the mapping; when full the oldest is dropped
  /// How long the tf buffer keeps transforms [s] of ROS time (tf2's default is 10 s): a scan older than
  /// the newest transform by more is rejected, so a bag played at 20x leaves only 10 / 20 s of wall time.
  double tf_cache = 30.0;
  /// Obstacle tiles whose voxels are all seen free again (at most ~reopen_probability) become free: people
  /// walking past do not leave obstacles behind. Covered tiles stay covered.
  bool clear_obstacles = false;
  double reopen_probability = 0.2;  //!< in (0, ~sensor_model/occupancy_threshold): the hysteresis
  /// Stray hits heal (mapping::ScanMapperConfig::confirm_scans): an obstacle tile hit in fewer than this many scans
  /// becomes free again once its voxels are seen free (the ~reopen_probability hysteresis), even with
  /// ~clear_obstacles off; hit in this many it stays. In [0, 255], 0: off.
  int confirm_scans = 5;
  /// With range noise and at least this many scans inserted per tile travelled (a 10 Hz laser), only a hit that
  /// leaves its voxel at the clamping maximum counts towards ~confirm_scans
  /// (mapping::ScanMapperConfig::confirm_dense_scans). >= 0, 0: every hit counts.
  double confirm_dense_scans = 3.0;
  /// The motion filter (as gmapping's linearUpdate / angularUpdate, mapping::ScanMapperConfig): a LaserScan is
  /// inserted only after the robot moved linear_update [m] or turned angular_update [rad] since the last one,
  /// or while a tile around it is not covered. 0 and 0: every scan (octomap_server's behaviour).
  double linear_update = 0.0;
  double angular_update = 0.0;
  /// The area to cover, [[x, y], ...] in ~map_frame (at least 3 vertices; [] = everywhere): tiles whose centre
  /// lies outside are never planned. The topic ~coverage_area (geometry_msgs/PolygonStamped) replaces it.
  std::vector<std::vector<double>> coverage_polygon;
  /// The area of coverage_polygon; @throws std::invalid_argument naming ~coverage_polygon when it is not a polygon
  std::optional<CoverageArea> coverageArea() const;

  /// Calls f(name, field) for every parameter above: the one list of their names, read by load(), by the
  /// unknown-parameter warning and by the test that checks config/coverage.yaml and the README against the
  /// defaults above (test/test_ros_params.cpp).
  template <class F>
  void forEach(F&& f)
  {
    f("backtracking_planner", backtracking_planner);
    f("robot_radius", robot_radius);
    f("criterion", criterion);
    f("selection", selection);
    f("strategy", strategy);
    f("fallback", fallback);
    f("grid_origin", grid_origin);
    f("grid_size", grid_size);
    f("max_grid_tiles", max_grid_tiles);
    f("map_frame", map_frame);
    f("base_frame", base_frame);
    f("scan_topic", scan_topic);
    f("cloud_topic", cloud_topic);
    f("prior_topic", prior_topic);
    f("octomap_resolution", octomap_resolution);
    f("obstacle_rule", obstacle_rule);
    f("z_min", z_min);
    f("z_max", z_max);
    f("free_fraction", free_fraction);
    f("max_range", max_range);
    f("sensor_model/hit", sensor_hit);
    f("sensor_model/miss", sensor_miss);
    f("sensor_model/min", sensor_min);
    f("sensor_model/max", sensor_max);
    f("sensor_model/occupancy_threshold", occupancy_threshold);
    f("hit_offset", hit_offset);
    f("noise_offset", noise_offset);
    f("noise_vote", noise_vote);
    f("drive", drive);
    f("use_move_base", use_move_base);
    f("move_base_action", move_base_action);
    f("goal_tolerance", goal_tolerance);
    f("progress_timeout", progress_timeout);
    f("continuous_lanes", continuous_lanes);
    f("max_reoffers", max_reoffers);
    f("wait_for_clear", wait_for_clear);
    f("lookahead", lookahead);
    f("clearance", clearance);
    f("max_redirects", max_redirects);
    f("max_vanished", max_vanished);
    f("control_rate", control_rate);
    f("visualization_rate", visualization_rate);
    f("plan_rate", plan_rate);
    f("tf_timeout", tf_timeout);
    f("output_dir", output_dir);
    f("snapshot_period", snapshot_period);
    f("snapshot_width", snapshot_width);
    f("autosave_period", autosave_period);
    f("resume_from", resume_from);
    f("map_name", map_name);
    f("max_octree_mb", max_octree_mb);
    f("scan_queue_size", scan_queue_size);
    f("tf_cache", tf_cache);
    f("clear_obstacles", clear_obstacles);
    f("reopen_probability", reopen_probability);
    f("confirm_scans", confirm_scans);
    f("confirm_dense_scans", confirm_dense_scans);
    f("linear_update", linear_update);
    f("angular_update", angular_update);
    f("coverage_polygon", coverage_polygon);
  }
  /// The names forEach() visits.
  static std::vector<std::string> names();

  /// Reads every parameter (missing ones keep the defaults above); warns once about each private parameter
  /// that is none of them (a misspelt name would otherwise silently keep its default).
  static CoverageRosParams load(const ros::NodeHandle& pnh);
  /// @throws std::invalid_argument with a message naming the parameter and its value
  void validate() const;

  /// The mapping's configuration for the nodelet's tile grid (cols x rows tiles of 2 x robot_radius from
  /// `origin`): the voxel size (the automatic one for ~octomap_resolution 0), the sensor model, ~hit_offset,
  /// ~max_range, ~max_octree_mb, the projection, ~clear_obstacles, the motion filter, `area`, and for a fixed
  /// grid the extent (the grid plus one tile). `origin_aligned` (optional) is set false when the automatic voxel
  /// size could not put the origin on a voxel edge.
  mapping::ScanMapperConfig mapperConfig(int cols, int rows, const Eigen::Vector2d& origin,
                                         const std::optional<CoverageArea>& area, bool* origin_aligned = nullptr) const;
};

/**
 * The coverage nodelet's work. Threading: a nodelet manager may call the callbacks from several
 * threads; every callback takes mutex_, which protects all core state (model, map, engine, goals), but never
 * while it waits for tf or renders a snapshot. Every timer and subscriber callback catches what it throws
 * (guardCallback: one throttled error, the nodelet runs on).
 * Range data take another way, on a callback queue and thread of their own (scan_queue_): the tf
 * MessageFilter's callback only looks up the transform the filter
 * has just found available and queues the message with it (queue_mutex_, bounded by ~scan_queue_size,
 * the oldest dropped when full); one mapping thread inserts the queued messages in stamp order under
 * mutex_. A slow scan therefore never holds the subscriber queue or waits past the tf buffer.
 */
class CoverageRos
{
public:
  /// @throws std::runtime_error (std::invalid_argument for a bad parameter, pluginlib's for an unknown plugin)
  CoverageRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~CoverageRos();

private:
  /// Tiles a growing grid starts with and grows by at least, per side.
  static constexpr int kGrowthChunk = 32;
  GrowthPolicy growthPolicy() const;
  /// One warning when the growing grid reached ~max_grid_tiles.
  void warnGrowthStopped();
  void resetState();
  /// A new executor over model_, engine_ and planner_ (after any of them was made anew).
  void makeExecutor();
  /// The engine's options from the parameters (~criterion, ~selection, ~strategy, ~fallback).
  CoverageOptions coverageOptions() const;
  /// A message that passed the tf filter, with the transform map_frame <- its frame at its stamp.
  struct PendingScan
  {
    sensor_msgs::LaserScan::ConstPtr scan;     //!< either a scan
    sensor_msgs::PointCloud2::ConstPtr cloud;  //!< or a cloud
    geometry_msgs::TransformStamped tf;
    ros::Time stamp;
  };
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  /// The tf filter gave up on a message: counts it rejected with the filter's reason (throttled warning).
  void onFilterFailure(const std_msgs::Header& header, const char* what,
                       tf2_ros::filter_failure_reasons::FilterFailureReason reason);
  void enqueue(PendingScan item);
  void mappingLoop();  //!< the mapping thread
  void insertScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::TransformStamped& tf);
  void insertCloud(const sensor_msgs::PointCloud2& msg, const geometry_msgs::TransformStamped& tf);
  void onPrior(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  /// map_frame <- the sensor's frame at the message stamp (no waiting: the filter has found it available);
  /// counts and warns (throttled) when missing. Runs on the range data's thread; takes no lock.
  std::optional<geometry_msgs::TransformStamped> sensorTransform(const std_msgs::Header& header, const char* what);
  void afterInsert(const SenseResult& result, const ros::Time& stamp, double wall_seconds, double cpu_seconds);
  void onControl(const ros::TimerEvent&);
  void onVisualization(const ros::TimerEvent&);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onSave(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onSnapshot(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onConfigure(online_coverage::Configure::Request& req, online_coverage::Configure::Response& res);
  void onSnapshotTimer(const ros::TimerEvent&);
  /// What a snapshot draws, captured under mutex_ so that the (slow) OSMesa render runs without it.
  struct SnapshotJob
  {
    std::string path;
    RunRecord record;
    std::unique_ptr<CoverageModel> model;  //!< a copy of the model shown
  };
  SnapshotJob captureSnapshot();  //!< needs mutex_; @throws std::runtime_error before the coverage started
  /// Takes snapshot_mutex_, captures under mutex_, renders and writes without it. @return the PNG's path
  std::string writeSnapshotPng();

  /// x, y, yaw in the map frame, the latest tf has; its stamp into *stamp when given.
  std::optional<Eigen::Vector3d> robotPose(ros::Time* stamp = nullptr);
  void sendGoal(const MotionGoal& goal);
  void sendActionGoal();
  void onMoveBaseDone(std::uint64_t id, const actionlib::SimpleClientGoalState& state);
  /// Hands the queued move_base outcomes to the executor (under mutex_). A success waits (up to
  /// kSuccessPoseWait of ROS time) for a robot pose stamped later than the success came in: the executor
  /// judges the arrival on that pose, and an older one lags behind the robot.
  void deliverOutcomes(const ros::Time& pose_stamp);
  /// Sends the executor's goal when it is new, and cancels when it was withdrawn.
  void syncGoal(const Eigen::Vector3d& pose);
  /// ~pause, ~resume, ~stop: the executor's action under mutex_, then the goal synced and the status sent.
  bool executionService(const char* name, const std::function<bool(std::string&)>& action,
                        std_srvs::Trigger::Response& res);
  bool onPause(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onResume(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onStop(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void updatePassivePlan();
  void publishStatus();
  void logSummary();
  std::string writeOutputs();

  // ---- Persistence and resume ----
  /// What a save writes, captured under mutex_ so that the (slow) writing runs without it.
  struct SaveJob
  {
    std::string folder;
    std::optional<RunState> state;  //!< none before the coverage (or the passive preview) has started
    std::string octomap;            //!< the OcTree as .bt bytes
    std::vector<RunRecord> runs;    //!< run.json
    std::vector<Tile> blocked;      //!< run.json's "blocked_tiles" (CoverageExecutor::blockedTiles)
    bool full = true;               //!< also octomap.bt and run.json (~save), not only the state (autosave)
  };
  SaveJob captureSave(bool full);  //!< needs mutex_
  /// Takes save_mutex_, captures under mutex_, writes without it. @return what was written, with the time taken
  std::string saveNow(bool full);
  void onAutosave(const ros::TimerEvent&);
  /// Loads ~resume_from, checks it against the parameters and restores the OctoMap, the model and the engine.
  /// @throws std::runtime_error naming the file and the mismatch
  void resumeFromState(const std::string& path);
  /// The first step after a restore or ~configure: OnlineCoverage::resumeFrom at the robot's tile.
  std::string mapName() const;

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  CoverageRosParams params_;
  Criterion criterion_ = Criterion::kEq5;
  Selection selection_ = Selection::kEuclidean;
  Strategy strategy_ = kDefaultStrategy;

  // pluginlib: the loader is declared before the planners it creates, so it is destroyed after them.
  pluginlib::ClassLoader<BacktrackingPlanner> loader_;
  std::shared_ptr<BacktrackingPlanner> planner_;
  std::shared_ptr<BacktrackingPlanner> preview_planner_;  //!< passive mode's plan preview

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::CallbackQueue scan_queue_;                    //!< the range data's subscribers and tf filters
  ros::NodeHandle scan_nh_;                          //!< nh_ on scan_queue_
  std::unique_ptr<ros::AsyncSpinner> scan_spinner_;  //!< one thread for scan_queue_, started last in the constructor
  message_filters::Subscriber<sensor_msgs::LaserScan> scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> cloud_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>> cloud_filter_;
  ros::Subscriber prior_sub_;
  ros::Subscriber area_sub_;
  std::optional<CoverageArea> area_;  //!< ~coverage_polygon, or the last valid ~coverage_area
  bool area_start_warned_ = false;    //!< the "robot outside the area" error was logged
  void onArea(const geometry_msgs::PolygonStamped::ConstPtr& msg);
  std::unique_ptr<actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>> move_base_;

  ros::Publisher goal_pub_, tiles_pub_, coverage_path_pub_, backtracking_path_pub_, markers_pub_, octomap_markers_pub_,
      status_pub_, plan_pub_;
  ros::Publisher regions_pub_;  //!< ~regions: the region tints as one OccupancyGrid (visualization.h)
  ros::ServiceServer reset_srv_, save_srv_, snapshot_srv_, configure_srv_, pause_srv_, resume_srv_, stop_srv_;
  ros::Timer control_timer_, visualization_timer_, snapshot_timer_, autosave_timer_;
  std::mutex save_mutex_;      //!< serialises saves (~save and autosave); taken before mutex_, never while holding it
  std::mutex snapshot_mutex_;  //!< serialises snapshots (~snapshot and the timer); taken before mutex_, as save_mutex_

  struct QueuedOutcome
  {
    std::uint64_t id;
    MotionOutcome outcome;
    ros::Time received;  //!< ROS time the done callback ran
  };
  std::mutex outcome_mutex_;  //!< protects outcomes_ only (taken by actionlib's done callback)
  std::vector<QueuedOutcome> outcomes_;
  std::vector<QueuedOutcome> held_outcomes_;  //!< successes waiting for a new enough pose (control thread only)
  std::mutex mutex_;                          //!< protects everything below
  std::unique_ptr<CoverageModel> model_;
  std::unique_ptr<mapping::ScanMapper> mapper_;
  std::unique_ptr<OnlineCoverage> engine_;
  std::unique_ptr<CoverageExecutor> executor_;    //!< goals out, poses and outcomes in (driving mode)
  std::unique_ptr<CoverageModel> preview_model_;  //!< passive mode: the model the preview ran on
  std::unique_ptr<OnlineCoverage> preview_;       //!< passive mode: the plan on what has been seen
  std::size_t preview_journal_size_ = 0;
  ros::Time last_preview_;
  /// The centre of the coverage's start tile [m], map frame: a point, so that it survives the grid's growth.
  Eigen::Vector2d start_point_{ 0.0, 0.0 };
  Tile startTile(const CoverageModel& model) const { return model.worldToTileUnchecked(start_point_); }
  std::string state_ = online_coverage::CoverageStatus::WAITING;  //!< CoverageStatus.state
  geometry_msgs::PoseStamped last_goal_;                          //!< the goal last published
  std::uint64_t sent_goal_id_ = 0;                                //!< the executor's id of last_goal_ (0: none)
  bool action_goal_sent_ = false;                                 //!< last_goal_ went to move_base
  bool action_goal_active_ = false;                               //!< move_base has a goal of ours that has not ended
  std::size_t scans_inserted_ = 0, readings_skipped_ = 0;
  std::atomic<std::size_t> scans_rejected_{ 0 };  //!< also counted by the range data's thread
  double last_scan_seconds_ = 0.0, last_latency_ = 0.0;
  bool summary_logged_ = false;
  ros::WallTime started_wall_;
  ros::Time started_ros_;
  Eigen::Vector2d last_robot_{ 0, 0 };
  double resumed_seconds_ = 0.0;        //!< run time before the restart [s], from the saved metrics
  std::size_t saved_journal_size_ = 0;  //!< the model's journal at the last save (autosave skips if unchanged)
  std::size_t saved_path_size_ = 0;     //!< regions + backtracks + steps at the last save
  double last_scan_wall_seconds_ = 0.0;
  double max_scan_seconds_ = 0.0;  //!< the largest CPU time of one scan [s]
  bool memory_warned_ = false;
  bool growth_warned_ = false;  //!< the growing grid hit ~max_grid_tiles (warned once)

  // The mapping queue (see the class comment); protected by queue_mutex_, never held with mutex_ waiting.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<PendingScan> queue_;
  std::size_t queue_peak_ = 0;
  bool stopping_ = false;
  std::atomic<std::size_t> scans_dropped_{ 0 };  //!< by the queue and by the OctoMap's memory bound
  std::thread mapping_thread_;                   //!< started last in the constructor, joined in the destructor
};

}  // namespace online_coverage
