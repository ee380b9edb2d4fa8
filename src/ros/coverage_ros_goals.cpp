// CoverageRos: following the executor's goals (the robot's pose, goals on ~goal and to move_base, their
// outcomes), the control timer and the ~pause, ~resume and ~stop services.
#include <online_coverage/ros/coverage_ros.h>

#include "coverage_ros_common.h"

#include <online_coverage/ros/callback_guard.h>
#include <online_coverage/ros/conversions.h>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <cmath>
#include <functional>
#include <string>

namespace online_coverage
{
using coverage_ros_detail::kLogger;

std::optional<Eigen::Vector3d> CoverageRos::robotPose(ros::Time* stamp)
{
  try
  {
    const auto tf = tf_buffer_.lookupTransform(params_.map_frame, params_.base_frame, ros::Time(0),
                                               ros::Duration(params_.tf_timeout));
    if (stamp)
      *stamp = tf.header.stamp;
    return Eigen::Vector3d(tf.transform.translation.x, tf.transform.translation.y, tf2::getYaw(tf.transform.rotation));
  }
  catch (const tf2::TransformException& e)
  {
    ROS_WARN_STREAM_THROTTLE_NAMED(
        5.0, kLogger, "no robot pose " << params_.map_frame << " <- " << params_.base_frame << ": " << e.what());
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
    ROS_WARN_STREAM_THROTTLE_NAMED(
        5.0, kLogger, "waiting for the move_base action server '" << params_.move_base_action << "' to send the goal");
    return;  // sent again from the control loop once the server is there
  }
  move_base_msgs::MoveBaseGoal action_goal;
  action_goal.target_pose = last_goal_;
  const std::uint64_t id = sent_goal_id_;
  // The done callback comes from the action client's callback queue (another thread): it takes mutex_.
  move_base_->sendGoal(action_goal,
                       [this, id](const actionlib::SimpleClientGoalState& state,
                                  const move_base_msgs::MoveBaseResultConstPtr&) { onMoveBaseDone(id, state); });
  action_goal_sent_ = true;
  action_goal_active_ = true;
}

void CoverageRos::onMoveBaseDone(std::uint64_t id, const actionlib::SimpleClientGoalState& state)
{
  guardCallback(kLogger, "the move_base done callback", [&] {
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
      ROS_WARN_STREAM_NAMED(kLogger, "move_base: goal "
                                         << id << " " << toString(*outcome)
                                         << (state.getText().empty() ? "" : " (" + state.getText() + ")"));
    std::lock_guard<std::mutex> lock(outcome_mutex_);
    outcomes_.push_back({ id, *outcome, ros::Time::now() });
  });
}

void CoverageRos::deliverOutcomes(const ros::Time& pose_stamp)
{
  {
    std::lock_guard<std::mutex> lock(outcome_mutex_);
    held_outcomes_.insert(held_outcomes_.end(), outcomes_.begin(), outcomes_.end());
    outcomes_.clear();
  }
  const ros::Time now = ros::Time::now();
  std::vector<QueuedOutcome> still_held;
  for (const QueuedOutcome& o : held_outcomes_)
  {
    if (o.id != sent_goal_id_)
      continue;  // a goal we replaced ourselves
    // The base stops within its tolerance and says so at once; the pose from tf may be older than that (a
    // simulation run faster than real time lags by tenths of a simulated second, a real localisation by a
    // cycle). Judged on that pose, a lane's end tile looks unswept ("stopped short"): the demo at 100x through
    // move_base drove 2.4 times as far, 262 such retries on map1. A pose newer than the success settles it:
    // strictly newer, since a simulated clock steps (0.5 s a step at 100x) and the success may be read before
    // this node's clock has taken the step in which it happened, when the tf of the same stamp is the old pose.
    if (o.outcome == MotionOutcome::kSucceeded && pose_stamp <= o.received &&
        (now - o.received).toSec() < coverage_ros_detail::kSuccessPoseWait)
    {
      still_held.push_back(o);
      continue;
    }
    action_goal_active_ = false;
    executor_->reportOutcome(o.id, o.outcome, now.toSec());
  }
  held_outcomes_.swap(still_held);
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
  guardCallback(kLogger, "the control timer", [&] {
    // The pose first: the tf lookup may wait up to ~tf_timeout, and mutex_ is not held through it.
    ros::Time pose_stamp;
    const auto pose = robotPose(&pose_stamp);
    if (!pose)
      return;
    std::lock_guard<std::mutex> lock(mutex_);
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
        ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger,
                                       "the robot at (" << robot.x() << ", " << robot.y()
                                                        << ") is outside the tile grid, which cannot grow "
                                                           "any more (~max_grid_tiles)");
      else
        ROS_WARN_STREAM_THROTTLE_NAMED(5.0, kLogger,
                                       "the robot at (" << robot.x() << ", " << robot.y()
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
    deliverOutcomes(pose_stamp);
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
    state_ = statusState(executor_->state());
    if (executor_->state() == ExecutionState::kComplete)
      logSummary();
    // A state change is published at once; the counters follow at ~visualization_rate (publishStatus
    // walks the whole model and path, too much to do at every cycle).
    if (state_ != previous)
      publishStatus();
  });
}

bool CoverageRos::executionService(const char* name, const std::function<bool(std::string&)>& action,
                                   std_srvs::Trigger::Response& res)
{
  const auto pose = robotPose();  // before mutex_: the tf lookup may wait up to ~tf_timeout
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
    syncGoal(pose.value_or(Eigen::Vector3d(last_robot_.x(), last_robot_.y(), 0.0)));
    state_ = statusState(executor_->state());
    if (executor_->state() == ExecutionState::kStopped)
      logSummary();
    publishStatus();
  }
  ROS_INFO_STREAM_NAMED(kLogger, "~" << name << ": " << why);
  return true;
}

bool CoverageRos::onPause(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return executionService(
      "pause", [this](std::string& why) { return executor_->pause(why); }, res);
}

bool CoverageRos::onResume(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return executionService(
      "resume", [this](std::string& why) { return executor_->resume(ros::Time::now().toSec(), why); }, res);
}

bool CoverageRos::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  return executionService(
      "stop", [this](std::string& why) { return executor_->stop(why); }, res);
}

}  // namespace online_coverage
