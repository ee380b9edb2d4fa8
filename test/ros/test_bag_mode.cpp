// rostest node: bag replay in passive mode builds a tile map and a plan preview from the shipped bag.
// Parameters: ~timeout (wall seconds, 60), ~min_free (tiles), ~min_obstacles (tiles).
#include <online_coverage/CoverageStatus.h>

#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

TEST(BagMode, BuildsTilesAndAPlanWithoutGoals)
{
  ros::NodeHandle nh, pnh("~");
  const double timeout = pnh.param("timeout", 60.0);
  const int min_free = pnh.param("min_free", 20);
  const int min_obstacles = pnh.param("min_obstacles", 20);
  online_coverage::CoverageStatus::ConstPtr status;
  nav_msgs::OccupancyGrid::ConstPtr tiles;
  int goals = 0;
  auto s1 = nh.subscribe<online_coverage::CoverageStatus>(
      "/coverage/status", 10, [&](const online_coverage::CoverageStatus::ConstPtr& s) { status = s; });
  auto s2 = nh.subscribe<nav_msgs::OccupancyGrid>("/coverage/tiles", 1,
                                                  [&](const nav_msgs::OccupancyGrid::ConstPtr& g) { tiles = g; });
  auto s3 = nh.subscribe<geometry_msgs::PoseStamped>("/coverage/goal", 10,
                                                     [&](const geometry_msgs::PoseStamped::ConstPtr&) { ++goals; });
  auto counts = [&](int value) {
    int n = 0;
    if (tiles)
      for (auto v : tiles->data)
        n += v == value;
    return n;
  };
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    ros::spinOnce();
    if (status && status->state == online_coverage::CoverageStatus::PASSIVE && status->regions >= 1 &&
        counts(0) + counts(30) >= min_free && counts(100) >= min_obstacles)
      break;
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_TRUE(status) << "no /coverage/status";
  ASSERT_TRUE(tiles) << "no /coverage/tiles";
  EXPECT_EQ(status->state, online_coverage::CoverageStatus::PASSIVE);
  EXPECT_TRUE(status->preview) << "a passive run's status must say it is a plan preview";
  EXPECT_GT(status->scans_inserted, 0u);
  EXPECT_GE(status->regions, 1u) << "no plan preview";
  EXPECT_GE(counts(0) + counts(30), min_free) << "too few free tiles mapped from the bag";
  EXPECT_GE(counts(100), min_obstacles) << "too few obstacle tiles mapped from the bag";
  EXPECT_EQ(goals, 0) << "passive mode published goals";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bag_mode");
  return RUN_ALL_TESTS();
}
