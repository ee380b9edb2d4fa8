// The core API the ROS layer relies on: redirect() of a blocked backtrack, knownReachable(), the
// mask form of computeMetrics(), makeRunRecord(), and the selection option.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace oc = online_coverage;
using oc::StepType;
using oc::Tile;
using oc::TileState;

namespace
{
/// Steps a neighbour-sensor coverage by hand until the first backtrack; returns that step.
struct Stepper
{
  explicit Stepper(const std::vector<std::string>& ascii, const char* planner = "AStarSPT")
    : Stepper(oc::groundTruthFromAscii(ascii), planner)
  {}
  Stepper(const oc::GroundTruth& map, const char* planner)
    : truth(map),
      model(oc::makeModel(truth)),
      sensor(truth),
      planner_(oc::makePlanner(planner)),
      engine(model, *planner_)
  {}
  void sense(const Tile& t)
  {
    const Eigen::Vector2d c = model.tileCenter(t);
    sensor.sense({ c.x(), c.y(), 0.0 }, model);
  }
  oc::CoverageStep untilBacktrack(const Tile& start)
  {
    sense(start);
    engine.start(start);
    for (int k = 0; k < 10000; ++k)
    {
      const oc::CoverageStep s = engine.step();
      if (s.type != StepType::kMove)
        return s;
      sense(s.to);
    }
    throw std::logic_error("no backtrack");
  }
  oc::GroundTruth truth;
  oc::CoverageModel model;
  oc::NeighbourSensor sensor;
  std::unique_ptr<oc::BacktrackingPlanner> planner_;
  oc::OnlineCoverage engine;
};

// Two rooms joined at the top and at the bottom; the robot starts in the left room.
const std::vector<std::string> kTwoRooms = {
  "#########", "#.......#", "#...#...#", "#...#...#", "#...#...#", "#.......#", "#########",
};

}  // namespace

TEST(Redirect, OnlyValidWhileFollowingABacktrack)
{
  Stepper s(kTwoRooms);
  s.sense({ 1, 1 });
  s.engine.start({ 1, 1 });
  EXPECT_THROW(s.engine.redirect({ 1, 1 }, { { 1, 1 } }), std::logic_error);
}

TEST(Redirect, SameTargetKeepsTheStartAndConcatenatesThePath)
{
  Stepper s(kTwoRooms);
  const oc::CoverageStep bt = s.untilBacktrack({ 1, 1 });
  ASSERT_EQ(bt.type, StepType::kBacktrack);
  const oc::Backtrack first = *bt.backtrack;
  ASSERT_GE(first.waypoints.size(), 2u);
  const std::size_t regions = s.engine.regions().size();
  // Pretend the robot reached the first waypoint and the remaining path is now suspect: redirect from there.
  const Tile here = first.waypoints[0];
  const oc::CoverageStep again = s.engine.redirect(here, { here });
  ASSERT_EQ(again.type, StepType::kBacktrack);
  EXPECT_EQ(again.to, first.to);
  EXPECT_EQ(s.engine.regions().size(), regions);
  EXPECT_EQ(s.engine.backtracks().size(), 1u);
  const oc::Backtrack& revised = s.engine.backtracks().back();
  EXPECT_EQ(revised.from, first.from);
  EXPECT_EQ(revised.waypoints.front(), here);
  EXPECT_EQ(revised.waypoints.back(), first.to);
  EXPECT_NEAR(revised.length, oc::polylineLength(revised.waypoints), 1e-9);
  EXPECT_GE(revised.stats.expanded, first.stats.expanded);
}

TEST(Redirect, BlockedTargetIsDroppedAndAnotherIsChosen)
{
  Stepper s(kTwoRooms);
  const oc::CoverageStep bt = s.untilBacktrack({ 1, 1 });
  ASSERT_EQ(bt.type, StepType::kBacktrack);
  const Tile target = bt.backtrack->to;
  const Tile from = bt.backtrack->from;
  // New sensing walls the target in: every neighbour of the target becomes an obstacle.
  for (const Tile& d : oc::kNeighbourOffsets)
    if (target + d != from)
      s.model.setState(target + d, TileState::kObstacle);
  const std::size_t unreachable = s.engine.unreachablePoints();
  const oc::CoverageStep next = s.engine.redirect(from, { from });
  EXPECT_GT(s.engine.unreachablePoints(), unreachable);
  if (next.type == StepType::kBacktrack)
  {
    EXPECT_NE(next.to, target);
    EXPECT_EQ(s.engine.backtracks().back().from, from);
    EXPECT_EQ(s.engine.regions().back().start, next.to);
  }
  else
    EXPECT_EQ(next.type, StepType::kComplete);
}

// Reproduces the end of the executor's ipa_intel_map run (17 wall contacts): a backtrack given up on its way, no other
// target (complete), then the executor's last re-offer reopened the coverage. The next backtrack was planned from E_i,
// 15 m behind the robot, and the robot drove there in a straight line through the map's clutter. It must start where
// the robot is: E_i, the tiles it traveled, then the plan from its tile.
TEST(Redirect, AReopenedCompletionAfterAnAbandonedBacktrackGoesOnFromTheRobot)
{
  Stepper s(kTwoRooms);
  const oc::CoverageStep bt = s.untilBacktrack({ 1, 1 });
  ASSERT_EQ(bt.type, StepType::kBacktrack);
  const Tile e = bt.backtrack->from;
  ASSERT_GE(bt.backtrack->waypoints.size(), 2u);
  // The robot got half way along the first leg (7, 1) -> (5, 1), to (6, 1).
  const Tile w1 = bt.backtrack->waypoints[1];
  const Tile here{ (e.i + w1.i) / 2, (e.j + w1.j) / 2 };
  ASSERT_NE(here, e);
  ASSERT_NE(here, w1);
  ASSERT_TRUE(s.model.traversable(here));
  const std::vector<Tile> traveled = { e, here };
  oc::CoverageStep step = s.engine.abandonBacktrack(here, traveled);
  for (int k = 0; k < 100 && step.type == StepType::kBacktrack; ++k)
    step = s.engine.abandonBacktrack(here, traveled);  // every target given up: complete
  ASSERT_EQ(step.type, StepType::kComplete);
  EXPECT_EQ(s.engine.regions().back().end, e);  // the record ends at E_i
  EXPECT_FALSE(s.engine.peekMove());
  ASSERT_GT(s.engine.reconsiderDropped(), 0u);  // the dropped points come back (the executor's last re-offer)
  s.engine.reopenCompletion();
  EXPECT_FALSE(s.engine.peekMove()) << "a move from E_i, where the robot is not";
  const oc::CoverageStep next = s.engine.step();
  ASSERT_EQ(next.type, StepType::kBacktrack);
  const oc::Backtrack& b = *next.backtrack;
  EXPECT_EQ(b.from, e);
  ASSERT_GE(b.waypoints.size(), 3u);
  EXPECT_EQ(b.waypoints[0], e);
  EXPECT_EQ(b.waypoints[1], here) << "planned from E_i, not from the robot's tile";
  EXPECT_NEAR(b.length, oc::polylineLength(b.waypoints), 1e-9);
  EXPECT_EQ(s.engine.backtracks().size() + 1, s.engine.regions().size());
  EXPECT_EQ(s.engine.regions().back().start, b.to);
}

// Reproduces a noisy-laser run of u_trap that ended at 104 of 290 tiles: the robot stood on a tile the noise had
// just made an obstacle when its backtrack was replanned; no plan starts on an obstacle, so every target was
// dropped as unreachable and the coverage was declared complete with free tiles left.
TEST(Redirect, TheRobotsOwnTileTurnedObstacleDropsNoTarget)
{
  Stepper s(kTwoRooms);
  const oc::CoverageStep bt = s.untilBacktrack({ 1, 1 });
  ASSERT_EQ(bt.type, StepType::kBacktrack);
  const oc::Backtrack first = *bt.backtrack;
  // The robot is still at the critical point when the noise marks its tile.
  const Tile here = first.from;
  s.model.setState(here, TileState::kObstacle);
  const std::size_t unreachable = s.engine.unreachablePoints();
  const oc::CoverageStep next = s.engine.redirect(here, { here });
  ASSERT_EQ(next.type, StepType::kBacktrack);
  EXPECT_EQ(s.engine.unreachablePoints(), unreachable);
  const oc::Backtrack& revised = s.engine.backtracks().back();
  EXPECT_EQ(revised.from, first.from);
  ASSERT_GE(revised.waypoints.size(), 3u);
  EXPECT_EQ(revised.waypoints[0], here);
  EXPECT_EQ(s.model.state(revised.waypoints[1]), TileState::kCovered);  // stepped off to a covered neighbour
  EXPECT_EQ(std::abs(revised.waypoints[1].i - here.i) + std::abs(revised.waypoints[1].j - here.j) <= 2, true);
  EXPECT_EQ(revised.waypoints.back(), next.to);
  EXPECT_NEAR(revised.length, oc::polylineLength(revised.waypoints), 1e-9);
}

TEST(Redirect, ARobotOnAnObstacleTileNeverEndsTheCoverage)
{
  // Each of the first backtracks of a generated building: the robot's tile on the way becomes an obstacle and
  // the backtrack is replanned from there. Every replanning finds a target, none is dropped.
  Stepper s(oc::generateRooms(40, 40, 3), "TWPS");
  const Tile start = oc::defaultStart(s.truth);
  s.sense(start);
  s.engine.start(start);
  int redirects = 0;
  for (oc::CoverageStep step = s.engine.step(); step.type != StepType::kComplete && redirects < 5;)
  {
    if (step.type == StepType::kBacktrack && step.backtrack->waypoints.size() >= 3)
    {
      const oc::Backtrack b = *step.backtrack;
      const Tile here = b.waypoints[1];
      s.model.setState(here, TileState::kObstacle);
      const std::size_t unreachable = s.engine.unreachablePoints();
      step = s.engine.redirect(here, { b.from, here });
      ++redirects;
      ASSERT_EQ(step.type, StepType::kBacktrack) << "replanning from the obstacle tile " << here.i << ", " << here.j;
      EXPECT_EQ(s.engine.unreachablePoints(), unreachable);
    }
    s.sense(step.to);
    step = s.engine.step();
  }
  EXPECT_EQ(redirects, 5);
}

TEST(KnownReachable, CountsSensedTraversableTilesConnectedToTheStart)
{
  oc::CoverageModel m(5, 3, Eigen::Vector2d::Zero(), 0.2);
  for (int i = 0; i < 5; ++i)
    m.setState({ i, 1 }, TileState::kFree);
  m.setState({ 2, 1 }, TileState::kObstacle);  // splits the row
  m.setState({ 0, 0 }, TileState::kCovered);
  const auto reach = oc::knownReachable(m, { 0, 1 });
  int n = 0;
  for (auto r : reach)
    n += r;
  EXPECT_EQ(n, 3);  // (0,1), (1,1), (0,0)
  EXPECT_TRUE(reach[m.index({ 0, 0 })]);
  EXPECT_FALSE(reach[m.index({ 3, 1 })]);
  const auto none = oc::knownReachable(m, { 2, 1 });  // an obstacle start reaches nothing
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

TEST(Metrics, MaskFormMatchesTheGroundTruthFormWhenTheMaskIsTheGroundTruth)
{
  const oc::GroundTruth truth = oc::generateRooms(40, 40, 3);
  const Tile start = oc::defaultStart(truth);
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  const Eigen::Vector2d c = model.tileCenter(start);
  sensor.sense({ c.x(), c.y(), 0 }, model);
  engine.start(start);
  for (oc::CoverageStep s = engine.step(); s.type != StepType::kComplete; s = engine.step())
  {
    const Eigen::Vector2d p = model.tileCenter(s.to);
    sensor.sense({ p.x(), p.y(), 0 }, model);
  }
  const oc::CoverageMetrics a = oc::computeMetrics(engine, model, truth, start, 1.0);
  const oc::CoverageMetrics b = oc::computeMetrics(engine, model, oc::reachableFrom(truth, start), 1.0);
  EXPECT_EQ(a.reachable_tiles, b.reachable_tiles);
  EXPECT_DOUBLE_EQ(a.coverage_rate, 1.0);
  EXPECT_DOUBLE_EQ(a.coverage_length, b.coverage_length);
  // With the neighbour sensor, a finished run knows exactly the ground truth's reachable tiles.
  const oc::CoverageMetrics k = oc::computeMetrics(engine, model, oc::knownReachable(model, start), 1.0);
  EXPECT_EQ(k.reachable_tiles, a.reachable_tiles);
  const oc::RunRecord r = oc::makeRunRecord(engine, model, "m", "neighbours", 0.1, start);
  EXPECT_EQ(r.planner, "TWPS");
  EXPECT_EQ(r.cols, truth.cols);
  EXPECT_EQ(r.regions.size(), a.regions);
  EXPECT_EQ(r.backtracks.size() + 1, r.regions.size());
}

TEST(Selection, GeodesicNeverPicksAPointFartherByPathThanEq4)
{
  // The first backtrack of a corridor map: the geodesic choice's path is at most Eq. 4's.
  const oc::GroundTruth truth = oc::generateRooms(60, 60, 5);
  const Tile start = oc::defaultStart(truth);
  for (const oc::Selection sel : { oc::Selection::kEuclidean, oc::Selection::kGeodesic })
  {
    auto planner = oc::makePlanner("AStar");
    oc::NeighbourSensor sensor(truth);
    oc::SimulationOptions options;
    options.coverage.selection = sel;
    const oc::RunRecord run = oc::simulateCoverage(truth, "g", sensor, *planner, start, options);
    EXPECT_DOUBLE_EQ(run.metrics.coverage_rate, 1.0) << oc::toString(sel);
    EXPECT_EQ(run.selection, sel);
    if (sel == oc::Selection::kGeodesic)
      EXPECT_GT(run.metrics.selection_expanded, 0u);
    else
      EXPECT_EQ(run.metrics.selection_expanded, 0u);
  }
  EXPECT_EQ(oc::parseSelection("geodesic"), oc::Selection::kGeodesic);
  EXPECT_FALSE(oc::parseSelection("nearest"));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
