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

/// The executor's run of the static world (maps/scenarios/static.yaml) on `map` with TWPS: its "dynamic" object.
nlohmann::json staticRun(const std::string& map, const TempDir& dir)
{
  const std::string json = dir.path().string() + "/run.json";
  std::string err;
  EXPECT_EQ(run("--dynamic " + std::string(TEST_DATA_DIR) + "/../../maps/scenarios/static.yaml --map " + map +
                    " --planner TWPS --quiet --json " + json,
                err),
            0)
      << err;
  const nlohmann::json runs = nlohmann::json::parse(readText(json));
  EXPECT_EQ(runs.size(), 1u);
  return runs.at(0)["dynamic"];
}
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

TEST(DynamicBench, WallTilesSeenFreeFromAfarDoNotKeepAStaticRunGoingForever)
{
  // With the laser's default 360 beams the executor's static run on map6 (TWPS) reached the 20000 s limit with every
  // free tile covered: wall tiles seen free from afar (grazing beams clear their voxels, ~clear_obstacles on) and as
  // obstacles from next to them kept sending the robot back (regions 111 -> 200+, 7456 m). Each such tile is now given
  // up after max_vanished arrivals (2): 2372.6 s, 715 m.
  TempDir dir("oc_dynamic_bench_vanished");
  const nlohmann::json d = staticRun(std::string(TEST_DATA_DIR) + "/../../maps/map6.yaml", dir);
  EXPECT_TRUE(d["complete"].get<bool>());
  EXPECT_EQ(d["covered_tiles"], d["static_free_tiles"]);
  EXPECT_EQ(d["covered_wall_tiles"].get<int>(), 0);
  EXPECT_GE(d["vanished_given_up"].get<int>(), 1) << "the reproduction: tiles that vanished on arrival";
  EXPECT_LT(d["sim_seconds"].get<double>(), 5000.0);  // simulated time, deterministic (was the 20000 s limit)
}

TEST(DynamicBench, ATileBlockedToReplanDoesNotEndTheCoverageWithFreeTilesBehindIt)
{
  // fcpp_basement (nobleo's full_coverage_path_planner map): a return in a doorway stopped the robot; after the wait
  // the doorway's covered tile was marked blocked to replan, the replan found no way to the free tiles behind it (the
  // engine dropped their backtracking points), and the coverage completed with 6626 of 6762 tiles covered. The tile
  // is given back and the dropped points reconsidered before completion now: 6762.
  TempDir dir("oc_dynamic_bench_borrowed");
  const nlohmann::json d = staticRun(std::string(TEST_DATA_DIR) + "/fcpp_basement.yaml", dir);
  EXPECT_TRUE(d["complete"].get<bool>());
  EXPECT_GE(d["borrowed_tiles"].get<int>(), 1) << "the reproduction: a tile was marked blocked to replan";
  EXPECT_EQ(d["covered_tiles"], d["static_free_tiles"]);
  EXPECT_EQ(d["covered_wall_tiles"].get<int>(), 0);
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
