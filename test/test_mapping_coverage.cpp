// Online coverage with the laser on every benchmark map and every planner: >= 97 % of the ground-truth
// reachable tiles, no collision (every boustrophedon tile free in the ground truth, every backtrack
// segment disc-clear against a model built from the ground truth).
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/mapping/laser_sensor.h>
#include <online_coverage/mapping/tile_projection.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;

namespace
{
struct Outcome
{
  std::string name;
  double rate = 0.0;
  std::vector<std::string> collisions;
  std::string error;
};

/// The ground truth as a model: free tiles free, the rest obstacles (what segmentClear tests against).
oc::CoverageModel truthModel(const oc::GroundTruth& gt)
{
  oc::CoverageModel m = oc::makeModel(gt);
  for (int j = 0; j < gt.rows; ++j)
    for (int i = 0; i < gt.cols; ++i)
      m.setState({ i, j }, gt.isFree({ i, j }) ? oc::TileState::kFree : oc::TileState::kObstacle);
  return m;
}

Outcome runOne(const std::string& map, const std::string& planner_name)
{
  Outcome out;
  out.name = map + " " + planner_name;
  try
  {
    const oc::GroundTruth gt = oc::loadGroundTruth(std::string(MAPS_DIR) + "/" + map + ".yaml", 0.1);
    ocm::LaserSensor sensor(gt);
    auto planner = oc::makePlanner(planner_name);
    const oc::RunRecord run = oc::simulateCoverage(gt, map, sensor, *planner, oc::defaultStart(gt));
    out.rate = run.metrics.coverage_rate;
    const oc::CoverageModel truth = truthModel(gt);
    for (const oc::Region& r : run.regions)
      for (const oc::Tile& t : r.tiles)
        if (!gt.isFree(t))
        {
          std::ostringstream s;
          s << "region " << r.index << " visits tile (" << t.i << ", " << t.j << ") that is not free";
          out.collisions.push_back(s.str());
        }
    for (std::size_t b = 0; b < run.backtracks.size(); ++b)
    {
      const auto& w = run.backtracks[b].waypoints;
      for (std::size_t k = 0; k + 1 < w.size(); ++k)
      {
        const Eigen::Vector2d p(w[k].i + 0.5, w[k].j + 0.5), q(w[k + 1].i + 0.5, w[k + 1].j + 0.5);
        if (!oc::segmentClear(truth, p, q, oc::kRobotRadiusInTiles))
        {
          std::ostringstream s;
          s << "backtrack " << b << " segment (" << w[k].i << ", " << w[k].j << ") -> (" << w[k + 1].i << ", "
            << w[k + 1].j << ") hits the ground truth";
          out.collisions.push_back(s.str());
        }
      }
    }
  }
  catch (const std::exception& e)
  {
    out.error = e.what();
  }
  return out;
}
/// fn(job) for every job on up to 4 threads, in the jobs' order.
template <typename Job, typename Fn>
std::vector<Outcome> runParallel(const std::vector<Job>& jobs, Fn fn)
{
  std::vector<Outcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{ 0 };
  auto worker = [&] {
    for (std::size_t k; (k = next++) < jobs.size();)
      outcomes[k] = fn(jobs[k]);
  };
  const unsigned n = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n; ++t)
    threads.emplace_back(worker);
  for (auto& t : threads)
    t.join();
  return outcomes;
}

void expectAll(const std::vector<Outcome>& outcomes, double min_rate)
{
  for (const Outcome& o : outcomes)
  {
    EXPECT_TRUE(o.error.empty()) << o.name << ": " << o.error;
    EXPECT_GE(o.rate, min_rate) << o.name;
    EXPECT_TRUE(o.collisions.empty()) << o.name << ": " << o.collisions.size()
                                      << " collisions, first: " << (o.collisions.empty() ? "" : o.collisions.front());
  }
}
}  // namespace

TEST(LaserCoverage, EveryMapEveryPlannerReaches97PercentWithoutCollision)
{
  std::vector<std::pair<std::string, std::string>> jobs;
  for (int m = 1; m <= 8; ++m)
    for (const std::string& p : oc::plannerNames())
      jobs.emplace_back("map" + std::to_string(m), p);
  expectAll(runParallel(jobs, [](const auto& j) { return runOne(j.first, j.second); }), 0.97);
}

namespace
{
/// The least distance [m] from the segment p-q to a non-free pixel of the map (the physical clearance of a
/// disc swept along it), sampled every quarter pixel; only pixels within `reach` of the segment are looked at.
double clearance(const oc::GroundTruth& gt, const Eigen::Vector2d& p, const Eigen::Vector2d& q, double reach)
{
  const double res = gt.metadata.resolution;
  const Eigen::Vector2d o = gt.metadata.origin.head<2>();
  const int h = gt.image.height;
  const int c0 = std::max(0, static_cast<int>(std::floor((std::min(p.x(), q.x()) - reach - o.x()) / res)));
  const int c1 =
      std::min(gt.image.width - 1, static_cast<int>(std::floor((std::max(p.x(), q.x()) + reach - o.x()) / res)));
  const int y0 = static_cast<int>(std::floor((std::min(p.y(), q.y()) - reach - o.y()) / res));
  const int y1 = static_cast<int>(std::floor((std::max(p.y(), q.y()) + reach - o.y()) / res));
  const int samples = 1 + static_cast<int>(std::ceil((q - p).norm() / (res / 4)));
  double best = std::numeric_limits<double>::infinity();
  for (int yi = std::max(0, y0); yi <= std::min(h - 1, y1); ++yi)
    for (int c = c0; c <= c1; ++c)
    {
      const int r = h - 1 - yi;
      if (gt.image.isFree(c, r))
        continue;
      const Eigen::Vector2d lo = o + Eigen::Vector2d(c, yi) * res, hi = lo + Eigen::Vector2d(res, res);
      for (int k = 0; k <= samples; ++k)
      {
        const Eigen::Vector2d x = p + (q - p) * (static_cast<double>(k) / samples);
        const Eigen::Vector2d d = (lo - x).cwiseMax(x - hi).cwiseMax(Eigen::Vector2d::Zero());
        best = std::min(best, d.norm());
      }
    }
  return best;
}

/// The laser's range and direction noise for sweepOne (none by default), and its seed.
struct Noise
{
  double range = 0.0, degrees = 0.0;
  unsigned seed = 1;
};

Outcome sweepOne(const std::string& map, double radius, const Noise& noise = {})
{
  Outcome out;
  out.name = map + " r=" + std::to_string(radius) + (noise.range > 0 ? " noise " + std::to_string(noise.range) : "");
  try
  {
    const oc::GroundTruth gt = oc::loadGroundTruth(std::string(MAPS_DIR) + "/" + map + ".yaml", radius);
    ocm::LaserSensorConfig config;
    config.map.resolution = ocm::alignedVoxelSize(gt.tile_size, gt.origin).resolution;  // what coverage_bench and
                                                                                        // the nodelet choose
    config.confirm_scans = 5;  // coverage_bench's and the nodelet's default; the noise offset is on by default
    config.laser.range_noise = noise.range;
    config.laser.angular_noise = noise.degrees * M_PI / 180.0;
    config.laser.seed = noise.seed;
    ocm::LaserSensor sensor(gt, config);
    auto planner = oc::makePlanner("TWPS");
    const oc::RunRecord run = oc::simulateCoverage(gt, map, sensor, *planner, oc::defaultStart(gt));
    out.rate = run.metrics.coverage_rate;
    // Every covered tile is free in the ground truth (validate_run.py's rule: no obstacle pixel in the tile, even
    // in a corner beyond the disc, which 0.05 m voxels let through on 0.4 and 0.5 m tiles), and the robot's disc
    // along every backtrack segment keeps clear of every obstacle pixel.
    const double tol = 1e-6;
    for (const oc::Region& r : run.regions)
      for (const oc::Tile& t : r.tiles)
      {
        const Eigen::Vector2d c = gt.tileCenter(t);
        if (!gt.isFree(t))
          out.collisions.push_back("region " + std::to_string(r.index) + " covers tile (" + std::to_string(t.i) + ", " +
                                   std::to_string(t.j) + "), not free in the ground truth" +
                                   (clearance(gt, c, c, radius) < radius - tol ? ": an obstacle within the disc" : ""));
      }
    for (std::size_t b = 0; b < run.backtracks.size(); ++b)
    {
      const auto& w = run.backtracks[b].waypoints;
      for (std::size_t k = 0; k + 1 < w.size(); ++k)
      {
        const Eigen::Vector2d p = gt.origin + Eigen::Vector2d(w[k].i + 0.5, w[k].j + 0.5) * gt.tile_size;
        const Eigen::Vector2d q = gt.origin + Eigen::Vector2d(w[k + 1].i + 0.5, w[k + 1].j + 0.5) * gt.tile_size;
        if (clearance(gt, p, q, radius) < radius - tol)
          out.collisions.push_back("backtrack " + std::to_string(b) + " segment " + std::to_string(k) +
                                   ": the disc touches an obstacle pixel");
      }
    }
  }
  catch (const std::exception& e)
  {
    out.error = e.what();
  }
  return out;
}
}  // namespace

// Any robot radius: tiles of 0.3, 0.34, 0.4 and 0.5 m do not all hold whole 0.05 m voxels; with the
// automatic voxel (0.025 m for the 0.4 and 0.5 m tiles) and the centre rule every map reaches 99 %, covers
// only tiles free in the ground truth, and the disc never touches an obstacle.
TEST(LaserCoverage, EveryRadiusReaches99PercentWithoutTouchingAnObstacle)
{
  std::vector<std::pair<std::string, double>> jobs;
  for (const double r : { 0.15, 0.17, 0.2, 0.25 })
    for (int m = 1; m <= 8; ++m)
      jobs.emplace_back("map" + std::to_string(m), r);
  expectAll(runParallel(jobs, [](const auto& j) { return sweepOne(j.first, j.second); }), 0.99);
}

// A noisy laser (1 cm range, 0.1 degree direction noise, seed 1): the hit offset that follows the estimated
// noise and the healing of stray hits keep 99 % of every map's tiles, and nothing but free tiles is covered.
// Without them (noise_offset 0, confirm_scans 0) map1 reached 97.9 % and map4 96.1 %.
TEST(LaserCoverage, ANoisyLaserReaches99PercentOnEveryMap)
{
  std::vector<std::pair<std::string, double>> jobs;
  for (int m = 1; m <= 8; ++m)
    jobs.emplace_back("map" + std::to_string(m), 0.1);
  expectAll(runParallel(jobs, [](const auto& j) { return sweepOne(j.first, j.second, { 0.01, 0.1, 1 }); }), 0.99);
}

TEST(VoxelAlignment, TheShiftPutsTheOriginOnTheLatticeOrIsZero)
{
  const double res = 0.05;
  // fcpp_basement's origin: half a voxel off in x, a quarter in y.
  const Eigen::Vector2d o(-24.024998, -6.2625);
  const Eigen::Vector2d s = ocm::voxelFrameShift(o, 0.2, res);
  for (int a = 0; a < 2; ++a)
  {
    const double k = (o[a] - s[a]) / res;
    EXPECT_NEAR(k, std::round(k), 1e-9) << a;
    EXPECT_LE(std::abs(s[a]), 0.5 * res + 1e-9) << a;
  }
  EXPECT_TRUE(ocm::voxelFrameShift({ -10.0, 0.0 }, 0.2, res).isZero());               // on the lattice
  EXPECT_TRUE(ocm::voxelFrameShift({ 0.01, 0.01 }, 0.34, res).isZero());              // 0.34 / 0.05: no tiling
  EXPECT_THROW(ocm::voxelFrameShift({ 0.0, 0.0 }, 0.2, 0.0), std::invalid_argument);  // named, not a crash
  EXPECT_THROW(ocm::voxelFrameShift({ NAN, 0.0 }, 0.2, res), std::invalid_argument);
}

// fcpp_basement (a map_server map, origin -24.025, -6.275) was covered 97.03 % with the laser against 99.97 % for the
// same image with an aligned origin: voxel centres on tile edges. Here map1 moved by (0.025, 0.0125) m, half and a
// quarter of a voxel: with the OcTree in a voxel-aligned frame (the LaserSensor's default) the run is that of the
// aligned map; in the map frame (align_voxels false) it loses tiles.
TEST(VoxelAlignment, AGridOriginOffTheVoxelLatticeLosesNoTiles)
{
  const double radius = 0.1;
  const oc::GroundTruth gt = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map1.yaml", radius);
  const auto run = [&](const Eigen::Vector2d& move, bool align) {
    oc::GroundTruth moved = gt;
    moved.origin += move;
    moved.metadata.origin.head<2>() += move;
    ocm::LaserSensorConfig config;
    config.map.resolution = ocm::alignedVoxelSize(moved.tile_size, moved.origin).resolution;
    config.align_voxels = align;
    ocm::LaserSensor sensor(moved, config);
    auto planner = oc::makePlanner("TWPS");
    return oc::simulateCoverage(moved, "map1", sensor, *planner, oc::defaultStart(moved)).metrics;
  };
  const Eigen::Vector2d off(0.025, 0.0125);
  const oc::CoverageMetrics aligned = run({ 0.0, 0.0 }, true);
  const oc::CoverageMetrics shifted = run(off, true);
  const oc::CoverageMetrics unshifted = run(off, false);
  std::printf(
      "map1 moved half and a quarter voxel: %.2f %% covered in the voxel-aligned frame, %.2f %% in the map "
      "frame (%.2f %% unmoved)\n",
      100.0 * shifted.coverage_rate, 100.0 * unshifted.coverage_rate, 100.0 * aligned.coverage_rate);
  EXPECT_DOUBLE_EQ(aligned.coverage_rate, 1.0);
  EXPECT_DOUBLE_EQ(shifted.coverage_rate, aligned.coverage_rate);
  EXPECT_NEAR(shifted.coverage_length, aligned.coverage_length, 1e-6 * aligned.coverage_length);
  EXPECT_LT(unshifted.coverage_rate, aligned.coverage_rate) << "the reproduction: tiles lost beside the walls";
}

TEST(LaserCoverage, TheClearanceCheckSeesAnObstacleInTheDisc)
{
  // The check itself: a disc of 0.17 m at a tile centre beside a wall of map1 touches it when moved 0.1 m in.
  const oc::GroundTruth gt = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map1.yaml", 0.1);
  const oc::Tile start = oc::defaultStart(gt);
  const Eigen::Vector2d c = gt.tileCenter(start);
  EXPECT_GE(clearance(gt, c, c, 0.5), 0.1 - 1e-9) << "a free tile's centre is at least r from obstacles";
  // Walk right until the disc touches; clearance() must find it before the tiles run out.
  double x = c.x();
  while (clearance(gt, { x, c.y() }, { x, c.y() }, 0.3) > 0.05 && x < c.x() + 20.0)
    x += 0.01;
  EXPECT_LT(x, c.x() + 20.0);
  EXPECT_LE(clearance(gt, { x, c.y() }, { x, c.y() }, 0.3), 0.05);
  EXPECT_LE(clearance(gt, c, { x + 1.0, c.y() }, 0.3), 1e-9) << "a segment into the wall touches it";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
