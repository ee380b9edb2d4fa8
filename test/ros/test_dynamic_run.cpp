// rostest node for a changing world: follows a simulated coverage with moving obstacles
// (demo.launch obstacles:=SCENARIO) to completion and checks that nothing was hit and nothing left out.
// Collisions: none with a wall, none that the robot drove into a moving obstacle (the simulated robot's
// ~robot_obstacle_collisions); ~max_struck (-1: any) bounds the others, where a person walked into the robot
// standing (the scenario's people walk blindly on: they do not avoid the robot, and it does not get out of their way).
// Parameters: ~map (the simulated world), ~robot_radius (0.1), ~timeout (wall seconds, 300),
// ~min_stops (1: the obstacles must have stood in the robot's way at least this often, so that the test
// cannot pass with a scenario that never meets the robot), ~max_blocked (0: tiles reported blocked at the end).
#include "ros_test_support.h"

#include <online_coverage/CoverageStatus.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/reachability.h>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>

#include <string>

namespace oc = online_coverage;
using testing_ros::waitFor;

class DynamicRunTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ros::NodeHandle pnh("~");
    ASSERT_TRUE(pnh.getParam("map", map_)) << "~map is required";
    pnh.param("robot_radius", robot_radius_, 0.1);
    pnh.param("timeout", timeout_, 300.0);
    pnh.param("min_stops", min_stops_, 1);
    pnh.param("max_blocked", max_blocked_, 0);
    pnh.param("max_struck", max_struck_, -1);
    status_sub_ =
        nh_.subscribe<oc::CoverageStatus>("/coverage/status", 10, [this](const oc::CoverageStatus::ConstPtr& s) {
          status_ = s;
          if (s->state != last_state_)
            ROS_INFO_STREAM("t = " << ros::Time::now().toSec() << " s: " << s->state << ", covered " << s->covered_tiles
                                   << ", blocked " << s->blocked_tiles << ", stops " << s->obstacle_stops
                                   << ", replans " << s->obstacle_replans);
          last_state_ = s->state;
        });
    walls_sub_ = nh_.subscribe<std_msgs::UInt32>(
        "/simulated_robot/collisions", 1, [this](const std_msgs::UInt32::ConstPtr& c) { wall_collisions_ = c->data; });
    obstacles_sub_ = nh_.subscribe<std_msgs::UInt32>("/simulated_robot/obstacle_collisions", 1,
                                                     [this](const std_msgs::UInt32::ConstPtr& c) {
                                                       obstacle_collisions_ = c->data;
                                                       obstacle_collisions_seen_ = true;
                                                     });
    robot_fault_sub_ = nh_.subscribe<std_msgs::UInt32>(
        "/simulated_robot/robot_obstacle_collisions", 1,
        [this](const std_msgs::UInt32::ConstPtr& c) { robot_fault_collisions_ = c->data; });
  }

  ros::NodeHandle nh_;
  std::string map_, last_state_;
  double robot_radius_ = 0.1, timeout_ = 300.0;
  int min_stops_ = 1, max_blocked_ = 0, max_struck_ = -1;
  ros::Subscriber status_sub_, walls_sub_, obstacles_sub_, robot_fault_sub_;
  oc::CoverageStatus::ConstPtr status_;
  std::uint32_t wall_collisions_ = 0, obstacle_collisions_ = 0, robot_fault_collisions_ = 0;
  bool obstacle_collisions_seen_ = false;
};

TEST_F(DynamicRunTest, CompletesWithoutCollisionAndCoversEveryFreeTile)
{
  // The simulated robot latches its obstacle collision count (0) when it has obstacles: it must have them.
  ASSERT_TRUE(waitFor([&] { return obstacle_collisions_seen_; }, 30.0))
      << "no /simulated_robot/obstacle_collisions: the simulated robot runs without ~obstacles";
  ASSERT_TRUE(waitFor([&] { return status_ && status_->state == online_coverage::CoverageStatus::COMPLETE; }, timeout_))
      << "coverage not complete within " << timeout_ << " s; last state "
      << (status_
              ? status_->state + ", covered " + std::to_string(status_->covered_tiles) + " of " +
                    std::to_string(status_->known_reachable_tiles) + ", stops " +
                    std::to_string(status_->obstacle_stops) + ", replans " + std::to_string(status_->obstacle_replans)
              : std::string("none"));
  waitFor([] { return false; }, 1.0);  // the collision counters latched last
  const oc::GroundTruth truth = oc::loadGroundTruth(map_, robot_radius_);
  std::size_t reachable = 0;
  for (auto r : oc::reachableFrom(truth, oc::defaultStart(truth)))
    reachable += r;
  ROS_INFO_STREAM("complete after " << status_->execution_seconds << " s: " << status_->covered_tiles << " covered of "
                                    << reachable << " free, " << status_->blocked_tiles << " blocked, "
                                    << status_->unreachable_tiles << " unreachable, " << status_->obstacle_stops
                                    << " stops, " << status_->obstacle_replans << " replans, " << obstacle_collisions_
                                    << " obstacle collisions (" << robot_fault_collisions_
                                    << " driven into by the robot), " << wall_collisions_ << " wall collisions");
  EXPECT_EQ(robot_fault_collisions_, 0u) << "the robot drove into a moving obstacle";
  if (max_struck_ >= 0)
  {
    EXPECT_LE(obstacle_collisions_ - robot_fault_collisions_, static_cast<std::uint32_t>(max_struck_))
        << "a moving obstacle walked into the standing robot";
  }
  EXPECT_EQ(wall_collisions_, 0u) << "the robot collided with a wall";
  EXPECT_GE(status_->obstacle_stops, static_cast<std::uint32_t>(min_stops_))
      << "the obstacles never stood in the robot's way: the scenario does not test the adaptation";
  EXPECT_LE(status_->blocked_tiles, static_cast<std::uint32_t>(max_blocked_));
  EXPECT_EQ(status_->unreachable_tiles, 0u);
  // Every tile free in the static map and reachable from the start is covered (the obstacles walked on).
  EXPECT_EQ(status_->covered_tiles + status_->unreachable_tiles, status_->known_reachable_tiles);
  EXPECT_EQ(status_->covered_tiles, reachable) << "covered tiles against the static map's reachable tiles";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_dynamic_run");
  return RUN_ALL_TESTS();
}
