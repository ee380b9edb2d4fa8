#include <online_coverage/ros/coverage_ros.h>

#include "coverage_ros_common.h"

#include <online_coverage/core/grid_search.h>
#include <online_coverage/ros/callback_guard.h>
#include <online_coverage/ros/visualization.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace online_coverage
{
using coverage_ros_detail::joined;
using coverage_ros_detail::kLogger;

CoverageRos::CoverageRos(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh),
    pnh_(pnh),
    params_(CoverageRosParams::load(pnh)),
    loader_("online_coverage", "online_coverage::BacktrackingPlanner"),
    tf_buffer_(ros::Duration(std::max(1.0, std::isfinite(params_.tf_cache) ? params_.tf_cache : 1.0))),
    tf_listener_(tf_buffer_),
    scan_nh_(nh)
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
                                                         << params_.criterion << ", selection " << params_.selection
                                                         << ", strategy " << params_.strategy << ", robot radius "
                                                         << params_.robot_radius << " m, "
                                                         << (params_.drive ? "driving" : "passive (no goals)"));
  resetState();
  const mapping::OnlineMapConfig& m = mapper_->config().map;  // what the OctoMap was made with
  ROS_INFO_STREAM_NAMED(kLogger, "OctoMap: " << m.resolution << " m voxels, sensor model hit " << m.prob_hit
                                             << ", miss " << m.prob_miss << ", clamped to [" << m.clamp_min << ", "
                                             << m.clamp_max << "], occupied above " << m.occupancy_thres
                                             << ", hit offset " << m.hit_offset << " m + " << m.noise_offset
                                             << " x the estimated range noise, range limit " << m.max_range << " m");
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
  const Eigen::Vector2d anchor = params_.grid_origin.empty()
                                     ? Eigen::Vector2d::Zero()
                                     : Eigen::Vector2d(params_.grid_origin[0], params_.grid_origin[1]);
  if (params_.growing())
  {
    // No ~grid_size: one chunk around the anchor, which moves to the first scan and grows with the map.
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
  bool aligned = true;
  const mapping::ScanMapperConfig mapper = params_.mapperConfig(cols, rows, origin, area_, &aligned);
  if (!aligned)
    ROS_WARN_STREAM_NAMED(kLogger, "~grid_origin (" << origin.x() << ", " << origin.y() << ") is not on an edge of the "
                                                    << mapper.map.resolution << " m voxels that tile the " << tile
                                                    << " m tiles: tiles beside walls may be lost; put it on a "
                                                       "multiple of the tile");
  memory_warned_ = false;
  mapper_ = std::make_unique<mapping::ScanMapper>(*model_, mapper);
  planner_->reset();
  const CoverageOptions options = coverageOptions();
  executor_.reset();
  engine_ = std::make_unique<OnlineCoverage>(*model_, *planner_, options);
  makeExecutor();
  preview_.reset();
  preview_model_.reset();
  preview_journal_size_ = 0;
  state_ = online_coverage::CoverageStatus::WAITING;
  summary_logged_ = false;
  started_wall_ = ros::WallTime::now();
  resumed_seconds_ = 0.0;
  saved_journal_size_ = 0;
  saved_path_size_ = 0;
}

CoverageOptions CoverageRos::coverageOptions() const
{
  CoverageOptions options;
  options.criterion = criterion_;
  options.selection = selection_;
  options.strategy = strategy_;
  options.fallback = params_.fallback;
  return options;
}

void CoverageRos::makeExecutor()
{
  // The executor refers to model_, engine_ and planner_: made anew whenever one of them is. Its goal ids start
  // again, so a success still held for the old one must not reach it.
  held_outcomes_.clear();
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
  exec.max_vanished = params_.max_vanished;
  executor_ = std::make_unique<CoverageExecutor>(*model_, *engine_, *planner_, exec);
  executor_->on_event = [](const std::string& line) { ROS_INFO_STREAM_NAMED(kLogger, line); };
  if (action_goal_active_ && move_base_)
    move_base_->cancelAllGoals();
  action_goal_active_ = false;
  sent_goal_id_ = 0;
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
    state_ = online_coverage::CoverageStatus::WAITING;
    return;
  }
  // The plan the robot would follow from here on what has been seen: the coverage loop on a copy of M,
  // with no further sensing.
  preview_journal_size_ = model_->journal().size();
  preview_model_ = std::make_unique<CoverageModel>(*model_);
  preview_planner_->reset();
  const CoverageOptions options = coverageOptions();
  preview_ = std::make_unique<OnlineCoverage>(*preview_model_, *preview_planner_, options);
  preview_->start(*tile);
  const std::size_t limit = 2 * preview_model_->size() + 2;
  for (std::size_t k = 0; k < limit && preview_->step().type != StepType::kComplete; ++k)
  {}
  start_point_ = model_->tileCenter(*tile);
  state_ = online_coverage::CoverageStatus::PASSIVE;
}

void CoverageRos::onVisualization(const ros::TimerEvent&)
{
  guardCallback(kLogger, "the visualization timer", [&] {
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
        const std::vector<Tile> last =
            shown->backtracks().empty() ? std::vector<Tile>{} : shown->backtracks().back().waypoints;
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
  });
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
      s.execution_seconds =
          (executor_->state() == ExecutionState::kComplete ? x.completed_at : ros::Time::now().toSec()) - x.started_at;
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
  s.range_noise = mapper_->map().rangeNoise().sigma();
  s.hit_offset = mapper_->map().hitOffset();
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
  ROS_INFO_STREAM_NAMED(
      kLogger, "coverage complete: " << m.covered_tiles << " tiles covered (" << 100.0 * m.coverage_rate << " % of "
                                     << m.reachable_tiles << " known reachable), " << m.regions << " regions, length "
                                     << m.coverage_length << " tiles (boustrophedon " << m.boustrophedon_length
                                     << ", backtracking " << m.backtracking_length << "), " << m.fallback_points
                                     << " fallback points, planner " << params_.backtracking_planner << " "
                                     << m.planner_seconds << " s / " << m.expanded << " expanded, " << scans_inserted_
                                     << " scans, wall " << m.total_seconds << " s");
  if (executor_)
  {
    const ExecutorStats& x = executor_->stats();
    const double end = x.completed_at > 0.0 ? x.completed_at : ros::Time::now().toSec();
    // Outcomes come from move_base's action only; goals on the topic alone are reached by distance.
    const auto goalOutcomes = [this](const ExecutorStats& s) {
      std::ostringstream o;
      if (params_.use_move_base)
        o << " (" << s.succeeded << " succeeded, " << s.aborted << " aborted, " << s.rejected << " rejected, "
          << s.preempted << " preempted)";
      else
        o << " on the goal topic (reached by distance; no move_base outcomes)";
      return o.str();
    };
    ROS_INFO_STREAM_NAMED(
        kLogger, "execution: " << toString(executor_->state()) << " after " << end - x.started_at << " s of ROS time, "
                               << x.travelled << " m driven, " << m.unreachable_tiles << " tiles unreachable, "
                               << x.goals_sent << " goals" << goalOutcomes(x) << ", " << x.timeouts
                               << " progress timeouts, " << x.retries << " retries, " << x.stopped_short
                               << " stopped short, " << x.redirects << " redirects");
  }
}

}  // namespace online_coverage
