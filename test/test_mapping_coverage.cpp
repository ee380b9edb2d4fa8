// Online coverage with the laser on every benchmark map and every planner: >= 97 % of the ground-truth
// reachable tiles, no collision (every boustrophedon tile free in the ground truth, every backtrack
// segment disc-clear against a model built from the ground truth).
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/run.h>
#include <online_coverage/mapping/laser_sensor.h>

#include <gtest/gtest.h>

#include <atomic>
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
}  // namespace

TEST(LaserCoverage, EveryMapEveryPlannerReaches97PercentWithoutCollision)
{
  std::vector<std::pair<std::string, std::string>> jobs;
  for (int m = 1; m <= 8; ++m)
    for (const std::string& p : oc::plannerNames())
      jobs.emplace_back("map" + std::to_string(m), p);
  std::vector<Outcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{ 0 };
  auto worker = [&] {
    for (std::size_t k; (k = next++) < jobs.size();)
      outcomes[k] = runOne(jobs[k].first, jobs[k].second);
  };
  const unsigned n = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < n; ++t)
    threads.emplace_back(worker);
  for (auto& t : threads)
    t.join();
  for (const Outcome& o : outcomes)
  {
    EXPECT_TRUE(o.error.empty()) << o.name << ": " << o.error;
    EXPECT_GE(o.rate, 0.97) << o.name;
    EXPECT_TRUE(o.collisions.empty()) << o.name << ": " << o.collisions.size() << " collisions, first: "
                                      << (o.collisions.empty() ? "" : o.collisions.front());
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
