// RangeNoiseEstimator measures a laser's range noise from its own scans, and OnlineMap's noise_offset moves hits
// behind a wall's face by that noise: noisy hits stop marking the free voxel in front of the face, a noise-free
// laser gets no offset at all.
#include <online_coverage/mapping/online_map.h>
#include <online_coverage/mapping/range_noise.h>
#include <online_coverage/mapping/scan_mapper.h>

#include <gtest/gtest.h>

#include <algorithm>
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

// A noise-free laser among round obstacles drawn in 5 cm pixels (discs of 0.5-3 m radius over about a tenth of a
// 40 m square), as on nav2's 100by100_10 benchmark map: the pixel steps of the round faces put neighbouring hits
// off one line by fractions of a millimetre, more the farther and the more grazing the beam, so the lower quartile
// of a scan's triples is not 0. There the estimate was 1.1 mm, above kNoNoise, and the hit offset of 2.2 mm moved
// hits that ended near a pixel's corner out of the pixel into a free tile (validate_run.py: 1-3 of 221212
// reachable tiles never covered).
double roundObstaclesEstimate(double sigma)
{
  constexpr int kSide = 800;
  constexpr double kRes = 0.05;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(0.0, kSide * kRes), radius(0.5, 3.0);
  std::vector<std::uint8_t> blocked(kSide * kSide, 0);
  std::size_t filled = 0;
  while (filled < blocked.size() / 10)
  {
    const double cx = at(rng), cy = at(rng), rr = radius(rng);
    for (int r = std::max(0, static_cast<int>((cy - rr) / kRes));
         r < std::min(kSide, static_cast<int>((cy + rr) / kRes) + 1); ++r)
      for (int c = std::max(0, static_cast<int>((cx - rr) / kRes));
           c < std::min(kSide, static_cast<int>((cx + rr) / kRes) + 1); ++c)
      {
        auto& b = blocked[static_cast<std::size_t>(r) * kSide + c];
        if (!b && std::hypot((c + 0.5) * kRes - cx, (r + 0.5) * kRes - cy) <= rr)
        {
          b = 1;
          ++filled;
        }
      }
  }
  ocm::LaserConfig config;
  config.range_noise = sigma;
  ocm::RayCastGrid grid(kSide, kSide, kRes, Eigen::Vector2d::Zero(), blocked);
  ocm::SimulatedLaser laser(grid, config);
  ocm::RangeNoiseEstimator e;
  for (int k = 0; k < 400 && e.scans() < 60; ++k)  // poses on the tile centres of a 0.2 m grid, in free space
  {
    const double x = 4.1 + 0.2 * ((k * 37) % 160), y = 4.1 + 0.2 * ((k * 53) % 160);
    if (!grid.blocked(x, y))
      e.add(laser.scan({ x, y, 0.0 }));
  }
  EXPECT_EQ(e.scans(), 60u);
  return e.sigma();
}

TEST(RangeNoise, ANoiseFreeLaserAmongRoundObstaclesGivesNoNoise)
{
  // 0.53 mm when every scan's quartile counted; 0.09 mm now (scans far from every flat face still count theirs).
  EXPECT_LT(roundObstaclesEstimate(0.0), 0.2 * ocm::OnlineMap::kNoNoise);
  // Real noise there is still seen as noise (the pixel steps add to it).
  for (const double sigma : { 0.0005, 0.002, 0.01 })
    EXPECT_GT(roundObstaclesEstimate(sigma), 0.8 * sigma) << "range noise " << sigma << " m";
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

namespace
{
// The occupied voxels in front of a wall at x = 1.0 after 40 scans of a 0.25 degree laser (a Hokuyo UTM-30LX)
// standing 0.3 m before it, with 1 cm of range noise.
int occupiedInFrontUpClose(double noise_vote)
{
  ocm::OnlineMapConfig c;
  c.resolution = 0.05;
  c.noise_vote = noise_vote;
  ocm::OnlineMap map(c);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 40; ++i)
  {
    ocm::LaserScan s;
    s.pose = { 0.7, 0.5, 0.0 };
    s.mount_height = 0.125;
    s.max_range = 8.0;
    for (int k = -180; k <= 180; ++k)  // +-45 degrees
    {
      const double a = 0.25 * k * M_PI / 180.0;
      s.angles.push_back(a);
      s.ranges.push_back(0.3 / std::cos(a) + noise(rng));
    }
    map.insertScan(s);
  }
  int n = 0;
  for (double y = 0.225; y < 0.8; y += 0.05)
  {
    const octomap::OcTreeNode* v = map.tree().search(0.975, y, 0.125);
    n += v && map.tree().isNodeOccupied(v) ? 1 : 0;
  }
  return n;
}
}  // namespace

TEST(RangeNoise, TheNoiseVoteClearsWhatADenseLaserHitsInFrontOfAWall)
{
  // OctoMap's rule (a voxel hit by one beam of a scan is occupied, however many of its beams cross it): up close,
  // tens of beams cross each voxel in front of the face, and the noise lands one of them short in most scans.
  EXPECT_GE(occupiedInFrontUpClose(0.0), 3) << "the reproduction";
  EXPECT_EQ(occupiedInFrontUpClose(10.0), 0);
}

namespace
{
// The tiles of a 10 x 5 grid of 0.2 m tiles in front of a wall at x = 1.0 (a tile edge: tile column 5 is the
// wall) after a noisy laser (1 cm) has looked at the wall from (x, 0.5) `standing` times, then from x = 0.3 m
// back, moving 5 cm per scan. What a 10 Hz laser does on a robot that stops in front of a wall at a lane's end.
struct WallRun
{
  std::vector<online_coverage::TileState> front;  //!< tiles (4, 0..4)
  online_coverage::TileState wall;                //!< tile (5, 2)
};
WallRun lookAtAWall(double confirm_dense_scans, int standing)
{
  online_coverage::CoverageModel m(10, 5, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapperConfig c;
  c.map.resolution = 0.05;
  c.confirm_scans = 5;
  c.confirm_dense_scans = confirm_dense_scans;
  ocm::ScanMapper mapper(m, c);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  const auto scan = [&](double x) {
    ocm::LaserScan s;
    s.pose = { x, 0.5, 0.0 };
    s.mount_height = 0.125;
    s.max_range = 8.0;
    for (int k = -120; k <= 120; ++k)  // +-60 degrees towards the wall, 0.5 degree apart
    {
      const double a = 0.5 * k * M_PI / 180.0;
      s.angles.push_back(a);
      s.ranges.push_back((1.0 - x) / std::cos(a) + noise(rng));
    }
    mapper.insertScan(s, m);
  };
  for (int k = 0; k < standing; ++k)
    scan(0.7);
  for (double x = 0.7; x >= 0.3; x -= 0.05)
    scan(x);
  WallRun r;
  for (int j = 0; j < 5; ++j)
    r.front.push_back(m.state({ 4, j }));
  r.wall = m.state({ 5, 2 });
  return r;
}
}  // namespace

TEST(RangeNoise, ALaserThatLooksOftenDoesNotConfirmTheNoiseInFrontOfAWall)
{
  // The reproduction: every hit counting, the tiles in front of the wall are confirmed obstacles for good.
  const WallRun every = lookAtAWall(0.0, 60);
  EXPECT_EQ(every.wall, online_coverage::TileState::kObstacle);
  EXPECT_GE(std::count(every.front.begin(), every.front.end(), online_coverage::TileState::kObstacle), 1);
  // With confirm_dense_scans (the robot stands still: every scan from the same place), only hits that leave their
  // voxel at the clamping maximum confirm: the noise in front of the wall heals, the wall stays.
  const WallRun dense = lookAtAWall(3.0, 60);
  EXPECT_EQ(dense.wall, online_coverage::TileState::kObstacle);
  for (std::size_t j = 0; j < dense.front.size(); ++j)
    EXPECT_NE(dense.front[j], online_coverage::TileState::kObstacle) << "tile (4, " << j << ")";
}

TEST(RangeNoise, ABadNoiseVoteOrDenseRateIsNamed)
{
  for (const double k : { -1.0, 1001.0, std::numeric_limits<double>::quiet_NaN() })
  {
    ocm::OnlineMapConfig c;
    c.noise_vote = k;
    try
    {
      ocm::OnlineMap map(c);
      ADD_FAILURE() << "accepted noise vote " << k;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("noise vote"), std::string::npos) << e.what();
    }
    online_coverage::CoverageModel m(4, 4, Eigen::Vector2d::Zero(), 0.2);
    ocm::ScanMapperConfig sc;
    sc.confirm_dense_scans = k < 0.0 || std::isnan(k) ? k : std::numeric_limits<double>::infinity();
    try
    {
      ocm::ScanMapper mapper(m, sc);
      ADD_FAILURE() << "accepted confirm_dense_scans " << sc.confirm_dense_scans;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("confirm_dense_scans"), std::string::npos) << e.what();
    }
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
