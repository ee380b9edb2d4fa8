// Coverage strategies: the paper's strategy pinned to its results, every strategy complete and
// deterministic with both sensors, and never planning over tiles its sensor has not revealed.
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/core/strategy.h>
#include <online_coverage/mapping/laser_sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace oc = online_coverage;
using oc::Tile;
using oc::TileState;

namespace
{
const std::vector<oc::Strategy> kStrategies{ oc::Strategy::kPaper, oc::Strategy::kAdaptive };

oc::GroundTruth mapFile(const std::string& stem)
{
  return oc::loadGroundTruth(std::string(MAPS_DIR) + "/" + stem + ".yaml", 0.1);
}

/// A model from a picture: '#' obstacle, '.' free, 'c' covered, '?' unknown; the first line is the top row.
oc::CoverageModel modelFrom(const std::vector<std::string>& rows)
{
  oc::CoverageModel m(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()), Eigen::Vector2d(0, 0), 0.2);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t i = 0; i < rows[r].size(); ++i)
    {
      const Tile t{ static_cast<int>(i), static_cast<int>(rows.size() - 1 - r) };
      const char c = rows[r][i];
      if (c == '#')
        m.setState(t, TileState::kObstacle);
      else if (c == '.')
        m.setState(t, TileState::kFree);
      else if (c == 'c')
      {
        m.setState(t, TileState::kFree);
        m.markCovered(t);
      }
    }
  return m;
}

/**
 * Wraps a sensor and records every tile it has revealed (sensed as anything but unknown), from the model's
 * change journal after each reading: the record the plans are checked against, kept apart from the model.
 */
class RecordingSensor final : public oc::Sensor
{
public:
  explicit RecordingSensor(std::unique_ptr<oc::Sensor> inner) : inner_(std::move(inner)) {}
  oc::SenseResult sense(const oc::Pose2D& pose, oc::CoverageModel& model) override
  {
    const oc::SenseResult r = inner_->sense(pose, model);
    if (revealed_.size() != model.size())
      revealed_.assign(model.size(), 0);  // the test grids do not grow
    const auto& journal = model.journal();
    for (; seen_ < journal.size(); ++seen_)
      if (journal[seen_].after != TileState::kUnknown)
        revealed_[journal[seen_].index] = 1;
    return r;
  }
  const char* name() const override { return inner_->name(); }
  bool revealed(const oc::CoverageModel& model, const Tile& t) const
  {
    return model.contains(t) && revealed_[model.index(t)] != 0;
  }

private:
  std::unique_ptr<oc::Sensor> inner_;
  std::vector<std::uint8_t> revealed_;
  std::size_t seen_ = 0;
};

/// Tiles a segment between tile centres passes through (sampled every 1/16 tile; both ends included).
std::vector<Tile> segmentTiles(const Tile& a, const Tile& b)
{
  std::vector<Tile> out;
  const double dx = b.i - a.i, dy = b.j - a.j;
  const int n = std::max(1, static_cast<int>(std::ceil(16.0 * std::hypot(dx, dy))));
  for (int k = 0; k <= n; ++k)
  {
    const double s = static_cast<double>(k) / n;
    const Tile t{ static_cast<int>(std::floor(a.i + 0.5 + s * dx)), static_cast<int>(std::floor(a.j + 0.5 + s * dy)) };
    if (out.empty() || out.back() != t)
      out.push_back(t);
  }
  return out;
}

struct Outcome
{
  oc::CoverageMetrics metrics;
  std::vector<Tile> path;
  std::vector<std::string> violations;  //!< plans over tiles the sensor had not revealed
  bool free_left = false;               //!< a sensed free tile, reachable in the model, left uncovered
};

/// The simulation loop of simulateCoverage, by hand, checking every move and backtrack against what the
/// sensor revealed before it was planned.
Outcome cover(const oc::GroundTruth& truth, oc::Strategy strategy, bool laser, const std::string& planner_name = "TWPS")
{
  std::unique_ptr<oc::Sensor> inner;
  if (laser)
    inner = std::make_unique<oc::mapping::LaserSensor>(truth);
  else
    inner = std::make_unique<oc::NeighbourSensor>(truth);
  RecordingSensor sensor(std::move(inner));
  auto planner = oc::makePlanner(planner_name);
  oc::CoverageModel model = oc::makeModel(truth);
  oc::CoverageOptions options;
  options.strategy = strategy;
  oc::OnlineCoverage engine(model, *planner, options);
  Outcome out;
  auto check = [&](const Tile& t, const std::string& what) {
    if (!sensor.revealed(model, t) && out.violations.size() < 5)
    {
      std::ostringstream m;
      m << what << " over unsensed tile (" << t.i << ", " << t.j << ")";
      out.violations.push_back(m.str());
    }
  };
  auto poseAt = [&](const Tile& t, double heading) {
    const Eigen::Vector2d c = model.tileCenter(t);
    return oc::Pose2D{ c.x(), c.y(), heading };
  };
  const Tile start = oc::defaultStart(truth);
  sensor.sense(poseAt(start, 0.0), model);
  engine.start(start);
  for (std::size_t steps = 0; steps < 2 * model.size() + 2; ++steps)
  {
    const std::optional<Tile> peek = engine.peekMove();
    const oc::CoverageStep s = engine.step();
    if (s.type == oc::StepType::kComplete)
      break;
    if (s.type == oc::StepType::kMove)
    {
      EXPECT_EQ(peek, std::optional<Tile>(s.to)) << "peekMove() and step() disagree";
      check(s.to, "move");
    }
    else
    {
      EXPECT_FALSE(peek.has_value()) << "peekMove() offered a move at a critical point";
      const std::vector<Tile>& w = s.backtrack->waypoints;
      for (std::size_t k = 0; k < w.size(); ++k)
        for (const Tile& t : segmentTiles(w[k], w[k + 1 < w.size() ? k + 1 : k]))
          check(t, "backtrack");
    }
    sensor.sense(poseAt(s.to, s.heading), model);
  }
  EXPECT_TRUE(engine.complete());
  // Complete on what was sensed: no tile the model knows to be reachable is left free.
  const std::vector<std::uint8_t> known = oc::knownReachable(model, start);
  for (std::size_t k = 0; k < known.size(); ++k)
    if (known[k] && model.stateAt(static_cast<int>(k)) == TileState::kFree)
    {
      out.free_left = true;
      break;
    }
  out.metrics = oc::computeMetrics(engine, model, truth, start, 0.0);
  out.path = engine.fullPath();
  return out;
}

void expectComplete(const oc::GroundTruth& truth, const std::string& name, bool laser)
{
  for (const oc::Strategy strategy : kStrategies)
  {
    SCOPED_TRACE(name + " " + oc::toString(strategy) + (laser ? " laser" : " neighbours"));
    const Outcome a = cover(truth, strategy, laser);
    EXPECT_FALSE(a.free_left);
    if (laser)  // the laser's projection can miss a tile of a narrow passage (README "Range sensing"), either strategy
      EXPECT_GE(a.metrics.coverage_rate, 0.99);
    else
    {
      EXPECT_EQ(a.metrics.coverage_rate, 1.0);
      EXPECT_EQ(a.metrics.covered_tiles, a.metrics.reachable_tiles);
    }
    EXPECT_TRUE(a.violations.empty()) << a.violations.front();
    const Outcome b = cover(truth, strategy, laser);
    EXPECT_EQ(a.path, b.path) << "not deterministic";
    EXPECT_EQ(a.metrics.coverage_length, b.metrics.coverage_length);
  }
}

}  // namespace

TEST(Strategy, NamesParseAndPrint)
{
  for (const std::string& name : oc::strategyNames())
  {
    const auto s = oc::parseStrategy(name);
    ASSERT_TRUE(s.has_value()) << name;
    EXPECT_EQ(name, oc::toString(*s));
  }
  EXPECT_EQ(oc::strategyNames().front(), oc::toString(oc::kDefaultStrategy));
  EXPECT_FALSE(oc::parseStrategy("Paper").has_value());
  EXPECT_FALSE(oc::parseStrategy("").has_value());
}

// Today's paper strategy (Algorithm 1 + Eq. 4/5, Tables 1-3) on map1 with TWPS, eq5 and the neighbour sensor:
// the whole run JSON but its timings equals the one main produced before strategies existed.
TEST(Strategy, PaperRunOnMap1IsUnchanged)
{
  std::ifstream f(std::string(TEST_DATA_DIR) + "/paper_map1_twps_eq5_neighbours.json");
  ASSERT_TRUE(f.good());
  const nlohmann::json expected = nlohmann::json::parse(f);

  const oc::GroundTruth truth = mapFile("map1");
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::SimulationOptions sim;
  sim.coverage.strategy = oc::Strategy::kPaper;
  oc::RunRecord run = oc::simulateCoverage(truth, "map1", sensor, *planner, oc::defaultStart(truth), sim);
  nlohmann::json got = nlohmann::json::parse(oc::runsToJson({ run }))[0];
  got.erase("map");
  got["metrics"].erase("planner_seconds");
  got["metrics"].erase("total_seconds");
  for (auto& b : got["backtracks"])
    b.erase("seconds");
  EXPECT_FALSE(got.contains("strategy")) << "a paper run's JSON has no strategy field";
  EXPECT_EQ(got["metrics"], expected["metrics"]);
  EXPECT_EQ(got["regions"].size(), expected["regions"].size());
  EXPECT_TRUE(got == expected) << "the paper strategy's map1 run differs from the pinned one";
}

TEST(Strategy, JsonCarriesTheStrategy)
{
  const oc::GroundTruth truth = oc::generateRooms(30, 30, 5);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::SimulationOptions sim;
  sim.coverage.strategy = oc::Strategy::kAdaptive;
  const oc::RunRecord run = oc::simulateCoverage(truth, "rooms", sensor, *planner, oc::defaultStart(truth), sim);
  EXPECT_EQ(run.strategy, oc::Strategy::kAdaptive);
  oc::testing_support::TempDir dir;
  oc::writeRunsJson(dir.file("r.json"), { run });
  const auto back = oc::readRunsJson(dir.file("r.json"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].strategy, oc::Strategy::kAdaptive);
  // A bad value is named.
  std::string text = oc::testing_support::readText(dir.file("r.json"));
  const auto at = text.find("\"adaptive\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "\"clever\"");
  std::ofstream(dir.file("bad.json")) << text;
  try
  {
    oc::readRunsJson(dir.file("bad.json"));
    FAIL() << "no error";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("strategy must be paper or adaptive"), std::string::npos) << e.what();
  }
}

TEST(Strategy, EstimatedTime)
{
  oc::CoverageMetrics m;
  m.coverage_length = 100.0;
  m.turns = 4;
  // 100 tiles x 0.2 m / 0.5 m/s = 40 s; 4 quarter turns at 2 rad/s = pi s.
  EXPECT_NEAR(m.estimatedSeconds(0.2), 40.0 + M_PI, 1e-12);
  EXPECT_NEAR(m.estimatedSeconds(0.2, 1.0, 1.0), 20.0 + 2.0 * M_PI, 1e-12);
}

TEST(Strategy, LaneOrderFollowsTheLongerSensedRun)
{
  const oc::AdaptiveTuning tuning;
  const oc::CoverageModel wide = modelFrom({ "##########",  //
                                             "#........#",  //
                                             "#........#",  //
                                             "##########" });
  EXPECT_EQ(oc::chooseLaneOrder(wide, { 4, 1 }, tuning), oc::kEastWestLanes);
  const oc::CoverageModel tall = modelFrom({ "####", "#..#", "#..#", "#..#", "#..#", "#..#", "####" });
  EXPECT_EQ(oc::chooseLaneOrder(tall, { 1, 2 }, tuning), oc::kNorthSouthLanes);
  // Unsensed space stops the run: with only 3 x 3 tiles sensed, north-south (Algorithm 1) stays.
  const oc::CoverageModel little = modelFrom({ "?????", "?...?", "?...?", "?...?", "?????" });
  EXPECT_EQ(oc::chooseLaneOrder(little, { 2, 2 }, tuning), oc::kNorthSouthLanes);
  // A covered start measures from its first free neighbour in Algorithm 1's order (here north).
  const oc::CoverageModel covered = modelFrom({ "#######", "#.....#", "#ccccc#", "#######" });
  EXPECT_EQ(oc::chooseLaneOrder(covered, { 3, 1 }, tuning), oc::kEastWestLanes);
}

TEST(Strategy, LaneOrderOfALargeSensedAreaHasFewerLanes)
{
  const oc::AdaptiveTuning tuning;
  ASSERT_EQ(tuning.lane_fill_min, 32u);
  // A one-tile corridor, 6 tiles long, north into a room 20 wide and 4 deep: 86 sensed free tiles. Through the
  // start, the run north-south (9) is longer than east-west (0): the run rule says north-south. But the area
  // lies in 10 east-west lanes (6 corridor rows, 4 room rows) against 20 north-south ones: east-west.
  const oc::CoverageModel room = modelFrom({ "######################",  //
                                             "#....................#",  //
                                             "#....................#",  //
                                             "#....................#",  //
                                             "#....................#",  //
                                             "##########.###########",  //
                                             "##########.###########",  //
                                             "##########.###########",  //
                                             "##########.###########",  //
                                             "##########.###########",  //
                                             "##########.###########",  //
                                             "######################" });
  const Tile start{ 10, 1 };
  EXPECT_EQ(oc::chooseLaneOrder(room, start, tuning), oc::kEastWestLanes);
  // Disabled, or with a larger minimum than the area, the run rule decides.
  oc::AdaptiveTuning runs_only = tuning;
  runs_only.lane_fill_tiles = 0;
  EXPECT_EQ(oc::chooseLaneOrder(room, start, runs_only), oc::kNorthSouthLanes);
  oc::AdaptiveTuning larger_min = tuning;
  larger_min.lane_fill_min = 87;
  larger_min.lane_fill_tiles = 500;
  EXPECT_EQ(oc::chooseLaneOrder(room, start, larger_min), oc::kNorthSouthLanes);
  larger_min.lane_fill_min = 86;
  EXPECT_EQ(oc::chooseLaneOrder(room, start, larger_min), oc::kEastWestLanes);
  // Counted breadth first up to lane_fill_tiles: the first 12 tiles are the corridor's 6 and 6 room tiles at
  // its mouth, in 3 north-south lanes against 9 east-west ones: north-south.
  oc::AdaptiveTuning few = tuning;
  few.lane_fill_tiles = 12;
  few.lane_fill_min = 12;
  EXPECT_EQ(oc::chooseLaneOrder(room, start, few), oc::kNorthSouthLanes);
  // Unsensed and covered tiles are not in the area. A shorter corridor into a room whose west part is covered
  // and east part unsensed: the free area is the corridor and one room column, 6 tiles in one north-south lane
  // (6 east-west). Counting the covered tiles too would make it 6 east-west lanes against 10: east-west.
  const oc::CoverageModel half = modelFrom({ "######################",  //
                                             "#ccccccccc.??????????#",  //
                                             "#ccccccccc.??????????#",  //
                                             "#ccccccccc.??????????#",  //
                                             "#ccccccccc.??????????#",  //
                                             "##########.###########",  //
                                             "##########.###########",  //
                                             "######################" });
  oc::AdaptiveTuning small_min = tuning;
  small_min.lane_fill_min = 4;
  EXPECT_EQ(oc::chooseLaneOrder(half, start, small_min), oc::kNorthSouthLanes);
  // A square area is a tie (as many lanes each way): north-south, Algorithm 1's order.
  const oc::CoverageModel square =
      modelFrom({ "########", "#......#", "#......#", "#......#", "#......#", "#......#", "#......#", "########" });
  small_min.lane_fill_min = 32;
  EXPECT_EQ(oc::chooseLaneOrder(square, { 3, 3 }, small_min), oc::kNorthSouthLanes);
  // 7 wide and 6 tall: fewer east-west lanes.
  const oc::CoverageModel wide = modelFrom(
      { "#########", "#.......#", "#.......#", "#.......#", "#.......#", "#.......#", "#.......#", "#########" });
  EXPECT_EQ(oc::chooseLaneOrder(wide, { 3, 3 }, small_min), oc::kEastWestLanes);
}

TEST(Strategy, AdaptiveMoveCoversAClosedSidePocketFirst)
{
  const oc::AdaptiveTuning tuning;
  // The robot at (2, 1) going north; (1, 1) west of it is a closed one-tile pocket: taken first.
  const oc::CoverageModel m = modelFrom({ "#####",  //
                                          "##..#",  //
                                          "#.c.#",  //
                                          "##c##" });
  EXPECT_EQ(oc::adaptiveMove(m, { 2, 1 }, oc::kNorthSouthLanes, tuning), std::optional<Tile>(Tile{ 1, 1 }));
  EXPECT_EQ(oc::closedPocket(m, { 1, 1 }, { 2, 1 }, 8), std::optional<std::size_t>(1));
  // The paper's order alone would go north.
  oc::AdaptiveTuning off = tuning;
  off.pocket_tiles = 0;
  EXPECT_EQ(oc::adaptiveMove(m, { 2, 1 }, oc::kNorthSouthLanes, off), std::optional<Tile>(Tile{ 2, 2 }));
  // An open side (unsensed beyond) is no pocket: the lane order decides.
  const oc::CoverageModel open = modelFrom({ "#####",  //
                                             "##..#",  //
                                             "?.c.#",  //
                                             "##c##" });
  EXPECT_EQ(oc::adaptiveMove(open, { 2, 1 }, oc::kNorthSouthLanes, tuning), std::optional<Tile>(Tile{ 2, 2 }));
  EXPECT_FALSE(oc::closedPocket(open, { 1, 1 }, { 2, 1 }, 8).has_value());
  // No free neighbour: a critical point.
  const oc::CoverageModel done = modelFrom({ "###", "#c#", "###" });
  EXPECT_FALSE(oc::adaptiveMove(done, { 1, 1 }, oc::kNorthSouthLanes, tuning).has_value());
}

TEST(Strategy, MoveAtIsTheStrategysMoveWithOneMoreTileCovered)
{
  // A wide sensed room: the adaptive strategy lanes east-west, the paper's north-south.
  for (const oc::Strategy strategy : kStrategies)
  {
    SCOPED_TRACE(oc::toString(strategy));
    oc::CoverageModel m = modelFrom({ "###########",  //
                                      "#.........#",  //
                                      "#.........#",  //
                                      "#.........#",  //
                                      "###########" });
    auto planner = oc::makePlanner("TWPS");
    oc::CoverageOptions options;
    options.strategy = strategy;
    oc::OnlineCoverage engine(m, *planner, options);
    engine.start({ 5, 2 });
    const bool ew = strategy == oc::Strategy::kAdaptive;
    const Tile first = ew ? Tile{ 6, 2 } : Tile{ 5, 3 };
    const Tile second = ew ? Tile{ 4, 2 } : Tile{ 5, 1 };
    EXPECT_EQ(engine.peekMove(), std::optional<Tile>(first));
    EXPECT_EQ(engine.moveAt({ 5, 2 }, first), std::optional<Tile>(second));
    // The executor's lane look-ahead from the first tile: east-west lanes go straight on; the paper's lane
    // meets the north wall and turns east.
    const Tile third = ew ? Tile{ 7, 2 } : Tile{ 6, 3 };
    EXPECT_EQ(engine.moveAt(first, { 5, 2 }), std::optional<Tile>(third));
  }
}

TEST(Strategy, EveryStrategyCoversTheMapsWithNeighbours)
{
  for (int k = 1; k <= 8; ++k)
    expectComplete(mapFile("map" + std::to_string(k)), "map" + std::to_string(k), false);
}

TEST(Strategy, EveryStrategyCoversGeneratedMapsWithNeighbours)
{
  for (const std::uint32_t seed : { 3u, 17u, 91u, 2024u })
    expectComplete(oc::generateRooms(70, 50, seed), "rooms:" + std::to_string(seed), false);
}

TEST(Strategy, EveryStrategyCoversSmallMapsWithTheLaser)
{
  for (const std::uint32_t seed : { 4u, 23u })
    expectComplete(oc::generateRooms(40, 30, seed), "rooms:" + std::to_string(seed), true);
  expectComplete(mapFile("map4"), "map4", true);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
