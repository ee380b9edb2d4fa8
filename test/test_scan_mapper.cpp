// ScanMapper: the shared range-data -> OcTree -> tiles pipeline, fed with point clouds (the nodelet's
// PointCloud2 path) and with scans, and its policy for applying the projection to M.
#include <online_coverage/mapping/scan_mapper.h>

#include <online_coverage/core/map_io.h>
#include <online_coverage/mapping/laser_sensor.h>

#include "../src/mapping/octree_access.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <tuple>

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

namespace
{
/// A scan from (x, y) at 0.15 m with beams every 0.5 degrees over +-half_fov [rad], each reading `range`.
ocm::LaserScan uniformScan(double x, double y, double yaw, double range, double max_range, double half_fov = 0.5)
{
  ocm::LaserScan scan;
  scan.pose = { x, y, yaw };
  scan.mount_height = 0.15;
  scan.min_range = 0.05;
  scan.max_range = max_range;
  for (double a = -half_fov; a <= half_fov + 1e-9; a += kPi / 360.0)
  {
    scan.angles.push_back(a);
    scan.ranges.push_back(range);
  }
  return scan;
}

/// The leaves of a tree as (key, occupied) at the finest depth, for comparisons.
std::map<std::tuple<unsigned, unsigned, unsigned>, float> leaves(const octomap::OcTree& tree)
{
  std::map<std::tuple<unsigned, unsigned, unsigned>, float> out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
  {
    const octomap::OcTreeKey k = it.getKey();
    out[{ k[0], k[1], k[2] + 100000u * it.getDepth() }] = it->getLogOdds();
  }
  return out;
}
}  // namespace

namespace
{
/// The same scan through octomap::OcTree::insertPointCloud (a no-return beam as a point beyond max_range).
// The whole tree as OctoMap writes it (.ot): every node, inner ones too, with its log-odds, and which are pruned.
std::string wholeTree(const octomap::OcTree& tree)
{
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

void insertAsPointCloud(octomap::OcTree& ref, const ocm::LaserScan& scan)
{
  octomap::Pointcloud cloud;
  for (std::size_t k = 0; k < scan.size(); ++k)
  {
    const double d = scan.ranges[k] == scan.max_range ? 1.5 * scan.max_range : scan.ranges[k];
    const double a = scan.pose.yaw + scan.angles[k];
    cloud.push_back(static_cast<float>(scan.pose.x + d * std::cos(a)),
                    static_cast<float>(scan.pose.y + d * std::sin(a)), 0.15f);
  }
  ref.insertPointCloud(cloud, octomap::point3d(static_cast<float>(scan.pose.x), static_cast<float>(scan.pose.y), 0.15f),
                       scan.max_range, false, false);
}
}  // namespace

TEST(RangeLimit, WithoutALimitTheTreeIsOctoMapsInsertPointCloud)
{
  // The mapper casts the beams itself (to clip them); with no limit and no extent the tree must be the
  // one octomap::OcTree::insertPointCloud builds from the same end points.
  ocm::OnlineMap map;
  octomap::OcTree ref(0.05);
  ocm::LaserScan scan = uniformScan(1.03, 2.01, 0.3, 2.5, 8.0, kPi);
  for (std::size_t k = 0; k < scan.ranges.size(); k += 7)
    scan.ranges[k] = 8.0;  // some no-returns
  for (int s = 0; s < 3; ++s)
  {
    scan.pose.x += 0.11;
    map.insertScan(scan);
    insertAsPointCloud(ref, scan);
  }
  EXPECT_EQ(map.tree().size(), ref.size());
  EXPECT_EQ(leaves(map.tree()), leaves(ref));
}

/// Scan s (0-39) of a robot that moves and turns in the square room [-1, 4] x [-1, 4], where a post of radius 0.3
/// stands at (2.5, 1.5) in scans 10-24; every 11th beam is a no-return. Free space and walls reach their clamping
/// bounds, and the post hits voxels that were clamped free.
ocm::LaserScan roomWithPostScan(int s)
{
  const double x = 0.5 + 0.07 * (s % 10), y = 1.0 + 0.05 * (s / 10), yaw = 0.3 * s;
  ocm::LaserScan scan = uniformScan(x, y, yaw, 8.0, 8.0, kPi);
  for (std::size_t k = 0; k < scan.size(); ++k)
  {
    const double a = yaw + scan.angles[k], c = std::cos(a), d = std::sin(a);
    double r = 8.0;
    r = std::min(r, c > 0 ? (4.0 - x) / c : c < 0 ? (-1.0 - x) / c : r);
    r = std::min(r, d > 0 ? (4.0 - y) / d : d < 0 ? (-1.0 - y) / d : r);
    if (s >= 10 && s < 25)
    {
      const double px = 2.5 - x, py = 1.5 - y, along = px * c + py * d, across2 = px * px + py * py - along * along;
      if (along > 0 && across2 < 0.09)
        r = std::min(r, along - std::sqrt(0.09 - across2));
    }
    scan.ranges[k] = k % 11 == 0 ? 8.0 : r;  // some no-returns
  }
  return scan;
}

TEST(RangeLimit, SkippedClampedUpdatesLeaveOctoMapsTree)
{
  // The ClampIndex skips the updates of voxels at their bounds: the tree must be insertPointCloud's, voxel for
  // voxel, all the way, also where the post appears in clamped-free space and leaves again.
  ocm::OnlineMap map;
  octomap::OcTree ref(0.05);
  for (int s = 0; s < 40; ++s)
  {
    const ocm::LaserScan scan = roomWithPostScan(s);
    map.insertScan(scan);
    insertAsPointCloud(ref, scan);
    ASSERT_EQ(leaves(map.tree()), leaves(ref)) << "after scan " << s;
    ASSERT_EQ(wholeTree(map.tree()), wholeTree(ref)) << "inner nodes differ after scan " << s;
  }
  EXPECT_EQ(map.tree().size(), ref.size());
  EXPECT_GT(map.skippedUpdates(), 0u) << "no update was skipped: the test does not exercise the ClampIndex";
  // The post's voxels were occupied and are free again.
  const octomap::OcTreeNode* post = map.tree().search(2.21, 1.5, 0.15);
  ASSERT_NE(post, nullptr);
  EXPECT_FALSE(map.tree().isNodeOccupied(post));
}

TEST(RangeLimit, TilesReadWithTheMapsHintsAreThoseOfTheTreeSearch)
{
  // The projection reads the voxels the ClampIndex knows at a bound from it, and searches only the z levels the
  // tree's leaves cover (OnlineMap::hints()): every tile of the room must get the class the plain search gives,
  // after every scan, the post's tiles included, and so in a map restored from the saved tree.
  ocm::OnlineMap map;
  const ocm::TileProjection projection(25, 25, Eigen::Vector2d(-1.0, -1.0), 0.2, 0.05);
  std::size_t obstacles = 0, free_tiles = 0, post_seen = 0;
  const auto expectSameClasses = [&](const ocm::OnlineMap& m, const std::string& when) {
    for (int j = 0; j < 25; ++j)
      for (int i = 0; i < 25; ++i)
      {
        const ocm::TileClass searched = projection.classify(m.tree(), i, j);
        ASSERT_EQ(projection.classify(m.tree(), i, j, m.hints()), searched)
            << "tile (" << i << ", " << j << ") " << when;
        obstacles += searched == ocm::TileClass::kObstacle ? 1 : 0;
        free_tiles += searched == ocm::TileClass::kFree ? 1 : 0;
      }
  };
  for (int s = 0; s < 40; ++s)
  {
    map.insertScan(roomWithPostScan(s));
    expectSameClasses(map, "after scan " + std::to_string(s));
    post_seen += projection.classify(map.tree(), 16, 12, map.hints()) == ocm::TileClass::kObstacle ? 1 : 0;
  }
  EXPECT_GT(obstacles, 0u);
  EXPECT_GT(free_tiles, 0u);
  EXPECT_GT(post_seen, 0u) << "the post's tile (2.2-2.4, 1.4-1.6) never classified an obstacle";
  EXPECT_GT(map.clampIndex().pages(), 0u) << "the ClampIndex knows no voxel: the test does not exercise it";
  const ocm::TreeHints hints = map.hints();
  EXPECT_EQ(hints.z_lo, hints.z_hi) << "a planar scan fills one z level";
  // A restored tree: no ClampIndex, and the z levels read from its leaves.
  std::stringstream bytes;
  ASSERT_TRUE(map.tree().writeBinaryConst(bytes));
  auto copy = std::make_unique<octomap::OcTree>(0.05);
  ASSERT_TRUE(copy->readBinary(bytes));
  ocm::OnlineMap restored;
  restored.restoreTree(std::move(copy));
  EXPECT_LE(restored.hints().z_lo, hints.z_lo);
  EXPECT_GE(restored.hints().z_hi, hints.z_hi);
  expectSameClasses(restored, "in the restored map");
  restored.insertScan(roomWithPostScan(12));  // the post again, into the restored tree
  expectSameClasses(restored, "after a scan into the restored map");
}

TEST(RangeLimit, ScansWithTheSameYawAndOtherAnglesAreInsertedAlongTheirOwnBeams)
{
  // The map keeps its beams' directions while the yaw and the angles stay: a scan with the same yaw but other
  // beam angles (another laser on the robot, a changed field of view) must be inserted along its own beams.
  ocm::OnlineMap map;
  octomap::OcTree ref(0.05);
  std::vector<ocm::LaserScan> scans = { uniformScan(1.0, 1.0, 0.4, 2.0, 8.0, 0.5),
                                        uniformScan(1.0, 1.0, 0.4, 2.0, 8.0, 0.5),
                                        uniformScan(1.0, 1.0, 0.4, 2.5, 8.0, 1.5),
                                        uniformScan(1.0, 1.0, 0.4, 2.5, 8.0, 1.5),
                                        uniformScan(1.0, 1.0, 1.9, 2.5, 8.0, 1.5) };
  for (double& a : scans[3].angles)
    a += 0.7;  // as many beams as scan 2, each turned by 40 degrees
  for (std::size_t s = 0; s < scans.size(); ++s)
  {
    map.insertScan(scans[s]);
    insertAsPointCloud(ref, scans[s]);
    ASSERT_EQ(leaves(map.tree()), leaves(ref)) << "after scan " << s;
  }
}

TEST(OctreeAccess, AncestorsSettledAfterLazyUpdatesAreThoseOfUpdatesOneByOne)
{
  // Batches of updates in a small box of voxels, so that siblings reach the same clamped value and their parents
  // are pruned, and later hits expand them again: updated lazily and settled once per batch, the tree (every node,
  // inner ones too) and the changed keys are those of updateNode one update at a time.
  octomap::OcTree one_by_one(0.05), batched(0.05);
  one_by_one.enableChangeDetection(true);
  batched.enableChangeDetection(true);
  const float miss = one_by_one.getProbMissLog(), hit = one_by_one.getProbHitLog();
  std::mt19937 rng(3);
  std::uniform_int_distribution<unsigned> x(32760, 32775), z(32766, 32769), coin(0, 99);
  std::vector<octomap::OcTreeKey> keys;
  std::size_t pruned_max = 0, pruned_before = 0;
  bool expanded_seen = false;
  for (int batch = 0; batch < 60; ++batch)
  {
    keys.clear();
    const unsigned hits = batch % 4 == 3 ? 30 : 2;  // now and then many hits, which expand pruned parents
    for (int n = 0; n < 400; ++n)
    {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(x(rng)), static_cast<octomap::key_type>(x(rng)),
                                 static_cast<octomap::key_type>(z(rng)));
      const float update = coin(rng) < hits ? hit : miss;
      one_by_one.updateNode(k, update, false);
      online_coverage::mapping::octree_access::updateLazy(batched, k, update);
      keys.push_back(k);
    }
    online_coverage::mapping::octree_access::updateAncestors(batched, keys);
    ASSERT_EQ(wholeTree(batched), wholeTree(one_by_one)) << "after batch " << batch;
    std::map<std::tuple<unsigned, unsigned, unsigned>, bool> changed_a, changed_b;
    for (auto it = one_by_one.changedKeysBegin(); it != one_by_one.changedKeysEnd(); ++it)
      changed_a[{ it->first[0], it->first[1], it->first[2] }] = it->second;
    for (auto it = batched.changedKeysBegin(); it != batched.changedKeysEnd(); ++it)
      changed_b[{ it->first[0], it->first[1], it->first[2] }] = it->second;
    ASSERT_EQ(changed_b, changed_a) << "after batch " << batch;
    one_by_one.resetChangeDetection();
    batched.resetChangeDetection();
    std::size_t pruned = 0;  // leaves above the voxel level: parents pruned from 8 equal children
    for (auto it = one_by_one.begin_leafs(), end = one_by_one.end_leafs(); it != end; ++it)
      pruned += it.getDepth() < one_by_one.getTreeDepth() ? 1 : 0;
    pruned_max = std::max(pruned_max, pruned);
    expanded_seen = expanded_seen || pruned < pruned_before;
    pruned_before = pruned;
  }
  EXPECT_GT(pruned_max, 0u) << "nothing was pruned: the test does not exercise it";
  EXPECT_TRUE(expanded_seen) << "no pruned parent was expanded again";
}

TEST(ClampIndex, RemembersStatesPerVoxelAcrossPages)
{
  ocm::ClampIndex index;
  const octomap::OcTreeKey a(32768, 32768, 32770), b(32768 + 63, 32768, 32770), c(32768 + 64, 32768, 32770),
      d(32768, 32768, 32771);
  EXPECT_EQ(index.get(a), ocm::ClampIndex::kUnknown);
  index.set(a, ocm::ClampIndex::kAtMin);
  index.set(c, ocm::ClampIndex::kAtMax);
  EXPECT_EQ(index.pages(), 2u);  // c is in the next page in x
  EXPECT_EQ(index.get(a), ocm::ClampIndex::kAtMin);
  EXPECT_EQ(index.get(b), ocm::ClampIndex::kUnknown);  // same page, another voxel
  EXPECT_EQ(index.get(c), ocm::ClampIndex::kAtMax);
  EXPECT_EQ(index.get(d), ocm::ClampIndex::kUnknown);  // another z level
  index.set(d, ocm::ClampIndex::kUnknown);
  EXPECT_EQ(index.pages(), 2u) << "setting kUnknown must not allocate a page";
  index.set(a, ocm::ClampIndex::kUnknown);
  EXPECT_EQ(index.get(a), ocm::ClampIndex::kUnknown);
  index.clear();
  EXPECT_EQ(index.get(c), ocm::ClampIndex::kUnknown);
  EXPECT_EQ(index.pages(), 0u);
}

TEST(ClampIndex, PageCacheAgreesWithAMapOfEveryState)
{
  // The index caches the pages last asked for, absent ones too, in slots that pages 8 apart share: states set
  // and read in a random order over 24 x 24 pages of three z levels (slots reused, absent pages created) must
  // read back as a plain map of every state says.
  ocm::ClampIndex index;
  std::map<std::tuple<unsigned, unsigned, unsigned>, ocm::ClampIndex::State> truth;
  std::mt19937 rng(5);
  std::uniform_int_distribution<unsigned> xy(32768 - 12 * 64, 32768 + 12 * 64 - 1), zs(32769, 32771), st(0, 2);
  for (int n = 0; n < 200000; ++n)
  {
    const octomap::OcTreeKey k(static_cast<octomap::key_type>(xy(rng)), static_cast<octomap::key_type>(xy(rng)),
                               static_cast<octomap::key_type>(zs(rng)));
    const auto at = std::make_tuple(unsigned(k[0]), unsigned(k[1]), unsigned(k[2]));
    if (n % 3 == 0)
    {
      const auto s = static_cast<ocm::ClampIndex::State>(st(rng));
      index.set(k, s);
      truth[at] = s;
    }
    const auto it = truth.find(at);
    ASSERT_EQ(index.get(k), it == truth.end() ? ocm::ClampIndex::kUnknown : it->second) << "step " << n;
  }
  EXPECT_GT(index.pages(), 24u * 24u * 2u);
  index.clear();
  for (const auto& [at, s] : truth)
    ASSERT_EQ(index.get(octomap::OcTreeKey(static_cast<octomap::key_type>(std::get<0>(at)),
                                           static_cast<octomap::key_type>(std::get<1>(at)),
                                           static_cast<octomap::key_type>(std::get<2>(at)))),
              ocm::ClampIndex::kUnknown);
}

TEST(ClampIndex, KnowsABlockWhoseVoxelsAreAllClampedFree)
{
  ocm::ClampIndex index;
  const unsigned x0 = 32768 + 8, y0 = 32768 + 16, z = 32770;  // the block of keys [x0, x0 + 8) x [y0, y0 + 8)
  const octomap::OcTreeKey corner(x0, y0, z), last(x0 + 7, y0 + 7, z);
  for (unsigned y = y0; y < y0 + 8; ++y)
    for (unsigned x = x0; x < x0 + 8; ++x)
    {
      EXPECT_FALSE(index.blockAtMin(corner)) << "the block is not full before its last voxel";
      index.set(octomap::OcTreeKey(x, y, z), ocm::ClampIndex::kAtMin);
    }
  EXPECT_TRUE(index.blockAtMin(corner));
  EXPECT_TRUE(index.blockAtMin(last));
  EXPECT_FALSE(index.blockAtMin(octomap::OcTreeKey(x0 + 8, y0, z))) << "the next block in x";
  EXPECT_FALSE(index.blockAtMin(octomap::OcTreeKey(x0, y0 - 1, z))) << "the block below";
  EXPECT_FALSE(index.blockAtMin(octomap::OcTreeKey(x0, y0, z + 1))) << "another z level";
  index.set(last, ocm::ClampIndex::kAtMin);  // setting a state again does not count it twice
  index.set(last, ocm::ClampIndex::kAtMax);  // a hit clamped it occupied
  EXPECT_FALSE(index.blockAtMin(corner));
  index.set(last, ocm::ClampIndex::kUnknown);
  EXPECT_FALSE(index.blockAtMin(corner));
  index.set(last, ocm::ClampIndex::kAtMin);
  EXPECT_TRUE(index.blockAtMin(corner));
  index.clear();
  EXPECT_FALSE(index.blockAtMin(corner));
}

TEST(RangeLimit, NoReturnAndFarHitsClearOnlyUpToTheLimit)
{
  ocm::OnlineMapConfig config;
  config.max_range = 2.0;
  ocm::OnlineMap map(config);
  // A real laser: 81.8 m maximum; half the beams read no return, half a wall at 20 m.
  ocm::LaserScan scan = uniformScan(0.0, 0.0, 0.0, 20.0, 81.8, 0.2);
  for (std::size_t k = 0; k < scan.ranges.size(); k += 2)
    scan.ranges[k] = 81.8;
  const ocm::InsertStats st = map.insertScan(scan);
  EXPECT_FALSE(st.scan_rejected);
  EXPECT_EQ(st.clipped, scan.size() / 2);  // the far hits; no-returns are not "clipped"
  const octomap::OcTree& tree = map.tree();
  const octomap::OcTreeNode* near = tree.search(1.5, 0.0, 0.15);
  ASSERT_NE(near, nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(near));
  EXPECT_EQ(tree.search(2.2, 0.0, 0.15), nullptr) << "cleared beyond the 2 m limit";
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
  {
    EXPECT_FALSE(tree.isNodeOccupied(*it)) << "a far hit was marked at " << it.getCoordinate();
    EXPECT_LE(it.getCoordinate().norm(), 2.0 + 0.1);
  }
}

TEST(RangeLimit, HitsInsideTheLimitAreMarked)
{
  ocm::OnlineMapConfig config;
  config.max_range = 3.0;
  ocm::OnlineMap map(config);
  map.insertScan(uniformScan(0.0, 0.0, 0.0, 2.52, 81.8, 0.1));
  const octomap::OcTreeNode* wall = map.tree().search(2.52, 0.0, 0.15);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(map.tree().isNodeOccupied(wall));
}

TEST(RangeLimit, TheExtentBoundsTheTree)
{
  ocm::OnlineMapConfig config;
  config.extent = Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(4.0, 4.0));
  ocm::OnlineMap map(config);
  // Looking towards -x from inside: a wall at x = -3 lies outside the box.
  const ocm::InsertStats st = map.insertScan(uniformScan(1.0, 2.0, kPi, 4.0, 8.0, 0.3));
  EXPECT_EQ(st.clipped, st.hits);
  const octomap::OcTreeNode* inside = map.tree().search(0.5, 2.0, 0.15);
  ASSERT_NE(inside, nullptr);
  EXPECT_FALSE(map.tree().isNodeOccupied(inside));
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it)
  {
    EXPECT_GE(it.getCoordinate().x(), -0.05) << "voxel outside the extent";
    EXPECT_FALSE(map.tree().isNodeOccupied(*it));
  }
  // From outside the box, the part of each beam inside it is inserted.
  ocm::OnlineMap map2(config);
  map2.insertScan(uniformScan(-1.0, 2.0, 0.0, 3.02, 8.0, 0.05));
  const octomap::OcTreeNode* wall = map2.tree().search(2.02, 2.0, 0.15);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(map2.tree().isNodeOccupied(wall));
  EXPECT_EQ(map2.tree().search(-0.5, 2.0, 0.15), nullptr);
}

TEST(RangeLimit, TheMemoryBoundKeepsTheTreeAndDropsLaterScans)
{
  oc::CoverageModel model(20, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig config;
  config.map.max_memory_mb = 0.001;  // ~1 kB: the first scan reaches it
  ocm::ScanMapper mapper(model, config);
  mapper.insertScan(uniformScan(1.0, 2.0, 0.0, 2.0, 8.0), model);
  ASSERT_TRUE(mapper.map().memoryFull());
  EXPECT_GE(mapper.map().memoryBytes(), 1000u);
  const std::size_t nodes = mapper.map().tree().size();
  const std::size_t known = model.size() - model.count(TileState::kUnknown);
  const oc::SenseResult r = mapper.insertScan(uniformScan(3.0, 2.0, kPi, 2.5, 8.0), model);
  EXPECT_EQ(r.changed_tiles, 0u);
  EXPECT_EQ(mapper.stats().dropped_scans, 1u);
  EXPECT_EQ(mapper.stats().rejected_scans, 0u);
  EXPECT_EQ(mapper.map().tree().size(), nodes);
  EXPECT_EQ(model.size() - model.count(TileState::kUnknown), known);
}

TEST(RangeLimit, InvalidLimitsThrow)
{
  ocm::OnlineMapConfig c;
  c.max_range = 0.0;
  EXPECT_THROW(ocm::OnlineMap{ c }, std::invalid_argument);
  c = {};
  c.max_range = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ocm::OnlineMap{ c }, std::invalid_argument);
  c = {};
  c.max_memory_mb = -1.0;
  EXPECT_THROW(ocm::OnlineMap{ c }, std::invalid_argument);
  c = {};
  c.extent = Eigen::AlignedBox2d(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 1.0));
  EXPECT_THROW(ocm::OnlineMap{ c }, std::invalid_argument);
}

/// A person at x = 2.5 m in front of a wall at x = 3.5 m, both seen from (1, 2.1) along +x (+-14 degrees).
struct Reopen : ::testing::Test
{
  oc::CoverageModel model{ 25, 20, Eigen::Vector2d::Zero(), 0.2 };
  ocm::LaserScan person = uniformScan(1.0, 2.1, 0.0, 1.52, 8.0, 0.25);
  ocm::LaserScan wall = uniformScan(1.0, 2.1, 0.0, 2.52, 8.0, 0.25);
  static constexpr int kPersonTile = 12;  // x = 2.47 - 2.52 m: tile column 12, row 10 (y 2.0 - 2.2)

  ocm::ScanMapperConfig config(bool clear) const
  {
    ocm::ScanMapperConfig c;
    c.clear_obstacles = clear;
    return c;
  }
  oc::TileState personTile() const { return model.state({ kPersonTile, 10 }); }
};

TEST_F(Reopen, AnObstacleTileBecomesFreeOnceItsVoxelsAreClearlyFree)
{
  ocm::ScanMapper mapper(model, config(true));
  for (int k = 0; k < 3; ++k)
    mapper.insertScan(person, model);
  ASSERT_EQ(personTile(), TileState::kObstacle);
  // The person leaves: beams pass the tile to the wall. The voxels first fall below 0.5 (the projection
  // says free), and only some scans later below 0.2: hysteresis keeps the obstacle until then.
  int scans = 0, projected_free = 0;
  while (personTile() == TileState::kObstacle && scans < 40)
  {
    mapper.insertScan(wall, model);
    ++scans;
    if (projected_free == 0 && mapper.projection().at(kPersonTile, 10) == ocm::TileClass::kFree)
      projected_free = scans;
  }
  EXPECT_EQ(personTile(), TileState::kFree) << "still an obstacle after " << scans << " clearing scans";
  ASSERT_GT(projected_free, 0);
  EXPECT_GT(scans, projected_free) << "re-opened without hysteresis";
  EXPECT_LT(scans, 20);
  EXPECT_GE(mapper.stats().reopened_obstacles, 1u);  // the person spans a few tiles of column 12
  // The wall itself stays an obstacle.
  EXPECT_EQ(model.state({ 17, 10 }), TileState::kObstacle);
}

TEST_F(Reopen, OffTheObstacleStaysAndCoveredStaysCovered)
{
  ocm::ScanMapper mapper(model, config(false));
  for (int k = 0; k < 3; ++k)
    mapper.insertScan(person, model);
  for (int k = 0; k < 30; ++k)
    mapper.insertScan(wall, model);
  EXPECT_EQ(personTile(), TileState::kObstacle);
  EXPECT_GT(mapper.stats().kept_obstacles, 0u);
  EXPECT_EQ(mapper.stats().reopened_obstacles, 0u);

  // With clearing on, a covered tile is never made an obstacle nor anything else.
  oc::CoverageModel other(25, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapper on(other, config(true));
  on.insertScan(wall, other);
  ASSERT_TRUE(other.markCovered({ kPersonTile, 10 }));
  for (int k = 0; k < 3; ++k)
    on.insertScan(person, other);
  for (int k = 0; k < 30; ++k)
    on.insertScan(wall, other);
  EXPECT_EQ(other.state({ kPersonTile, 10 }), TileState::kCovered);
}

TEST_F(Reopen, AnObstacleThatIsStillThereIsNotReopened)
{
  // A thin obstacle hit by some beams and passed by others: its voxels never fall to the re-open level.
  ocm::ScanMapper mapper(model, config(true));
  for (int k = 0; k < 40; ++k)
    mapper.insertScan(k % 2 ? wall : person, model);
  EXPECT_EQ(personTile(), TileState::kObstacle);
}

TEST_F(Reopen, StrayHitsHealWithConfirmScansAndConfirmedObstaclesStay)
{
  // Clearing off, confirm_scans 3. A stray obstacle (hit in 2 scans: a noisy reading in front of the wall) heals
  // once its voxels are seen free; one hit in 3 scans is confirmed and stays, however often it is seen free after.
  auto run = [&](int confirm, int person_scans) {
    oc::CoverageModel m(25, 20, Eigen::Vector2d::Zero(), 0.2);
    ocm::ScanMapperConfig c = config(false);
    c.confirm_scans = confirm;
    ocm::ScanMapper mapper(m, c);
    for (int k = 0; k < person_scans; ++k)
      mapper.insertScan(person, m);
    EXPECT_EQ(m.state({ kPersonTile, 10 }), TileState::kObstacle);
    for (int k = 0; k < 40; ++k)
      mapper.insertScan(wall, m);
    EXPECT_EQ(m.state({ 17, 10 }), TileState::kObstacle);  // the wall, hit in every scan, stays
    return m.state({ kPersonTile, 10 });
  };
  EXPECT_EQ(run(3, 2), TileState::kFree);
  EXPECT_EQ(run(3, 3), TileState::kObstacle);
  EXPECT_EQ(run(0, 1), TileState::kObstacle);  // off: obstacle tiles stay obstacles
  oc::CoverageModel m(25, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig c;
  c.confirm_scans = -1;
  EXPECT_THROW(ocm::ScanMapper(m, c), std::invalid_argument);
  c.confirm_scans = 256;
  EXPECT_THROW(ocm::ScanMapper(m, c), std::invalid_argument);
}

TEST(ScanMapper, ReopenProbabilityIsChecked)
{
  oc::CoverageModel model(20, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig c;
  c.reopen_probability = 0.5;
  EXPECT_THROW(ocm::ScanMapper(model, c), std::invalid_argument);
  c.reopen_probability = 0.0;
  EXPECT_THROW(ocm::ScanMapper(model, c), std::invalid_argument);
}

// The frame shift (ScanMapperConfig::frame_shift) moves the tree, not the world: a grid and a cloud moved by a
// quarter voxel, inserted with that shift, give the tiles of the unmoved grid and cloud inserted without one; the
// same moved grid without the shift puts the wall's voxel centres on tile edges and loses the tile in front of it.
TEST(ScanMapper, AFrameShiftPutsAGridOffTheVoxelsOnThemAgain)
{
  const auto wall = [](const Eigen::Vector3d& move) {
    std::vector<Eigen::Vector3d> pts;
    for (double y = 0.5; y <= 3.5; y += 0.01)
      pts.push_back(Eigen::Vector3d(3.0, y, 0.15) + move);  // on the edge between tile columns 14 and 15
    return pts;
  };
  const auto tiles = [&](const Eigen::Vector2d& move, const Eigen::Vector2d& shift) {
    oc::CoverageModel model(20, 20, move, 0.2);
    ocm::ScanMapperConfig c;
    c.frame_shift = shift;
    ocm::ScanMapper mapper(model, c);
    const Eigen::Vector3d m3(move.x(), move.y(), 0.0);
    mapper.insertCloud(Eigen::Vector3d(1.0, 2.0, 0.15) + m3, wall(m3), 8.0, model);
    std::vector<TileState> out;
    for (int k = 0; k < static_cast<int>(model.size()); ++k)
      out.push_back(model.stateAt(k));
    return out;
  };
  const Eigen::Vector2d move(0.0125, 0.025);  // a quarter and a half voxel of 0.05 m
  const Eigen::Vector2d shift = ocm::voxelFrameShift(move, 0.2, 0.05);
  ASSERT_FALSE(shift.isZero());
  const std::vector<TileState> reference = tiles(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  EXPECT_EQ(tiles(move, shift), reference);
  EXPECT_EQ(reference[10 * 20 + 14], TileState::kFree);  // the tile in front of the wall
  EXPECT_EQ(reference[10 * 20 + 15], TileState::kObstacle);
  EXPECT_NE(tiles(move, Eigen::Vector2d::Zero()), reference) << "the reproduction: the unshifted tree loses tiles";
  // More than a voxel is not a shift onto the lattice: one clear error naming the field.
  oc::CoverageModel model(20, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig c;
  c.frame_shift = { 0.2, 0.0 };
  try
  {
    ocm::ScanMapper mapper(model, c);
    ADD_FAILURE() << "a shift of 0.2 m for 0.05 m voxels was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("frame_shift"), std::string::npos) << e.what();
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// ---------------------------------------------------------------- a growing grid

TEST(GrowingGrid, TheLaserOnAGrowingGridSeesWhatItSeesOnTheWholeGrid)
{
  // The same scans, from poses all over map2, into a model of the map's grid and into one that starts as an
  // 8 x 8 chunk at the first pose and grows: every tile of the map ends in the same state in both.
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map2.yaml", 0.1);
  std::vector<Tile> poses;
  for (int j = 2; j < truth.rows; j += 7)
    for (int i = 2; i < truth.cols; i += 9)
      if (truth.isFree({ i, j }))
        poses.push_back({ i, j });
  ASSERT_GT(poses.size(), 10u);
  oc::CoverageModel whole = oc::makeModel(truth);
  const Eigen::Vector2d first = truth.tileCenter(poses.front());
  oc::CoverageModel grown(8, 8, first - Eigen::Vector2d(4.5, 4.5) * truth.tile_size, truth.tile_size);
  oc::GrowthPolicy g;
  g.enabled = true;
  g.chunk = 8;
  grown.setGrowthPolicy(g);
  ocm::LaserSensorConfig config;
  ocm::LaserSensor whole_laser(truth, config);
  ocm::LaserSensor grown_laser(truth, grown, config);
  for (const Tile& t : poses)
  {
    const Eigen::Vector2d c = truth.tileCenter(t);
    whole_laser.sense({ c.x(), c.y(), 0.3 }, whole);
    grown_laser.sense({ c.x(), c.y(), 0.3 }, grown);
  }
  EXPECT_GT(grown.layoutEpoch(), 3u);
  EXPECT_EQ(grown_laser.projection().cols(), grown.cols());
  std::size_t known = 0;
  for (int j = 0; j < truth.rows; ++j)
    for (int i = 0; i < truth.cols; ++i)
    {
      const TileState w = whole.state({ i, j });
      const auto t = grown.worldToTile(truth.tileCenter({ i, j }));
      const TileState s = t ? grown.state(*t) : TileState::kUnknown;
      ASSERT_EQ(s, w) << "tile (" << i << ", " << j << ")";
      known += w != TileState::kUnknown;
    }
  EXPECT_GT(known, whole.size() / 2);
  // Nothing known outside the map's grid (the laser does not see through the outer walls), and the grid holds
  // what was seen, not much more.
  EXPECT_EQ(grown.size() - grown.count(TileState::kUnknown), known);
  EXPECT_LE(grown.size(), 4 * whole.size());
}

TEST(GrowingGrid, AGridThatGrewIsFollowedAnotherIsRejected)
{
  oc::CoverageModel model(20, 20, Eigen::Vector2d::Zero(), 0.2);
  oc::GrowthPolicy g;
  g.enabled = true;
  g.chunk = 4;
  model.setGrowthPolicy(g);
  ocm::ScanMapper mapper(model, ocm::ScanMapperConfig{});
  // A wall beyond the grid on the west: the model grows and the projection follows.
  std::vector<Eigen::Vector3d> pts;
  for (double y = 1.0; y <= 3.0; y += 0.01)
    pts.emplace_back(-2.01, y, 0.15);
  mapper.insertCloud({ 1.0, 2.0, 0.15 }, pts, 8.0, model);
  EXPECT_LT(model.origin().x(), -2.0);
  EXPECT_EQ(mapper.projection().cols(), model.cols());
  const auto wall = model.worldToTile(Eigen::Vector2d(-2.1, 2.0));  // the tile [-2.2, -2.0) holding x = -2.01
  ASSERT_TRUE(wall);
  EXPECT_EQ(model.state(*wall), TileState::kObstacle);
  EXPECT_EQ(model.state(*model.worldToTile(Eigen::Vector2d(-1.0, 2.0))), TileState::kFree);
  // A model that did not grow but has another grid is still an error.
  oc::CoverageModel other(model.cols() + 3, model.rows(), model.origin(), 0.2);
  EXPECT_THROW(mapper.insertCloud({ 1.0, 2.0, 0.15 }, pts, 8.0, other), std::invalid_argument);
}

namespace
{
/// A ring of walls 1.2 m around (x, y) seen by a full scan: the 3 x 3 tiles around the sensor become known.
ocm::LaserScan ringScan(double x, double y, double yaw = 0.0) { return uniformScan(x, y, yaw, 1.2, 8.0, kPi); }

/// Marks the free tiles of columns i0..i1, rows j0..j1 covered (where the robot has been).
void coverBox(oc::CoverageModel& model, int i0, int i1, int j0, int j1)
{
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (model.state({ i, j }) == TileState::kFree)
      {
        ASSERT_TRUE(model.markCovered({ i, j }));
      }
}
}  // namespace

TEST(MotionFilter, OffByDefaultEveryScanIsInserted)
{
  oc::CoverageModel model(30, 30, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapper mapper(model, ocm::ScanMapperConfig{});
  for (int k = 0; k < 3; ++k)
    mapper.insertScan(ringScan(3.0, 3.0), model);
  EXPECT_EQ(mapper.stats().filtered_scans, 0u);
  EXPECT_EQ(mapper.map().scansInserted(), 3u);
}

TEST(MotionFilter, AScanIsLeftOutUntilTheRobotHasMovedFarEnough)
{
  oc::CoverageModel model(30, 30, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig config;
  config.linear_update = 0.5;
  ocm::ScanMapper mapper(model, config);
  mapper.insertScan(ringScan(3.0, 3.0), model);
  ASSERT_EQ(mapper.map().scansInserted(), 1u);
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      ASSERT_EQ(model.state({ 15 + di, 15 + dj }), TileState::kFree);
  EXPECT_FALSE(mapper.filterScan({ 3.1, 3.0, 0.0 }, model)) << "free tiles not covered yet around the robot";
  coverBox(model, 13, 21, 14, 16);  // the robot has been there: from now on scans may be left out
  const std::size_t nodes = mapper.map().tree().size();
  // 0.3 m on, turned by 90 degrees: a turn is no trigger when angular_update is 0.
  const oc::SenseResult r = mapper.insertScan(ringScan(3.3, 3.0, kPi / 2), model);
  EXPECT_EQ(r.changed_tiles, 0u);
  EXPECT_EQ(mapper.stats().filtered_scans, 1u);
  EXPECT_EQ(mapper.stats().scans, 2u);
  EXPECT_EQ(mapper.map().scansInserted(), 1u);
  EXPECT_EQ(mapper.map().tree().size(), nodes);
  // 0.5 m from the last inserted scan (not from the one left out): inserted.
  mapper.insertScan(ringScan(3.5, 3.0), model);
  EXPECT_EQ(mapper.map().scansInserted(), 2u);
  EXPECT_TRUE(mapper.filterScan({ 3.7, 3.0, 0.0 }, model));
  EXPECT_FALSE(mapper.filterScan({ 4.0, 3.0, 0.0 }, model));
}

TEST(MotionFilter, TurningTriggersWhenAngularUpdateIsSet)
{
  oc::CoverageModel model(30, 30, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig config;
  config.linear_update = 1.0;
  config.angular_update = 0.5;
  ocm::ScanMapper mapper(model, config);
  mapper.insertScan(ringScan(3.0, 3.0, 3.0), model);
  coverBox(model, 14, 16, 14, 16);
  EXPECT_TRUE(mapper.filterScan({ 3.0, 3.0, 3.4 }, model));
  EXPECT_FALSE(mapper.filterScan({ 3.0, 3.0, 3.6 }, model));
  EXPECT_FALSE(mapper.filterScan({ 3.0, 3.0, 3.0 - 2.0 * kPi + 0.6 }, model)) << "the turn is taken modulo 2 pi";
  EXPECT_TRUE(mapper.filterScan({ 3.0, 3.0, 3.0 + 2.0 * kPi }, model));
}

TEST(MotionFilter, AnUnknownOrUncoveredTileAroundTheRobotAlwaysTakesTheScan)
{
  oc::CoverageModel model(30, 30, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig config;
  config.linear_update = 5.0;
  ocm::ScanMapper mapper(model, config);
  // A narrow scan (+-0.2 rad towards +x): the tiles behind the robot stay unknown.
  mapper.insertScan(uniformScan(3.0, 3.0, 0.0, 1.2, 8.0, 0.2), model);
  ASSERT_EQ(model.state({ 14, 15 }), TileState::kUnknown);
  coverBox(model, 14, 16, 14, 16);
  EXPECT_FALSE(mapper.filterScan({ 3.05, 3.0, 0.0 }, model)) << "an unknown tile behind the robot";
  mapper.insertScan(ringScan(3.05, 3.0), model);
  EXPECT_EQ(mapper.map().scansInserted(), 2u);
  ASSERT_EQ(model.state({ 14, 15 }), TileState::kFree);
  EXPECT_FALSE(mapper.filterScan({ 3.1, 3.0, 0.0 }, model)) << "a free tile not covered yet";
  coverBox(model, 14, 16, 14, 16);
  EXPECT_TRUE(mapper.filterScan({ 3.1, 3.0, 0.0 }, model)) << "all 3 x 3 tiles covered now";
}

TEST(MotionFilter, NegativeOrNonFiniteThresholdsAreRejected)
{
  oc::CoverageModel model(10, 10, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig config;
  config.linear_update = -0.1;
  EXPECT_THROW(ocm::ScanMapper(model, config), std::invalid_argument);
  config.linear_update = 0.0;
  config.angular_update = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ocm::ScanMapper(model, config), std::invalid_argument);
}
