// ScanMapper: the shared range-data -> OcTree -> tiles pipeline, fed with point clouds (the nodelet's
// PointCloud2 path) and with scans, and its policy for applying the projection to M.
#include <online_coverage/mapping/scan_mapper.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;
using oc::Tile;
using oc::TileState;

namespace
{
constexpr double kPi = 3.14159265358979323846;

/// A 20 x 20-tile model (4 m) and a mapper on its grid.
struct Fixture : ::testing::Test
{
  oc::CoverageModel model{ 20, 20, Eigen::Vector2d::Zero(), 0.2 };
  ocm::ScanMapper mapper{ model, ocm::ScanMapperConfig{} };

  /// A ring of points on a wall at x = wall_x seen from (1, 2, 0.15), one point per 0.01 m of wall.
  std::vector<Eigen::Vector3d> wallPoints(double wall_x) const
  {
    std::vector<Eigen::Vector3d> pts;
    for (double y = 0.5; y <= 3.5; y += 0.01)
      pts.emplace_back(wall_x, y, 0.15);
    return pts;
  }
};

}  // namespace

TEST_F(Fixture, CloudMarksTheWallTilesAndClearsTheSpaceInFront)
{
  const Eigen::Vector3d origin(1.0, 2.0, 0.15);
  const oc::SenseResult r = mapper.insertCloud(origin, wallPoints(3.01), 8.0, model);
  EXPECT_EQ(r.skipped_readings, 0u);
  EXPECT_GT(r.changed_tiles, 0u);
  // The wall at x = 3.01 m lies in tile column 15; the tiles between the sensor and the wall are free.
  EXPECT_EQ(model.state({ 15, 10 }), TileState::kObstacle);
  for (int i = 6; i <= 13; ++i)
    EXPECT_EQ(model.state({ i, 10 }), TileState::kFree) << "tile (" << i << ", 10)";
  // Behind the wall nothing is known.
  EXPECT_EQ(model.state({ 17, 10 }), TileState::kUnknown);
  EXPECT_EQ(mapper.stats().scans, 1u);
  EXPECT_GT(mapper.stats().rays, 0u);
}

TEST_F(Fixture, PointsBeyondTheRangeClearSpaceOnly)
{
  const Eigen::Vector3d origin(1.0, 2.0, 0.15);
  mapper.insertCloud(origin, wallPoints(3.01), 1.5, model);  // the wall is 2 m away: beyond 1.5 m
  EXPECT_NE(model.state({ 15, 10 }), TileState::kObstacle);
  EXPECT_EQ(model.state({ 7, 10 }), TileState::kFree);
  EXPECT_EQ(model.count(TileState::kObstacle), 0u);
}

TEST_F(Fixture, NonFinitePointsAreSkippedAndCounted)
{
  std::vector<Eigen::Vector3d> pts = wallPoints(3.01);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pts.emplace_back(nan, 1.0, 0.15);
  pts.emplace_back(2.0, std::numeric_limits<double>::infinity(), 0.15);
  const oc::SenseResult r = mapper.insertCloud({ 1.0, 2.0, 0.15 }, pts, 8.0, model);
  EXPECT_EQ(r.skipped_readings, 2u);
  EXPECT_EQ(model.state({ 15, 10 }), TileState::kObstacle);
}

TEST_F(Fixture, ABadOriginRejectsTheCloudAndKeepsTheMap)
{
  mapper.insertCloud({ 1.0, 2.0, 0.15 }, wallPoints(3.01), 8.0, model);
  const std::size_t known = model.size() - model.count(TileState::kUnknown);
  const std::size_t nodes = mapper.map().tree().size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const oc::SenseResult r = mapper.insertCloud({ nan, 2.0, 0.15 }, wallPoints(2.5), 8.0, model);
  EXPECT_GT(r.skipped_readings, 0u);
  EXPECT_EQ(r.changed_tiles, 0u);
  EXPECT_EQ(mapper.stats().rejected_scans, 1u);
  EXPECT_EQ(model.size() - model.count(TileState::kUnknown), known);
  EXPECT_EQ(mapper.map().tree().size(), nodes);
}

TEST_F(Fixture, ObstacleReadingsNeverTurnACoveredTileIntoAnObstacle)
{
  mapper.insertCloud({ 1.0, 2.0, 0.15 }, wallPoints(3.01), 8.0, model);
  ASSERT_EQ(model.state({ 10, 10 }), TileState::kFree);
  ASSERT_TRUE(model.markCovered({ 10, 10 }));
  // A wall right through the covered tile.
  mapper.insertCloud({ 1.0, 2.0, 0.15 }, wallPoints(2.11), 8.0, model);
  EXPECT_EQ(model.state({ 10, 10 }), TileState::kCovered);
  EXPECT_GE(mapper.stats().suppressed_obstacles, 1u);
}

TEST_F(Fixture, ScansAndCloudsOfTheSameWallAgree)
{
  oc::CoverageModel other(20, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapper scan_mapper(other, ocm::ScanMapperConfig{});
  ocm::LaserScan scan;
  scan.pose = { 1.0, 2.0, 0.0 };
  scan.mount_height = 0.15;
  scan.min_range = 0.05;
  scan.max_range = 8.0;
  std::vector<Eigen::Vector3d> pts;
  for (int k = -60; k <= 60; ++k)
  {
    const double a = k * kPi / 180.0 * 0.5;  // +-30 degrees
    const double range = 2.01 / std::cos(a);
    scan.angles.push_back(a);
    scan.ranges.push_back(range);
    pts.emplace_back(1.0 + range * std::cos(a), 2.0 + range * std::sin(a), 0.15);
  }
  scan_mapper.insertScan(scan, other);
  mapper.insertCloud({ 1.0, 2.0, 0.15 }, pts, 8.0, model);
  for (std::size_t k = 0; k < model.size(); ++k)
    EXPECT_EQ(model.stateAt(static_cast<int>(k)), other.stateAt(static_cast<int>(k))) << "tile " << k;
}

TEST(ScanMapper, ModelOfAnotherGridIsRejected)
{
  oc::CoverageModel model(20, 20, Eigen::Vector2d::Zero(), 0.2);
  oc::CoverageModel wrong(10, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapper mapper(model, ocm::ScanMapperConfig{});
  EXPECT_THROW(mapper.insertCloud({ 1, 1, 0.15 }, { { 2, 1, 0.15 } }, 8.0, wrong), std::invalid_argument);
  ocm::ScanMapperConfig bad;
  bad.map.resolution = -1.0;
  EXPECT_THROW(ocm::ScanMapper(model, bad), std::invalid_argument);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
