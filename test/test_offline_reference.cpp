// The offline reference: complete on every map, legal steps only, deterministic, at least the lower bound, and
// the exact optimum on small hand-made maps; its run record is what the run JSON and validate_run.py expect.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/offline_reference.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace oc = online_coverage;
using oc::LaneAxis;
using oc::Tile;

namespace
{
Eigen::Vector2d centre(const Tile& t) { return { t.i + 0.5, t.j + 0.5 }; }

/// Checks every claim of OfflineCoverage's doc comment against the ground truth itself.
void expectValid(const oc::GroundTruth& truth, const Tile& start, const oc::OfflineCoverage& o, const std::string& what)
{
  SCOPED_TRACE(what + " " + oc::toString(o.axis));
  const oc::CoverageModel m = oc::reachableModel(truth, start);
  const std::vector<std::uint8_t> reach = oc::reachableFrom(truth, start);
  ASSERT_FALSE(o.path.empty());
  ASSERT_EQ(o.path.size(), o.lane.size());
  EXPECT_EQ(o.path.front(), start);
  std::vector<std::uint8_t> on_lane(reach.size(), 0);
  for (std::size_t k = 0; k < o.path.size(); ++k)
  {
    const Tile& b = o.path[k];
    ASSERT_TRUE(truth.isFree(b)) << "vertex " << k << " (" << b.i << ", " << b.j << ") is not free";
    ASSERT_TRUE(reach[static_cast<std::size_t>(b.j) * truth.cols + b.i]) << "vertex " << k << " not reachable";
    if (o.lane[k])
      on_lane[static_cast<std::size_t>(b.j) * truth.cols + b.i] = 1;
    if (k == 0)
      continue;
    const Tile& a = o.path[k - 1];
    ASSERT_NE(a, b) << "repeated vertex at " << k;
    const Tile d{ b.i - a.i, b.j - a.j };
    if (std::abs(d.i) <= 1 && std::abs(d.j) <= 1)
      ASSERT_TRUE(oc::canStep(m, a, d)) << "step " << k << " cuts a corner";
    else
      ASSERT_TRUE(oc::segmentClear(m, centre(a), centre(b), oc::kRobotRadiusInTiles))
          << "segment " << k << " (" << a.i << ", " << a.j << ") -> (" << b.i << ", " << b.j << ") is not clear";
  }
  std::size_t reachable = 0;
  for (std::size_t k = 0; k < reach.size(); ++k)
  {
    reachable += reach[k] != 0;
    ASSERT_TRUE(!reach[k] || on_lane[k]) << "reachable tile " << k % truth.cols << ", " << k / truth.cols
                                         << " is on no lane";
  }
  EXPECT_EQ(o.metrics.reachable_tiles, reachable);
  EXPECT_EQ(o.metrics.covered_tiles, reachable);
  EXPECT_EQ(o.metrics.coverage_rate, 1.0);
  EXPECT_NEAR(o.metrics.coverage_length, oc::polylineLength(o.path), 1e-9);
  EXPECT_NEAR(o.metrics.boustrophedon_length + o.metrics.backtracking_length, o.metrics.coverage_length, 1e-6);
  EXPECT_EQ(o.metrics.turns, oc::countTurns(o.path));
  EXPECT_GE(o.metrics.coverage_length, reachable - 1.0 - 1e-9);
  EXPECT_GE(o.metrics.lowerBoundRatio(), 1.0 - 1e-12);
}

/// The run record: regions of 4-neighbour steps over free tiles holding every lane tile, joined by backtracks.
void expectRecord(const oc::GroundTruth& truth, const Tile& start, const oc::OfflineCoverage& o)
{
  const oc::RunRecord r = oc::offlineRunRecord(o, truth, "m", start);
  EXPECT_EQ(r.planner, "offline");
  ASSERT_EQ(r.backtracks.size() + 1, r.regions.size());
  std::vector<std::uint8_t> in_region(truth.free.size(), 0);
  double length = 0;
  for (std::size_t k = 0; k < r.regions.size(); ++k)
  {
    const oc::Region& g = r.regions[k];
    ASSERT_FALSE(g.tiles.empty());
    EXPECT_EQ(g.start, g.tiles.front());
    EXPECT_EQ(g.end, g.tiles.back());
    for (std::size_t n = 0; n < g.tiles.size(); ++n)
    {
      in_region[static_cast<std::size_t>(g.tiles[n].j) * truth.cols + g.tiles[n].i] = 1;
      if (n > 0)
      {
        ASSERT_EQ(std::abs(g.tiles[n].i - g.tiles[n - 1].i) + std::abs(g.tiles[n].j - g.tiles[n - 1].j), 1);
      }
    }
    length += static_cast<double>(g.tiles.size() - 1);
    if (k + 1 < r.regions.size())
    {
      EXPECT_EQ(r.backtracks[k].from, g.end);
      EXPECT_EQ(r.backtracks[k].to, r.regions[k + 1].start);
      length += oc::polylineLength(r.backtracks[k].waypoints);
    }
  }
  for (std::size_t k = 0; k < o.path.size(); ++k)
    if (o.lane[k])
    {
      ASSERT_TRUE(in_region[static_cast<std::size_t>(o.path[k].j) * truth.cols + o.path[k].i]);
    }
  EXPECT_NEAR(length, r.metrics.coverage_length, 1e-6);
  EXPECT_EQ(r.regions.size(), o.metrics.regions);
}

void expectCompleteEverywhere(const oc::GroundTruth& truth, const std::string& what)
{
  const Tile start = oc::defaultStart(truth);
  double shorter = std::numeric_limits<double>::infinity();
  for (const LaneAxis axis : { LaneAxis::kNorthSouth, LaneAxis::kEastWest })
  {
    const oc::OfflineCoverage o = oc::planOfflineCoverage(truth, start, axis);
    expectValid(truth, start, o, what);
    expectRecord(truth, start, o);
    EXPECT_GT(o.cells, 0u);
    shorter = std::min(shorter, o.metrics.coverage_length);
  }
  const oc::OfflineCoverage best = oc::planOfflineCoverage(truth, start);
  const oc::OfflineCoverage again = oc::planOfflineCoverage(truth, start);
  EXPECT_EQ(best.path, again.path) << what << ": not deterministic";
  EXPECT_EQ(best.lane, again.lane);
  EXPECT_DOUBLE_EQ(best.metrics.coverage_length, shorter) << what << ": keeps the shorter axis";
}

}  // namespace

TEST(OfflineReference, CompleteLegalAndDeterministicOnEveryPackageMap)
{
  for (int k = 1; k <= 8; ++k)
  {
    const std::string path = std::string(MAPS_DIR) + "/map" + std::to_string(k) + ".yaml";
    expectCompleteEverywhere(oc::loadGroundTruth(path, 0.1), path);
  }
}

TEST(OfflineReference, CompleteOnTheTestMaps)
{
  int maps = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MAPS_DIR) + "/test"))
  {
    if (entry.path().extension() != ".yaml")
      continue;
    expectCompleteEverywhere(oc::loadGroundTruth(entry.path().string(), 0.1), entry.path().string());
    ++maps;
  }
  EXPECT_GE(maps, 5);
}

TEST(OfflineReference, CompleteOnAGeneratedBuilding)
{
  expectCompleteEverywhere(oc::generateFromSpec("rooms:90x70:27183"), "rooms:90x70:27183");
}

TEST(OfflineReference, TheImprovedOrderIsNeverLongerThanTheGreedyOne)
{
  // map5 (corridors, many cells): greedy alone, improved on exact distances, and improved on the near corners only
  // (what a large map gets): all complete and legal, the improved ones clearly shorter than greedy.
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map5.yaml", 0.1);
  const Tile start = oc::defaultStart(truth);
  oc::OfflineOptions greedy;
  greedy.improve = false;
  oc::OfflineOptions near;
  near.matrix_budget = 0;
  const auto g = oc::planOfflineCoverage(truth, start, LaneAxis::kNorthSouth, greedy);
  const auto exact = oc::planOfflineCoverage(truth, start, LaneAxis::kNorthSouth);
  const auto approx = oc::planOfflineCoverage(truth, start, LaneAxis::kNorthSouth, near);
  expectValid(truth, start, g, "greedy");
  expectValid(truth, start, exact, "exact");
  expectValid(truth, start, approx, "near corners");
  expectRecord(truth, start, approx);
  EXPECT_LT(exact.metrics.coverage_length, 0.97 * g.metrics.coverage_length);
  EXPECT_LT(approx.metrics.coverage_length, 0.97 * g.metrics.coverage_length);
  EXPECT_EQ(approx.path, oc::planOfflineCoverage(truth, start, LaneAxis::kNorthSouth, near).path);
}

TEST(OfflineReference, HamiltonianRoomsReachTheLowerBound)
{
  // A 4 x 3 room from a corner: snake lanes, every tile once.
  const std::vector<std::string> room{ "######", "#....#", "#....#", "#S...#", "######" };
  const oc::GroundTruth truth = oc::groundTruthFromAscii(room);
  const Tile s = oc::findMark(room, 'S');
  const oc::OfflineCoverage ns = oc::planOfflineCoverage(truth, s, LaneAxis::kNorthSouth);
  expectValid(truth, s, ns, "room");
  EXPECT_DOUBLE_EQ(ns.metrics.coverage_length, 11.0);
  EXPECT_EQ(ns.metrics.turns, 6u);  // four lanes of 3: two turns between each pair
  EXPECT_EQ(ns.cells, 1u);
  EXPECT_EQ(ns.lanes, 4u);
  const oc::OfflineCoverage best = oc::planOfflineCoverage(truth, s);
  EXPECT_DOUBLE_EQ(best.metrics.coverage_length, 11.0);
  EXPECT_EQ(best.axis, LaneAxis::kEastWest);  // three lanes of 4: four turns
  EXPECT_EQ(best.metrics.turns, 4u);
}

TEST(OfflineReference, ExactOptimumWhereTilesMustBeRepeated)
{
  // A corridor of 5 tiles from its middle: to one end and back along it, 2 + 4 tiles, one reversal.
  const std::vector<std::string> corridor{ "#######", "#..S..#", "#######" };
  const oc::GroundTruth c = oc::groundTruthFromAscii(corridor);
  const Tile s = oc::findMark(corridor, 'S');
  for (const LaneAxis axis : { LaneAxis::kNorthSouth, LaneAxis::kEastWest })
  {
    const oc::OfflineCoverage o = oc::planOfflineCoverage(c, s, axis);
    expectValid(c, s, o, "corridor");
    EXPECT_DOUBLE_EQ(o.metrics.coverage_length, 6.0);
    EXPECT_EQ(o.metrics.turns, 1u);
  }
  // A ring around a pillar from a corner: four cells, 7 steps (the lower bound), whichever axis.
  const std::vector<std::string> ring{ "#####", "#...#", "#.#.#", "#S..#", "#####" };
  const oc::GroundTruth g = oc::groundTruthFromAscii(ring);
  const Tile r = oc::findMark(ring, 'S');
  const oc::OfflineCoverage o = oc::planOfflineCoverage(g, r, LaneAxis::kNorthSouth);
  expectValid(g, r, o, "ring");
  EXPECT_EQ(o.cells, 4u);
  EXPECT_DOUBLE_EQ(o.metrics.coverage_length, 7.0);
  // A T: the stem's far end must be entered and left again; from the left arm's end the optimum is
  // 2 (to the junction) + 2 down the stem + 2 back + 2 to the right arm's end = 8 steps for 7 tiles.
  const std::vector<std::string> tee{ "#######", "#S....#", "###.###", "###.###", "#######" };
  const oc::GroundTruth t = oc::groundTruthFromAscii(tee);
  const Tile ts = oc::findMark(tee, 'S');
  const oc::OfflineCoverage best = oc::planOfflineCoverage(t, ts);
  expectValid(t, ts, best, "tee");
  EXPECT_DOUBLE_EQ(best.metrics.coverage_length, 8.0);
}

TEST(OfflineReference, TransitsAreSmoothedLikeTheOnlineBacktracks)
{
  // A 7 x 7 room, the start 3 east and 1 north of the south-west corner: the grid path to the nearest corner
  // is 1 + sqrt 2 + 1 long, the smoothed one a single segment of sqrt 10; then 7 lanes of 7 tiles.
  std::vector<std::string> rows(9, "#.......#");
  rows.front() = rows.back() = "#########";
  rows[6][4] = 'S';
  const oc::GroundTruth truth = oc::groundTruthFromAscii(rows);
  const Tile s = oc::findMark(rows, 'S');
  ASSERT_EQ(s, (Tile{ 4, 2 }));
  const oc::OfflineCoverage o = oc::planOfflineCoverage(truth, s, LaneAxis::kNorthSouth);
  expectValid(truth, s, o, "room");
  EXPECT_EQ(o.cells, 1u);
  ASSERT_GE(o.path.size(), 2u);
  EXPECT_TRUE(o.path[1] == (Tile{ 1, 1 }) || o.path[1] == (Tile{ 7, 1 }));
  EXPECT_NEAR(o.metrics.backtracking_length, std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(o.metrics.coverage_length, 48.0 + std::sqrt(10.0), 1e-12);
  EXPECT_EQ(o.metrics.turns, 1u + 12u);  // onto the first lane, then two between each pair of lanes
}

TEST(OfflineReference, StartOutsideTheFreeSpaceIsOneClearError)
{
  const std::vector<std::string> rows{ "####", "#S.#", "####" };
  const oc::GroundTruth truth = oc::groundTruthFromAscii(rows);
  try
  {
    oc::planOfflineCoverage(truth, Tile{ 0, 0 });
    FAIL() << "no error";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("(0, 0)"), std::string::npos) << e.what();
  }
}

TEST(OfflineReference, TheBenchPrintsItAndWritesItToTheJson)
{
  const oc::testing_support::TempDir dir("oc_offline");
  const std::string map = std::string(MAPS_DIR) + "/map1.yaml";
  const std::string common = oc::testing_support::shellQuote(COVERAGE_BENCH) + " --map " +
                             oc::testing_support::shellQuote(map) + " --sensor neighbours --planner TWPS --quiet";
  const auto with = oc::testing_support::runCommand(common + " --strategy both --offline --json " +
                                                    oc::testing_support::shellQuote(dir.file("with.json")));
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find("## The offline reference: the map known in advance"), std::string::npos) << with.out;
  EXPECT_NE(with.out.find("## Online against the offline reference"), std::string::npos);
  EXPECT_NE(with.out.find("| map1 | neighbours | eq5 | TWPS | "), std::string::npos);

  const oc::GroundTruth truth = oc::loadGroundTruth(map, 0.1);
  const oc::OfflineCoverage expected = oc::planOfflineCoverage(truth, oc::defaultStart(truth));
  const std::vector<oc::RunRecord> runs = oc::readRunsJson(dir.file("with.json"));
  ASSERT_EQ(runs.size(), 3u);  // the offline reference, paper, adaptive
  const oc::RunRecord& o = runs.front();
  EXPECT_EQ(o.planner, "offline");
  EXPECT_EQ(o.sensor, "none");
  EXPECT_NEAR(o.metrics.coverage_length, expected.metrics.coverage_length, 1e-6);
  EXPECT_EQ(o.metrics.turns, expected.metrics.turns);
  EXPECT_EQ(o.metrics.coverage_rate, 1.0);
  std::vector<std::uint8_t> covered(truth.free.size(), 0);
  for (const oc::Region& g : o.regions)
    for (const Tile& t : g.tiles)
      covered[static_cast<std::size_t>(t.j) * truth.cols + t.i] = 1;
  const std::vector<std::uint8_t> reach = oc::reachableFrom(truth, oc::defaultStart(truth));
  for (std::size_t k = 0; k < reach.size(); ++k)
    ASSERT_TRUE(!reach[k] || covered[k]) << "tile " << k << " is in no region of the JSON";

  // The online runs are the same with and without the offline reference.
  const auto without =
      oc::testing_support::runCommand(common + " --json " + oc::testing_support::shellQuote(dir.file("without.json")));
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const std::vector<oc::RunRecord> paper = oc::readRunsJson(dir.file("without.json"));
  ASSERT_EQ(paper.size(), 1u);
  EXPECT_EQ(paper[0].metrics.coverage_length, runs[1].metrics.coverage_length);
  EXPECT_EQ(paper[0].metrics.turns, runs[1].metrics.turns);
  EXPECT_EQ(without.out.find("offline reference"), std::string::npos);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
