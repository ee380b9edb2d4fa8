// rostest node: an unknown planner name fails with a message listing the available plugins; the
// plugin description is found by rospack; bad parameters are named. The executables are run by path
// (COVERAGE_NODE, SIMULATED_ROBOT_NODE), not through rosrun, which walks the whole package folder.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <sys/wait.h>

namespace
{
struct Output
{
  int status;
  std::string text;
};

Output run(const std::string& cmd)
{
  std::array<char, 4096> buf{};
  std::string text;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p)
    return { -1, "" };
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0)
    text.append(buf.data(), n);
  const int rc = pclose(p);
  return { WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, text };
}

}  // namespace

TEST(RosErrors, UnknownPlannerListsTheAvailableOnes)
{
  const Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_planner "
                       "_backtracking_planner:=online_coverage/NoSuchPlanner");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("online_coverage/NoSuchPlanner"), std::string::npos) << o.text;
  for (const char* name : { "online_coverage/AStar", "online_coverage/AStarSPT", "online_coverage/DStarLite",
                            "online_coverage/TWPS" })
    EXPECT_NE(o.text.find(name), std::string::npos) << name << " not listed in: " << o.text;
}

TEST(RosErrors, BadParametersAreNamed)
{
  Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_radius _robot_radius:=-0.1");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("robot_radius"), std::string::npos) << o.text;
  o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_criterion _criterion:=eq7");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("eq7"), std::string::npos) << o.text;
  o = run(std::string("timeout 60 ") + SIMULATED_ROBOT_NODE + " __name:=bad_map _map:=/nonexistent/world.yaml");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("/nonexistent/world.yaml"), std::string::npos) << o.text;
}

TEST(RosErrors, BadExecutionParametersAreNamed)
{
  // A progress timeout <= 0, a goal tolerance < 0 or larger than a tile (0.2 m here), a negative abort_every.
  for (const char* arg : { "_progress_timeout:=0.0", "_progress_timeout:=-5.0" })
  {
    const Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_timeout " + arg);
    EXPECT_EQ(o.status, 1) << arg << ": " << o.text;
    EXPECT_NE(o.text.find("progress_timeout"), std::string::npos) << o.text;
  }
  for (const char* arg : { "_goal_tolerance:=-0.01", "_goal_tolerance:=0.3" })
  {
    const Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_tolerance " + arg);
    EXPECT_EQ(o.status, 1) << arg << ": " << o.text;
    EXPECT_NE(o.text.find("goal_tolerance"), std::string::npos) << o.text;
  }
  Output o = run(std::string("timeout 60 ") + SIMULATED_ROBOT_NODE +
                 " __name:=bad_abort _map:=" MAPS_DIR "/test/u_trap.yaml _abort_every:=-1");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("abort_every"), std::string::npos) << o.text;
  o = run(std::string("timeout 60 ") + SIMULATED_ROBOT_NODE +
          " __name:=bad_xy _map:=" MAPS_DIR "/test/u_trap.yaml _xy_goal_tolerance:=-0.1");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("xy_goal_tolerance"), std::string::npos) << o.text;
}

TEST(RosErrors, PluginDescriptionIsFound)
{
  const Output o = run("rospack plugins --attrib=plugin online_coverage");
  EXPECT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("planner_plugins.xml"), std::string::npos) << o.text;
  const Output n = run("rospack plugins --attrib=plugin nodelet");
  EXPECT_NE(n.text.find("nodelet_plugins.xml"), std::string::npos) << n.text;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_ros_errors");
  return RUN_ALL_TESTS();
}
