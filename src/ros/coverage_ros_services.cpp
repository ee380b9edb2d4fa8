// CoverageRos: ~snapshot, ~configure, ~reset and ~save, the autosave and the resume from a saved run state.
#include <online_coverage/ros/coverage_ros.h>

#include "coverage_ros_common.h"

#include <online_coverage/ros/callback_guard.h>

#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/mapping/octomap_io.h>
#include <online_coverage/render/snapshot.h>

#include <tf2/utils.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace online_coverage
{
using coverage_ros_detail::joined;
using coverage_ros_detail::kLogger;
using coverage_ros_detail::SteadyClock;

std::string CoverageRos::writeOutputs() { return saveNow(true); }

CoverageRos::SnapshotJob CoverageRos::captureSnapshot()
{
  const OnlineCoverage* shown = params_.drive ? engine_.get() : preview_.get();
  const CoverageModel* model = params_.drive ? model_.get() : preview_model_.get();
  if (!shown || !model || !shown->started())
    throw std::runtime_error("nothing to draw yet: the coverage has not started");
  SnapshotJob job;
  job.path = (std::filesystem::path(params_.output_dir) / "snapshot.png").string();
  job.record = makeRunRecord(*shown, *model, params_.map_frame, "ros", params_.robot_radius, startTile(*model));
  job.record.planner = params_.backtracking_planner;
  job.record.metrics = computeMetrics(*shown, *model, knownReachable(*model, startTile(*model)),
                                      (ros::WallTime::now() - started_wall_).toSec());
  job.model = std::make_unique<CoverageModel>(*model);
  return job;
}

std::string CoverageRos::writeSnapshotPng()
{
  std::lock_guard<std::mutex> snapshot_lock(snapshot_mutex_);
  SnapshotJob job;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job = captureSnapshot();
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(job.path).parent_path(), ec);
  render::SnapshotOptions options;
  options.width = params_.snapshot_width;
  options.warn = [](const std::string& w) { ROS_WARN_STREAM_THROTTLE_NAMED(60.0, kLogger, "snapshot: " << w); };
  // Drawn from M itself: unknown tiles grey, obstacles dark, as the robot knows them now.
  render::writePng(job.path, render::renderSnapshot(job.record, *job.model, options));
  return job.path;
}

bool CoverageRos::onSnapshot(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  // No lock here: writeSnapshotPng() captures under mutex_ and renders without it.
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
  guardCallback(kLogger, "the snapshot timer", [&] {
    try
    {
      writeSnapshotPng();
    }
    catch (const std::exception& e)
    {
      ROS_WARN_STREAM_THROTTLE_NAMED(30.0, kLogger, "periodic snapshot not written: " << e.what());
    }
  });
}

bool CoverageRos::onConfigure(online_coverage::Configure::Request& req, online_coverage::Configure::Response& res)
{
  std::lock_guard<std::mutex> lock(mutex_);
  res.available_planners = loader_.getDeclaredClasses();
  const std::string planner =
      req.backtracking_planner.empty() ? params_.backtracking_planner : req.backtracking_planner;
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
    res.message =
        "cannot load backtracking planner '" + planner + "'. Available plugins: " + joined(res.available_planners);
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
  const CoverageOptions options = coverageOptions();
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

// ---- Persistence and resume ----

std::string CoverageRos::mapName() const
{
  if (!params_.map_name.empty())
    return params_.map_name;
  const std::string topic = !params_.prior_topic.empty()  ? params_.prior_topic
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
    if (params_.drive && executor_)
      state.execution = executor_->memory();  // give-ups and blocked marks survive the restart too
    try
    {
      const auto tf = tf_buffer_.lookupTransform(params_.map_frame, params_.base_frame, ros::Time(0));
      state.robot_pose =
          Pose2D{ tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation) };
    }
    catch (const tf2::TransformException&)
    {}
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
    written = files.manifest + " (" + std::to_string(files.bytes) + " bytes with " +
              fs::path(files.octomap).filename().string() + ")";
  }
  if (job.full)
  {
    const std::string octomap_path = (dir / "octomap.bt").string();
    const std::string run_path = (dir / "run.json").string();
    writeFileAtomic(octomap_path, job.octomap);
    std::string json = runsToJson(job.runs);
    // The tiles an obstacle that appeared still blocks (not covered, not dropped) as [i, j] pairs, the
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
  out << " in " << std::fixed << std::setprecision(1) << total_ms << " ms (" << capture_ms
      << " ms of it holding the map)";
  return out.str();
}

void CoverageRos::onAutosave(const ros::TimerEvent&)
{
  guardCallback(kLogger, "the autosave timer", [&] {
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
  });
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
      // ScanMapper exposes its map read-only; the object itself is not const. (A ScanMapper::restoreTree that
      // also re-projects would be the cleaner home for this.)
      const_cast<mapping::OnlineMap&>(mapper_->map()).restoreTree(std::move(tree));
    }
    catch (const std::invalid_argument& e)
    {
      throw std::runtime_error("~resume_from: " + loaded.octomap + ": " + e.what() + " (~octomap_resolution)");
    }
  }
  planner_->reset();
  const CoverageOptions options = coverageOptions();
  engine_ = std::make_unique<OnlineCoverage>(*model_, *planner_, options);
  makeExecutor();
  start_point_ = model_->tileCenter(state.start);
  if (params_.drive)
  {
    engine_->restore(state.progress);
    if (!state.progress.complete)
      executor_->resumeFromRobot();
    executor_->restoreMemory(state.execution);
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
