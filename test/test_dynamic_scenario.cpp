// A changing world: the scenario format (moving discs, furniture), its motion as a function of time, and its errors.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/scenario.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace oc = online_coverage;

namespace
{
/// 12 x 6 tiles of 0.2 m with a wall down the middle (column 6) open at the top row only.
oc::GroundTruth walledRoom()
{
  return oc::groundTruthFromAscii({
      "##############",
      "#............#",
      "#......#.....#",
      "#......#.....#",
      "#......#.....#",
      "#......#.....#",
      "#......#.....#",
      "##############",
  });
}

oc::Scenario parse(const std::string& text, const oc::GroundTruth& truth)
{
  return oc::parseScenario(YAML::Load(text), "test.yaml", truth);
}

/// The error message of parsing `text`, or "" when it parses.
std::string errorOf(const std::string& text, const oc::GroundTruth& truth)
{
  try
  {
    parse(text, truth);
  }
  catch (const oc::ScenarioError& e)
  {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, DiscWalksItsClosedPolylineAsAFunctionOfTime)
{
  const oc::GroundTruth truth = walledRoom();
  const oc::Scenario s = parse(R"(
obstacles:
  - name: p
    type: disc
    radius: 0.1
    speed: 0.5
    start_time: 2
    waypoints: [[0.5, 0.5], [1.0, 0.5], [1.0, 1.0]]
)",
                               truth);
  ASSERT_EQ(s.discs.size(), 1u);
  const oc::MovingDisc& d = s.discs[0];
  EXPECT_NEAR(d.loopLength(), 0.5 + 0.5 + std::sqrt(0.5), 1e-12);
  EXPECT_TRUE(d.position(0.0).isApprox(Eigen::Vector2d(0.5, 0.5)));  // waits for its start time
  EXPECT_TRUE(d.position(2.0).isApprox(Eigen::Vector2d(0.5, 0.5)));
  EXPECT_TRUE(d.position(2.5).isApprox(Eigen::Vector2d(0.75, 0.5)));
  EXPECT_TRUE(d.position(3.5).isApprox(Eigen::Vector2d(1.0, 0.75)));
  // Closed: after one loop it is back at the start, and the closing leg goes straight back.
  const double loop = d.loopLength() / d.speed;
  EXPECT_TRUE(d.position(2.0 + loop).isApprox(Eigen::Vector2d(0.5, 0.5), 1e-9));
  EXPECT_TRUE(d.position(2.0 + loop - 0.5 * std::sqrt(0.5) / 0.5).isApprox(Eigen::Vector2d(0.75, 0.75), 1e-9));
  // Pure: the same time gives the same position, in any order of queries.
  EXPECT_EQ(d.position(17.3), d.position(17.3));
  const oc::ObstacleSnapshot snap = s.snapshot(2.5);
  ASSERT_EQ(snap.discs.size(), 1u);
  EXPECT_TRUE(snap.discs[0].center.isApprox(Eigen::Vector2d(0.75, 0.5)));
}

TEST(Scenario, FurnitureAppearsAndDisappearsAtItsTimes)
{
  const oc::GroundTruth truth = walledRoom();
  const oc::Scenario s = parse(R"(
obstacles:
  - {name: chair, type: box, min: [0.4, 0.4], max: [0.6, 0.6], appear_at: 10, disappear_at: 20}
  - {name: door, type: box, min: [1.4, 0.2], max: [1.6, 1.2], disappear_at: 300}
)",
                               truth);
  ASSERT_EQ(s.furniture.size(), 2u);
  EXPECT_EQ(s.snapshot(0).boxes.size(), 1u);  // only the door
  EXPECT_EQ(s.snapshot(10).boxes.size(), 2u);
  EXPECT_EQ(s.snapshot(19.99).boxes.size(), 2u);
  EXPECT_EQ(s.snapshot(20).boxes.size(), 1u);
  EXPECT_TRUE(s.snapshot(300).empty());
  EXPECT_TRUE(s.snapshot(15).contains({ 0.5, 0.5 }));
  EXPECT_FALSE(s.snapshot(25).contains({ 0.5, 0.5 }));
}

TEST(Scenario, RaysHitDiscsAndBoxesAtTheirSurface)
{
  oc::ObstacleSnapshot s;
  s.discs.push_back({ { 2.0, 0.0 }, 0.5, 0 });
  s.boxes.push_back({ { -3.0, -1.0 }, { -2.0, 1.0 }, 0 });
  EXPECT_NEAR(s.castRay(0, 0, 0.0, 10.0), 1.5, 1e-12);
  EXPECT_NEAR(s.castRay(0, 0, M_PI, 10.0), 2.0, 1e-12);
  EXPECT_TRUE(std::isinf(s.castRay(0, 0, M_PI / 2, 10.0)));
  EXPECT_TRUE(std::isinf(s.castRay(0, 0, 0.0, 1.0)));  // beyond the range
  EXPECT_EQ(s.castRay(2.0, 0.1, 1.0, 10.0), 0.0);      // inside
  // Tangent-ish ray misses, a ray just inside hits.
  EXPECT_TRUE(std::isinf(s.castRay(0, 0.51, 0.0, 10.0)));
  EXPECT_TRUE(std::isfinite(s.castRay(0, 0.49, 0.0, 10.0)));
  int which = 0;
  EXPECT_TRUE(s.overlapsDisc({ 1.45, 0.0 }, 0.1, 0.0, &which));
  EXPECT_EQ(which, 1);
  EXPECT_FALSE(s.overlapsDisc({ 1.35, 0.0 }, 0.1, 0.0));
  EXPECT_TRUE(s.overlapsDisc({ -1.95, 0.0 }, 0.1, 0.0, &which));
  EXPECT_EQ(which, -1);
}

TEST(Scenario, AYieldingDiscWaitsForTheRobotTurnsBackAndWalksOnWhenItHasPassed)
{
  const oc::GroundTruth truth = walledRoom();
  // A person walking to and fro along y = 0.5 between x = 0.35 and 1.2 m; the robot (radius 0.1 m) stands in
  // its path at x = 0.9 m for 4 s, then stands aside (y = 1.3 m) for 4 s.
  struct Seen
  {
    double min_distance = 1e9, max_x_before = 0.0, max_x_after = 0.0;
    int standing_steps = 0;
    bool same_as_pure = true;
    double waited = 0.0;
    int turns = 0;
  };
  const auto run = [&](bool yields) {
    const oc::Scenario s =
        parse(std::string("obstacles:\n  - {name: p, type: disc, radius: 0.1, speed: 0.5, yields: ") +
                  (yields ? "true" : "false") + ", waypoints: [[0.35, 0.5], [1.2, 0.5]]}\n",
              truth);
    EXPECT_EQ(s.discs[0].yields, yields);
    oc::ScenarioMotion motion(s);
    Seen seen;
    for (int k = 1; k <= 800; ++k)
    {
      const double t = 0.01 * k;
      const Eigen::Vector2d robot = t <= 4.0 ? Eigen::Vector2d(0.9, 0.5) : Eigen::Vector2d(0.9, 1.3);
      motion.advance(t, robot, 0.1);
      const Eigen::Vector2d c = motion.snapshot().discs.at(0).center;
      seen.same_as_pure = seen.same_as_pure && c == s.snapshot(t).discs.at(0).center;
      if (t <= 4.0)
      {
        seen.min_distance = std::min(seen.min_distance, (c - robot).norm());
        seen.max_x_before = std::max(seen.max_x_before, c.x());
        seen.standing_steps += motion.velocity(0).norm() == 0.0 ? 1 : 0;
      }
      else
        seen.max_x_after = std::max(seen.max_x_after, c.x());
    }
    seen.waited = motion.waited(0);
    seen.turns = motion.turns(0);
    return seen;
  };
  const Seen yielding = run(true);
  // It never comes closer than the two radii and the margin: it stops in front of the robot, waits, turns back
  // (so that neither waits for the other for good), and walks past once the robot has stepped aside.
  EXPECT_GE(yielding.min_distance, 0.2 + oc::ScenarioMotion::kYieldMargin - 1e-9);
  EXPECT_LT(yielding.max_x_before, 0.9 - 0.2);
  EXPECT_GE(yielding.standing_steps, 150);
  EXPECT_GE(yielding.waited, oc::ScenarioMotion::kTurnBackAfter - 1e-9);
  EXPECT_GE(yielding.turns, 1);
  EXPECT_GT(yielding.max_x_after, 1.19);
  EXPECT_FALSE(yielding.same_as_pure);
  // The same person walking blindly walks into the robot, and is the pure function of time.
  const Seen blind = run(false);
  EXPECT_LT(blind.min_distance, 0.2);
  EXPECT_EQ(blind.waited, 0.0);
  EXPECT_EQ(blind.turns, 0);
  EXPECT_TRUE(blind.same_as_pure);
}

TEST(Scenario, BadInputNamesTheFileTheEntryAndTheField)
{
  const oc::GroundTruth truth = walledRoom();
  // A missing field.
  std::string e = errorOf(R"(
obstacles:
  - {name: ok, type: box, min: [0.4, 0.4], max: [0.6, 0.6]}
  - {name: person, type: disc, speed: 0.5, waypoints: [[0.5, 0.5]]}
)",
                          truth);
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("obstacles[1] (person)"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'radius'"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  // yields that is not a boolean.
  e = errorOf(
      "obstacles:\n  - {name: p, type: disc, radius: 0.1, speed: 0.5, yields: maybe, waypoints: [[0.5, 0.5]]}\n",
      truth);
  EXPECT_NE(e.find("obstacles[0] (p)"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'yields'"), std::string::npos) << e;
  EXPECT_NE(e.find("true or false"), std::string::npos) << e;
  // A negative speed.
  e = errorOf("obstacles:\n  - {type: disc, radius: 0.1, speed: -1, waypoints: [[0.5, 0.5]]}\n", truth);
  EXPECT_NE(e.find("obstacles[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'speed'"), std::string::npos) << e;
  EXPECT_NE(e.find("negative"), std::string::npos) << e;
  // A start inside a wall (column 7 is the wall: x in [1.4, 1.6)).
  e = errorOf("obstacles:\n  - {name: p, type: disc, radius: 0.1, speed: 1, waypoints: [[1.5, 0.6], [0.5, 0.6]]}\n",
              truth);
  EXPECT_NE(e.find("obstacles[0] (p)"), std::string::npos) << e;
  EXPECT_NE(e.find("field 'waypoints[0]'"), std::string::npos) << e;
  EXPECT_NE(e.find("wall"), std::string::npos) << e;
  // A disc whose centre is free but whose radius reaches into the wall.
  e = errorOf("obstacles:\n  - {type: disc, radius: 0.15, speed: 1, waypoints: [[1.3, 0.6]]}\n", truth);
  EXPECT_NE(e.find("field 'waypoints[0]'"), std::string::npos) << e;
  // A path through the wall, both ends free: rejected by its leg.
  e = errorOf("obstacles:\n  - {type: disc, radius: 0.05, speed: 1, waypoints: [[0.5, 0.6], [2.2, 0.6]]}\n", truth);
  EXPECT_NE(e.find("field 'waypoints'"), std::string::npos) << e;
  EXPECT_NE(e.find("crosses a wall"), std::string::npos) << e;
  // The same two ends through the gap at the top are fine.
  EXPECT_EQ(errorOf("obstacles:\n  - {type: disc, radius: 0.05, speed: 1, waypoints: [[0.5, 0.6], [0.5, 1.3], "
                    "[2.2, 1.3], [2.2, 0.6], [2.2, 1.3], [0.5, 1.3]]}\n",
                    truth),
            "");
  // The closing leg counts too.
  e = errorOf(
      "obstacles:\n  - {type: disc, radius: 0.05, speed: 1, waypoints: [[0.5, 0.6], [0.5, 1.3], "
      "[2.2, 1.3], [2.2, 0.6]]}\n",
      truth);
  EXPECT_NE(e.find("closing the loop"), std::string::npos) << e;
  // Other bad values.
  EXPECT_NE(errorOf("obstacles:\n  - {type: disc, radius: 0.1, speed: x, waypoints: [[0.5, 0.5]]}\n", truth)
                .find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf("obstacles:\n  - {type: table}\n", truth).find("field 'type'"), std::string::npos);
  EXPECT_NE(errorOf("obstacles:\n  - {type: box, min: [0.6, 0.6], max: [0.4, 0.8]}\n", truth).find("field 'max'"),
            std::string::npos);
  EXPECT_NE(
      errorOf("obstacles:\n  - {type: box, min: [0.4, 0.4], max: [0.6, 0.6], appear_at: 5, disappear_at: 5}\n", truth)
          .find("field 'disappear_at'"),
      std::string::npos);
  EXPECT_NE(errorOf("obstacles:\n  - {type: disc, radius: 0.1, speed: 1, waypoints: [[50, 0.5]]}\n", truth)
                .find("outside the map"),
            std::string::npos);
  EXPECT_NE(errorOf("nothing: 1\n", truth).find("field 'obstacles': missing"), std::string::npos);
  // An unreadable file.
  try
  {
    oc::loadScenario("/nonexistent/scenario.yaml", truth);
    FAIL() << "no error";
  }
  catch (const oc::ScenarioError& err)
  {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
}

TEST(Scenario, RandomWalkIsSeededAndNeverCrossesAWall)
{
  const oc::GroundTruth truth = walledRoom();
  const std::string text = R"(
duration: 200
obstacles:
  - {type: disc, radius: 0.08, speed: 0.5, random_walk: {start: [0.5, 0.5], seed: SEED, leg: [0.2, 1.0]}}
)";
  auto with = [&](const std::string& seed) {
    std::string t = text;
    t.replace(t.find("SEED"), 4, seed);
    return parse(t, truth);
  };
  const oc::Scenario a = with("3"), b = with("3"), c = with("4");
  ASSERT_EQ(a.discs.size(), 1u);
  const oc::MovingDisc& d = a.discs[0];
  EXPECT_TRUE(d.random_walk);
  EXPECT_GT(d.waypoints.size(), 20u);
  EXPECT_EQ(d.waypoints, b.discs[0].waypoints);
  EXPECT_NE(d.waypoints, c.discs[0].waypoints);
  EXPECT_GE(d.loopLength(), 2.0 * 0.5 * 200.0 - 1e-9);  // forth for the duration, then back
  for (std::size_t k = 0; k < d.waypoints.size(); ++k)
    EXPECT_TRUE(oc::sweepClearOfWalls(truth, d.waypoints[k], d.waypoints[(k + 1) % d.waypoints.size()], d.radius))
        << "leg " << k;
  // Sampled positions are never in a wall either.
  for (double t = 0.0; t < 400.0; t += 0.37)
    EXPECT_TRUE(oc::discClearOfWalls(truth, d.position(t), d.radius)) << "t = " << t;
}

TEST(Scenario, ThePackagesScenariosLoadOnTheirMaps)
{
  std::size_t loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MAPS_DIR) + "/scenarios"))
  {
    if (entry.path().extension() != ".yaml")
      continue;
    const std::string path = entry.path().string();
    const std::string map = oc::scenarioMapPath(path);
    if (map.empty())
    {
      // static.yaml: no map and no obstacles, a static world on the map given with --map.
      const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map1.yaml", 0.1);
      EXPECT_TRUE(oc::loadScenario(path, truth).empty()) << path << " names no map, so it must move nothing";
      continue;
    }
    const oc::GroundTruth truth = oc::loadGroundTruth(map, 0.1);
    const oc::Scenario s = oc::loadScenario(path, truth);
    EXPECT_FALSE(s.empty()) << path;
    for (const oc::MovingDisc& d : s.discs)
      for (double t = 0.0; t < 2000.0; t += 0.5)
        ASSERT_TRUE(oc::discClearOfWalls(truth, d.position(t), d.radius)) << path << " at t = " << t;
    ++loaded;
  }
  EXPECT_GE(loaded, 4u);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
