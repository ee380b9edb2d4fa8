#include <online_coverage/ros/coverage_ros.h>

#include <online_coverage/ros/param_reader.h>

#include <online_coverage/core/cpu_time.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/mapping/octomap_io.h>
#include <online_coverage/render/snapshot.h>
#include <online_coverage/ros/visualization.h>

#include <geometry_msgs/PoseStamped.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2/utils.h>
#include <yaml-cpp/yaml.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <ctime>
#include <iterator>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace online_coverage
{
namespace
{
constexpr const char* kLogger = "coverage";
using SteadyClock = std::chrono::steady_clock;

std::string joined(const std::vector<std::string>& v)
{
  std::string out;
  for (const auto& s : v)
    out += (out.empty() ? "" : ", ") + s;
  return out;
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


}  // namespace

namespace
{
/// "[[x, y], ...]" (YAML) as vertices; @throws std::invalid_argument naming the parameter
std::vector<std::vector<double>> parsePolygonString(const std::string& text, const std::string& name)
{
  std::vector<std::vector<double>> out;
  try
  {
    const YAML::Node node = YAML::Load(text);
    if (!node.IsSequence())
      throw std::invalid_argument("not a list");
    for (std::size_t k = 0; k < node.size(); ++k)
    {
      if (!node[k].IsSequence() || node[k].size() != 2)
        throw std::invalid_argument("vertex " + std::to_string(k) + " is not [x, y]");
      out.push_back({ node[k][0].as<double>(), node[k][1].as<double>() });
    }
  }
  catch (const std::exception& e)  // YAML::Exception and the above
  {
    throw std::invalid_argument("parameter " + name + " = '" + text + "': expected a list of [x, y] lists (" + e.what() + ")");
  }
  return out;
}
}  // namespace

CoverageRosParams CoverageRosParams::load(const ros::NodeHandle& pnh)
{
  CoverageRosParams p;
  params::readParam(pnh, "backtracking_planner", p.backtracking_planner);
  params::readParam(pnh, "robot_radius", p.robot_radius);
  params::readParam(pnh, "criterion", p.criterion);
  params::readParam(pnh, "selection", p.selection);
  params::readParam(pnh, "strategy", p.strategy);
  params::readParam(pnh, "fallback", p.fallback);
  params::readParam(pnh, "grid_origin", p.grid_origin);  // [] or [x, y], checked in validate()
  params::readParam(pnh, "grid_size", p.grid_size);
  params::readParam(pnh, "max_grid_tiles", p.max_grid_tiles);
  params::readParam(pnh, "map_frame", p.map_frame);
  params::readParam(pnh, "base_frame", p.base_frame);
  params::readParam(pnh, "scan_topic", p.scan_topic);
  params::readParam(pnh, "cloud_topic", p.cloud_topic);
  params::readParam(pnh, "prior_topic", p.prior_topic);
  params::readParam(pnh, "octomap_resolution", p.octomap_resolution);
  params::readParam(pnh, "obstacle_rule", p.obstacle_rule);
  params::readParam(pnh, "z_min", p.z_min);
  params::readParam(pnh, "z_max", p.z_max);
  params::readParam(pnh, "free_fraction", p.free_fraction);
  params::readParam(pnh, "max_range", p.max_range);
  params::readParam(pnh, "drive", p.drive);
  params::readParam(pnh, "use_move_base", p.use_move_base);
  params::readParam(pnh, "move_base_action", p.move_base_action);
  params::readParam(pnh, "goal_tolerance", p.goal_tolerance);
  params::readParam(pnh, "progress_timeout", p.progress_timeout);
  params::readParam(pnh, "continuous_lanes", p.continuous_lanes);
  params::readParam(pnh, "max_reoffers", p.max_reoffers);
  params::readParam(pnh, "wait_for_clear", p.wait_for_clear);
  params::readParam(pnh, "lookahead", p.lookahead);
  params::readParam(pnh, "clearance", p.clearance);
  params::readParam(pnh, "max_redirects", p.max_redirects);
  params::readParam(pnh, "control_rate", p.control_rate);
  params::readParam(pnh, "visualization_rate", p.visualization_rate);
  params::readParam(pnh, "plan_rate", p.plan_rate);
  params::readParam(pnh, "tf_timeout", p.tf_timeout);
  params::readParam(pnh, "output_dir", p.output_dir);
  params::readParam(pnh, "snapshot_period", p.snapshot_period);
  params::readParam(pnh, "snapshot_width", p.snapshot_width);
  params::readParam(pnh, "autosave_period", p.autosave_period);
  params::readParam(pnh, "resume_from", p.resume_from);
  params::readParam(pnh, "map_name", p.map_name);
  params::readParam(pnh, "max_octree_mb", p.max_octree_mb);
  params::readParam(pnh, "scan_queue_size", p.scan_queue_size);
  params::readParam(pnh, "tf_cache", p.tf_cache);
  params::readParam(pnh, "clear_obstacles", p.clear_obstacles);
  params::readParam(pnh, "reopen_probability", p.reopen_probability);
  params::readParam(pnh, "linear_update", p.linear_update);
  params::readParam(pnh, "angular_update", p.angular_update);
  // As move_base's footprint: a list of [x, y] lists, or the same as a string (a `_coverage_polygon:=...` on the
  // command line arrives as one).
  XmlRpc::XmlRpcValue polygon;
  if (pnh.getParam("coverage_polygon", polygon) && polygon.getType() == XmlRpc::XmlRpcValue::TypeString)
    p.coverage_polygon = parsePolygonString(static_cast<std::string&>(polygon), pnh.resolveName("coverage_polygon"));
  else
    params::readParam(pnh, "coverage_polygon", p.coverage_polygon, 2);
  // A misspelt private parameter would silently keep its default: name it.
  params::warnUnknownParams(pnh, { "backtracking_planner", "robot_radius", "criterion", "selection", "strategy", "fallback", "grid_origin", "grid_size", "map_frame", "base_frame", "scan_topic", "cloud_topic", "prior_topic", "octomap_resolution", "obstacle_rule", "z_min", "z_max", "free_fraction", "max_range", "drive", "use_move_base", "move_base_action", "goal_tolerance", "progress_timeout", "continuous_lanes", "max_reoffers", "wait_for_clear", "lookahead", "clearance", "max_redirects", "control_rate", "visualization_rate", "plan_rate", "tf_timeout", "output_dir", "snapshot_period", "snapshot_width", "autosave_period", "resume_from", "map_name", "max_octree_mb", "scan_queue_size", "tf_cache", "clear_obstacles", "reopen_probability", "linear_update", "angular_update", "coverage_polygon", "max_grid_tiles" });
  return p;
}

void CoverageRosParams::validate() const
{
  auto bad = [](const std::string& name, const std::string& value, const std::string& why) {
    throw std::invalid_argument("parameter ~" + name + " = " + value + ": " + why);
  };
  auto positive = [&](const std::string& name, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      bad(name, std::to_string(v), "must be a positive number");
  };
  positive("robot_radius", robot_radius);
  if (!(octomap_resolution >= 0.0) || !std::isfinite(octomap_resolution))
    bad("octomap_resolution", std::to_string(octomap_resolution), "must be a voxel side > 0 in metres, or 0 for the automatic choice");
  try
  {
    mapping::parseObstacleRule(obstacle_rule);
  }
  catch (const std::invalid_argument&)
  {
    bad("obstacle_rule", "'" + obstacle_rule + "'", "must be centre or overlap");
  }
  positive("max_range", max_range);
  if (!(goal_tolerance > 0.0) || !(goal_tolerance <= 2.0 * robot_radius + 1e-12))
    bad("goal_tolerance", std::to_string(goal_tolerance),
        "must be > 0 and at most one tile (2 x ~robot_radius = " + std::to_string(2.0 * robot_radius) +
            " m); <= ~robot_radius makes an arrival sweep the tile's centre");
  positive("progress_timeout", progress_timeout);
  if (max_reoffers < 0)
    bad("max_reoffers", std::to_string(max_reoffers), "must be >= 0");
  if (!(wait_for_clear >= 0.0) || !std::isfinite(wait_for_clear))
    bad("wait_for_clear", std::to_string(wait_for_clear), "must be a finite number of seconds >= 0 (0: replan at once)");
  positive("lookahead", lookahead);
  if (!(clearance >= 0.0) || !std::isfinite(clearance))
    bad("clearance", std::to_string(clearance), "must be a finite number of metres >= 0");
  if (max_redirects < 0)
    bad("max_redirects", std::to_string(max_redirects), "must be >= 0");
  positive("control_rate", control_rate);
  positive("visualization_rate", visualization_rate);
  positive("plan_rate", plan_rate);
  positive("tf_timeout", tf_timeout);
  if (!parseCriterion(criterion))
    bad("criterion", "'" + criterion + "'", "must be eq2 or eq5");
  if (!parseSelection(selection))
    bad("selection", "'" + selection + "'", "must be euclidean or geodesic");
  if (!parseStrategy(strategy))
    bad("strategy", "'" + strategy + "'", "must be adaptive or paper");
  // Both may be [] (issue 11): no ~grid_size means a grid that grows; no ~grid_origin, tiles on the map frame's origin.
  if (!grid_origin.empty() &&
      (grid_origin.size() != 2 || !std::isfinite(grid_origin[0]) || !std::isfinite(grid_origin[1])))
    bad("grid_origin", std::to_string(grid_origin.size()) + " values", "must be [] or [x, y] in metres");
  if (!grid_size.empty() && (grid_size.size() != 2 || !(grid_size[0] > 0) || !(grid_size[1] > 0) ||
                             !std::isfinite(grid_size[0]) || !std::isfinite(grid_size[1])))
    bad("grid_size", std::to_string(grid_size.size()) + " values",
        "must be [] (a grid that grows) or [width, height] > 0 in metres");
  if (grid_size.size() == 2 && grid_size[0] * grid_size[1] / (4.0 * robot_radius * robot_radius) > 4e7)
    bad("grid_size", std::to_string(grid_size[0]) + " x " + std::to_string(grid_size[1]), "gives too many tiles");
  if (max_grid_tiles < 1)
    bad("max_grid_tiles", std::to_string(max_grid_tiles), "must be at least 1");
  if (!(z_max >= z_min) || !std::isfinite(z_min) || !std::isfinite(z_max))
    bad("z_max", std::to_string(z_max), "must be finite and >= ~z_min (" + std::to_string(z_min) + ")");
  if (!(free_fraction > 0.0 && free_fraction <= 1.0))
    bad("free_fraction", std::to_string(free_fraction), "must lie in (0, 1]");
  if (map_frame.empty())
    bad("map_frame", "''", "must not be empty");
  if (base_frame.empty())
    bad("base_frame", "''", "must not be empty");
  if (!(snapshot_period >= 0.0) || !std::isfinite(snapshot_period))
    bad("snapshot_period", std::to_string(snapshot_period), "must be >= 0 (0: snapshots only on request)");
  if (!(autosave_period >= 0.0) || !std::isfinite(autosave_period))
    bad("autosave_period", std::to_string(autosave_period), "must be >= 0 seconds (0: no autosave)");
  if (snapshot_width < 200 || snapshot_width > 16000)
    bad("snapshot_width", std::to_string(snapshot_width), "must lie in [200, 16000] pixels");
  if (scan_topic.empty() && cloud_topic.empty())
    bad("scan_topic", "''", "~scan_topic and ~cloud_topic are both empty: no range data");
  positive("max_octree_mb", max_octree_mb);
  if (!(tf_cache >= 1.0) || !std::isfinite(tf_cache))
    bad("tf_cache", std::to_string(tf_cache), "must be at least 1 s");
  if (!(reopen_probability > 0.0 && reopen_probability < 0.5))
    bad("reopen_probability", std::to_string(reopen_probability), "must lie in (0, 0.5), below the occupancy threshold");
  if (!(linear_update >= 0.0) || !std::isfinite(linear_update))
    bad("linear_update", std::to_string(linear_update), "must be finite and >= 0 m (0: every scan)");
  if (!(angular_update >= 0.0) || !std::isfinite(angular_update))
    bad("angular_update", std::to_string(angular_update), "must be finite and >= 0 rad (0: every scan)");
  if (scan_queue_size < 1 || scan_queue_size > 10000)
    bad("scan_queue_size", std::to_string(scan_queue_size), "must lie in [1, 10000] messages");
  coverageArea();
}

std::optional<CoverageArea> CoverageRosParams::coverageArea() const
{
  if (coverage_polygon.empty())
    return std::nullopt;
  std::vector<Eigen::Vector2d> vertices;
  for (const auto& v : coverage_polygon)
    vertices.emplace_back(v.at(0), v.at(1));
  return CoverageArea(vertices, "parameter ~coverage_polygon");
}

CoverageRos::CoverageRos(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh)
  , pnh_(pnh)
  , params_(CoverageRosParams::load(pnh))
  , loader_("online_coverage", "online_coverage::BacktrackingPlanner")
  , tf_buffer_(ros::Duration(std::max(1.0, std::isfinite(params_.tf_cache) ? params_.tf_cache : 1.0)))
  , tf_listener_(tf_buffer_)
  , scan_nh_(nh)
{
  scan_nh_.setCallbackQueue(&scan_queue_);
  params_.validate();
  area_ = params_.coverageArea();
  criterion_ = *parseCriterion(params_.criterion);
  selection_ = *parseSelection(params_.selection);
  strategy_ = *parseStrategy(params_.strategy);
  try
  {
    planner_ = loader_.createSharedInstance(params_.backtracking_planner);
    preview_planner_ = loader_.createSharedInstance(params_.backtracking_planner);
  }
  catch (const pluginlib::PluginlibException& e)
  {
    throw std::runtime_error("cannot load backtracking planner '" + params_.backtracking_planner +
                             "' (parameter ~backtracking_planner). Available plugins: " +
                             joined(loader_.getDeclaredClasses()) + ". pluginlib said: " + e.what());
  }
  ROS_INFO_STREAM_NAMED(kLogger, "backtracking planner " << params_.backtracking_planner << ", criterion "
                                                         << params_.criterion << ", selection " << params_.selection << ", strategy " << params_.strategy
                                                         << ", robot radius " << params_.robot_radius << " m, "
                                                         << (params_.drive ? "driving" : "passive (no goals)"));
  resetState();
  if (!params_.resume_from.empty())
    resumeFromState(params_.resume_from);  // a state that does not fit stops the nodelet here: nothing is written

  goal_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("goal", 10, true);
  tiles_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("tiles", 1, true);
  coverage_path_pub_ = pnh_.advertise<nav_msgs::Path>("coverage_path", 1, true);
  backtracking_path_pub_ = pnh_.advertise<nav_msgs::Path>("backtracking_path", 1, true);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  regions_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("regions", 1, true);
  octomap_markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("octomap_markers", 1, true);
  status_pub_ = pnh_.advertise<online_coverage::CoverageStatus>("status", 10, true);
  plan_pub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
  reset_srv_ = pnh_.advertiseService("reset", &CoverageRos::onReset, this);
  save_srv_ = pnh_.advertiseService("save", &CoverageRos::onSave, this);
  snapshot_srv_ = pnh_.advertiseService("snapshot", &CoverageRos::onSnapshot, this);
  configure_srv_ = pnh_.advertiseService("configure", &CoverageRos::onConfigure, this);
  pause_srv_ = pnh_.advertiseService("pause", &CoverageRos::onPause, this);
  resume_srv_ = pnh_.advertiseService("resume", &CoverageRos::onResume, this);
  stop_srv_ = pnh_.advertiseService("stop", &CoverageRos::onStop, this);

  // The move_base action client is created on the first control tick, not here: creating it while an
  // action server of the same name is being constructed in the same nodelet manager (the simulated
  // robot) can deadlock both constructors.

  // Range data have a callback queue and a thread of their own (scan_spinner_), so no coverage callback
  // holding mutex_ can keep them waiting. The subscriber and filter queues only hold what arrives while
  // the filter callback (a lookup and a push) runs, or a message waiting for its transform; the bounded
  // queue of the mapping thread is ~scan_queue_size. A message waits for tf at most until the filter
  // drops it (OutTheBack: older than the tf buffer; Unknown: pushed out of the filter's queue).
  if (!params_.scan_topic.empty())
  {
    scan_sub_.subscribe(scan_nh_, params_.scan_topic, 50);
    scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::LaserScan>>(scan_sub_, tf_buffer_,
                                                                                  params_.map_frame, 100, scan_nh_);
    scan_filter_->setTolerance(ros::Duration(0.0));
    scan_filter_->registerCallback(&CoverageRos::onScan, this);
    scan_filter_->registerFailureCallback(
        [this](const sensor_msgs::LaserScan::ConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason r) {
          onFilterFailure(msg->header, "scan", r);
        });
  }
  if (!params_.cloud_topic.empty())
  {
    cloud_sub_.subscribe(scan_nh_, params_.cloud_topic, 10);
    cloud_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>>(cloud_sub_, tf_buffer_,
                                                                                     params_.map_frame, 20, scan_nh_);
    cloud_filter_->registerCallback(&CoverageRos::onCloud, this);
    cloud_filter_->registerFailureCallback(
        [this](const sensor_msgs::PointCloud2::ConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason r) {
          onFilterFailure(msg->header, "cloud", r);
        });
  }
  if (!params_.prior_topic.empty())
    prior_sub_ = nh_.subscribe(params_.prior_topic, 1, &CoverageRos::onPrior, this);
  area_sub_ = pnh_.subscribe("coverage_area", 1, &CoverageRos::onArea, this);

  control_timer_ = nh_.createTimer(ros::Duration(1.0 / params_.control_rate), &CoverageRos::onControl, this);
  visualization_timer_ =
      nh_.createTimer(ros::Duration(1.0 / params_.visualization_rate), &CoverageRos::onVisualization, this);
  if (params_.snapshot_period > 0.0)
    snapshot_timer_ = nh_.createTimer(ros::Duration(params_.snapshot_period), &CoverageRos::onSnapshotTimer, this);
  if (params_.autosave_period > 0.0)
    autosave_timer_ = nh_.createTimer(ros::Duration(params_.autosave_period), &CoverageRos::onAutosave, this);
  mapping_thread_ = std::thread(&CoverageRos::mappingLoop, this);
  scan_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &scan_queue_);
  scan_spinner_->start();
}

CoverageRos::~CoverageRos()
{
  if (scan_spinner_)
    scan_spinner_->stop();
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (mapping_thread_.joinable())
    mapping_thread_.join();
  control_timer_.stop();
  visualization_timer_.stop();
  snapshot_timer_.stop();
  autosave_timer_.stop();
}

GrowthPolicy CoverageRos::growthPolicy() const
{
  GrowthPolicy g;
  g.enabled = true;
  g.chunk = kGrowthChunk;
  g.max_tiles = static_cast<std::uint64_t>(params_.max_grid_tiles);
  return g;
}

void CoverageRos::warnGrowthStopped()
{
  if (growth_warned_ || !model_->growthStopped())
    return;
  growth_warned_ = true;
  ROS_WARN_STREAM_NAMED(kLogger, model_->growthWarning() << " (~max_grid_tiles = " << params_.max_grid_tiles
                                                         << "; set ~grid_origin and ~grid_size for a fixed grid)");
}

void CoverageRos::resetState()
{
  // The holders of the model go first: they are its listeners (CoverageModel::addListener).
  executor_.reset();
  engine_.reset();
  preview_.reset();
  const double tile = 2.0 * params_.robot_radius;
  const Eigen::Vector2d anchor =
      params_.grid_origin.empty() ? Eigen::Vector2d::Zero() : Eigen::Vector2d(params_.grid_origin[0], params_.grid_origin[1]);
  if (params_.growing())
  {
    // No ~grid_size (issue 11): one chunk around the anchor, which moves to the first scan and grows with the map.
    model_ = std::make_unique<CoverageModel>(kGrowthChunk, kGrowthChunk,
                                             anchor - Eigen::Vector2d::Constant(kGrowthChunk / 2 * tile), tile);
    model_->setGrowthPolicy(growthPolicy());
  }
  else
  {
    const int cols = std::max(1, static_cast<int>(std::ceil(params_.grid_size[0] / tile - 1e-9)));
    const int rows = std::max(1, static_cast<int>(std::ceil(params_.grid_size[1] / tile - 1e-9)));
    model_ = std::make_unique<CoverageModel>(cols, rows, anchor, tile);
  }
  const int cols = model_->cols(), rows = model_->rows();
  const Eigen::Vector2d origin = model_->origin();
  growth_warned_ = false;
  mapping::ScanMapperConfig mapper;
  mapper.map.resolution = params_.octomap_resolution;
  if (!(mapper.map.resolution > 0.0))
  {
    const mapping::VoxelChoice v = mapping::alignedVoxelSize(tile, origin);
    mapper.map.resolution = v.resolution;
    if (!v.origin_aligned)
      ROS_WARN_STREAM_NAMED(kLogger, "~grid_origin (" << origin.x() << ", " << origin.y() << ") is not on an edge of the "
                                         << v.resolution << " m voxels that tile the " << tile
                                         << " m tiles: tiles beside walls may be lost; put it on a multiple of the tile");
  }
  mapper.projection.obstacle_rule = mapping::parseObstacleRule(params_.obstacle_rule);
  mapper.area = area_;
  mapper.projection.z_min = params_.z_min;
  mapper.projection.z_max = params_.z_max;
  mapper.projection.free_fraction = params_.free_fraction;
  mapper.map.max_range = params_.max_range;
  mapper.clear_obstacles = params_.clear_obstacles;
  mapper.reopen_probability = params_.reopen_probability;
  mapper.linear_update = params_.linear_update;
  mapper.angular_update = params_.angular_update;
  mapper.map.max_memory_mb = params_.max_octree_mb;
  // A fixed grid: the tree holds the grid and one tile around it, nothing beyond can change a tile. A growing
  // grid: the tree is bounded by ~max_octree_mb only, and the grid by ~max_grid_tiles.
  if (!params_.growing())
    mapper.map.extent = Eigen::AlignedBox2d(origin - Eigen::Vector2d::Constant(tile),
                                            origin + Eigen::Vector2d(cols + 1, rows + 1) * tile);
  memory_warned_ = false;
  mapper_ = std::make_unique<mapping::ScanMapper>(*model_, mapper);
  planner_->reset();
  CoverageOptions options;
  options.criterion = criterion_;
  options.selection = selection_;
  options.strategy = strategy_;
  options.fallback = params_.fallback;
  executor_.reset();
  engine_ = std::make_unique<OnlineCoverage>(*model_, *planner_, options);
  makeExecutor();
  preview_.reset();
  preview_model_.reset();
  preview_journal_size_ = 0;
  state_ = "waiting";
  summary_logged_ = false;
  started_wall_ = ros::WallTime::now();
  resumed_seconds_ = 0.0;
  saved_journal_size_ = 0;
  saved_path_size_ = 0;
}

void CoverageRos::makeExecutor()
{
  // The executor refers to model_, engine_ and planner_: made anew whenever one of them is.
  ExecutorOptions exec;
  exec.robot_radius = params_.robot_radius;
  exec.goal_tolerance = params_.goal_tolerance;
  exec.progress_timeout = params_.progress_timeout;
  exec.continuous_lanes = params_.continuous_lanes;
  exec.max_reoffers = params_.max_reoffers;
  exec.wait_for_clear = params_.wait_for_clear;
  exec.lookahead = params_.lookahead;
  exec.clearance = params_.clearance;
  exec.max_redirects = params_.max_redirects;
  executor_ = std::make_unique<CoverageExecutor>(*model_, *engine_, *planner_, exec);
  executor_->on_event = [](const std::string& line) { ROS_INFO_STREAM_NAMED(kLogger, line); };
  if (action_goal_active_ && move_base_)
    move_base_->cancelAllGoals();
  action_goal_active_ = false;
  sent_goal_id_ = 0;
}

void CoverageRos::afterInsert(const SenseResult& result, const ros::Time& stamp, double wall_seconds,
                              double cpu_seconds)
{
  warnGrowthStopped();
  ++scans_inserted_;
  if (executor_)
    executor_->scanInserted();
  readings_skipped_ += result.skipped_readings;
  last_scan_seconds_ = cpu_seconds;
  last_scan_wall_seconds_ = wall_seconds;
  max_scan_seconds_ = std::max(max_scan_seconds_, cpu_seconds);
  last_latency_ = (ros::Time::now() - stamp).toSec();
  if (result.skipped_readings > 0)
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, kLogger, result.skipped_readings
                                                      << " invalid readings (NaN, infinite or out of range) skipped "
                                                         "in the last scan; "
                                                      << readings_skipped_ << " in all");
  if (mapper_->map().memoryFull() && !memory_warned_)
  {
    memory_warned_ = true;
    ROS_ERROR_STREAM_NAMED(kLogger, "the OctoMap reached " << mapper_->map().memoryBytes() / (1024.0 * 1024.0)
                                                           << " MiB, the bound ~max_octree_mb = " << params_.max_octree_mb
                                                           << ": later scans are dropped (counted in ~status "
                                                              "scans_dropped), the map so far is kept. Raise "
                                                              "~max_octree_mb, or lower ~grid_size or raise "
                                                              "~octomap_resolution.");
  }
}

std::optional<geometry_msgs::TransformStamped> CoverageRos::sensorTransform(const std_msgs::Header& header,
                                                                          const char* what)
{
  try
  {
    return tf_buffer_.lookupTransform(params_.map_frame, header.frame_id, header.stamp);
  }
  catch (const tf2::TransformException& e)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, what << " rejected: " << e.what());
    return std::nullopt;
  }
}

void CoverageRos::onFilterFailure(const std_msgs::Header& header, const char* what,
                                  tf2_ros::filter_failure_reasons::FilterFailureReason reason)
{
  ++scans_rejected_;
  const char* why = "its transform did not arrive before newer messages pushed it out of the tf filter's queue";
  if (reason == tf2_ros::filter_failure_reasons::OutTheBack)
    why = "it is older than the tf buffer holds";
  else if (reason == tf2_ros::filter_failure_reasons::EmptyFrameID)
    why = "its frame_id is empty";
  ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, what << " at " << header.stamp << " in frame '" << header.frame_id
                                                    << "' rejected (no transform to " << params_.map_frame
                                                    << "): " << why << "; " << scans_rejected_.load() << " rejected in all");
}

void CoverageRos::onScan(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  auto tf = sensorTransform(msg->header, "scan");
  if (tf)
    enqueue({ msg, nullptr, std::move(*tf), msg->header.stamp });
}

void CoverageRos::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg)
{
  auto tf = sensorTransform(msg->header, "cloud");
  if (tf)
    enqueue({ nullptr, msg, std::move(*tf), msg->header.stamp });
}

void CoverageRos::enqueue(PendingScan item)
{
  std::size_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    // Stamp order: the filter's callbacks may run on several threads of the manager.
    auto at = queue_.end();
    while (at != queue_.begin() && std::prev(at)->stamp > item.stamp)
      --at;
    queue_.insert(at, std::move(item));
    if (queue_.size() > static_cast<std::size_t>(params_.scan_queue_size))
    {
      queue_.pop_front();
      dropped = ++scans_dropped_;
    }
    queue_peak_ = std::max(queue_peak_, queue_.size());
  }
  queue_cv_.notify_one();
  if (dropped == 1)
    ROS_WARN_STREAM_NAMED(kLogger, "the mapping cannot keep up with the range data: the oldest waiting message was "
                                   "dropped (~scan_queue_size = "
                                       << params_.scan_queue_size
                                       << " full). Dropped messages are counted in ~status scans_dropped; lower "
                                          "~max_range or raise ~octomap_resolution to map faster.");
  else if (dropped > 1)
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, kLogger, dropped << " range messages dropped so far: the mapping cannot keep up");
}

void CoverageRos::mappingLoop()
{
  for (;;)
  {
    PendingScan item;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_)
        return;
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    try
    {
      if (item.scan)
        insertScan(*item.scan, item.tf);
      else if (item.cloud)
        insertCloud(*item.cloud, item.tf);
    }
    catch (const std::exception& e)
    {
      ++scans_rejected_;
      ROS_ERROR_STREAM_THROTTLE_NAMED(5.0, kLogger, "range message at " << item.stamp << " rejected: " << e.what());
    }
  }
}

void CoverageRos::insertScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::TransformStamped& tf)
{
  const auto t0 = SteadyClock::now();
  const double c0 = threadCpuSeconds();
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
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "scan at " << msg.header.stamp << " rejected: " << msg.ranges.size()
                                                            << " beams from angle_min " << msg.angle_min << " by "
                                                            << msg.angle_increment << " rad end at " << span
                                                            << ", not at angle_max " << msg.angle_max);
    return;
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
  // The executor watches the corridor ahead with every scan's end points in the map frame (the transform the scan
  // is inserted with), whatever the mapping does with the scan (a motion filter, a full queue).
  if (executor_ && params_.drive)
  {
    std::vector<Eigen::Vector2d> ends;
    std::vector<std::uint8_t> hits;
    ends.reserve(scan.ranges.size());
    hits.reserve(scan.ranges.size());
    for (std::size_t k = 0; k < scan.ranges.size(); ++k)
    {
      const double r = scan.ranges[k];
      if (!std::isfinite(r) || r < scan.min_range || r > scan.max_range)
        continue;
      ends.push_back(scan.pointInMap(k).head<2>());
      hits.push_back(r < scan.max_range ? 1 : 0);
    }
    executor_->observeScan({ scan.pose.x, scan.pose.y }, std::move(ends), std::move(hits), msg.header.stamp.toSec());
  }
  const std::size_t dropped_before = mapper_->stats().dropped_scans;
  const SenseResult result = mapper_->insertScan(scan, *model_);
  if (mapper_->stats().dropped_scans != dropped_before)
  {
    ++scans_dropped_;
    return;
  }
  if (result.skipped_readings == msg.ranges.size() && !msg.ranges.empty())
    ++scans_rejected_;
  afterInsert(result, msg.header.stamp, std::chrono::duration<double>(SteadyClock::now() - t0).count(),
              threadCpuSeconds() - c0);
}

void CoverageRos::insertCloud(const sensor_msgs::PointCloud2& msg, const geometry_msgs::TransformStamped& tf)
{
  const auto t0 = SteadyClock::now();
  const double c0 = threadCpuSeconds();
  const Eigen::Isometry3d T = toEigen(tf);
  std::vector<Eigen::Vector3d> points;
  std::size_t invalid = 0;
  try
  {
    points.reserve(static_cast<std::size_t>(msg.width) * msg.height);
    for (sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z"); x != x.end();
         ++x, ++y, ++z)
    {
      const Eigen::Vector3d p(*x, *y, *z);
      if (!p.allFinite())
      {
        ++invalid;
        continue;
      }
      points.push_back(T * p);
    }
  }
  catch (const std::exception& e)
  {
    ++scans_rejected_;
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "cloud without float x, y, z fields dropped: " << e.what());
    return;
  }
  const std::size_t dropped_before = mapper_->stats().dropped_scans;
  SenseResult result = mapper_->insertCloud(T.translation(), points, params_.max_range, *model_);
  if (mapper_->stats().dropped_scans != dropped_before)
  {
    ++scans_dropped_;
    return;
  }
  result.skipped_readings += invalid;
  afterInsert(result, msg.header.stamp, std::chrono::duration<double>(SteadyClock::now() - t0).count(),
              threadCpuSeconds() - c0);
}

void CoverageRos::onPrior(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (msg->info.resolution <= 0 || msg->data.size() != static_cast<std::size_t>(msg->info.width) * msg->info.height)
  {
    ROS_WARN_NAMED(kLogger, "prior occupancy grid ignored: inconsistent size or resolution");
    return;
  }
  // A tile takes the prior's verdict when every prior cell centred in it agrees it is free, or one is occupied.
  const double res = msg->info.resolution;
  const Eigen::Vector2d o(msg->info.origin.position.x, msg->info.origin.position.y);
  if (params_.growing())
  {
    // A growing grid takes the prior's extent in (up to ~max_grid_tiles).
    model_->growToInclude(o, o + Eigen::Vector2d(msg->info.width, msg->info.height) * res);
    warnGrowthStopped();
  }
  std::vector<int> free_cells(model_->size(), 0), cells(model_->size(), 0), occupied(model_->size(), 0);
  for (unsigned r = 0; r < msg->info.height; ++r)
    for (unsigned c = 0; c < msg->info.width; ++c)
    {
      const auto t = model_->worldToTile(o + Eigen::Vector2d((c + 0.5) * res, (r + 0.5) * res));
      if (!t)
        continue;
      const int k = model_->index(*t);
      const int8_t v = msg->data[static_cast<std::size_t>(r) * msg->info.width + c];
      ++cells[k];
      free_cells[k] += v == 0;
      occupied[k] += v >= 65;
    }
  std::size_t applied = 0;
  for (std::size_t k = 0; k < model_->size(); ++k)
  {
    const Tile t = model_->tileAt(static_cast<int>(k));
    if (occupied[k] > 0)
      applied += model_->observe(t, Observation::kObstacle);
    else if (cells[k] > 0 && free_cells[k] == cells[k])
      applied += model_->observe(t, Observation::kFree);
  }
  if (area_)
    applied += area_->apply(*model_);
  ROS_INFO_STREAM_NAMED(kLogger, "prior occupancy grid applied to " << applied << " tiles");
}

void CoverageRos::onArea(const geometry_msgs::PolygonStamped::ConstPtr& msg)
{
  const std::string frame = msg->header.frame_id.empty() ? params_.map_frame : msg->header.frame_id;
  std::vector<Eigen::Vector2d> vertices;
  try
  {
    const geometry_msgs::TransformStamped tf = tf_buffer_.lookupTransform(params_.map_frame, frame, ros::Time(0));
    for (const geometry_msgs::Point32& p : msg->polygon.points)
    {
      geometry_msgs::Point in, out;
      in.x = p.x;
      in.y = p.y;
      in.z = p.z;
      tf2::doTransform(in, out, tf);
      vertices.emplace_back(out.x, out.y);
    }
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_STREAM_NAMED(kLogger, "~coverage_area ignored (the area so far is kept): no transform "
                                       << params_.map_frame << " <- " << frame << ": " << e.what());
    return;
  }
  std::optional<CoverageArea> area;
  try
  {
    area.emplace(vertices, "topic ~coverage_area");
  }
  catch (const std::invalid_argument& e)
  {
    ROS_WARN_STREAM_NAMED(kLogger, e.what() << "; ignored, the area so far is kept");
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (engine_ && engine_->started() && !area->contains(last_robot_))
    ROS_WARN_STREAM_NAMED(kLogger, "topic ~coverage_area: the robot at (" << last_robot_.x() << ", " << last_robot_.y()
                                                                          << ") is outside the new area; it will not "
                                                                             "start (or go on) until it is inside");
  area_ = area;
  mapper_->setArea(area_);
  const std::size_t changed = area_->apply(*model_);
  if (executor_)
    executor_->scanInserted();
  ROS_INFO_STREAM_NAMED(kLogger, "coverage area of " << vertices.size() << " vertices, " << area_->area()
                                                      << " m^2: " << changed << " known tiles outside it excluded");
}

std::optional<Eigen::Vector3d> CoverageRos::robotPose()
{
  try
  {
    const auto tf = tf_buffer_.lookupTransform(params_.map_frame, params_.base_frame, ros::Time(0),
                                               ros::Duration(params_.tf_timeout));
    return Eigen::Vector3d(tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation));
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "no robot pose " << params_.map_frame << " <- " << params_.base_frame
                                                                  << ": " << e.what());
    return std::nullopt;
  }
}

void CoverageRos::sendGoal(const MotionGoal& g)
{
  geometry_msgs::PoseStamped goal;
  goal.header.frame_id = params_.map_frame;
  goal.header.stamp = ros::Time::now();
  goal.pose.position.x = g.position.x();
  goal.pose.position.y = g.position.y();
  goal.pose.orientation.z = std::sin(g.yaw / 2.0);
  goal.pose.orientation.w = std::cos(g.yaw / 2.0);
  goal_pub_.publish(goal);
  last_goal_ = goal;
  sent_goal_id_ = g.id;
  action_goal_sent_ = false;
  sendActionGoal();
  nav_msgs::Path plan;
  plan.header = goal.header;
  for (const Eigen::Vector2d& p : g.path)
  {
    geometry_msgs::PoseStamped ps;
    ps.header = goal.header;
    ps.pose.position.x = p.x();
    ps.pose.position.y = p.y();
    ps.pose.orientation = goal.pose.orientation;
    plan.poses.push_back(ps);
  }
  plan_pub_.publish(plan);
}

void CoverageRos::sendActionGoal()
{
  if (!params_.drive || !params_.use_move_base || action_goal_sent_ || sent_goal_id_ == 0)
    return;
  if (!move_base_)  // the callbacks run on the nodelet's own queue: no extra spinner thread
    move_base_ = std::make_unique<actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>>(
        nh_, params_.move_base_action, false);
  if (!move_base_->isServerConnected())
  {
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "waiting for the move_base action server '"
                                                     << params_.move_base_action << "' to send the goal");
    return;  // sent again from the control loop once the server is there
  }
  move_base_msgs::MoveBaseGoal action_goal;
  action_goal.target_pose = last_goal_;
  const std::uint64_t id = sent_goal_id_;
  // The done callback comes from the action client's callback queue (another thread): it takes mutex_.
  move_base_->sendGoal(action_goal, [this, id](const actionlib::SimpleClientGoalState& state,
                                               const move_base_msgs::MoveBaseResultConstPtr&) {
    onMoveBaseDone(id, state);
  });
  action_goal_sent_ = true;
  action_goal_active_ = true;
}

void CoverageRos::onMoveBaseDone(std::uint64_t id, const actionlib::SimpleClientGoalState& state)
{
  // Called by actionlib with its own lock held, while the control loop may hold mutex_ and call into
  // actionlib (sendGoal, cancelGoal): taking mutex_ here would deadlock. The outcome is queued under its
  // own mutex and handed to the executor by the next control cycle.
  std::optional<MotionOutcome> outcome;
  switch (state.state_)
  {
    case actionlib::SimpleClientGoalState::SUCCEEDED:
      outcome = MotionOutcome::kSucceeded;
      break;
    case actionlib::SimpleClientGoalState::ABORTED:
      outcome = MotionOutcome::kAborted;
      break;
    case actionlib::SimpleClientGoalState::REJECTED:
      outcome = MotionOutcome::kRejected;
      break;
    case actionlib::SimpleClientGoalState::PREEMPTED:
    case actionlib::SimpleClientGoalState::RECALLED:
      outcome = MotionOutcome::kPreempted;
      break;
    default:
      ROS_WARN_STREAM_NAMED(kLogger, "move_base goal ended in state " << state.toString() << ": treated as aborted");
      outcome = MotionOutcome::kAborted;
  }
  if (*outcome != MotionOutcome::kSucceeded)
    ROS_WARN_STREAM_NAMED(kLogger, "move_base: goal " << id << " " << toString(*outcome)
                                                      << (state.getText().empty() ? "" : " (" + state.getText() + ")"));
  std::lock_guard<std::mutex> lock(outcome_mutex_);
  outcomes_.emplace_back(id, *outcome);
}

void CoverageRos::deliverOutcomes()
{
  std::vector<std::pair<std::uint64_t, MotionOutcome>> outcomes;
  {
    std::lock_guard<std::mutex> lock(outcome_mutex_);
    outcomes.swap(outcomes_);
  }
  for (const auto& [id, outcome] : outcomes)
  {
    if (id != sent_goal_id_)
      continue;  // a goal we replaced ourselves
    action_goal_active_ = false;
    executor_->reportOutcome(id, outcome, ros::Time::now().toSec());
  }
}

void CoverageRos::syncGoal(const Eigen::Vector3d& pose)
{
  if (executor_->takeCancel())
  {
    if (move_base_ && action_goal_active_)
      move_base_->cancelGoal();
    action_goal_active_ = false;
    // On the goal topic a cancel is a goal where the robot stands.
    MotionGoal here;
    here.id = 0;
    here.position = pose.head<2>();
    here.yaw = pose.z();
    here.path = { pose.head<2>() };
    geometry_msgs::PoseStamped goal;
    goal.header.frame_id = params_.map_frame;
    goal.header.stamp = ros::Time::now();
    goal.pose.position.x = pose.x();
    goal.pose.position.y = pose.y();
    goal.pose.orientation.z = std::sin(pose.z() / 2.0);
    goal.pose.orientation.w = std::cos(pose.z() / 2.0);
    if (!params_.use_move_base)
      goal_pub_.publish(goal);
    plan_pub_.publish(nav_msgs::Path());
    sent_goal_id_ = 0;
  }
  const auto& g = executor_->goal();
  if (g && g->id != sent_goal_id_)
    sendGoal(*g);
  else
    sendActionGoal();  // a goal the move_base server was not there for yet
}

void CoverageRos::onControl(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const auto pose = robotPose();
  if (!pose)
    return;
  const Eigen::Vector2d robot = pose->head<2>();
  last_robot_ = robot;
  if (!params_.drive)
    return updatePassivePlan();
  if (!model_->worldToTile(robot) && params_.growing())
  {
    // A growing grid takes the robot's tile in (before any scan, or after a long jump of the localisation).
    model_->growToInclude(robot, robot);
    warnGrowthStopped();
  }
  if (!model_->worldToTile(robot))
  {
    if (params_.growing())
      ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "the robot at (" << robot.x() << ", " << robot.y()
                                                                    << ") is outside the tile grid, which cannot grow "
                                                                       "any more (~max_grid_tiles)");
    else
      ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger, "the robot at (" << robot.x() << ", " << robot.y()
                                                                    << ") is outside the tile grid (~grid_origin, ~grid_size)");
    return;
  }
  if (area_ && !engine_->started() && !area_->contains(robot))
  {
    if (!std::exchange(area_start_warned_, true))
      ROS_ERROR_STREAM_NAMED(kLogger, "the robot at (" << robot.x() << ", " << robot.y()
                                                                   << ") is outside the coverage area (~coverage_polygon "
                                                                      "or ~coverage_area): the coverage does not start "
                                                                      "until it is inside");
    return;
  }
  const bool was_started = engine_->started();
  deliverOutcomes();
  try
  {
    executor_->update({ robot.x(), robot.y(), pose->z() }, ros::Time::now().toSec());
  }
  catch (const std::exception& e)
  {
    ROS_ERROR_STREAM_THROTTLE_NAMED(5.0, kLogger, "coverage step failed: " << e.what());
    return;
  }
  if (!was_started && engine_->started())
  {
    start_point_ = model_->tileCenter(engine_->regions().front().start);
    started_wall_ = ros::WallTime::now();
    started_ros_ = ros::Time::now();
  }
  syncGoal(*pose);
  const std::string previous = state_;
  state_ = toString(executor_->state());
  if (executor_->state() == ExecutionState::kComplete)
    logSummary();
  // A state change is published at once; the counters follow at ~visualization_rate (publishStatus
  // walks the whole model and path, too much to do at every cycle).
  if (state_ != previous)
    publishStatus();
}

bool CoverageRos::executionService(const char* name, const std::function<bool(std::string&)>& action,
                                   std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!params_.drive)
  {
    res.success = false;
    res.message = std::string("passive mode (~drive false): there is nothing to ") + name;
    return true;
  }
  std::string why;
  res.success = action(why);
  res.message = why;
  if (res.success)
  {
    const auto pose = robotPose();
    syncGoal(pose.value_or(Eigen::Vector3d(last_robot_.x(), last_robot_.y(), 0.0)));
    state_ = toString(executor_->state());
    if (executor_->state() == ExecutionState::kStopped)
      logSummary();
    publishStatus();
  }
  ROS_INFO_STREAM_NAMED(kLogger, "~" << name << ": " << why);
  return true;
}

bool CoverageRos::onPause(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return executionService("pause", [this](std::string& why) { return executor_->pause(why); }, res);
}

bool CoverageRos::onResume(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return executionService(
      "resume", [this](std::string& why) { return executor_->resume(ros::Time::now().toSec(), why); }, res);
}

bool CoverageRos::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return executionService("stop", [this](std::string& why) { return executor_->stop(why); }, res);
}

void CoverageRos::updatePassivePlan()
{
  const ros::Time now = ros::Time::now();
  if (!last_preview_.isZero() && (now - last_preview_).toSec() < 1.0 / params_.plan_rate && now >= last_preview_)
    return;
  last_preview_ = now;
  if (model_->journal().size() == preview_journal_size_ && preview_)
    return;
  const auto tile = model_->worldToTile(last_robot_);
  if (!tile || model_->state(*tile) != TileState::kFree)
  {
    state_ = "waiting";
    return;
  }
  // The plan the robot would follow from here on what has been seen: the coverage loop on a copy of M,
  // with no further sensing.
  preview_journal_size_ = model_->journal().size();
  preview_model_ = std::make_unique<CoverageModel>(*model_);
  preview_planner_->reset();
  CoverageOptions options;
  options.criterion = criterion_;
  options.selection = selection_;
  options.strategy = strategy_;
  options.fallback = params_.fallback;
  preview_ = std::make_unique<OnlineCoverage>(*preview_model_, *preview_planner_, options);
  preview_->start(*tile);
  const std::size_t limit = 2 * preview_model_->size() + 2;
  for (std::size_t k = 0; k < limit && preview_->step().type != StepType::kComplete; ++k)
  {
  }
  start_point_ = model_->tileCenter(*tile);
  state_ = "passive";
}

void CoverageRos::onVisualization(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time stamp = ros::Time::now();
  const OnlineCoverage* shown = params_.drive ? engine_.get() : preview_.get();
  const CoverageModel* model = params_.drive ? model_.get() : preview_model_.get();
  if (tiles_pub_.getNumSubscribers() > 0)
    tiles_pub_.publish(makeTileGrid(*model_, params_.map_frame, stamp));
  if (shown && model && shown->started())
  {
    if (coverage_path_pub_.getNumSubscribers() > 0)
    {
      // Driving: the path the robot really drove; passive: the preview's planned path.
      if (params_.drive && executor_)
        coverage_path_pub_.publish(makePointPath(executor_->robotPath(), params_.map_frame, stamp));
      else
        coverage_path_pub_.publish(makePath(shown->fullPath(), *model, params_.map_frame, stamp));
    }
    if (regions_pub_.getNumSubscribers() > 0)
      regions_pub_.publish(makeRegionGrid(*shown, *model, params_.map_frame, stamp));
    if (backtracking_path_pub_.getNumSubscribers() > 0)
    {
      const std::vector<Tile> last = shown->backtracks().empty() ? std::vector<Tile>{} : shown->backtracks().back().waypoints;
      backtracking_path_pub_.publish(makePath(last, *model, params_.map_frame, stamp));
    }
  }
  else if (regions_pub_.getNumSubscribers() > 0)
  {
    regions_pub_.publish(makeEmptyRegionGrid(*model_, params_.map_frame, stamp));  // nothing stale after ~reset
  }
  if (markers_pub_.getNumSubscribers() > 0)
  {
    // The coverage's markers once it started, and always the robot's footprint (it follows base_frame).
    visualization_msgs::MarkerArray markers = makeClearMarkers(params_.map_frame, stamp);
    if (shown && model && shown->started())
    {
      std::optional<Tile> critical;
      if (!shown->backtracks().empty())
        critical = shown->backtracks().back().from;
      markers = makeCoverageMarkers(*shown, *model, params_.map_frame, stamp, critical);
    }
    for (auto& m : makeFootprintMarkers(params_.robot_radius, params_.base_frame))
      markers.markers.push_back(std::move(m));
    markers_pub_.publish(markers);
  }
  if (octomap_markers_pub_.getNumSubscribers() > 0)
    octomap_markers_pub_.publish(makeOctomapMarkers(mapper_->map().tree(), params_.map_frame, stamp));
  publishStatus();
}

void CoverageRos::publishStatus()
{
  const OnlineCoverage* shown = params_.drive ? engine_.get() : preview_.get();
  const CoverageModel& model = (params_.drive || !preview_model_) ? *model_ : *preview_model_;
  online_coverage::CoverageStatus s;
  s.header.stamp = ros::Time::now();
  s.header.frame_id = params_.map_frame;
  s.state = state_;
  s.planner = params_.backtracking_planner;
  s.criterion = params_.criterion;
  s.selection = params_.selection;
  s.covered_tiles = static_cast<uint32_t>(model.count(TileState::kCovered));
  s.free_tiles = static_cast<uint32_t>(model.count(TileState::kFree));
  s.obstacle_tiles = static_cast<uint32_t>(model.count(TileState::kObstacle));
  s.unknown_tiles = static_cast<uint32_t>(model.count(TileState::kUnknown));
  if (shown && shown->started())
  {
    const auto reach = knownReachable(model, startTile(model));
    const CoverageMetrics m = computeMetrics(*shown, model, reach, (ros::WallTime::now() - started_wall_).toSec());
    s.known_reachable_tiles = static_cast<uint32_t>(m.reachable_tiles);
    s.coverage_rate = m.coverage_rate;
    s.regions = static_cast<uint32_t>(m.regions);
    s.backtracks = static_cast<uint32_t>(m.backtracks);
    s.fallback_points = static_cast<uint32_t>(m.fallback_points);
    s.coverage_length = m.coverage_length;
    s.boustrophedon_length = m.boustrophedon_length;
    s.backtracking_length = m.backtracking_length;
    s.planner_expanded = m.expanded;
    s.planner_peak_held = m.peak_held;
    s.planner_seconds = m.planner_seconds;
    s.unreachable_tiles = static_cast<uint32_t>(m.unreachable_tiles);
  }
  if (params_.drive && executor_)
  {
    const ExecutorStats& x = executor_->stats();
    s.goals_sent = static_cast<uint32_t>(x.goals_sent);
    s.goal_retries = static_cast<uint32_t>(x.retries);
    s.goal_failures = static_cast<uint32_t>(x.failures);
    s.progress_timeouts = static_cast<uint32_t>(x.timeouts);
    s.travelled_distance = x.travelled;
    s.blocked_tiles = static_cast<uint32_t>(executor_->blockedTiles().size());
    s.obstacle_stops = static_cast<uint32_t>(x.obstacle_stops + x.lane_waits);
    s.obstacle_replans = static_cast<uint32_t>(x.obstacle_replans);
    if (engine_->started())
      s.execution_seconds = (executor_->state() == ExecutionState::kComplete ? x.completed_at : ros::Time::now().toSec()) -
                            x.started_at;
  }
  s.scans_inserted = static_cast<uint32_t>(scans_inserted_);
  s.scans_rejected = static_cast<uint32_t>(scans_rejected_.load());
  s.readings_skipped = static_cast<uint32_t>(readings_skipped_);
  s.last_scan_seconds = last_scan_seconds_;
  s.scan_to_tiles_latency = last_latency_;
  s.scans_dropped = static_cast<uint32_t>(scans_dropped_.load());
  s.last_scan_wall_seconds = last_scan_wall_seconds_;
  s.max_scan_seconds = max_scan_seconds_;
  s.octomap_nodes = mapper_->map().tree().size();
  s.octomap_bytes = mapper_->map().memoryBytes();
  {
    std::lock_guard<std::mutex> queue_lock(queue_mutex_);
    s.scan_queue = static_cast<uint32_t>(queue_.size());
    s.scan_queue_peak = static_cast<uint32_t>(queue_peak_);
  }
  s.preview = !params_.drive;
  status_pub_.publish(s);
}

void CoverageRos::logSummary()
{
  if (summary_logged_)
    return;
  summary_logged_ = true;
  const auto reach = knownReachable(*model_, startTile(*model_));
  const CoverageMetrics m = computeMetrics(*engine_, *model_, reach, (ros::WallTime::now() - started_wall_).toSec());
  ROS_INFO_STREAM_NAMED(kLogger, "coverage complete: " << m.covered_tiles << " tiles covered ("
                                                       << 100.0 * m.coverage_rate << " % of " << m.reachable_tiles
                                                       << " known reachable), " << m.regions << " regions, length "
                                                       << m.coverage_length << " tiles (boustrophedon "
                                                       << m.boustrophedon_length << ", backtracking "
                                                       << m.backtracking_length << "), " << m.fallback_points
                                                       << " fallback points, planner " << params_.backtracking_planner
                                                       << " " << m.planner_seconds << " s / " << m.expanded
                                                       << " expanded, " << scans_inserted_ << " scans, wall "
                                                       << m.total_seconds << " s");
  if (executor_)
  {
    const ExecutorStats& x = executor_->stats();
    const double end = x.completed_at > 0.0 ? x.completed_at : ros::Time::now().toSec();
    ROS_INFO_STREAM_NAMED(kLogger, "execution: " << toString(executor_->state()) << " after " << end - x.started_at
                                                 << " s of ROS time, " << x.travelled << " m driven, "
                                                 << m.unreachable_tiles << " tiles unreachable, " << x.goals_sent
                                                 << " goals (" << x.succeeded << " succeeded, " << x.aborted
                                                 << " aborted, " << x.rejected << " rejected, " << x.preempted
                                                 << " preempted), " << x.timeouts << " progress timeouts, "
                                                 << x.retries << " retries, " << x.stopped_short
                                                 << " stopped short, " << x.redirects << " redirects");
  }
}

std::string CoverageRos::writeOutputs() { return saveNow(true); }

std::string CoverageRos::writeSnapshotPng()
{
  const OnlineCoverage* shown = params_.drive ? engine_.get() : preview_.get();
  const CoverageModel* model = params_.drive ? model_.get() : preview_model_.get();
  if (!shown || !model || !shown->started())
    throw std::runtime_error("nothing to draw yet: the coverage has not started");
  std::error_code ec;
  std::filesystem::create_directories(params_.output_dir, ec);
  const std::string path = (std::filesystem::path(params_.output_dir) / "snapshot.png").string();
  RunRecord r = makeRunRecord(*shown, *model, params_.map_frame, "ros", params_.robot_radius, startTile(*model));
  r.planner = params_.backtracking_planner;
  r.metrics = computeMetrics(*shown, *model, knownReachable(*model, startTile(*model)), (ros::WallTime::now() - started_wall_).toSec());
  render::SnapshotOptions options;
  options.width = params_.snapshot_width;
  options.warn = [](const std::string& w) { ROS_WARN_STREAM_THROTTLE_NAMED(60.0, kLogger, "snapshot: " << w); };
  // Drawn from M itself: unknown tiles grey, obstacles dark, as the robot knows them now.
  render::writePng(path, render::renderSnapshot(r, *model, options));
  return path;
}

bool CoverageRos::onSnapshot(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  try
  {
    res.message = "wrote " + writeSnapshotPng();
    res.success = true;
  }
  catch (const std::exception& e)
  {
    res.success = false;
    res.message = e.what();
    ROS_ERROR_STREAM_NAMED(kLogger, "~snapshot failed: " << e.what());
  }
  return true;
}

void CoverageRos::onSnapshotTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  try
  {
    writeSnapshotPng();
  }
  catch (const std::exception& e)
  {
    ROS_WARN_STREAM_THROTTLE_NAMED(30.0, kLogger, "periodic snapshot not written: " << e.what());
  }
}

bool CoverageRos::onConfigure(online_coverage::Configure::Request& req, online_coverage::Configure::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.available_planners = loader_.getDeclaredClasses();
  const std::string planner = req.backtracking_planner.empty() ? params_.backtracking_planner : req.backtracking_planner;
  const std::string criterion = req.criterion.empty() ? params_.criterion : req.criterion;
  const auto parsed = parseCriterion(criterion);
  if (!parsed)
  {
    res.success = false;
    res.message = "criterion '" + criterion + "' is not eq2 or eq5";
    return true;
  }
  std::shared_ptr<BacktrackingPlanner> loaded, preview;
  try
  {
    loaded = loader_.createSharedInstance(planner);
    preview = loader_.createSharedInstance(planner);
  }
  catch (const pluginlib::PluginlibException& e)
  {
    res.success = false;
    res.message = "cannot load backtracking planner '" + planner + "'. Available plugins: " +
                  joined(res.available_planners);
    return true;
  }
  // The map and the covered tiles stay; only the rest is planned anew (~reset is the full restart). The engine
  // refers to the planner: take its progress and drop it before the planner it uses.
  const bool started = engine_ && engine_->started();
  OnlineCoverage::Progress progress;
  if (started)
    progress = engine_->progress();
  executor_.reset();
  engine_.reset();
  preview_.reset();
  planner_ = loaded;
  preview_planner_ = preview;
  params_.backtracking_planner = planner;
  params_.criterion = criterion;
  criterion_ = *parsed;
  planner_->reset();
  CoverageOptions options;
  options.criterion = criterion_;
  options.selection = selection_;
  options.strategy = strategy_;
  options.fallback = params_.fallback;
  engine_ = std::make_unique<OnlineCoverage>(*model_, *planner_, options);
  preview_model_.reset();
  preview_journal_size_ = 0;
  makeExecutor();
  if (started)
  {
    engine_->restore(progress);
    // The goal being followed was planned by the old planner: dropped with the old executor; the next
    // control tick plans from the robot's tile with the new one.
    if (!progress.complete)
      executor_->resumeFromRobot();
    summary_logged_ = false;
  }
  res.success = true;
  res.message = "now " + planner + " and " + criterion + ": the map and " +
                std::to_string(model_->count(TileState::kCovered)) +
                " covered tiles kept, the rest planned from the robot's tile (~reset restarts from scratch)";
  ROS_INFO_STREAM_NAMED(kLogger, "~configure: " << res.message);
  return true;
}

bool CoverageRos::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  resetState();
  res.success = true;
  res.message = "coverage reset: empty OctoMap and tile model, waiting for the first scan";
  ROS_INFO_STREAM_NAMED(kLogger, res.message);
  return true;
}

bool CoverageRos::onSave(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  // No lock here: writeOutputs() captures under mutex_ and writes without it (see saveNow).
  try
  {
    res.message = "wrote " + writeOutputs();
    res.success = true;
    ROS_INFO_STREAM_NAMED(kLogger, res.message);
  }
  catch (const std::exception& e)
  {
    res.success = false;
    res.message = e.what();
    ROS_ERROR_STREAM_NAMED(kLogger, "~save failed: " << e.what());
  }
  return true;
}

// ---- Persistence and resume (issue 9) ----

std::string CoverageRos::mapName() const
{
  if (!params_.map_name.empty())
    return params_.map_name;
  const std::string topic = !params_.prior_topic.empty() ? params_.prior_topic
                            : !params_.scan_topic.empty() ? params_.scan_topic
                                                          : params_.cloud_topic;
  return "ros:" + nh_.resolveName(topic);
}

CoverageRos::SaveJob CoverageRos::captureSave(bool full)
{
  SaveJob job;
  job.folder = params_.output_dir;
  job.full = full;
  std::ostringstream bt;
  if (!mapper_->map().tree().writeBinaryConst(bt))
    throw std::runtime_error("serialising the OctoMap failed");
  job.octomap = bt.str();
  // Driving: the run itself. Passive (bag) mode: the plan on what has been seen, on the model it ran on.
  const OnlineCoverage* shown = params_.drive ? engine_.get() : preview_.get();
  const CoverageModel* model = params_.drive ? model_.get() : preview_model_.get();
  if (shown && model && shown->started())
  {
    CoverageMetrics m = computeMetrics(*shown, *model, knownReachable(*model, startTile(*model)),
                                       resumed_seconds_ + (ros::WallTime::now() - started_wall_).toSec());
    m.skipped_readings = readings_skipped_;
    RunState state = captureRunState(*shown, *model, mapName(), params_.map_frame, "ros", params_.robot_radius,
                                     startTile(*model), m);
    state.planner = params_.backtracking_planner;
    try
    {
      const auto tf = tf_buffer_.lookupTransform(params_.map_frame, params_.base_frame, ros::Time(0));
      state.robot_pose = Pose2D{ tf.transform.translation.x, tf.transform.translation.y,
                                 tf2::getYaw(tf.transform.rotation) };
    }
    catch (const tf2::TransformException&)
    {
    }
    if (full)
    {
      RunRecord r = runRecordFromState(state);  // with the tile states: coverage_snapshot draws it without a map
      job.runs.push_back(std::move(r));
      if (params_.drive && executor_)
        job.blocked = executor_->blockedTiles();
    }
    job.state = std::move(state);
  }
  return job;
}

std::string CoverageRos::saveNow(bool full)
{
  namespace fs = std::filesystem;
  std::lock_guard<std::mutex> save_lock(save_mutex_);
  const auto t0 = SteadyClock::now();
  SaveJob job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!params_.drive && !preview_)
      updatePassivePlan();  // bag mode saved before its first preview: plan now rather than write nothing
    job = captureSave(full);
    saved_journal_size_ = model_->journal().size();
    if (engine_)
      saved_path_size_ = engine_->regions().size() + engine_->backtracks().size() + engine_->boustrophedonSteps();
  }
  const double capture_ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
  const fs::path dir(job.folder);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error("cannot create ~output_dir '" + dir.string() + "': " + ec.message());
  std::string written;
  if (job.state)
  {
    const RunStateFiles files = saveRunState(job.folder, *job.state, &job.octomap);
    written = files.manifest + " (" + std::to_string(files.bytes) + " bytes with " + fs::path(files.octomap).filename().string() + ")";
  }
  if (job.full)
  {
    const std::string octomap_path = (dir / "octomap.bt").string();
    const std::string run_path = (dir / "run.json").string();
    writeFileAtomic(octomap_path, job.octomap);
    std::string json = runsToJson(job.runs);
    // Issue 13: the tiles an obstacle that appeared still blocks (not covered, not dropped) as [i, j] pairs, the
    // first member of the run's object (the run schema of the core has no such field).
    if (const auto brace = json.find('{'); brace != std::string::npos)
    {
      std::ostringstream blocked;
      blocked << "\"blocked_tiles\": [";
      for (std::size_t k = 0; k < job.blocked.size(); ++k)
        blocked << (k ? ", " : "") << "[" << job.blocked[k].i << ", " << job.blocked[k].j << "]";
      blocked << "], ";
      json.insert(brace + 1, blocked.str());
    }
    writeFileAtomic(run_path, json + "\n");
    written += (written.empty() ? "" : ", ") + octomap_path + " and " + run_path;
  }
  const double total_ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
  std::ostringstream out;
  out << (written.empty() ? std::string("nothing") : written);
  if (!job.state)
    out << " (no run state: the coverage has not started)";
  out << " in " << std::fixed << std::setprecision(1) << total_ms << " ms (" << capture_ms << " ms of it holding the map)";
  return out.str();
}

void CoverageRos::onAutosave(const ros::TimerEvent&)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool running = params_.drive ? engine_ && engine_->started() : static_cast<bool>(preview_);
    const std::size_t path_size =
        engine_ ? engine_->regions().size() + engine_->backtracks().size() + engine_->boustrophedonSteps() : 0;
    if (!running || (model_->journal().size() == saved_journal_size_ && path_size == saved_path_size_))
      return;  // nothing new since the last save
  }
  try
  {
    ROS_INFO_STREAM_NAMED(kLogger, "autosave: wrote " << saveNow(false));
  }
  catch (const std::exception& e)
  {
    ROS_ERROR_STREAM_THROTTLE_NAMED(60.0, kLogger, "autosave failed: " << e.what());
  }
}

void CoverageRos::resumeFromState(const std::string& path)
{
  const auto t0 = SteadyClock::now();
  LoadedRunState loaded;
  std::unique_ptr<octomap::OcTree> tree;
  try
  {
    loaded = loadRunState(path);
    // A growing grid takes the saved grid as it is (it grew during the saved run); a fixed one must match it.
    const RunState& st = loaded.state;
    if (params_.growing())
      checkRunStateFits(st, { st.cols, st.rows, st.origin, model_->tileSize(), params_.map_frame }, loaded.manifest);
    else
      checkRunStateFits(st, { model_->cols(), model_->rows(), model_->origin(), model_->tileSize(), params_.map_frame },
                        loaded.manifest);
    if (!loaded.octomap.empty())
      tree = mapping::readOcTree(loaded.octomap);
  }
  catch (const std::exception& e)
  {
    throw std::runtime_error(std::string("~resume_from: ") + e.what() + " (the file is left as it is)");
  }
  const RunState& state = loaded.state;
  CoverageModel restored = modelFromRunState(state);
  if (!params_.drive)
  {
    // Passive mode covers nothing: the saved tiles marked covered were the preview's plan.
    for (std::size_t k = 0; k < restored.size(); ++k)
      if (restored.stateAt(static_cast<int>(k)) == TileState::kCovered)
        restored.setState(restored.tileAt(static_cast<int>(k)), TileState::kFree);
  }
  executor_.reset();
  engine_.reset();
  model_ = std::make_unique<CoverageModel>(std::move(restored));
  if (params_.growing())
  {
    // The saved grid grows on from where it was; the projection starts on that grid.
    model_->setGrowthPolicy(growthPolicy());
    mapper_ = std::make_unique<mapping::ScanMapper>(*model_, mapper_->config());
  }
  if (tree)
  {
    try
    {
      // ScanMapper exposes its map read-only; the object itself is not const. (After issue 10 is merged a
      // ScanMapper::restoreTree that also re-projects would be the cleaner home for this.)
      const_cast<mapping::OnlineMap&>(mapper_->map()).restoreTree(std::move(tree));
    }
    catch (const std::invalid_argument& e)
    {
      throw std::runtime_error("~resume_from: " + loaded.octomap + ": " + e.what() + " (~octomap_resolution)");
    }
  }
  planner_->reset();
  CoverageOptions options;
  options.criterion = criterion_;
  options.selection = selection_;
  options.strategy = strategy_;
  options.fallback = params_.fallback;
  engine_ = std::make_unique<OnlineCoverage>(*model_, *planner_, options);
  makeExecutor();
  start_point_ = model_->tileCenter(state.start);
  if (params_.drive)
  {
    engine_->restore(state.progress);
    if (!state.progress.complete)
      executor_->resumeFromRobot();
    resumed_seconds_ = state.metrics.total_seconds;
  }
  saved_journal_size_ = model_->journal().size();
  saved_path_size_ = engine_->regions().size() + engine_->backtracks().size() + engine_->boustrophedonSteps();
  std::ostringstream msg;
  if (state.planner != params_.backtracking_planner || state.criterion != criterion_ || state.selection != selection_)
    msg << "(planned so far with " << state.planner << ", " << toString(state.criterion) << ", "
        << toString(state.selection) << "; it continues with the parameters' planner and criterion) ";
  msg << model_->count(TileState::kCovered) << " covered tiles, " << state.progress.regions.size()
      << " regions, OctoMap " << (loaded.octomap.empty() ? std::string("none") : loaded.octomap) << ", in "
      << std::fixed << std::setprecision(1)
      << std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count()
      << " ms; the next step is planned from the robot's pose";
  ROS_INFO_STREAM_NAMED(kLogger, "resumed from " << loaded.manifest << " (" << state.map << "): " << msg.str());
}

}  // namespace online_coverage
