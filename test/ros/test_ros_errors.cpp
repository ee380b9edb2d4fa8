// rostest node: an unknown planner name fails with a message listing the available plugins; the
// plugin description is found by rospack; bad parameters are named. The executables are run by path
// (COVERAGE_NODE, SIMULATED_ROBOT_NODE), not through rosrun, which walks the whole package folder.
#include <online_coverage/core/run_state.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <ros/ros.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <cstdio>
#include <memory>
#include <string>

namespace
{
struct Output
{
  int status;
  std::string text;
};

/// Runs a command line, its stderr with its stdout.
Output run(const std::string& cmd)
{
  using online_coverage::testing_support::Stderr;
  const auto r = online_coverage::testing_support::runCommand(cmd, Stderr::kMerge);
  return { r.exit_code, r.out };
}

}  // namespace

TEST(RosErrors, UnknownPlannerListsTheAvailableOnes)
{
  const Output o = run(std::string("timeout 60 ") + COVERAGE_NODE +
                       " __name:=bad_planner "
                       "_backtracking_planner:=online_coverage/NoSuchPlanner");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("online_coverage/NoSuchPlanner"), std::string::npos) << o.text;
  for (const char* name :
       { "online_coverage/AStar", "online_coverage/AStarSPT", "online_coverage/DStarLite", "online_coverage/TWPS" })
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
  // A nested name (octomap_server's sensor model) is named whole, with its value.
  o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_hit _sensor_model/hit:=0.45");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("~sensor_model/hit = 0.450000"), std::string::npos) << o.text;
  o = run(std::string("timeout 60 ") + SIMULATED_ROBOT_NODE + " __name:=bad_map _map:=/nonexistent/world.yaml");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("/nonexistent/world.yaml"), std::string::npos) << o.text;
}

/// A small valid run state on the fixed grid the test gives the node (50 x 50 m from (-25, -25), 0.2 m tiles;
/// the nodelet's default grid grows and takes any saved grid).
online_coverage::RunState defaultGridState(int cols = 250)
{
  online_coverage::RunState s;
  s.map = "test";
  s.planner = "online_coverage/TWPS";
  s.cols = cols;
  s.rows = 250;
  s.origin = { -25.0, -25.0 };
  s.tile_size = 0.2;
  s.tiles.assign(static_cast<std::size_t>(cols) * 250, online_coverage::TileState::kUnknown);
  s.tiles[static_cast<std::size_t>(125) * cols + 50] = online_coverage::TileState::kCovered;
  s.start = { 50, 125 };
  s.progress.robot = s.start;
  s.progress.regions.push_back({ 1, s.start, s.start, { s.start } });
  return s;
}

std::string readAll(const std::string& path)
{
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(RosErrors, ResumeFromABadStateIsNamedAndTheFileIsKept)
{
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("test_ros_errors_resume_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // A fixed grid (lists cannot be given as _name:= arguments): the saved grid must match it.
  ros::NodeHandle nh;
  nh.setParam("/resume_check/grid_origin", std::vector<double>{ -25.0, -25.0 });
  nh.setParam("/resume_check/grid_size", std::vector<double>{ 50.0, 50.0 });
  const std::string node = std::string("timeout 60 ") + COVERAGE_NODE + " __name:=resume_check _autosave_period:=0.5 ";

  // Another grid: 100 x 250 tiles where the parameters give 250 x 250.
  const online_coverage::RunState other = defaultGridState(100);
  const std::string other_dir = (dir / "other_grid").string();
  online_coverage::saveRunState(other_dir, other);
  const std::string other_text = readAll(other_dir + "/state.json");
  Output o = run(node + "_resume_from:=" + other_dir);
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find(other_dir + "/state.json: the saved grid has 100 x 250 tiles, the parameters give 250 x 250"),
            std::string::npos)
      << o.text;
  EXPECT_EQ(readAll(other_dir + "/state.json"), other_text);

  // The right grid in another frame.
  const std::string good_dir = (dir / "good").string();
  online_coverage::saveRunState(good_dir, defaultGridState());
  o = run(node + "_resume_from:=" + good_dir + " _map_frame:=odom");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("frame 'map', the parameters use 'odom'"), std::string::npos) << o.text;

  // Truncated, and of another version.
  const std::string text = readAll(good_dir + "/state.json");
  std::ofstream(good_dir + "/state.json", std::ios::trunc) << text.substr(0, text.size() / 2);
  o = run(node + "_resume_from:=" + good_dir);
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find(good_dir + "/state.json: truncated"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("the file is left as it is"), std::string::npos) << o.text;
  EXPECT_EQ(readAll(good_dir + "/state.json"), text.substr(0, text.size() / 2));
  std::string v2 = text;
  v2.replace(v2.find("\"version\": 1"), 12, "\"version\": 7");
  std::ofstream(good_dir + "/state.json", std::ios::trunc) << v2;
  o = run(node + "_resume_from:=" + good_dir + "/state.json");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("run state version 7, this build reads version 1 only"), std::string::npos) << o.text;
  EXPECT_EQ(readAll(good_dir + "/state.json"), v2);
  fs::remove_all(dir);
}

TEST(RosErrors, WronglyTypedParameterIsAnErrorAndAMisspeltOneIsNamed)
{
  Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=typed _robot_radius:=abc");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("robot_radius"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("abc"), std::string::npos) << o.text;
  o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=scalar_grid _grid_size:=0");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("grid_size"), std::string::npos) << o.text;
  // A misspelt name runs with the defaults, but says so (the node runs on: stopped by the timeout); so does a
  // misspelt nested one, named whole. The sensor model set beside them is the OctoMap's (its start line; SIGINT,
  // a clean shutdown, so that the node's buffered stdout reaches the pipe).
  o = run(std::string("timeout -s INT 8 ") + COVERAGE_NODE +
          " __name:=misspelt _robt_radius:=0.2 _sensor_model/hti:=0.6 _sensor_model/hit:=0.6 _hit_offset:=0.025");
  EXPECT_NE(o.text.find("robt_radius"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("unknown parameter /misspelt/sensor_model/hti"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("sensor model hit 0.6, miss 0.4,"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("hit offset 0.025 m"), std::string::npos) << o.text;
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

TEST(RosErrors, BadCoveragePolygonsAndObstacleRulesAreNamed)
{
  // Two vertices, a bow tie, a flat list: one error each, naming ~coverage_polygon.
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "'_coverage_polygon:=[[0, 0], [1, 0]]'", "at least 3 vertices, not 2" },
    { "'_coverage_polygon:=[[0, 0], [1, 1], [1, 0], [0, 1]]'", "is not simple" },
    { "'_coverage_polygon:=[0, 0, 1, 0, 1, 1]'", "vertex 0 is not [x, y]" },
    { "'_coverage_polygon:=[[0, 0], [1, x]]'", "expected a list of [x, y] lists" },
  };
  for (const auto& c : cases)
  {
    const Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_polygon " + c.first);
    EXPECT_EQ(o.status, 1) << c.first << ": " << o.text;
    EXPECT_NE(o.text.find("coverage_polygon"), std::string::npos) << o.text;
    EXPECT_NE(o.text.find(c.second), std::string::npos) << o.text;
  }
  const Output o = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_rule _obstacle_rule:=middle");
  EXPECT_EQ(o.status, 1) << o.text;
  EXPECT_NE(o.text.find("obstacle_rule = 'middle'"), std::string::npos) << o.text;
  const Output r = run(std::string("timeout 60 ") + COVERAGE_NODE + " __name:=bad_res _octomap_resolution:=-0.05");
  EXPECT_EQ(r.status, 1) << r.text;
  EXPECT_NE(r.text.find("octomap_resolution"), std::string::npos) << r.text;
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
