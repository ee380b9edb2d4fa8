// A changing world: the simulated laser sees the scenario's moving obstacles and furniture; the static path is
// unchanged.
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/scenario.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_scanner.h>
#include <online_coverage/mapping/laser_sensor.h>

#include <gtest/gtest.h>

#include <cmath>

namespace oc = online_coverage;
namespace m = online_coverage::mapping;

namespace
{
oc::GroundTruth room() { return oc::loadGroundTruth(std::string(MAPS_DIR) + "/test/empty_room.yaml", 0.1); }

m::LaserConfig fourBeams()
{
  m::LaserConfig c;
  c.beams = 4;  // -pi (west), -pi/2 (south), 0 (east), pi/2 (north)
  c.max_range = 8.0;
  return c;
}
}  // namespace

TEST(DynamicLaser, BeamsReadTheNearerOfWallAndObstacle)
{
  const oc::GroundTruth truth = room();
  m::SimulatedLaser laser(truth, fourBeams());
  const oc::Pose2D pose{ 1.0, 1.0, 0.0 };
  const m::LaserScan plain = laser.scan(pose);
  oc::ObstacleSnapshot none;
  const m::LaserScan same = laser.scan(pose, none);
  EXPECT_EQ(plain.ranges, same.ranges);  // an empty snapshot is the static map
  oc::ObstacleSnapshot s;
  s.discs.push_back({ { 1.8, 1.0 }, 0.2, 0 });           // east, surface at x = 1.6
  s.boxes.push_back({ { 0.9, 1.4 }, { 1.1, 1.5 }, 0 });  // north, surface at y = 1.4
  const m::LaserScan seen = laser.scan(pose, s);
  EXPECT_NEAR(seen.ranges[2], 0.6, 1e-3);
  EXPECT_NEAR(seen.ranges[3], 0.4, 1e-3);
  EXPECT_EQ(seen.ranges[0], plain.ranges[0]);  // west and south see the walls as before
  EXPECT_EQ(seen.ranges[1], plain.ranges[1]);
  EXPECT_LT(seen.ranges[2], plain.ranges[2]);
  // An obstacle beyond the wall is not seen through it.
  oc::ObstacleSnapshot behind;
  behind.discs.push_back({ { 5.0, 1.0 }, 0.2, 0 });
  EXPECT_EQ(laser.scan(pose, behind).ranges, plain.ranges);
}

TEST(DynamicLaser, TheSensorMapsAnObstacleAndClearsItWhenItLeaves)
{
  const oc::GroundTruth truth = room();
  m::LaserSensorConfig config;
  config.clear_obstacles = true;
  m::LaserSensor sensor(truth, config);
  oc::CoverageModel model = oc::makeModel(truth);
  const oc::Pose2D pose{ 0.5, 0.9, 0.0 };
  oc::ObstacleSnapshot s;
  s.discs.push_back({ { 1.9, 0.9 }, 0.15, 0 });
  sensor.setDynamicObstacles(s);
  for (int k = 0; k < 3; ++k)
    sensor.sense(pose, model);
  const oc::Tile face = *model.worldToTile({ 1.76, 0.9 });
  EXPECT_EQ(model.state(face), oc::TileState::kObstacle);
  EXPECT_EQ(sensor.lastScan().size(), 360u);
  // It walks away: later scans clear the tile again (the mapper's hysteresis, clear_obstacles).
  sensor.setDynamicObstacles({});
  for (int k = 0; k < 40 && model.state(face) != oc::TileState::kFree; ++k)
    sensor.sense(pose, model);
  EXPECT_EQ(model.state(face), oc::TileState::kFree);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
