// RangeNoiseEstimator measures a laser's range noise from its own scans, and OnlineMap's noise_offset moves hits
// behind a wall's face by that noise: noisy hits stop marking the free voxel in front of the face, a noise-free
// laser gets no offset at all.
#include <online_coverage/mapping/online_map.h>
#include <online_coverage/mapping/range_noise.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ocm = online_coverage::mapping;

namespace
{
// A room [0, 4] x [0, 3] m with a square pillar [2.5, 2.9] x [1.2, 1.6], seen by a 360-beam laser at (x, y).
// The true range of each beam is exact (ray against the room's walls and the pillar's four faces); noise of
// deviation `sigma` is added along the beam.
ocm::LaserScan roomScan(double x, double y, double sigma, std::mt19937& rng, bool pillar = true)
{
  ocm::LaserScan s;
  s.pose = { x, y, 0.3 };
  s.min_range = 0.05;
  s.max_range = 8.0;
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  for (int k = 0; k < 360; ++k)
  {
    const double a = -M_PI + 2.0 * M_PI * k / 360.0;
    const double dx = std::cos(a + s.pose.yaw), dy = std::sin(a + s.pose.yaw);
    double t = std::numeric_limits<double>::infinity();
    // The room's walls, from inside.
    if (dx > 0)
      t = std::min(t, (4.0 - x) / dx);
    if (dx < 0)
      t = std::min(t, (0.0 - x) / dx);
    if (dy > 0)
      t = std::min(t, (3.0 - y) / dy);
    if (dy < 0)
      t = std::min(t, (0.0 - y) / dy);
    if (pillar)  // slab test against the pillar's box
    {
      double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
      const double o[2] = { x, y }, d[2] = { dx, dy }, lo[2] = { 2.5, 1.2 }, hi[2] = { 2.9, 1.6 };
      bool miss = false;
      for (int i = 0; i < 2 && !miss; ++i)
      {
        if (std::abs(d[i]) < 1e-12)
        {
          miss = o[i] < lo[i] || o[i] > hi[i];
          continue;
        }
        double ta = (lo[i] - o[i]) / d[i], tb = (hi[i] - o[i]) / d[i];
        if (ta > tb)
          std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        miss = t0 > t1;
      }
      if (!miss && t0 > 0.0)
        t = std::min(t, t0);
    }
    s.angles.push_back(a);
    s.ranges.push_back(t + (sigma > 0.0 ? noise(rng) : 0.0));
  }
  return s;
}

double estimated(double sigma, bool pillar = true)
{
  std::mt19937 rng(7);
  ocm::RangeNoiseEstimator e;
  for (int i = 0; i < 40; ++i)
    EXPECT_TRUE(e.add(roomScan(0.6 + 0.05 * i, 0.7 + 0.02 * i, sigma, rng, pillar)));
  EXPECT_EQ(e.scans(), 40u);
  return e.sigma();
}
}  // namespace

TEST(RangeNoise, ANoiseFreeLaserGivesNoNoiseCornersAndThePillarsEdgesIncluded)
{
  EXPECT_LT(estimated(0.0), 1e-6);
  EXPECT_LT(estimated(0.0, false), 1e-6);
}

TEST(RangeNoise, TheEstimateFollowsTheRangeNoise)
{
  for (const double sigma : { 0.003, 0.01, 0.02, 0.04 })
  {
    const double e = estimated(sigma);
    EXPECT_NEAR(e, sigma, 0.15 * sigma) << "range noise " << sigma << " m";
  }
}

TEST(RangeNoise, ScansWithTooFewNeighbouringHitsCountForNothing)
{
  ocm::RangeNoiseEstimator e;
  ocm::LaserScan s;
  s.max_range = 8.0;
  for (int k = 0; k < 360; ++k)
  {
    s.angles.push_back(-M_PI + 2.0 * M_PI * k / 360.0);
    s.ranges.push_back(k % 2 ? 8.0 : 2.0);  // every other beam without return: no three neighbouring hits
  }
  EXPECT_FALSE(e.add(s));
  s.ranges.assign(360, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(e.add(s));
  s.ranges.clear();  // and a malformed scan (fewer ranges than angles) is no crash
  EXPECT_FALSE(e.add(s));
  EXPECT_EQ(e.scans(), 0u);
  EXPECT_EQ(e.sigma(), 0.0);
}

namespace
{
// The occupied voxels of the column x in [0.95, 1.0) (the free voxels in front of the wall x = 1.0) after scans
// of a wall at x = 1.0 from the left, with range noise `sigma`.
int occupiedInFront(double sigma, double noise_offset, std::string* tree_bytes = nullptr)
{
  ocm::OnlineMapConfig c;
  c.resolution = 0.05;
  c.noise_offset = noise_offset;
  ocm::OnlineMap map(c);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  for (int i = 0; i < 30; ++i)
  {
    ocm::LaserScan s;
    s.pose = { 0.0, 0.02 * i, 0.0 };
    s.mount_height = 0.125;
    s.max_range = 8.0;
    for (int k = -40; k <= 40; ++k)  // +-40 degrees towards the wall
    {
      const double a = k * M_PI / 180.0;
      s.angles.push_back(a);
      s.ranges.push_back(1.0 / std::cos(a) + (sigma > 0.0 ? noise(rng) : 0.0));
    }
    map.insertScan(s);
  }
  if (tree_bytes)
  {
    std::ostringstream out;
    map.tree().writeBinaryConst(out);
    *tree_bytes = out.str();
  }
  int n = 0;
  for (double y = -0.5; y < 1.1; y += 0.05)
  {
    const octomap::OcTreeNode* v = map.tree().search(0.975, y + 0.025, 0.125);
    n += v && map.tree().isNodeOccupied(v) ? 1 : 0;
  }
  return n;
}
}  // namespace

TEST(RangeNoise, TheNoiseOffsetKeepsNoisyHitsOutOfTheVoxelsInFrontOfAWall)
{
  const int without = occupiedInFront(0.01, 0.0);
  const int with = occupiedInFront(0.01, 2.0);
  EXPECT_GE(without, 10) << "the reproduction: 1 cm noise marks the voxels in front of the face";
  EXPECT_LE(with, 1) << "with the offset the hits land behind the face";
}

TEST(RangeNoise, ANoiseFreeLaserGetsNoOffsetTheTreeIsTheSame)
{
  std::string off, on;
  occupiedInFront(0.0, 0.0, &off);
  occupiedInFront(0.0, 2.0, &on);
  EXPECT_EQ(off, on);
}

TEST(RangeNoise, AnEstimateBelowAMillimetreGivesNoOffset)
{
  ocm::OnlineMapConfig c;
  c.noise_offset = 2.0;
  ocm::OnlineMap map(c);
  std::mt19937 rng(9);
  const ocm::InsertStats quiet = map.insertScan(roomScan(1.0, 1.0, 0.0004, rng));
  EXPECT_GT(map.rangeNoise().sigma(), 0.0002);
  EXPECT_LT(map.rangeNoise().sigma(), ocm::OnlineMap::kNoNoise);
  EXPECT_EQ(quiet.hit_offset, 0.0);
  ocm::OnlineMap noisy_map(c);
  const ocm::InsertStats noisy = noisy_map.insertScan(roomScan(1.0, 1.0, 0.005, rng));
  EXPECT_NEAR(noisy.hit_offset, 2.0 * noisy_map.rangeNoise().sigma(), 1e-12);
  EXPECT_GT(noisy.hit_offset, 0.007);
}

TEST(RangeNoise, TheOffsetIsAtMostHalfAVoxel)
{
  ocm::OnlineMapConfig c;
  c.resolution = 0.05;
  c.noise_offset = 10.0;
  ocm::OnlineMap map(c);
  std::mt19937 rng(5);
  const ocm::InsertStats st = map.insertScan(roomScan(1.0, 1.0, 0.02, rng));
  EXPECT_GT(map.rangeNoise().sigma(), 0.015);
  EXPECT_DOUBLE_EQ(st.hit_offset, 0.025);
  EXPECT_DOUBLE_EQ(map.noiseOffset(), 0.025);
}

TEST(RangeNoise, ABadNoiseOffsetIsNamed)
{
  for (const double k : { -1.0, 11.0, std::numeric_limits<double>::quiet_NaN() })
  {
    ocm::OnlineMapConfig c;
    c.noise_offset = k;
    try
    {
      ocm::OnlineMap map(c);
      ADD_FAILURE() << "accepted noise offset " << k;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("noise offset"), std::string::npos) << e.what();
    }
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
