// Online boustrophedon motion (Algorithm 1) and the coverage loop's step() API (Algorithm 3).
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace oc = online_coverage;
using oc::StepType;
using oc::Tile;
using oc::TileState;

namespace
{
constexpr double kPi = 3.14159265358979323846;

/// An ASCII room: interior w x h free tiles inside a one-tile wall.
std::vector<std::string> room(int w, int h)
{
  std::vector<std::string> rows;
  rows.push_back(std::string(w + 2, '#'));
  for (int k = 0; k < h; ++k)
    rows.push_back("#" + std::string(w, '.') + "#");
  rows.push_back(std::string(w + 2, '#'));
  return rows;
}

/// The visit order of north-south lanes over the interior [x0, x0+w) x [y0, y0+h): the first lane runs
/// up (or down), the lanes advance east (or west).
std::vector<Tile> lanes(int x0, int y0, int w, int h, bool east, bool first_up)
{
  std::vector<Tile> out;
  for (int k = 0; k < w; ++k)
  {
    const int x = east ? x0 + k : x0 + w - 1 - k;
    const bool up = (k % 2 == 0) == first_up;
    for (int m = 0; m < h; ++m)
      out.push_back({ x, up ? y0 + m : y0 + h - 1 - m });
  }
  return out;
}

/// A robot in a ground truth: the model, the neighbour sensor, a planner and the engine, stepped by hand
/// the way simulateCoverage does it (sense at the start, then after every step at its target).
class Robot
{
public:
  explicit Robot(oc::GroundTruth truth, oc::CoverageOptions options = {}, const std::string& planner = "TWPS")
    : truth_(std::move(truth)),
      model_(oc::makeModel(truth_)),
      sensor_(truth_),
      planner_(oc::makePlanner(planner)),
      engine_(model_, *planner_, options)
  {}

  void start(const Tile& s)
  {
    sense(s, 0.0);
    engine_.start(s);
  }
  oc::CoverageStep step()
  {
    const oc::CoverageStep s = engine_.step();
    if (s.type != StepType::kComplete)
      sense(s.to, s.heading);
    return s;
  }
  /// Steps to completion; returns the steps taken (the last is kComplete).
  std::vector<StepType> run(std::size_t limit = 100000)
  {
    std::vector<StepType> types;
    while (types.size() < limit)
    {
      types.push_back(step().type);
      if (types.back() == StepType::kComplete)
        break;
    }
    return types;
  }

  const oc::GroundTruth& truth() const { return truth_; }
  oc::CoverageModel& model() { return model_; }
  oc::OnlineCoverage& engine() { return engine_; }

private:
  void sense(const Tile& t, double heading)
  {
    const Eigen::Vector2d c = model_.tileCenter(t);
    sensor_.sense(oc::Pose2D{ c.x(), c.y(), heading }, model_);
  }

  oc::GroundTruth truth_;
  oc::CoverageModel model_;
  oc::NeighbourSensor sensor_;
  std::unique_ptr<oc::BacktrackingPlanner> planner_;
  oc::OnlineCoverage engine_;
};

// ---------------------------------------------------------------- lanes in an empty room

struct Corner
{
  const char* name;
  bool east_side;   //!< start on the east wall
  bool north_side;  //!< start on the north wall
};

class EmptyRoomCorner : public testing::TestWithParam<Corner>
{};

TEST_P(EmptyRoomCorner, OneRegionOfNorthSouthLanes)
{
  for (const auto& [w, h] : { std::pair<int, int>{ 4, 3 }, { 5, 4 }, { 7, 2 }, { 1, 5 }, { 6, 6 } })
  {
    const Corner c = GetParam();
    Robot robot(oc::groundTruthFromAscii(room(w, h)));
    // Starting on the south side the first lane runs north (N first); on the north side north is a
    // wall, so it runs south. Lanes then advance away from the start's side wall (E before W).
    const auto expected = lanes(1, 1, w, h, !c.east_side, !c.north_side);
    robot.start(expected.front());
    const auto types = robot.run();
    ASSERT_EQ(types.size(), expected.size()) << w << "x" << h;
    for (std::size_t k = 0; k + 1 < types.size(); ++k)
      EXPECT_EQ(types[k], StepType::kMove);
    EXPECT_EQ(types.back(), StepType::kComplete);
    const auto& regions = robot.engine().regions();
    ASSERT_EQ(regions.size(), 1u);
    EXPECT_EQ(regions[0].index, 1);
    EXPECT_EQ(regions[0].tiles, expected) << w << "x" << h;
    EXPECT_EQ(regions[0].start, expected.front());
    EXPECT_EQ(regions[0].end, expected.back());
    EXPECT_TRUE(robot.engine().backtracks().empty());
    EXPECT_EQ(robot.engine().boustrophedonSteps(), expected.size() - 1);
    EXPECT_EQ(robot.model().count(TileState::kCovered), static_cast<std::size_t>(w * h));
    EXPECT_EQ(robot.model().count(TileState::kFree), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(FourCorners, EmptyRoomCorner,
                         testing::Values(Corner{ "SouthWest", false, false }, Corner{ "NorthWest", false, true },
                                         Corner{ "NorthEast", true, true }, Corner{ "SouthEast", true, false }),
                         [](const testing::TestParamInfo<Corner>& info) { return std::string(info.param.name); });

TEST(EmptyRoom, ExactOrderFromTheSouthWestCorner)
{
  // Written out by hand for a 4 x 3 room: up, right, down, right, up, right, down.
  Robot robot(oc::groundTruthFromAscii(room(4, 3)));
  robot.start({ 1, 1 });
  robot.run();
  const std::vector<Tile> expected{ { 1, 1 }, { 1, 2 }, { 1, 3 }, { 2, 3 }, { 2, 2 }, { 2, 1 },
                                    { 3, 1 }, { 3, 2 }, { 3, 3 }, { 4, 3 }, { 4, 2 }, { 4, 1 } };
  ASSERT_EQ(robot.engine().regions().size(), 1u);
  EXPECT_EQ(robot.engine().regions()[0].tiles, expected);
}

TEST(EmptyRoom, SimulateCoverageCoversItInOneRegionWithEveryPlanner)
{
  const auto truth = oc::groundTruthFromAscii(room(9, 6));
  for (const std::string& name : oc::allPlannerNames())
    for (auto criterion : { oc::Criterion::kEq2, oc::Criterion::kEq5 })
    {
      auto planner = oc::makePlanner(name);
      oc::NeighbourSensor sensor(truth);
      oc::SimulationOptions options;
      options.coverage.criterion = criterion;
      const auto run = oc::simulateCoverage(truth, "room", sensor, *planner, { 9, 6 }, options);
      EXPECT_EQ(run.regions.size(), 1u) << name;
      EXPECT_TRUE(run.backtracks.empty()) << name;
      EXPECT_EQ(run.metrics.coverage_rate, 1.0) << name;
      EXPECT_EQ(run.metrics.reachable_tiles, 54u);
      EXPECT_EQ(run.metrics.covered_tiles, 54u);
      EXPECT_DOUBLE_EQ(run.metrics.coverage_length, 53.0);
      EXPECT_EQ(run.regions[0].tiles, lanes(1, 1, 9, 6, false, false)) << name;
    }
}

// ---------------------------------------------------------------- critical points and the step() API

class StepApi : public testing::Test
{
protected:
  StepApi() : robot_(oc::groundTruthFromAscii(room(4, 3))) {}
  Robot robot_;
};

TEST_F(StepApi, ErrorsBeforeStartAndOnABadStart)
{
  EXPECT_FALSE(robot_.engine().started());
  EXPECT_THROW(robot_.engine().step(), std::logic_error);
  EXPECT_THROW(robot_.engine().start({ 2, 2 }), std::invalid_argument);  // unknown: nothing sensed yet
  EXPECT_THROW(robot_.start({ 0, 0 }), std::invalid_argument);           // a wall
  robot_.start({ 2, 2 });
  EXPECT_TRUE(robot_.engine().started());
  EXPECT_EQ(robot_.model().state({ 2, 2 }), TileState::kCovered);
  EXPECT_THROW(robot_.engine().start({ 2, 1 }), std::logic_error);
}

TEST_F(StepApi, MovesCriticalPointBacktrackAndComplete)
{
  // Start in the middle of the 4 x 3 room (interior x 1..4, y 1..3).
  robot_.start({ 2, 2 });
  const std::vector<Tile> region1{ { 2, 2 }, { 2, 3 }, { 3, 3 }, { 3, 2 }, { 3, 1 }, { 4, 1 }, { 4, 2 }, { 4, 3 } };
  for (std::size_t k = 1; k < region1.size(); ++k)
  {
    const auto s = robot_.step();
    ASSERT_EQ(s.type, StepType::kMove) << k;
    EXPECT_EQ(s.from, region1[k - 1]);
    EXPECT_EQ(s.to, region1[k]);
    EXPECT_EQ(s.backtrack, nullptr);
    EXPECT_NEAR(s.heading, std::atan2(s.to.j - s.from.j, s.to.i - s.from.i), 1e-12);
    EXPECT_EQ(robot_.engine().robot(), region1[k]);
    EXPECT_EQ(robot_.engine().regions().back().end, region1[k]);
  }
  // (4, 3) is a critical point: N and E are walls, S and W covered.
  for (const Tile& d : oc::kBoustrophedonOrder)
    EXPECT_NE(robot_.model().state(Tile{ 4, 3 } + d), TileState::kFree);
  EXPECT_TRUE(robot_.engine().backtracks().empty());

  // Eq. 5's backtracking points: (2, 3) [tau(v5, v4)], (2, 2) [tau(v5, v3), tau(v7, v8)], (3, 1)
  // [tau(v5, v6)]. Nearest to (4, 3): (2, 3), at distance 2.
  const auto b = robot_.step();
  ASSERT_EQ(b.type, StepType::kBacktrack);
  EXPECT_EQ(b.from, (Tile{ 4, 3 }));
  EXPECT_EQ(b.to, (Tile{ 2, 3 }));
  ASSERT_NE(b.backtrack, nullptr);
  EXPECT_EQ(b.backtrack->from, (Tile{ 4, 3 }));
  EXPECT_EQ(b.backtrack->to, (Tile{ 2, 3 }));
  EXPECT_FALSE(b.backtrack->fallback);
  ASSERT_GE(b.backtrack->waypoints.size(), 2u);
  EXPECT_EQ(b.backtrack->waypoints.front(), (Tile{ 4, 3 }));
  EXPECT_EQ(b.backtrack->waypoints.back(), (Tile{ 2, 3 }));
  EXPECT_DOUBLE_EQ(b.backtrack->length, 2.0);
  EXPECT_NEAR(b.heading, kPi, 1e-12);  // arriving westwards
  EXPECT_EQ(robot_.engine().robot(), (Tile{ 2, 3 }));
  ASSERT_EQ(robot_.engine().regions().size(), 2u);
  EXPECT_EQ(robot_.engine().regions()[0].tiles, region1);
  EXPECT_EQ(robot_.engine().regions()[0].end, (Tile{ 4, 3 }));
  EXPECT_EQ(robot_.engine().regions()[1].index, 2);
  EXPECT_EQ(robot_.engine().regions()[1].start, (Tile{ 2, 3 }));
  ASSERT_EQ(robot_.engine().backtracks().size(), 1u);
  EXPECT_EQ(&robot_.engine().backtracks().back(), b.backtrack);

  // Region 2: west, then the last lane down, then east into (2, 1), a critical point with nothing left.
  const std::vector<Tile> region2{ { 2, 3 }, { 1, 3 }, { 1, 2 }, { 1, 1 }, { 2, 1 } };
  for (std::size_t k = 1; k < region2.size(); ++k)
  {
    const auto s = robot_.step();
    ASSERT_EQ(s.type, StepType::kMove) << k;
    EXPECT_EQ(s.to, region2[k]);
  }
  const auto done = robot_.step();
  EXPECT_EQ(done.type, StepType::kComplete);
  EXPECT_EQ(done.from, (Tile{ 2, 1 }));
  EXPECT_EQ(done.to, (Tile{ 2, 1 }));
  EXPECT_EQ(done.backtrack, nullptr);
  EXPECT_TRUE(robot_.engine().complete());
  EXPECT_EQ(robot_.engine().regions()[1].tiles, region2);
  EXPECT_EQ(robot_.model().count(TileState::kFree), 0u);
  EXPECT_EQ(robot_.model().count(TileState::kCovered), 12u);
  // Complete stays complete.
  const auto again = robot_.step();
  EXPECT_EQ(again.type, StepType::kComplete);
  EXPECT_EQ(again.to, (Tile{ 2, 1 }));
  EXPECT_EQ(robot_.engine().regions().size(), 2u);
  EXPECT_EQ(robot_.engine().fallbackPoints(), 0u);
  EXPECT_EQ(robot_.engine().unreachablePoints(), 0u);
  EXPECT_GT(robot_.engine().detectionWork(), 0u);
  EXPECT_LE(robot_.engine().detectionWork(), 9 * robot_.model().journal().size());
  // The full path: both regions and the backtrack between them, without repeated tiles at the joints.
  const auto path = robot_.engine().fullPath();
  EXPECT_EQ(path.front(), (Tile{ 2, 2 }));
  EXPECT_EQ(path.back(), (Tile{ 2, 1 }));
  EXPECT_EQ(path.size(), region1.size() + region2.size() + b.backtrack->waypoints.size() - 2);
}

TEST(CriticalPoints, EveryMoveFollowsNorthSouthEastWestAndEveryRegionEndsAtACriticalPoint)
{
  for (std::uint32_t seed : { 1u, 2u })
  {
    Robot robot(oc::generateRooms(40, 30, seed, 12));
    robot.start(oc::defaultStart(robot.truth()));
    std::size_t steps = 0;
    while (steps++ < 100000)
    {
      // What Algorithm 1 must do from here.
      const Tile at = robot.engine().robot();
      std::optional<Tile> expected_move;
      for (const Tile& d : oc::kBoustrophedonOrder)
        if (robot.model().state(at + d) == TileState::kFree)
        {
          expected_move = at + d;
          break;
        }
      const auto s = robot.step();
      EXPECT_EQ(s.from, at);
      if (expected_move)
      {
        ASSERT_EQ(s.type, StepType::kMove) << "seed " << seed;
        EXPECT_EQ(s.to, *expected_move);
      }
      else
        ASSERT_NE(s.type, StepType::kMove) << "seed " << seed;
      if (s.type == StepType::kBacktrack)
      {
        // The target is a covered tile that was a backtracking point (Eq. 5) or borders a free tile.
        EXPECT_EQ(robot.model().state(s.to), TileState::kCovered);
        EXPECT_EQ(s.backtrack->fallback, !oc::isBacktrackingPoint(robot.model(), s.to, oc::Criterion::kEq5));
      }
      if (s.type == StepType::kComplete)
        break;
    }
    EXPECT_TRUE(robot.engine().complete());
    const auto& regions = robot.engine().regions();
    const auto& backtracks = robot.engine().backtracks();
    ASSERT_EQ(backtracks.size() + 1, regions.size());
    EXPECT_GT(regions.size(), 3u) << "seed " << seed << ": the building should need several regions";
    for (std::size_t k = 0; k < backtracks.size(); ++k)
    {
      EXPECT_EQ(backtracks[k].from, regions[k].end);
      EXPECT_EQ(backtracks[k].to, regions[k + 1].start);
    }
    const auto reach = oc::reachableFrom(robot.truth(), regions.front().start);
    for (std::size_t k = 0; k < reach.size(); ++k)
      if (reach[k])
      {
        EXPECT_EQ(robot.model().stateAt(static_cast<int>(k)), TileState::kCovered) << "seed " << seed;
      }
    EXPECT_LE(robot.engine().detectionWork(), 9 * robot.model().journal().size());
  }
}

TEST(StepLoop, ByHandEqualsSimulateCoverage)
{
  const auto truth = oc::generateRooms(36, 36, 5, 12);
  Robot robot(truth);
  robot.start(oc::defaultStart(truth));
  robot.run();
  auto planner = oc::makePlanner("TWPS");
  oc::NeighbourSensor sensor(truth);
  std::size_t callbacks = 0, moves = 0, backtracks = 0;
  oc::SimulationOptions options;
  options.on_step = [&](const oc::OnlineCoverage&, const oc::CoverageStep& s) {
    ++callbacks;
    moves += s.type == StepType::kMove;
    backtracks += s.type == StepType::kBacktrack;
  };
  const auto run = oc::simulateCoverage(truth, "rooms", sensor, *planner, oc::defaultStart(truth), options);
  ASSERT_EQ(run.regions.size(), robot.engine().regions().size());
  for (std::size_t k = 0; k < run.regions.size(); ++k)
    EXPECT_EQ(run.regions[k].tiles, robot.engine().regions()[k].tiles);
  ASSERT_EQ(run.backtracks.size(), robot.engine().backtracks().size());
  for (std::size_t k = 0; k < run.backtracks.size(); ++k)
    EXPECT_EQ(run.backtracks[k].waypoints, robot.engine().backtracks()[k].waypoints);
  EXPECT_EQ(moves, robot.engine().boustrophedonSteps());
  EXPECT_EQ(backtracks, run.backtracks.size());
  EXPECT_EQ(callbacks, moves + backtracks + 1);  // and one kComplete
  EXPECT_EQ(run.metrics.coverage_rate, 1.0);
}

// ---------------------------------------------------------------- the completeness fallback

/// A model set by hand (no sensor): '#' obstacle, 'c' covered, '?' unknown, '.' or 'S' free.
oc::CoverageModel handModel(const std::vector<std::string>& rows)
{
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows.front().size());
  oc::CoverageModel m(w, h, Eigen::Vector2d::Zero(), 0.2);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const char ch = rows[r][c];
      const TileState s = ch == '#'   ? TileState::kObstacle
                          : ch == 'c' ? TileState::kCovered
                          : ch == '?' ? TileState::kUnknown
                                      : TileState::kFree;
      m.setState({ c, h - 1 - r }, s);
    }
  return m;
}

class Fallback : public testing::TestWithParam<oc::Selection>
{
protected:
  // (1, 1) is covered and its only free neighbour is its north one, (1, 2): no term of Eq. 2 or Eq. 5
  // has v3 first, so only the fallback finds it. The robot starts at S = (2, 1), a critical point.
  const std::vector<std::string> rows_{
    "#####",  //
    "#.###",  //
    "#cS##",  //
    "#####",  //
  };
};

TEST_P(Fallback, FindsTheNorthOnlyNeighbour)
{
  oc::CoverageModel m = handModel(rows_);
  auto planner = oc::makePlanner("AStar");
  oc::CoverageOptions options;
  options.selection = GetParam();
  oc::OnlineCoverage engine(m, *planner, options);
  engine.start({ 2, 1 });
  EXPECT_EQ(oc::cornerSum(m, { 1, 1 }, oc::Criterion::kEq5), 0);
  const auto b = engine.step();
  ASSERT_EQ(b.type, StepType::kBacktrack);
  EXPECT_EQ(b.to, (Tile{ 1, 1 }));
  ASSERT_NE(b.backtrack, nullptr);
  EXPECT_TRUE(b.backtrack->fallback);
  EXPECT_EQ(engine.fallbackPoints(), 1u);
  EXPECT_TRUE(engine.backtrackingList().corners().empty());
  const auto up = engine.step();
  ASSERT_EQ(up.type, StepType::kMove);
  EXPECT_EQ(up.to, (Tile{ 1, 2 }));
  EXPECT_NEAR(up.heading, kPi / 2, 1e-12);
  EXPECT_EQ(engine.step().type, StepType::kComplete);
  EXPECT_EQ(m.count(TileState::kFree), 0u);
  EXPECT_EQ(engine.fallbackPoints(), 1u);
  EXPECT_EQ(engine.regions().size(), 2u);
}

TEST_P(Fallback, WithoutItTheTileStaysUncovered)
{
  oc::CoverageModel m = handModel(rows_);
  auto planner = oc::makePlanner("AStar");
  oc::CoverageOptions options;
  options.fallback = false;
  options.selection = GetParam();
  oc::OnlineCoverage engine(m, *planner, options);
  engine.start({ 2, 1 });
  const auto s = engine.step();
  EXPECT_EQ(s.type, StepType::kComplete);
  EXPECT_EQ(m.state({ 1, 2 }), TileState::kFree);
  EXPECT_EQ(engine.fallbackPoints(), 0u);
  EXPECT_EQ(engine.regions().size(), 1u);
}

TEST_P(Fallback, Eq5FindsWhatEq2LeavesToTheFallback)
{
  // (1, 1) covered with v1 = (2, 1) free, v7 and v3 covered, v2 and v8 unknown: only Eq. 5's
  // tau(v1, v7) and tau(v1, v3) see it. The robot starts at S = (0, 3), a critical point.
  const std::vector<std::string> rows{
    "S##",  //
    "cc?",  //
    "cc.",  //
    "cc?",  //
  };
  for (auto criterion : { oc::Criterion::kEq2, oc::Criterion::kEq5 })
    for (bool fallback : { true, false })
    {
      oc::CoverageModel m = handModel(rows);
      ASSERT_EQ(oc::cornerSum(m, { 1, 1 }, oc::Criterion::kEq2), 0);
      ASSERT_EQ(oc::cornerSum(m, { 1, 1 }, oc::Criterion::kEq5), 2);
      auto planner = oc::makePlanner("TWPS");
      oc::CoverageOptions options;
      options.criterion = criterion;
      options.fallback = fallback;
      options.selection = GetParam();
      oc::OnlineCoverage engine(m, *planner, options);
      engine.start({ 0, 3 });
      const auto s = engine.step();
      if (criterion == oc::Criterion::kEq2 && !fallback)
      {
        EXPECT_EQ(s.type, StepType::kComplete);
        EXPECT_EQ(m.state({ 2, 1 }), TileState::kFree);
        continue;
      }
      ASSERT_EQ(s.type, StepType::kBacktrack) << oc::toString(criterion) << " fallback " << fallback;
      EXPECT_EQ(s.to, (Tile{ 1, 1 }));
      EXPECT_EQ(s.backtrack->fallback, criterion == oc::Criterion::kEq2);
      EXPECT_EQ(engine.fallbackPoints(), criterion == oc::Criterion::kEq2 ? 1u : 0u);
      EXPECT_EQ(engine.step().to, (Tile{ 2, 1 }));
      EXPECT_EQ(engine.step().type, StepType::kComplete);
      EXPECT_EQ(m.count(TileState::kFree), 0u);
    }
}

INSTANTIATE_TEST_SUITE_P(BothSelections, Fallback, testing::Values(oc::Selection::kEuclidean, oc::Selection::kGeodesic),
                         [](const testing::TestParamInfo<oc::Selection>& info) {
                           return std::string(oc::toString(info.param));
                         });

TEST(Selection, ParseAndPrint)
{
  EXPECT_EQ(oc::parseSelection("euclidean"), oc::Selection::kEuclidean);
  EXPECT_EQ(oc::parseSelection("geodesic"), oc::Selection::kGeodesic);
  EXPECT_FALSE(oc::parseSelection("manhattan").has_value());
  EXPECT_STREQ(oc::toString(oc::Selection::kGeodesic), "geodesic");
}

TEST(Selection, EuclideanTriesThePointBehindTheWallGeodesicDoesNot)
{
  // Two backtracking points seen from the critical point S = (1, 1): A = (3, 1) (v1 free, v8 a wall),
  // Euclidean distance 2 but behind the wall column x = 2 and not connected to S at all, and
  // B = (1, 5) (v1 free, v8 a wall) at distance 4 up the covered west column. Eq. 4 picks A, the
  // planner finds no path, A is discarded (an unreachable point) and B is next; the geodesic selection
  // only ever sees B.
  const std::vector<std::string> rows{
    "#######",  // row 6
    "#c.####",  // row 5: B = (1, 5)
    "#c#####",  //
    "#c#..##",  //
    "#c#c###",  //
    "#S#c.##",  // row 1: S = (1, 1), A = (3, 1)
    "#######",  //
  };
  for (auto selection : { oc::Selection::kEuclidean, oc::Selection::kGeodesic })
  {
    oc::CoverageModel m = handModel(rows);
    auto planner = oc::makePlanner("AStar");
    oc::CoverageOptions options;
    options.selection = selection;
    oc::OnlineCoverage engine(m, *planner, options);
    engine.start({ 1, 1 });
    const auto s = engine.step();
    ASSERT_EQ(s.type, StepType::kBacktrack) << oc::toString(selection);
    EXPECT_EQ(s.to, (Tile{ 1, 5 })) << oc::toString(selection);
    EXPECT_EQ(engine.unreachablePoints(), selection == oc::Selection::kEuclidean ? 1u : 0u);
    if (selection == oc::Selection::kGeodesic)
    {
      EXPECT_GT(engine.selectionExpanded(), 0u);
    }
    else
    {
      EXPECT_EQ(engine.selectionExpanded(), 0u);
    }
  }
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
