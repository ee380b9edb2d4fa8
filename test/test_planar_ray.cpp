// forEachPlanarRayKey gives the keys octomap::OcTree::computeRayKeys gives, in the same order, for rays in one z
// plane; it declines rays that are not planar or leave the key range.
#include <online_coverage/mapping/planar_ray.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace ocm = online_coverage::mapping;

namespace
{
std::vector<octomap::OcTreeKey> walked(const octomap::OcTree& tree, const octomap::point3d& a,
                                       const octomap::point3d& b, bool* planar = nullptr)
{
  std::vector<octomap::OcTreeKey> keys;
  const bool ok = ocm::forEachPlanarRayKey(tree, a, b, [&](const octomap::OcTreeKey& k) { keys.push_back(k); });
  if (planar)
    *planar = ok;
  return keys;
}

std::vector<octomap::OcTreeKey> octomaps(const octomap::OcTree& tree, const octomap::point3d& a,
                                         const octomap::point3d& b)
{
  octomap::KeyRay ray;
  EXPECT_TRUE(tree.computeRayKeys(a, b, ray));
  return std::vector<octomap::OcTreeKey>(ray.begin(), ray.end());
}

std::string text(const octomap::point3d& a, const octomap::point3d& b)
{
  return "(" + std::to_string(a.x()) + ", " + std::to_string(a.y()) + ", " + std::to_string(a.z()) + ") -> (" +
         std::to_string(b.x()) + ", " + std::to_string(b.y()) + ")";
}

// The keys of the skipping walk, and computeRayKeys' keys outside the skipped blocks (3-bit blocks: 8 x 8 keys).
struct Skipped
{
  std::vector<octomap::OcTreeKey> walked, expected;
  std::size_t asked = 0;
};

template <typename Skip>
Skipped skipping(const octomap::OcTree& tree, const octomap::point3d& a, const octomap::point3d& b, Skip skip)
{
  Skipped out;
  static ocm::PlanarRayTimes times;
  const bool ok = ocm::forEachPlanarRayKeySkipping<3>(
      tree, a, b, times,
      [&](const octomap::OcTreeKey& k) {
        ++out.asked;
        return skip(k);
      },
      [&](const octomap::OcTreeKey& k) { out.walked.push_back(k); });
  EXPECT_TRUE(ok);
  for (const octomap::OcTreeKey& k : octomaps(tree, a, b))
    if (!skip(k))
      out.expected.push_back(k);
  return out;
}

// A block skipped or not by a hash of its coordinates: `share` of the blocks, at random.
struct HashedBlocks
{
  unsigned share_per_256;
  bool operator()(const octomap::OcTreeKey& k) const
  {
    const std::uint32_t bx = k[0] >> 3, by = k[1] >> 3;
    std::uint32_t h = bx * 73856093u ^ by * 19349663u ^ share_per_256 * 83492791u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return (h & 255u) < share_per_256;
  }
};

}  // namespace

TEST(PlanarRay, SameKeysAsComputeRayKeysOnRandomRays)
{
  for (const double resolution : { 0.05, 0.02, 0.034 })
  {
    octomap::OcTree tree(resolution);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> pos(-20.0f, 20.0f), len(0.0f, 12.0f), ang(-3.1416f, 3.1416f);
    std::size_t keys = 0;
    for (int n = 0; n < 20000; ++n)
    {
      const float z = 0.15f;
      const octomap::point3d a(pos(rng), pos(rng), z);
      const float r = len(rng), t = ang(rng);
      const octomap::point3d b(a.x() + r * std::cos(t), a.y() + r * std::sin(t), z);
      bool planar = false;
      const auto mine = walked(tree, a, b, &planar);
      ASSERT_TRUE(planar);
      ASSERT_EQ(mine, octomaps(tree, a, b)) << text(a, b) << " at " << resolution << " m";
      keys += mine.size();
    }
    EXPECT_GT(keys, 20000u * 50u);  // the rays are long enough to cross many voxels
  }
}

TEST(PlanarRay, SameKeysOnAxesDiagonalsAndVoxelBorders)
{
  octomap::OcTree tree(0.05);
  std::vector<std::pair<octomap::point3d, octomap::point3d>> rays;
  const float z = 0.175f;
  // From a voxel centre, a voxel corner and a voxel border, along the axes, the diagonals and a shallow slope.
  for (const octomap::point3d& a : { octomap::point3d(0.025f, 0.025f, z), octomap::point3d(0.0f, 0.0f, z),
                                     octomap::point3d(1.0f, -0.35f, z), octomap::point3d(-2.5f, 3.05f, z) })
    for (const auto& d :
         { octomap::point3d(1, 0, 0), octomap::point3d(-1, 0, 0), octomap::point3d(0, 1, 0), octomap::point3d(0, -1, 0),
           octomap::point3d(1, 1, 0), octomap::point3d(-1, 1, 0), octomap::point3d(1, -1, 0),
           octomap::point3d(-1, -1, 0), octomap::point3d(1, 0.001f, 0), octomap::point3d(-0.3f, 1, 0) })
      for (const float r : { 0.0f, 0.01f, 0.05f, 0.5f, 1.0f, 3.333f, 10.0f })
        rays.emplace_back(a, a + d.normalized() * r);
  for (const auto& [a, b] : rays)
    ASSERT_EQ(walked(tree, a, b), octomaps(tree, a, b)) << text(a, b);
}

TEST(PlanarRay, SkippingWalkLeavesOutExactlyTheSkippedBlocks)
{
  for (const double resolution : { 0.05, 0.02, 0.034 })
  {
    octomap::OcTree tree(resolution);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(-20.0f, 20.0f), len(0.0f, 12.0f), ang(-3.1416f, 3.1416f);
    std::uniform_int_distribution<int> corner(0, 3);
    std::size_t skipped_keys = 0, walked_keys = 0;
    for (int n = 0; n < 20000; ++n)
    {
      const float z = 0.15f;
      octomap::point3d a(pos(rng), pos(rng), z);
      if (corner(rng) == 0)  // a quarter of the rays start on a voxel corner (ties between the axes)
        a = octomap::point3d(static_cast<float>(std::round(a.x() / resolution) * resolution),
                             static_cast<float>(std::round(a.y() / resolution) * resolution), z);
      const float r = len(rng), t = ang(rng);
      const octomap::point3d b(a.x() + r * std::cos(t), a.y() + r * std::sin(t), z);
      const HashedBlocks blocks{ static_cast<unsigned>(n % 257) };  // 0 to 100 % of the blocks skipped
      const Skipped s = skipping(tree, a, b, blocks);
      ASSERT_EQ(s.walked, s.expected) << text(a, b) << " at " << resolution << " m, " << blocks.share_per_256
                                      << "/256 of the blocks skipped";
      walked_keys += s.walked.size();
      skipped_keys += octomaps(tree, a, b).size() - s.walked.size();
    }
    EXPECT_GT(walked_keys, 20000u * 10u);
    EXPECT_GT(skipped_keys, 20000u * 10u);  // both kinds of block were crossed often
  }
}

TEST(PlanarRay, SkippingWalkOnAxesDiagonalsBlockBordersAndLongRays)
{
  octomap::OcTree tree(0.05);
  const float z = 0.175f;
  std::vector<std::pair<octomap::point3d, octomap::point3d>> rays;
  // From a voxel centre, a voxel corner, a block corner (0.4 m: 8 keys) and a block border.
  for (const octomap::point3d& a : { octomap::point3d(0.025f, 0.025f, z), octomap::point3d(0.0f, 0.0f, z),
                                     octomap::point3d(0.4f, -0.8f, z), octomap::point3d(1.2f, 0.33f, z) })
    for (const auto& d :
         { octomap::point3d(1, 0, 0), octomap::point3d(-1, 0, 0), octomap::point3d(0, 1, 0), octomap::point3d(0, -1, 0),
           octomap::point3d(1, 1, 0), octomap::point3d(-1, 1, 0), octomap::point3d(1, -1, 0),
           octomap::point3d(-1, -1, 0), octomap::point3d(1, 0.001f, 0), octomap::point3d(-0.3f, 1, 0) })
      for (const float r : { 0.0f, 0.01f, 0.05f, 0.4f, 0.8f, 3.333f, 10.0f, 150.0f })  // 150 m: 3000 keys
        rays.emplace_back(a, a + d.normalized() * r);
  for (const unsigned share : { 0u, 64u, 200u, 256u })
    for (const auto& [a, b] : rays)
    {
      const Skipped s = skipping(tree, a, b, HashedBlocks{ share });
      ASSERT_EQ(s.walked, s.expected) << text(a, b) << ", " << share << "/256 skipped";
    }
  // All blocks skipped: a ray across 10 m of them asks once per block, never per key.
  const Skipped all = skipping(tree, { 0.025f, 0.025f, z }, { 10.225f, 0.025f, z }, HashedBlocks{ 256 });
  EXPECT_TRUE(all.walked.empty());
  EXPECT_EQ(all.asked, 25u + 1u) << "204 keys: 25 blocks of 8 crossed, and the walk ends in the 26th";
}

TEST(PlanarRay, DeclinesRaysThatAreNotPlanarOrLeaveTheKeyRange)
{
  octomap::OcTree tree(0.05);
  bool planar = true;
  EXPECT_TRUE(walked(tree, { 0, 0, 0.1f }, { 1, 1, 0.2f }, &planar).empty());
  EXPECT_FALSE(planar);
  // 0.05 m voxels: the key range ends at 32768 x 0.05 m = 1638.4 m from the origin.
  EXPECT_TRUE(walked(tree, { 0, 0, 0.1f }, { 5000.0f, 0, 0.1f }, &planar).empty());
  EXPECT_FALSE(planar);
  EXPECT_TRUE(walked(tree, { 0.01f, 0.01f, 0.1f }, { 0.02f, 0.02f, 0.1f }, &planar).empty());  // one voxel
  EXPECT_TRUE(planar);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
