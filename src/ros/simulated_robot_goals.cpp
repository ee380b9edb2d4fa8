// SimulatedRobot: goals on ~goal and from the move_base action server, and the route an emulated move_base
// plans for them over the ground truth.
#include <online_coverage/ros/simulated_robot.h>

#include <online_coverage/core/grid_search.h>
#include <online_coverage/ros/callback_guard.h>

#include <string>
#include <vector>

namespace online_coverage
{
namespace
{
constexpr const char* kLogger = "simulated_robot";
}  // namespace

void SimulatedRobot::onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg)
{
  guardCallback(kLogger, "the ~goal callback", [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!msg->header.frame_id.empty() && msg->header.frame_id != params_.map_frame)
    {
      ROS_WARN_STREAM_THROTTLE_NAMED(
          5.0, kLogger,
          "goal in frame '" << msg->header.frame_id << "' ignored: goals must be in '" << params_.map_frame << "'");
      return;
    }
    goal_ = Eigen::Vector2d(msg->pose.position.x, msg->pose.position.y);
    route_ = { *goal_ };  // a goal on the topic is driven to in a straight line
  });
}

std::vector<Eigen::Vector2d> SimulatedRobot::planRoute(const Eigen::Vector2d& goal) const
{
  const auto from = known_->worldToTile(pose_.head<2>());
  const auto to = known_->worldToTile(goal);
  if (!from || !to)
    return {};
  if (*from == *to)
    return { goal };
  const PlanResult plan = route_planner_->plan(*known_, *from, *to);
  if (plan.status == PlanStatus::kInvalidStart)
    return { goal };  // the robot's centre is on a tile with an obstacle pixel: no plan from there, drive straight
  if (!plan.solved())
    return {};
  std::vector<Eigen::Vector2d> route;
  const auto units = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d {
    return (p - known_->origin()) / known_->tileSize();
  };
  // Leave out the own tile's centre when the way to the next vertex is clear from where the robot is.
  std::size_t first = 0;
  if (plan.waypoints.size() >= 2 &&
      segmentClear(*known_, units(pose_.head<2>()), units(known_->tileCenter(plan.waypoints[1])), kRobotRadiusInTiles))
    first = 1;
  for (std::size_t k = first; k + 1 < plan.waypoints.size(); ++k)
    route.push_back(known_->tileCenter(plan.waypoints[k]));
  route.push_back(goal);
  return route;
}

void SimulatedRobot::onActionGoal()
{
  guardCallback(kLogger, "the move_base goal callback", [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto goal = action_->acceptNewGoal();
    goal_ = Eigen::Vector2d(goal->target_pose.pose.position.x, goal->target_pose.pose.position.y);
    action_active_ = true;
    abort_in_.reset();
    ++action_goals_;
    // Failure injection, and what move_base does with a goal in an obstacle: no plan, abort after a while.
    if (params_.abort_every > 0 && action_goals_ % static_cast<std::uint64_t>(params_.abort_every) == 0)
    {
      abort_in_ = params_.abort_delay;
      abort_reason_ = "injected failure (~abort_every " + std::to_string(params_.abort_every) + ")";
    }
    else if (discBlocked(*goal_))
    {
      abort_in_ = params_.abort_delay;
      abort_reason_ = "the goal lies in an obstacle: no plan";
    }
    else
    {
      // As move_base: a global plan around what is known (here the ground truth), then the local motion.
      route_ = planRoute(*goal_);
      ROS_DEBUG_STREAM_NAMED(kLogger, "goal from (" << pose_.x() << ", " << pose_.y() << ") at " << v_
                                                    << " m/s: route of " << route_.size() << " points to ("
                                                    << goal_->x() << ", " << goal_->y() << ")");
      if (route_.empty())
      {
        abort_in_ = params_.abort_delay;
        abort_reason_ = "no global plan to the goal";
      }
    }
  });
}

void SimulatedRobot::onActionPreempt()
{
  guardCallback(kLogger, "the move_base preempt callback", [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    action_->setPreempted();
    action_active_ = false;
    goal_.reset();
  });
}

}  // namespace online_coverage
