// coverage_bench --dynamic: the same scenario and seed give the same JSON; bad scenarios fail clearly.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "test_support.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace
{
using online_coverage::testing_support::readText;
using online_coverage::testing_support::TempDir;

/// Runs coverage_bench with args: its exit status, and its stderr in err.
int run(const std::string& args, std::string& err)
{
  const auto r = online_coverage::testing_support::runCommand(std::string(COVERAGE_BENCH) + " " + args);
  err = r.err;
  return r.exit_code;
}

const std::string kScenario = std::string(TEST_DATA_DIR) + "/../scenarios/room_crossing.yaml";
}  // namespace

TEST(DynamicBench, TheSameScenarioGivesTheSameJson)
{
  TempDir dir("oc_dynamic_bench_json");
  std::string err;
  const std::string a = dir.path().string() + "/a.json", b = dir.path().string() + "/b.json";
  ASSERT_EQ(run("--dynamic " + kScenario + " --planner TWPS --planner DStarLite --quiet --json " + a, err), 0) << err;
  ASSERT_EQ(run("--dynamic " + kScenario + " --planner TWPS --planner DStarLite --quiet --json " + b, err), 0) << err;
  const std::string ja = readText(a);
  EXPECT_EQ(ja, readText(b));
  const nlohmann::json runs = nlohmann::json::parse(ja);
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& r : runs)
  {
    SCOPED_TRACE(r["planner"].get<std::string>());
    const auto& d = r["dynamic"];
    EXPECT_TRUE(d["complete"].get<bool>());
    EXPECT_TRUE(r["static"]["complete"].get<bool>());
    EXPECT_EQ(r["static"]["covered_tiles"], r["static"]["static_free_tiles"]);
    // Every static-free tile is covered or reported blocked by an obstacle still there; none was hit.
    EXPECT_EQ(d["covered_tiles"].get<int>() + d["blocked_explained"].get<int>(), d["static_free_tiles"].get<int>());
    EXPECT_EQ(d["obstacle_collisions"], 0);
    EXPECT_EQ(d["wall_collisions"], 0);
    EXPECT_GE(d["obstacle_stops"].get<int>() + d["lane_waits"].get<int>(), 1);  // the person was in the way
  }
}

TEST(DynamicBench, ANoisyLaserWhileDrivingKeepsTheTilesAlongTheWalls)
{
  // The executor drives u_trap with a 10 Hz laser of 1 cm and 0.1 degree noise, ~clear_obstacles off (the
  // nodelet's defaults). Before the noise vote and the dense-rate confirmation the tiles in front of every wall
  // stayed obstacles (178 of 290 covered; the nodelet's rostest 162-189); now 276, and no wall tile is covered.
  TempDir dir("oc_dynamic_bench_noise");
  const std::string maps = std::string(TEST_DATA_DIR) + "/../../maps";
  const std::string base = "--dynamic " + maps + "/scenarios/static.yaml --map " + maps +
                           "/test/u_trap.yaml --planner TWPS --clear-obstacles 0 --noise 0.01 --angular-noise 0.1 "
                           "--seed 1 --quiet --json ";
  const auto covered = [&](const std::string& extra, const std::string& name) {
    std::string err;
    const std::string json = dir.path().string() + "/" + name;
    EXPECT_EQ(run(base + json + extra, err), 0) << err;
    const nlohmann::json runs = nlohmann::json::parse(readText(json));
    EXPECT_EQ(runs.size(), 1u);
    const auto& d = runs.at(0)["dynamic"];
    EXPECT_TRUE(d["complete"].get<bool>()) << name;
    EXPECT_EQ(d["covered_wall_tiles"].get<int>(), 0) << name;
    EXPECT_EQ(d["static_free_tiles"].get<int>(), 290);
    return d["covered_tiles"].get<int>();
  };
  EXPECT_LT(covered(" --noise-vote 0 --confirm-dense-scans 0", "before.json"), 200) << "the reproduction";
  EXPECT_GE(covered("", "now.json"), 270);
}

TEST(DynamicBench, BadScenariosGiveOneClearError)
{
  TempDir dir("oc_dynamic_bench_bad");
  const std::string map = std::string(TEST_DATA_DIR) + "/../../maps/test/empty_room.yaml";
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = dir.path().string() + "/" + name;
    std::ofstream(p) << "map: " << map << "\n" << text;
    return p;
  };
  std::string err;
  const std::string missing =
      write("missing.yaml", "obstacles:\n  - {name: p, type: disc, speed: 1, waypoints: [[1, 1]]}\n");
  EXPECT_EQ(run("--dynamic " + missing + " --planner TWPS", err), 2);
  EXPECT_NE(err.find(missing + ": obstacles[0] (p): field 'radius': missing"), std::string::npos) << err;
  const std::string wall =
      write("wall.yaml", "obstacles:\n  - {type: disc, radius: 0.1, speed: 1, waypoints: [[0.1, 1.0], [1, 1]]}\n");
  EXPECT_EQ(run("--dynamic " + wall + " --planner TWPS", err), 2);
  EXPECT_NE(err.find("obstacles[0]: field 'waypoints[0]'"), std::string::npos) << err;
  const std::string speed =
      write("speed.yaml", "obstacles:\n  - {type: disc, radius: 0.1, speed: -0.5, waypoints: [[1, 1]]}\n");
  EXPECT_EQ(run("--dynamic " + speed + " --planner TWPS", err), 2);
  EXPECT_NE(err.find("field 'speed'"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
