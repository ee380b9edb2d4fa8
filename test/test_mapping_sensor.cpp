// The laser sensor through the Sensor interface: bad input, the noise policy, OctoMap files.
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_sensor.h>
#include <online_coverage/mapping/octomap_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;
namespace fs = std::filesystem;

namespace
{
std::string treeBytes(const octomap::OcTree& t)
{
  std::ostringstream s;
  t.writeBinaryConst(s);
  return s.str();
}

fs::path tempDir()
{
  const fs::path d = fs::temp_directory_path() / ("oc_mapping_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

class LaserSensorTest : public ::testing::Test
{
protected:
  LaserSensorTest()
    : truth(oc::loadGroundTruth(std::string(MAPS_DIR) + "/test/empty_room.yaml", 0.1)),
      sensor(truth, config()),
      model(oc::makeModel(truth))
  {}
  static ocm::LaserSensorConfig config()
  {
    ocm::LaserSensorConfig c;
    c.laser.beams = 90;
    return c;
  }
  /// A first good scan from the room's centre, so that there is a map to keep intact.
  void scanOnce() { sensor.sense({ 1.3, 0.9, 0.0 }, model); }
  ocm::LaserScan scanAt(double x, double y) const
  {
    ocm::LaserScan s;
    s.pose = { x, y, 0.0 };
    s.mount_height = 0.15;
    s.min_range = 0.05;
    s.max_range = 8.0;
    return s;
  }

  oc::GroundTruth truth;
  ocm::LaserSensor sensor;
  oc::CoverageModel model;
};
}  // namespace

TEST_F(LaserSensorTest, FirstScanRevealsTheRoom)
{
  const oc::SenseResult r = sensor.sense({ 1.3, 0.9, 0.0 }, model);
  EXPECT_EQ(r.skipped_readings, 0u);
  EXPECT_GT(r.changed_tiles, 50u);
  EXPECT_EQ(model.state({ 6, 4 }), oc::TileState::kFree);
  // Everything it calls free is free in the ground truth, everything it calls an obstacle is not free.
  for (int j = 0; j < truth.rows; ++j)
    for (int i = 0; i < truth.cols; ++i)
    {
      const auto s = model.state({ i, j });
      if (s == oc::TileState::kFree)
      {
        EXPECT_TRUE(truth.isFree({ i, j })) << i << "," << j;
      }
      if (s == oc::TileState::kObstacle)
      {
        EXPECT_FALSE(truth.isFree({ i, j })) << i << "," << j;
      }
    }
  EXPECT_GT(model.count(oc::TileState::kObstacle), 10u);
}

TEST_F(LaserSensorTest, InvalidRangesAreSkippedAndCounted)
{
  scanOnce();
  const std::string before = treeBytes(sensor.map().tree());
  ocm::LaserScan s = scanAt(1.3, 0.9);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  s.angles = { 0.0, 0.5, 1.0, 1.5, 2.0, 2.5 };
  s.ranges = { nan, inf, -inf, 0.01, 9.0, -1.0 };
  const oc::SenseResult r = sensor.insertScan(s, model);
  EXPECT_EQ(r.skipped_readings, 6u);
  EXPECT_EQ(r.changed_tiles, 0u);
  EXPECT_EQ(treeBytes(sensor.map().tree()), before);  // the map built so far is intact
  // Mixed: the two valid beams are inserted, the invalid ones counted.
  s.ranges = { 0.5, nan, 8.0, inf, 0.01, 9.0 };
  EXPECT_EQ(sensor.insertScan(s, model).skipped_readings, 4u);
  EXPECT_EQ(sensor.stats().skipped_readings, 10u);
}

TEST_F(LaserSensorTest, RejectedScansLeaveTheMapIntact)
{
  scanOnce();
  const std::string before = treeBytes(sensor.map().tree());
  const std::size_t free_before = model.count(oc::TileState::kFree);
  ocm::LaserScan empty = scanAt(1.3, 0.9);  // zero beams
  EXPECT_EQ(sensor.insertScan(empty, model).skipped_readings, 1u);
  ocm::LaserScan mismatch = scanAt(1.3, 0.9);
  mismatch.angles = { 0.0 };
  mismatch.ranges = { 1.0, 1.0 };
  EXPECT_GT(sensor.insertScan(mismatch, model).skipped_readings, 0u);
  ocm::LaserScan nan_pose = scanAt(std::nan(""), 0.9);
  nan_pose.angles = { 0.0 };
  nan_pose.ranges = { 1.0 };
  EXPECT_EQ(sensor.insertScan(nan_pose, model).skipped_readings, 1u);
  ocm::LaserScan far = scanAt(1e6, 0.9);  // beyond what the OcTree can address
  far.angles = { 0.0 };
  far.ranges = { 1.0 };
  EXPECT_EQ(sensor.insertScan(far, model).skipped_readings, 1u);
  // A sensor pose outside the map: one skipped reading, nothing inserted.
  EXPECT_EQ(sensor.sense({ -5.0, 0.9, 0.0 }, model).skipped_readings, 1u);
  EXPECT_EQ(sensor.sense({ 1.3, 1e9, 0.0 }, model).skipped_readings, 1u);
  EXPECT_EQ(sensor.sense({ 1.3, 0.9, std::nan("") }, model).skipped_readings, 1u);
  EXPECT_EQ(sensor.stats().rejected_scans, 7u);
  EXPECT_EQ(treeBytes(sensor.map().tree()), before);
  EXPECT_EQ(model.count(oc::TileState::kFree), free_before);
}

TEST_F(LaserSensorTest, ZeroBeamsAndBadBandsAreConfigErrors)
{
  ocm::LaserSensorConfig c;
  c.laser.beams = 0;
  EXPECT_THROW(ocm::LaserSensor(truth, c), std::invalid_argument);
  c = {};
  c.laser.mount_height = 1.0;  // above the default band [0, 0.5]
  EXPECT_THROW(ocm::LaserSensor(truth, c), std::invalid_argument);
  c = {};
  c.map.resolution = 0.0;
  EXPECT_THROW(ocm::LaserSensor(truth, c), std::invalid_argument);
}

TEST_F(LaserSensorTest, ModelOfAnotherGridIsRejected)
{
  oc::CoverageModel other(3, 3, Eigen::Vector2d(0, 0), 0.2);
  ocm::LaserScan s = scanAt(0.3, 0.3);
  s.angles = { 0.0 };
  s.ranges = { 0.5 };
  EXPECT_THROW(sensor.insertScan(s, other), std::invalid_argument);
}

TEST_F(LaserSensorTest, ObstacleReadingsNeverTurnACoveredTileIntoAnObstacle)
{
  scanOnce();
  ASSERT_TRUE(model.markCovered({ 6, 4 }));
  // Hand-made hits inside tile (6, 4) (x in [1.2, 1.4), y in [0.8, 1.0)), from the west.
  ocm::LaserScan s = scanAt(0.7, 0.9);
  for (int k = 0; k < 5; ++k)
  {
    s.angles.push_back(0.0);
    s.ranges.push_back(0.6);
  }
  for (int k = 0; k < 3; ++k)
    sensor.insertScan(s, model);
  EXPECT_EQ(sensor.projection().at(6, 4), ocm::TileClass::kObstacle);
  EXPECT_EQ(model.state({ 6, 4 }), oc::TileState::kCovered);
  EXPECT_GE(sensor.stats().suppressed_obstacles, 1u);
  // The same on a free tile makes it an obstacle, and it stays one (clear_obstacles is off).
  ASSERT_EQ(model.state({ 4, 4 }), oc::TileState::kFree);
  ocm::LaserScan t = scanAt(0.3, 0.9);
  t.angles = { 0.0 };
  t.ranges = { 0.6 };  // x = 0.9: tile 4
  for (int k = 0; k < 3; ++k)
    sensor.insertScan(t, model);
  EXPECT_EQ(model.state({ 4, 4 }), oc::TileState::kObstacle);
  for (int k = 0; k < 20; ++k)
    sensor.sense({ 0.5, 0.9, 0.0 }, model);  // the true scans clear the voxel again
  EXPECT_EQ(sensor.projection().at(4, 4), ocm::TileClass::kFree);
  EXPECT_EQ(model.state({ 4, 4 }), oc::TileState::kObstacle);
  EXPECT_GT(sensor.stats().kept_obstacles, 0u);
}

TEST(LaserSensorPolicy, ClearObstaclesLetsClearedTilesBecomeFree)
{
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/test/empty_room.yaml", 0.1);
  ocm::LaserSensorConfig c;
  c.laser.beams = 90;
  c.clear_obstacles = true;
  ocm::LaserSensor sensor(truth, c);
  oc::CoverageModel model = oc::makeModel(truth);
  sensor.sense({ 1.3, 0.9, 0.0 }, model);
  ocm::LaserScan t;
  t.pose = { 0.3, 0.9, 0.0 };
  t.angles = { 0.0 };
  t.ranges = { 0.6 };
  for (int k = 0; k < 3; ++k)
    sensor.insertScan(t, model);
  ASSERT_EQ(model.state({ 4, 4 }), oc::TileState::kObstacle);
  for (int k = 0; k < 20; ++k)
    sensor.sense({ 0.5, 0.9, 0.0 }, model);
  EXPECT_EQ(model.state({ 4, 4 }), oc::TileState::kFree);
}

// ---- OctoMap files ----

TEST(OctomapFiles, BinaryRoundTripKeepsOccupancy)
{
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map2.yaml", 0.1);
  ocm::LaserSensor sensor(truth);
  oc::CoverageModel model = oc::makeModel(truth);
  for (const auto& p : { Eigen::Vector2d(6.5, 6.1), Eigen::Vector2d(3.0, 3.0), Eigen::Vector2d(9.5, 8.0) })
    if (truth.isFree(*model.worldToTile(p)))
      sensor.sense({ p.x(), p.y(), 0.0 }, model);
  const fs::path file = tempDir() / "online.bt";
  sensor.map().writeBinary(file.string());
  const auto back = ocm::readOcTree(file.string());
  const octomap::OcTree& orig = sensor.map().tree();
  EXPECT_EQ(back->getResolution(), orig.getResolution());
  std::size_t checked = 0;
  for (auto it = orig.begin_leafs(), end = orig.end_leafs(); it != end; ++it)
  {
    const octomap::OcTreeNode* n = back->search(it.getKey(), it.getDepth());
    ASSERT_NE(n, nullptr);
    ASSERT_EQ(back->isNodeOccupied(n), orig.isNodeOccupied(*it));
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
  // The projection of the read-back tree is the online one.
  EXPECT_EQ(sensor.projection().fullProjection(*back), sensor.projection().classes());
  // A full (.ot) file of the same tree reads back too.
  const fs::path ot = tempDir() / "online.ot";
  ASSERT_TRUE(orig.write(ot.string()));
  const auto back_ot = ocm::readOcTree(ot.string());
  EXPECT_EQ(back_ot->size(), orig.size());
  fs::remove(file);
  fs::remove(ot);
}

TEST(OctomapFiles, SomeoneElsesOctreeIsAWorld)
{
  const std::string geb = std::string(TEST_DATA_DIR) + "/octomap_geb079.bt";
  const auto tree = ocm::readOcTree(geb);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.08);
  EXPECT_EQ(tree->size(), 532566u);
  const oc::GroundTruth gt = ocm::loadOctomapGroundTruth(geb, 0.1, 0.0, 0.5);
  EXPECT_EQ(gt.metadata.yaml_path, geb);
  EXPECT_GT(gt.cols, 150);
  EXPECT_GT(gt.rows, 60);
  std::size_t free = 0;
  for (const auto f : gt.free)
    free += f != 0;
  EXPECT_GT(free, 500u);
  EXPECT_LT(free, gt.free.size());
}

TEST(OctomapFiles, TruncatedAndForeignFilesAreErrors)
{
  const fs::path dir = tempDir();
  std::ifstream in(std::string(TEST_DATA_DIR) + "/octomap_geb079.bt", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::size_t keep : { bytes.size() / 2, bytes.size() - 1, std::size_t(60), std::size_t(10) })
  {
    const fs::path cut = dir / "cut.bt";
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    EXPECT_THROW(ocm::readOcTree(cut.string()), oc::MapLoadError) << keep;
    EXPECT_THROW(ocm::loadOctomapGroundTruth(cut.string(), 0.1, 0.0, 0.5), oc::MapLoadError) << keep;
  }
  // Corrupt: every child code set to "has children" nests past the tree depth.
  std::string corrupt = bytes;
  const std::size_t data = corrupt.find("data\n") + 5;
  for (std::size_t k = data; k < corrupt.size(); ++k)
    corrupt[k] = static_cast<char>(0xff);
  std::ofstream(dir / "corrupt.bt", std::ios::binary) << corrupt;
  EXPECT_THROW(ocm::readOcTree((dir / "corrupt.bt").string()), oc::MapLoadError);
  // Not an OctoMap at all, a missing file, and a foreign tree type.
  EXPECT_THROW(ocm::readOcTree(std::string(TEST_DATA_DIR) + "/valid_small.yaml"), oc::MapLoadError);
  EXPECT_THROW(ocm::readOcTree((dir / "missing.bt").string()), oc::MapLoadError);
  std::ofstream(dir / "color.ot") << "# Octomap OcTree file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n";
  EXPECT_THROW(ocm::readOcTree((dir / "color.ot").string()), oc::MapLoadError);
  fs::remove_all(dir);
}

TEST(OctomapFiles, Extensions)
{
  EXPECT_TRUE(ocm::isOctomapPath("a/b.bt"));
  EXPECT_TRUE(ocm::isOctomapPath("B.OT"));
  EXPECT_FALSE(ocm::isOctomapPath("map.yaml"));
  EXPECT_FALSE(ocm::isOctomapPath("bt"));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
