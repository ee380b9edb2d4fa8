// The OctoMap -> tiles projection: hand-made voxel layouts, and incremental against full re-projection.
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_sensor.h>
#include <online_coverage/mapping/tile_projection.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;
using ocm::TileClass;

namespace
{
constexpr double kRes = 0.05;
constexpr double kTile = 0.2;

/// Marks every cell of tile (i, j) at height z (voxel centres) free, except the listed cells (cx, cy in 0..3).
void fillTileFree(octomap::OcTree& tree, int i, int j, double z, std::vector<std::pair<int, int>> skip = {})
{
  for (int cx = 0; cx < 4; ++cx)
    for (int cy = 0; cy < 4; ++cy)
    {
      bool skipped = false;
      for (const auto& s : skip)
        skipped |= s.first == cx && s.second == cy;
      if (!skipped)
        tree.updateNode(octomap::point3d(static_cast<float>(i * kTile + (cx + 0.5) * kRes),
                                         static_cast<float>(j * kTile + (cy + 0.5) * kRes), static_cast<float>(z)),
                        false);
    }
}

void occupy(octomap::OcTree& tree, double x, double y, double z)
{
  for (int n = 0; n < 3; ++n)  // well above the threshold
    tree.updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), true);
}

class ProjectionLayout : public ::testing::Test
{
protected:
  ProjectionLayout() : tree(kRes) {}
  ocm::TileProjection projection(double free_fraction = 1.0) const
  {
    ocm::ProjectionConfig c;
    c.z_min = 0.0;
    c.z_max = 0.5;
    c.free_fraction = free_fraction;
    return ocm::TileProjection(4, 3, Eigen::Vector2d(0, 0), kTile, kRes, c);
  }
  octomap::OcTree tree;
};
}  // namespace

TEST_F(ProjectionLayout, ObstacleFreeAndUnknown)
{
  fillTileFree(tree, 0, 0, 0.175);  // all 16 cells free: free
  fillTileFree(tree, 1, 0, 0.175);  // free, and one occupied voxel: obstacle
  occupy(tree, 0.2 + 0.125, 0.075, 0.175);
  fillTileFree(tree, 2, 0, 0.175, { { 3, 3 } });  // one cell never seen: unknown at fraction 1
  const auto p = projection();
  EXPECT_EQ(p.classify(tree, 0, 0), TileClass::kFree);
  EXPECT_EQ(p.classify(tree, 1, 0), TileClass::kObstacle);
  EXPECT_EQ(p.classify(tree, 2, 0), TileClass::kUnknown);
  EXPECT_EQ(p.classify(tree, 3, 0), TileClass::kUnknown);  // nothing known
  // 15 of 16 cells pass a fraction of 0.9 (needs 15).
  EXPECT_EQ(projection(0.9).classify(tree, 2, 0), TileClass::kFree);
  EXPECT_EQ(projection(0.95).classify(tree, 2, 0), TileClass::kUnknown);
}

TEST_F(ProjectionLayout, HeightBandBoundaries)
{
  // Band [0, 0.5]: voxel centres 0.025 and 0.475 are inside, -0.025 and 0.525 outside.
  fillTileFree(tree, 0, 1, 0.175);
  occupy(tree, 0.025, 0.225, 0.525);  // just above the band: ignored
  fillTileFree(tree, 1, 1, 0.175);
  occupy(tree, 0.225, 0.225, 0.475);  // top layer of the band: obstacle
  fillTileFree(tree, 2, 1, 0.175);
  occupy(tree, 0.425, 0.225, -0.025);  // just below the band: ignored
  fillTileFree(tree, 3, 1, 0.175);
  occupy(tree, 0.625, 0.225, 0.025);  // bottom layer of the band: obstacle
  fillTileFree(tree, 0, 2, 0.525);    // free, but only above the band: unknown
  fillTileFree(tree, 1, 2, 0.025);    // free in the bottom layer only: free
  const auto p = projection();
  EXPECT_EQ(p.classify(tree, 0, 1), TileClass::kFree);
  EXPECT_EQ(p.classify(tree, 1, 1), TileClass::kObstacle);
  EXPECT_EQ(p.classify(tree, 2, 1), TileClass::kFree);
  EXPECT_EQ(p.classify(tree, 3, 1), TileClass::kObstacle);
  EXPECT_EQ(p.classify(tree, 0, 2), TileClass::kUnknown);
  EXPECT_EQ(p.classify(tree, 1, 2), TileClass::kFree);
  // The full projection agrees tile by tile.
  const auto full = p.fullProjection(tree);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(full[j * 4 + i], p.classify(tree, i, j)) << i << "," << j;
}

TEST_F(ProjectionLayout, PrunedLeavesCountAsTheirVoxels)
{
  // A 0.4 m cube of free space (pruned into one node at depth 13) covers tiles (0..1, 0..1) in the band.
  for (double x = 0.025; x < 0.4; x += kRes)
    for (double y = 0.025; y < 0.4; y += kRes)
      for (double z = 0.025; z < 0.4; z += kRes)
        tree.updateNode(octomap::point3d(x, y, z), false);
  tree.prune();
  EXPECT_LT(tree.getNumLeafNodes(), 8u * 8u * 8u);
  const auto p = projection();
  const auto full = p.fullProjection(tree);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
    {
      EXPECT_EQ(p.classify(tree, i, j), TileClass::kFree);
      EXPECT_EQ(full[j * 4 + i], TileClass::kFree);
    }
  EXPECT_EQ(full[2], TileClass::kUnknown);
}

TEST(Projection, UnalignedVoxelsMarkEveryTileTheyOverlapUnderTheOverlapRule)
{
  // 0.08 m voxels on 0.2 m tiles: the voxel [0.16, 0.24) straddles tiles 0 and 1.
  octomap::OcTree tree(0.08);
  occupy(tree, 0.2, 0.04, 0.2);
  ocm::ProjectionConfig c;
  c.obstacle_rule = ocm::ObstacleRule::kOverlap;
  ocm::TileProjection p(3, 1, Eigen::Vector2d(0, 0), kTile, 0.08, c);
  EXPECT_EQ(p.classify(tree, 0, 0), TileClass::kObstacle);
  EXPECT_EQ(p.classify(tree, 1, 0), TileClass::kObstacle);
  EXPECT_EQ(p.classify(tree, 2, 0), TileClass::kUnknown);
  const auto full = p.fullProjection(tree);
  EXPECT_EQ(full, (std::vector<TileClass>{ TileClass::kObstacle, TileClass::kObstacle, TileClass::kUnknown }));
}

TEST(Projection, UnalignedVoxelsMarkOnlyTheTileOfTheirCentreUnderTheCentreRule)
{
  // The voxel [0.16, 0.24) has its centre 0.2 in tile 1 ([0.2, 0.4)); tile 0 is left unknown, not an obstacle.
  octomap::OcTree tree(0.08);
  occupy(tree, 0.2, 0.04, 0.2);
  ocm::TileProjection p(3, 1, Eigen::Vector2d(0, 0), kTile, 0.08);  // the default rule
  EXPECT_EQ(p.classify(tree, 0, 0), TileClass::kUnknown);
  EXPECT_EQ(p.classify(tree, 1, 0), TileClass::kObstacle);
  EXPECT_EQ(p.classify(tree, 2, 0), TileClass::kUnknown);
  EXPECT_EQ(p.fullProjection(tree),
            (std::vector<TileClass>{ TileClass::kUnknown, TileClass::kObstacle, TileClass::kUnknown }));
  // A wall face on a tile edge, as the ground truth sees it: 0.34 m tiles, 0.05 m voxels, the wall's first
  // voxel [0.30, 0.35) holds the edge 0.34 but has its centre in tile 0: tile 0 is the obstacle, tile 1 not.
  octomap::OcTree wall(0.05);
  occupy(wall, 0.325, 0.1, 0.2);
  ocm::TileProjection q(2, 1, Eigen::Vector2d(0, 0), 0.34, 0.05);
  EXPECT_EQ(q.classify(wall, 0, 0), TileClass::kObstacle);
  EXPECT_EQ(q.classify(wall, 1, 0), TileClass::kUnknown);
  ocm::ProjectionConfig c;
  c.obstacle_rule = ocm::ObstacleRule::kOverlap;
  ocm::TileProjection r(2, 1, Eigen::Vector2d(0, 0), 0.34, 0.05, c);
  EXPECT_EQ(r.classify(wall, 1, 0), TileClass::kObstacle) << "the overlap rule loses the free tile beside the wall";
}

TEST(Projection, ObstacleRuleNames)
{
  EXPECT_EQ(ocm::parseObstacleRule("centre"), ocm::ObstacleRule::kCentre);
  EXPECT_EQ(ocm::parseObstacleRule("center"), ocm::ObstacleRule::kCentre);
  EXPECT_EQ(ocm::parseObstacleRule("overlap"), ocm::ObstacleRule::kOverlap);
  EXPECT_STREQ(ocm::toString(ocm::ObstacleRule::kOverlap), "overlap");
  try
  {
    ocm::parseObstacleRule("middle");
    FAIL() << "no throw";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("'middle'"), std::string::npos) << e.what();
  }
}

TEST(Projection, AlignedVoxelSize)
{
  // Tiles that are a whole number of 0.05 m voxels from an origin on a voxel edge keep 0.05 m.
  auto v = ocm::alignedVoxelSize(0.2, Eigen::Vector2d(-1.0, -1.0));
  EXPECT_DOUBLE_EQ(v.resolution, 0.05);
  EXPECT_EQ(v.per_tile, 4);
  EXPECT_TRUE(v.origin_aligned);
  v = ocm::alignedVoxelSize(0.3, Eigen::Vector2d(-10.0, -10.0));
  EXPECT_NEAR(v.resolution, 0.05, 1e-12);
  EXPECT_EQ(v.per_tile, 6);
  // 0.34 m (a TurtleBot's tiles): 7 voxels of 0.0486 m from an origin at 0.
  v = ocm::alignedVoxelSize(0.34, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(v.per_tile, 7);
  EXPECT_NEAR(v.resolution, 0.34 / 7, 1e-12);
  EXPECT_TRUE(v.origin_aligned);
  // From -10 m only 17 voxels per tile (0.02 m) would divide the tile and meet the origin: too fine; the
  // 0.05 m voxels meet the origin (turtlebot3_world's map, whose pixels are 0.05 m from -10 m).
  v = ocm::alignedVoxelSize(0.34, Eigen::Vector2d(-10.0, -10.0));
  EXPECT_DOUBLE_EQ(v.resolution, 0.05);
  EXPECT_TRUE(v.origin_aligned);
  // From 0.1 m 0.34 / 7 does not meet the origin, 0.34 / 10 = 0.034 m does.
  v = ocm::alignedVoxelSize(0.34, Eigen::Vector2d(0.102, 0.0));
  EXPECT_EQ(v.per_tile, 10);
  EXPECT_NEAR(v.resolution, 0.034, 1e-12);
  // No aligned choice: the tile side alone decides, and says so.
  v = ocm::alignedVoxelSize(0.34, Eigen::Vector2d(0.001234, 0.0));
  EXPECT_EQ(v.per_tile, 7);
  EXPECT_FALSE(v.origin_aligned);
  EXPECT_THROW(ocm::alignedVoxelSize(0.0, Eigen::Vector2d(0, 0)), std::invalid_argument);
  EXPECT_THROW(ocm::alignedVoxelSize(0.2, Eigen::Vector2d(std::nan(""), 0)), std::invalid_argument);
  EXPECT_THROW(ocm::alignedVoxelSize(0.2, Eigen::Vector2d(0, 0), -1.0), std::invalid_argument);
}

TEST(Projection, InvalidConfigThrows)
{
  ocm::ProjectionConfig c;
  c.z_min = 1.0;
  c.z_max = 0.5;
  EXPECT_THROW(ocm::TileProjection(2, 2, Eigen::Vector2d(0, 0), kTile, kRes, c), std::invalid_argument);
  c = {};
  c.free_fraction = 0.0;
  EXPECT_THROW(ocm::TileProjection(2, 2, Eigen::Vector2d(0, 0), kTile, kRes, c), std::invalid_argument);
  EXPECT_THROW(ocm::TileProjection(0, 2, Eigen::Vector2d(0, 0), kTile, kRes), std::invalid_argument);
}

/// Random noisy scans from random free tiles: after every scan the incremental projection equals a full
/// re-projection of the tree, for aligned and for unaligned voxels.
class IncrementalEqualsFull : public ::testing::TestWithParam<std::tuple<double, ocm::ObstacleRule>>
{};

TEST_P(IncrementalEqualsFull, AfterARandomSequenceOfScans)
{
  const oc::GroundTruth gt = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map3.yaml", 0.1);
  ocm::LaserSensorConfig cfg;
  cfg.laser.beams = 180;
  cfg.laser.max_range = 4.0;
  cfg.laser.range_noise = 0.02;
  cfg.laser.angular_noise = 0.01;
  cfg.laser.seed = 3;
  cfg.map.resolution = std::get<0>(GetParam());
  cfg.projection.obstacle_rule = std::get<1>(GetParam());
  ocm::LaserSensor sensor(gt, cfg);
  oc::CoverageModel model = oc::makeModel(gt);
  std::vector<oc::Tile> free;
  for (int j = 0; j < gt.rows; ++j)
    for (int i = 0; i < gt.cols; ++i)
      if (gt.isFree({ i, j }))
        free.push_back({ i, j });
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  std::uniform_real_distribution<double> yaw(-3.14, 3.14);
  for (int scan = 0; scan < 60; ++scan)
  {
    const Eigen::Vector2d c = gt.tileCenter(free[pick(rng)]);
    sensor.sense({ c.x(), c.y(), yaw(rng) }, model);
    const auto full = sensor.projection().fullProjection(sensor.map().tree());
    ASSERT_EQ(full, sensor.projection().classes()) << "after scan " << scan;
  }
  std::size_t known = 0;
  for (const TileClass c : sensor.projection().classes())
    known += c != TileClass::kUnknown;
  EXPECT_GT(known, gt.free.size() / 2);
  EXPECT_GT(sensor.projection().tilesEvaluated(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Voxels, IncrementalEqualsFull,
                         ::testing::Combine(::testing::Values(0.05, 0.07),
                                            ::testing::Values(ocm::ObstacleRule::kCentre,
                                                              ocm::ObstacleRule::kOverlap)));

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
