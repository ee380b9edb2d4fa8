#include <online_coverage/core/reachability.h>
#include <online_coverage/ros/simulated_robot.h>

#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/ros/callback_guard.h>
#include <online_coverage/ros/conversions.h>

#include <nav_msgs/OccupancyGrid.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/UInt32.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace online_coverage
{
namespace
{
constexpr const char* kLogger = "simulated_robot";

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

SimulatedRobot::SimulatedRobot(ros::NodeHandle nh, ros::NodeHandle pnh)
  : nh_(nh), pnh_(pnh), params_(SimulatedRobotParams::load(pnh))
{
  params_.validate();
  truth_ = loadGroundTruth(params_.map, params_.robot_radius);  // MapLoadError names the file
  mapping::LaserConfig laser;
  laser.beams = params_.beams;
  laser.fov = params_.fov;
  laser.min_range = params_.range_min;
  laser.max_range = params_.range_max;
  laser.angular_noise = params_.angular_noise;
  laser.range_noise = params_.range_noise;
  laser.seed = static_cast<std::uint32_t>(params_.seed);
  laser.mount_height = params_.mount_height;
  laser.mount_offset = { params_.mount_x, params_.mount_y };
  laser_ = std::make_unique<mapping::SimulatedLaser>(truth_, laser);
  known_ = std::make_unique<CoverageModel>(makeModel(truth_));
  for (int j = 0; j < truth_.rows; ++j)
    for (int i = 0; i < truth_.cols; ++i)
      known_->setState({ i, j }, truth_.isFree({ i, j }) ? TileState::kFree : TileState::kObstacle);
  route_planner_ = makePlanner("AStarSPT");

  if (params_.start.empty())
  {
    const Eigen::Vector2d c = truth_.tileCenter(defaultStart(truth_));
    pose_ = { c.x(), c.y(), params_.start_yaw };
  }
  else
    pose_ = { params_.start[0], params_.start[1], params_.start_yaw };
  if (laser_->grid().blocked(pose_.x(), pose_.y()))
    throw std::invalid_argument("parameter ~start = (" + std::to_string(pose_.x()) + ", " + std::to_string(pose_.y()) +
                                ") lies in an obstacle or outside the map " + params_.map);

  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 20);
  truth_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("ground_truth", 1, true);
  collisions_pub_ = pnh_.advertise<std_msgs::UInt32>("collisions", 1, true);
  if (!params_.obstacles.empty())
  {
    scenario_ = loadScenario(params_.obstacles, truth_);  // ScenarioError names the file, the entry and the field
    people_ = ScenarioMotion(scenario_);
    obstacle_collisions_pub_ = pnh_.advertise<std_msgs::UInt32>("obstacle_collisions", 1, true);
    obstacle_markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("obstacle_markers", 1, true);
    robot_obstacle_collisions_pub_ = pnh_.advertise<std_msgs::UInt32>("robot_obstacle_collisions", 1, true);
    std_msgs::UInt32 zero;
    obstacle_collisions_pub_.publish(zero);
    robot_obstacle_collisions_pub_.publish(zero);
    ROS_INFO_STREAM_NAMED(kLogger, "obstacles from " << params_.obstacles << ": " << scenario_.discs.size()
                                                     << " moving discs, " << scenario_.furniture.size()
                                                     << " pieces of furniture");
  }
  if (params_.publish_clock)
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  goal_sub_ = nh_.subscribe("goal", 10, &SimulatedRobot::onGoal, this);
  action_ = std::make_unique<actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>>(nh_, "move_base", false);
  action_->registerGoalCallback([this] { onActionGoal(); });
  action_->registerPreemptCallback([this] { onActionPreempt(); });
  action_->start();

  // The ground truth as an occupancy grid (rviz; not read by the coverage unless asked for as a prior).
  nav_msgs::OccupancyGrid grid;
  grid.header.frame_id = params_.map_frame;
  grid.info.resolution = static_cast<float>(truth_.metadata.resolution);
  grid.info.width = static_cast<unsigned>(truth_.image.width);
  grid.info.height = static_cast<unsigned>(truth_.image.height);
  grid.info.origin.position.x = truth_.metadata.origin.x();
  grid.info.origin.position.y = truth_.metadata.origin.y();
  grid.info.origin.orientation.w = 1.0;
  grid.data.resize(truth_.image.cells.size());
  for (int r = 0; r < truth_.image.height; ++r)
    for (int c = 0; c < truth_.image.width; ++c)
      grid.data[static_cast<std::size_t>(truth_.image.height - 1 - r) * truth_.image.width + c] =
          truth_.image.cells[static_cast<std::size_t>(r) * truth_.image.width + c];
  truth_pub_.publish(grid);

  sim_time_ = params_.publish_clock ? ros::Time(1.0) : ros::Time::now();
  const ros::Time t0 = simNow();
  static_tf_pub_.sendTransform({ makeTransform(params_.map_frame, params_.odom_frame, t0, 0, 0, 0, 0),
                                 makeTransform(params_.base_frame, params_.laser_frame, t0, params_.mount_x,
                                               params_.mount_y, params_.mount_height, 0) });
  ROS_INFO_STREAM_NAMED(kLogger, "simulated robot on " << params_.map << " at (" << pose_.x() << ", " << pose_.y()
                                                       << "), laser " << params_.beams << " beams, "
                                                       << params_.range_max << " m, speed x" << params_.speed);
  thread_ = std::thread(&SimulatedRobot::loop, this);
}

SimulatedRobot::~SimulatedRobot()
{
  running_ = false;
  if (thread_.joinable())
    thread_.join();
}

ros::Time SimulatedRobot::simNow() const { return params_.publish_clock ? sim_time_ : ros::Time::now(); }

void SimulatedRobot::loop()
{
  // Updates at update_rate of wall time. With publish_clock each update advances the simulated time by
  // speed / update_rate, integrated in sub-steps of `step`; /clock, tf and (when due) one scan are
  // published once per update, so the message load does not grow with the speed.
  const ros::WallDuration period(1.0 / params_.update_rate);
  ros::WallTime next = ros::WallTime::now();
  ros::Time last = ros::Time::now();
  while (running_ && ros::ok())
  {
    // One bad update (an exception) is logged and the loop goes on: a dead thread would leave the robot still.
    guardCallback(kLogger, "the simulation loop", [&] {
      double dt;
      if (params_.publish_clock)
      {
        dt = params_.speed / params_.update_rate;
        sim_time_ += ros::Duration(dt);
        rosgraph_msgs::Clock clock;
        clock.clock = sim_time_;
        clock_pub_.publish(clock);
      }
      else
      {
        const ros::Time now = ros::Time::now();
        dt = std::max(0.0, (now - last).toSec());
        last = now;
      }
      for (double done = 0.0; done < dt - 1e-12;)
      {
        const double h = std::min(params_.step, dt - done);
        integrate(h);
        done += h;
      }
      const ros::Time now = simNow();
      publishTf(now);
      since_scan_ += dt;
      if (since_scan_ >= 1.0 / params_.scan_rate - 1e-9)
      {
        since_scan_ = std::fmod(since_scan_, 1.0 / params_.scan_rate);
        publishScan(now);
      }
      next += period;
      const ros::WallTime wall = ros::WallTime::now();
      if (next > wall)
        (next - wall).sleep();
      else if ((wall - next).toSec() > 1.0)
        next = wall;  // far behind (a slow machine): do not try to catch up in a burst
    });
  }
}

void SimulatedRobot::integrate(double dt)
{
  // The action server calls onActionGoal() holding its own lock, which then takes mutex_; so the action
  // server is never called while mutex_ is held here (lock order: server, then mutex_).
  ActionEnd end = ActionEnd::kNone;
  std::string reason;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    end = step(dt);
    reason = abort_reason_;
  }
  if (end == ActionEnd::kSucceeded)
    action_->setSucceeded();
  else if (end == ActionEnd::kAborted)
    action_->setAborted(move_base_msgs::MoveBaseResult(), reason);
}

SimulatedRobot::ActionEnd SimulatedRobot::step(double dt)
{
  ActionEnd end = ActionEnd::kNone;
  if (goal_ && action_active_ && abort_in_)
  {
    // An aborted goal (injected, or one that ends in an obstacle): the base stands and gives up later.
    *abort_in_ -= dt;
    v_ = 0.0;
    if (*abort_in_ <= 0.0)
    {
      goal_.reset();
      action_active_ = false;
      abort_in_.reset();
      end = ActionEnd::kAborted;
    }
  }
  else if (goal_)
  {
    const bool last = route_.size() <= 1;
    const Eigen::Vector2d target = route_.empty() ? *goal_ : route_.front();
    const Eigen::Vector2d d = target - pose_.head<2>();
    const double dist = d.norm();
    if (!last && dist < 1e-4)
    {
      pose_.head<2>() = target;
      v_ = 0.0;
      route_.erase(route_.begin());
    }
    else if (action_active_ && last && dist <= params_.xy_goal_tolerance)
    {
      // move_base's goal check: within xy_goal_tolerance the base stops and reports success.
      v_ = 0.0;
      goal_.reset();
      action_active_ = false;
      end = ActionEnd::kSucceeded;
    }
    else if (dist < 1e-4)
    {
      pose_.head<2>() = *goal_;
      v_ = 0.0;
      goal_.reset();
      end = action_active_ ? ActionEnd::kSucceeded : ActionEnd::kNone;
      action_active_ = false;
    }
    else
    {
      const double err = wrapAngle(std::atan2(d.y(), d.x()) - pose_.z());
      if (std::abs(err) >= 0.05 && v_ > 0.0)
      {
        // A new direction while moving: brake along the current heading first; an emulated move_base
        // then plans again from where the robot stopped.
        v_ = std::max(0.0, v_ - params_.max_accel * dt);
        pose_.head<2>() += Eigen::Vector2d(std::cos(pose_.z()), std::sin(pose_.z())) * v_ * dt;
        if (v_ == 0.0 && action_active_)
        {
          route_ = planRoute(*goal_);
          if (route_.empty())
          {
            abort_in_ = params_.abort_delay;
            abort_reason_ = "no global plan to the goal";
          }
        }
      }
      else
      {
        const double turn = std::clamp(err / dt, -params_.max_turn_rate, params_.max_turn_rate);
        pose_.z() = wrapAngle(pose_.z() + turn * dt);
        if (std::abs(err) < 0.05)
        {
          // Trapezoidal speed: accelerate, cruise, and brake so as to stop at the goal.
          const double stop_speed = std::sqrt(2.0 * params_.max_accel * dist);
          const double target = std::min(params_.max_speed, stop_speed);
          v_ = target > v_ ? std::min(target, v_ + params_.max_accel * dt) : target;
          const double ds = std::min(v_ * dt, dist);
          pose_.head<2>() += d / dist * ds;
        }
      }
    }
  }
  else if (v_ > 0.0)
  {
    // No goal (cancelled): brake along the heading.
    v_ = std::max(0.0, v_ - params_.max_accel * dt);
    pose_.head<2>() += Eigen::Vector2d(std::cos(pose_.z()), std::sin(pose_.z())) * v_ * dt;
  }
  countCollisions(dt);
  return end;
}

void SimulatedRobot::countCollisions(double dt)
{
  // Collision counting: the disc (90 % of its radius) against the ground truth's blocked pixels.
  const bool hit = discBlocked(pose_.head<2>());
  if (hit && !in_collision_)
  {
    ++collisions_;
    std::ostringstream where;
    where << "collision at (" << pose_.x() << ", " << pose_.y() << "), heading " << pose_.z() << " rad, speed " << v_
          << " m/s";
    if (goal_)
      where << ", driving to (" << goal_->x() << ", " << goal_->y() << ")";
    ROS_WARN_STREAM_NAMED(kLogger, where.str() << ", " << collisions_ << " so far");
    std_msgs::UInt32 msg;
    msg.data = collisions_;
    collisions_pub_.publish(msg);
  }
  in_collision_ = hit;
  // Collisions with the scenario's obstacles, counted apart from the walls.
  scenario_time_ += dt;
  if (!scenario_.empty())
  {
    people_.advance(scenario_time_, pose_.head<2>(), params_.robot_radius);
    int which = 0;
    const bool touch = people_.snapshot().overlapsDisc(pose_.head<2>(), params_.robot_radius, 0.005, &which);
    if (touch && !in_obstacle_)
    {
      ++obstacle_collisions_;
      const std::string name = which > 0 ? scenario_.discs[which - 1].name : scenario_.furniture[-which - 1].name;
      // Who moved into whom (as coverage_bench --dynamic counts it): the robot's speed towards the obstacle against
      // the obstacle's towards the robot; furniture stands still.
      double robot_towards = v_, towards_robot = 0.0;
      if (which > 0)
      {
        const std::size_t k = static_cast<std::size_t>(which - 1);
        const Eigen::Vector2d u = (pose_.head<2>() - people_.snapshot().discs[k].center).normalized();
        towards_robot = people_.velocity(k).dot(u);
        robot_towards = -(Eigen::Vector2d(std::cos(pose_.z()), std::sin(pose_.z())) * v_).dot(u);
      }
      const bool robot_fault = robot_towards > 0.01 && robot_towards >= towards_robot;
      robot_obstacle_collisions_ += robot_fault ? 1 : 0;
      ROS_WARN_STREAM_NAMED(
          kLogger, "collision with obstacle '"
                       << name << "' at (" << pose_.x() << ", " << pose_.y() << "), robot speed " << v_
                       << " m/s: " << (robot_fault ? "the robot drove into it" : "it walked into the robot") << ", "
                       << obstacle_collisions_ << " so far (" << robot_obstacle_collisions_ << " by the robot)");
      std_msgs::UInt32 msg;
      msg.data = obstacle_collisions_;
      obstacle_collisions_pub_.publish(msg);
      msg.data = robot_obstacle_collisions_;
      robot_obstacle_collisions_pub_.publish(msg);
    }
    in_obstacle_ = touch;
  }
}

bool SimulatedRobot::discBlocked(const Eigen::Vector2d& p) const
{
  bool hit = laser_->grid().blocked(p.x(), p.y());
  for (int k = 0; k < 16 && !hit; ++k)
  {
    const double a = k * M_PI / 8.0;
    hit = laser_->grid().blocked(p.x() + 0.9 * params_.robot_radius * std::cos(a),
                                 p.y() + 0.9 * params_.robot_radius * std::sin(a));
  }
  return hit;
}

void SimulatedRobot::publishTf(const ros::Time& now)
{
  Eigen::Vector3d p;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    p = pose_;
  }
  tf_pub_.sendTransform(makeTransform(params_.odom_frame, params_.base_frame, now, p.x(), p.y(), 0.0, p.z()));
}

void SimulatedRobot::publishScan(const ros::Time& now)
{
  Eigen::Vector3d p;
  ObstacleSnapshot obstacles;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    p = pose_;
    obstacles = people_.snapshot();
  }
  const mapping::LaserScan scan = laser_->scan({ p.x(), p.y(), p.z() }, obstacles);
  if (!scenario_.empty())
    publishObstacles(obstacles, now);
  sensor_msgs::LaserScan msg;
  msg.header.frame_id = params_.laser_frame;
  msg.header.stamp = now;
  msg.angle_min = static_cast<float>(scan.angles.empty() ? 0.0 : scan.angles.front());
  msg.angle_increment = static_cast<float>(scan.angles.size() > 1 ? scan.angles[1] - scan.angles[0] : 0.0);
  msg.angle_max = static_cast<float>(msg.angle_min + msg.angle_increment * (scan.angles.size() - 1));
  msg.range_min = static_cast<float>(params_.range_min);
  msg.range_max = static_cast<float>(params_.range_max);
  msg.scan_time = static_cast<float>(1.0 / params_.scan_rate);
  msg.ranges.resize(scan.ranges.size());
  for (std::size_t k = 0; k < scan.ranges.size(); ++k)  // REP 117: no return is +inf
    msg.ranges[k] = scan.ranges[k] >= params_.range_max ? std::numeric_limits<float>::infinity()
                                                        : static_cast<float>(scan.ranges[k]);
  scan_pub_.publish(msg);
}

void SimulatedRobot::publishObstacles(const ObstacleSnapshot& obstacles, const ros::Time& now)
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.ns = "obstacles";
  array.markers.push_back(clear);
  int id = 0;
  auto base = [&](int type) {
    visualization_msgs::Marker m;
    m.header.frame_id = params_.map_frame;
    m.header.stamp = now;
    m.ns = "obstacles";
    m.id = id++;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.color.a = 0.9f;
    return m;
  };
  for (const ObstacleSnapshot::Disc& d : obstacles.discs)
  {
    visualization_msgs::Marker m = base(visualization_msgs::Marker::CYLINDER);
    m.pose.position.x = d.center.x();
    m.pose.position.y = d.center.y();
    m.pose.position.z = 0.5;
    m.scale.x = m.scale.y = 2.0 * d.radius;
    m.scale.z = 1.0;
    m.color.r = 1.0f;
    m.color.g = 0.4f;
    array.markers.push_back(m);
  }
  for (const ObstacleSnapshot::Box& b : obstacles.boxes)
  {
    visualization_msgs::Marker m = base(visualization_msgs::Marker::CUBE);
    m.pose.position.x = 0.5 * (b.min.x() + b.max.x());
    m.pose.position.y = 0.5 * (b.min.y() + b.max.y());
    m.pose.position.z = 0.4;
    m.scale.x = b.max.x() - b.min.x();
    m.scale.y = b.max.y() - b.min.y();
    m.scale.z = 0.8;
    m.color.r = 0.6f;
    m.color.g = 0.4f;
    m.color.b = 0.2f;
    array.markers.push_back(m);
  }
  obstacle_markers_pub_.publish(array);
}

}  // namespace online_coverage
