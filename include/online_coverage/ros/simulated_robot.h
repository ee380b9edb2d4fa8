// A kinematic robot with a simulated planar laser on a ground-truth map, for demos and rostests.
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/scenario.h>
#include <online_coverage/mapping/laser_scanner.h>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <Eigen/Core>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace online_coverage
{
/// Parameters of the simulated robot (private namespace; README: SimulatedRobotNodelet).
struct SimulatedRobotParams
{
  std::string map;            //!< map_server YAML of the world (required)
  double robot_radius = 0.1;  //!< [m], for the default start and collision counting
  std::vector<double> start;  //!< [x, y] in the map frame; empty: the benchmark's default start
  double start_yaw = 0.0;     //!< [rad]
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string laser_frame = "laser";
  int beams = 360;
  double fov = 2.0 * M_PI;     //!< [rad]
  double range_min = 0.05;     //!< [m]
  double range_max = 8.0;      //!< [m]
  double angular_noise = 0.0;  //!< [rad], standard deviation
  double range_noise = 0.0;    //!< [m], standard deviation
  int seed = 1;
  double mount_height = 0.15;      //!< [m]
  double mount_x = 0.0;            //!< [m] the laser's position on the robot, forward (tf base_frame -> laser_frame)
  double mount_y = 0.0;            //!< [m] ... and to the left
  double scan_rate = 10.0;         //!< [Hz] of simulated time
  double max_speed = 0.5;          //!< [m/s]
  double max_turn_rate = 2.0;      //!< [rad/s]
  double max_accel = 1.0;          //!< [m/s^2]: speeds up and slows down to stop at the goal
  double xy_goal_tolerance = 0.1;  //!< [m]: an action goal succeeds this close, as move_base's
  int abort_every = 0;             //!< abort every n-th action goal (0: never), failure injection
  double abort_delay = 2.0;        //!< [s] before a goal is aborted (injected, or ending in an obstacle)
  double speed = 1.0;              //!< simulated seconds per wall second (with publish_clock)
  bool publish_clock = false;      //!< publish /clock (run with /use_sim_time true)
  double step = 0.01;              //!< integration sub-step [s of simulated time]
  double update_rate = 200.0;      //!< [Hz of wall time]: /clock, tf and at most one scan per update
  std::string obstacles;           //!< a scenario file: moving discs and furniture; "": none

  /// Calls f(name, field) for every parameter above: the one list of their names (load(), the unknown-parameter
  /// warning, test/test_ros_params.cpp).
  template <class F>
  void forEach(F&& f)
  {
    f("map", map);
    f("robot_radius", robot_radius);
    f("start", start);
    f("start_yaw", start_yaw);
    f("map_frame", map_frame);
    f("odom_frame", odom_frame);
    f("base_frame", base_frame);
    f("laser_frame", laser_frame);
    f("beams", beams);
    f("fov", fov);
    f("range_min", range_min);
    f("range_max", range_max);
    f("angular_noise", angular_noise);
    f("range_noise", range_noise);
    f("seed", seed);
    f("mount_height", mount_height);
    f("mount_x", mount_x);
    f("mount_y", mount_y);
    f("scan_rate", scan_rate);
    f("max_speed", max_speed);
    f("max_turn_rate", max_turn_rate);
    f("max_accel", max_accel);
    f("xy_goal_tolerance", xy_goal_tolerance);
    f("abort_every", abort_every);
    f("abort_delay", abort_delay);
    f("speed", speed);
    f("publish_clock", publish_clock);
    f("step", step);
    f("update_rate", update_rate);
    f("obstacles", obstacles);
  }
  /// The names forEach() visits.
  static std::vector<std::string> names();

  /// Reads every parameter (missing ones keep the defaults above); warns once about each private parameter
  /// that is none of them.
  static SimulatedRobotParams load(const ros::NodeHandle& pnh);
  /// @throws std::invalid_argument naming the parameter and its value
  void validate() const;
};

/**
 * Publishes tf map -> odom -> base_link -> laser, a sensor_msgs/LaserScan from the core's simulated
 * laser, and moves kinematically (rotate towards the goal, then drive, within the speed limits) to the
 * latest goal from the `goal` topic or the `move_base` action. With publish_clock it also drives /clock.
 * The simulation loop runs in its own thread; goal callbacks take mutex_. The action server is never
 * called with mutex_ held (its callbacks hold the server's lock and then take mutex_).
 */
class SimulatedRobot
{
public:
  /// @throws std::runtime_error (MapLoadError for a map that cannot be loaded, std::invalid_argument for a parameter)
  SimulatedRobot(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~SimulatedRobot();

private:
  void loop();
  void integrate(double dt);
  enum class ActionEnd
  {
    kNone,
    kSucceeded,
    kAborted,
  };
  /// One sub-step of the motion under mutex_; @return how the action goal ended in it, if it did.
  ActionEnd step(double dt);
  /// After a sub-step of dt: counts (and reports) a new collision with a wall or with one of the scenario's
  /// obstacles. Under mutex_.
  void countCollisions(double dt);
  /// The route an emulated move_base drives to goal: a global plan on the ground truth's tiles (A*SPT),
  /// ending at the goal itself; empty when there is none.
  std::vector<Eigen::Vector2d> planRoute(const Eigen::Vector2d& goal) const;
  /// Whether the disc (90 % of the radius) at p meets a blocked pixel of the ground truth.
  bool discBlocked(const Eigen::Vector2d& p) const;
  void publishScan(const ros::Time& now);
  void publishTf(const ros::Time& now);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onActionGoal();
  void onActionPreempt();
  ros::Time simNow() const;
  /// The scenario's obstacles as markers (~obstacle_markers): discs as cylinders, furniture as boxes.
  void publishObstacles(const ObstacleSnapshot& obstacles, const ros::Time& now);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  SimulatedRobotParams params_;
  GroundTruth truth_;
  std::unique_ptr<mapping::SimulatedLaser> laser_;

  ros::Publisher scan_pub_, clock_pub_, truth_pub_, collisions_pub_;
  ros::Publisher obstacle_collisions_pub_, obstacle_markers_pub_;  //!< with ~obstacles only
  ros::Publisher robot_obstacle_collisions_pub_;  //!< those of obstacle_collisions_pub_ the robot drove into
  ros::Subscriber goal_sub_;
  tf2_ros::TransformBroadcaster tf_pub_;
  tf2_ros::StaticTransformBroadcaster static_tf_pub_;
  std::unique_ptr<actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>> action_;

  std::mutex mutex_;                 //!< protects the pose, the goal and the action state
  Eigen::Vector3d pose_{ 0, 0, 0 };  //!< x, y, yaw
  std::optional<Eigen::Vector2d> goal_;
  std::vector<Eigen::Vector2d> route_;    //!< points still to drive to; the last is goal_
  std::unique_ptr<CoverageModel> known_;  //!< the ground truth as tiles, for the emulated move_base's plans
  std::unique_ptr<BacktrackingPlanner> route_planner_;
  bool action_active_ = false;
  double v_ = 0.0;                  //!< forward speed [m/s]
  std::uint64_t action_goals_ = 0;  //!< action goals received
  std::optional<double> abort_in_;  //!< [s] until the current action goal is aborted
  std::string abort_reason_;
  std::uint32_t collisions_ = 0;
  bool in_collision_ = false;
  // ~obstacles: the scenario, its clock (simulated seconds since the start), collisions with it.
  Scenario scenario_;
  ScenarioMotion people_;  //!< the scenario's obstacles now (discs that yield wait for the robot)
  double scenario_time_ = 0.0;
  std::uint32_t obstacle_collisions_ = 0;
  std::uint32_t robot_obstacle_collisions_ = 0;  //!< of those: the robot moved into the obstacle
  bool in_obstacle_ = false;

  ros::Time sim_time_;
  double since_scan_ = 1e9;
  std::atomic<bool> running_{ true };
  std::thread thread_;
};

}  // namespace online_coverage
