// forEachPlanarRayKey gives the keys octomap::OcTree::computeRayKeys gives, in the same order, for rays in one z
// plane; it declines rays that are not planar or leave the key range.
#include <online_coverage/mapping/planar_ray.h>

#include <gtest/gtest.h>

#include <cmath>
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
