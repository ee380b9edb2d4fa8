// Restoring the engine from a saved state and resuming after a restart: a coverage interrupted at
// 25, 50 and 90 % of map1 and map4, with the robot going on for a while after the last save (work the restart
// loses), completes 100 %; the tiles covered twice and the extra length against an uninterrupted run are
// measured and bounded by the lost work.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace oc = online_coverage;
using oc::StepType;
using oc::Tile;
using oc::TileState;

namespace
{
struct Session
{
  oc::CoverageModel model;
  std::unique_ptr<oc::BacktrackingPlanner> planner;
  std::unique_ptr<oc::OnlineCoverage> engine;
};

void sense(oc::Sensor& sensor, oc::CoverageModel& model, const Tile& t, double heading = 0.0)
{
  const Eigen::Vector2d c = model.tileCenter(t);
  sensor.sense({ c.x(), c.y(), heading }, model);
}

/// Steps to completion (sensing after each step). @return false when it did not finish within the bound
bool runToEnd(oc::OnlineCoverage& engine, oc::CoverageModel& model, oc::Sensor& sensor)
{
  for (std::size_t k = 0; k < 2 * model.size() + 2; ++k)
  {
    const oc::CoverageStep s = engine.step();
    if (s.type == StepType::kComplete)
      return true;
    sense(sensor, model, s.to, s.heading);
  }
  return false;
}

double lengthOf(const oc::OnlineCoverage& engine, const oc::CoverageModel& model)
{
  return oc::computeMetrics(engine, model, std::vector<std::uint8_t>{}, 0.0).coverage_length;
}

/// One interruption: what the restart cost.
struct ResumeResult
{
  double coverage_rate = 0.0;  //!< covered reachable tiles after the resume / reachable tiles
  std::size_t reachable = 0;
  std::size_t lost_tiles = 0;      //!< covered after the last save, before the kill
  std::size_t double_covered = 0;  //!< of those, covered again after the resume
  double length = 0.0;             //!< the robot's whole path, before and after the kill [tiles]
  double baseline_length = 0.0;    //!< an uninterrupted run [tiles]
  std::size_t resumed_regions = 0;
};

/**
 * Covers `map` with TWPS and the neighbour sensor; saves the state (through its JSON form) when `share` of the
 * reachable tiles are covered; goes on for `lost_steps` more steps; then is "killed" and resumed from a fresh
 * model and engine built from the saved state, at the tile the robot had reached, and runs to the end.
 */
ResumeResult interruptAndResume(const std::string& map, double share, std::size_t lost_steps,
                                const std::string& planner_name = "TWPS")
{
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/" + map + ".yaml", 0.1);
  const Tile start = oc::defaultStart(truth);
  const std::vector<std::uint8_t> reach = oc::reachableFrom(truth, start);
  ResumeResult out;
  for (auto r : reach)
    out.reachable += r != 0;

  {
    oc::NeighbourSensor sensor(truth);
    auto planner = oc::makePlanner(planner_name);
    out.baseline_length = oc::simulateCoverage(truth, map, sensor, *planner, start).metrics.coverage_length;
  }

  // Before the kill.
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner(planner_name);
  oc::OnlineCoverage engine(model, *planner);
  sense(sensor, model, start);
  engine.start(start);
  while (model.count(TileState::kCovered) < share * out.reachable)
  {
    const oc::CoverageStep s = engine.step();
    EXPECT_NE(s.type, StepType::kComplete);
    if (s.type == StepType::kComplete)
      return out;
    sense(sensor, model, s.to, s.heading);
  }
  const oc::CoverageMetrics at_save = oc::computeMetrics(engine, model, reach, 0.0);
  const std::string saved =
      oc::runStateToJson(oc::captureRunState(engine, model, map, "map", sensor.name(), 0.1, start, at_save));
  std::vector<std::uint8_t> covered_at_save(model.size());
  for (std::size_t k = 0; k < model.size(); ++k)
    covered_at_save[k] = model.stateAt(static_cast<int>(k)) == TileState::kCovered;
  for (std::size_t k = 0; k < lost_steps && !engine.complete(); ++k)
  {
    const oc::CoverageStep s = engine.step();
    if (s.type != StepType::kComplete)
      sense(sensor, model, s.to, s.heading);
  }
  const Tile robot = engine.robot();
  const double length_at_kill = lengthOf(engine, model);
  std::vector<std::uint8_t> lost(model.size());
  for (std::size_t k = 0; k < model.size(); ++k)
  {
    lost[k] = model.stateAt(static_cast<int>(k)) == TileState::kCovered && !covered_at_save[k];
    out.lost_tiles += lost[k];
  }

  // The restart: everything from the saved state, the robot where it was when killed.
  const oc::RunState state = oc::runStateFromJson(saved, "saved");
  oc::CoverageModel restored = oc::modelFromRunState(state);
  auto planner2 = oc::makePlanner(state.planner);
  oc::CoverageOptions options;
  options.criterion = state.criterion;
  options.selection = state.selection;
  options.fallback = state.fallback;
  oc::OnlineCoverage resumed(restored, *planner2, options);
  resumed.restore(state.progress);
  const std::size_t saved_regions = resumed.regions().size();
  const double saved_length = lengthOf(resumed, restored);
  EXPECT_DOUBLE_EQ(saved_length, at_save.coverage_length);
  oc::NeighbourSensor sensor2(truth);
  sense(sensor2, restored, robot);
  const oc::CoverageStep first = resumed.resumeFrom(robot);
  EXPECT_EQ(first.from, robot);
  if (first.type == StepType::kBacktrack)
  {
    EXPECT_EQ(first.backtrack->from, robot);
    EXPECT_EQ(first.backtrack->waypoints.front(), robot);
    sense(sensor2, restored, first.to, first.heading);
    EXPECT_TRUE(runToEnd(resumed, restored, sensor2));
  }
  out.coverage_rate = oc::computeMetrics(resumed, restored, reach, 0.0).coverage_rate;
  out.length = length_at_kill + (lengthOf(resumed, restored) - saved_length);
  out.resumed_regions = resumed.regions().size() - saved_regions;
  for (std::size_t r = saved_regions; r < resumed.regions().size(); ++r)
    for (const Tile& t : resumed.regions()[r].tiles)
      if (lost[restored.index(t)])
      {
        ++out.double_covered;
        lost[restored.index(t)] = 0;  // count a tile once
      }
  return out;
}

class ResumeOnMaps : public ::testing::TestWithParam<std::tuple<std::string, double>>
{};

}  // namespace

TEST_P(ResumeOnMaps, ResumedCoverageCompletesWithBoundedDoubleCoverage)
{
  const auto& [map, share] = GetParam();
  // The robot goes on for 13 steps after the last save (0.5 % of the ~2680 reachable tiles of these maps:
  // an autosave period of 13 tiles' travel), then is killed.
  const std::size_t lost_steps = 13;
  const ResumeResult r = interruptAndResume(map, share, lost_steps);
  EXPECT_DOUBLE_EQ(r.coverage_rate, 1.0) << map << " at " << share;
  EXPECT_LE(r.lost_tiles, lost_steps);
  EXPECT_LE(r.double_covered, r.lost_tiles);
  EXPECT_LT(static_cast<double>(r.double_covered), 0.01 * r.reachable);
  EXPECT_GE(r.resumed_regions, 1u);
  const double extra = r.length - r.baseline_length;
  std::printf(
      "[ measure  ] %s interrupted at %2.0f %%: coverage %.2f %%, %zu lost tiles, %zu covered twice "
      "(%.2f %% of %zu reachable), length %.1f vs %.1f uninterrupted (%+.1f tiles, %+.2f %%)\n",
      map.c_str(), 100.0 * share, 100.0 * r.coverage_rate, r.lost_tiles, r.double_covered,
      100.0 * r.double_covered / r.reachable, r.reachable, r.length, r.baseline_length, extra,
      100.0 * extra / r.baseline_length);
  RecordProperty("double_covered", static_cast<int>(r.double_covered));
  RecordProperty("extra_length_tiles", std::to_string(extra));
}

INSTANTIATE_TEST_SUITE_P(Maps, ResumeOnMaps,
                         ::testing::Combine(::testing::Values("map1", "map4"), ::testing::Values(0.25, 0.5, 0.9)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_at_" +
                                  std::to_string(static_cast<int>(std::get<1>(info.param) * 100));
                         });

TEST(Resume, WithNothingLostNoTileIsCoveredTwice)
{
  for (const std::string map : { "map1", "map4" })
  {
    const ResumeResult r = interruptAndResume(map, 0.5, 0);
    EXPECT_DOUBLE_EQ(r.coverage_rate, 1.0) << map;
    EXPECT_EQ(r.lost_tiles, 0u);
    EXPECT_EQ(r.double_covered, 0u);
  }
}

TEST(Resume, EveryPlannerResumes)
{
  for (const std::string& planner : oc::allPlannerNames())
  {
    const ResumeResult r = interruptAndResume("map4", 0.5, 13, planner);
    EXPECT_DOUBLE_EQ(r.coverage_rate, 1.0) << planner;
    EXPECT_LE(r.double_covered, r.lost_tiles) << planner;
  }
}

TEST(Resume, RestoreKeepsTheCountersAndTheBacktrackingList)
{
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map4.yaml", 0.1);
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  const Tile start = oc::defaultStart(truth);
  sense(sensor, model, start);
  engine.start(start);
  for (int k = 0; k < 800; ++k)
  {
    const oc::CoverageStep s = engine.step();
    ASSERT_NE(s.type, StepType::kComplete);
    sense(sensor, model, s.to, s.heading);
  }
  oc::CoverageModel copy = model;
  auto planner2 = oc::makePlanner("TWPS");
  oc::OnlineCoverage restored(copy, *planner2);
  restored.restore(engine.progress());
  EXPECT_TRUE(restored.started());
  EXPECT_EQ(restored.robot(), engine.robot());
  EXPECT_EQ(restored.regions().size(), engine.regions().size());
  EXPECT_EQ(restored.backtracks().size(), engine.backtracks().size());
  EXPECT_EQ(restored.boustrophedonSteps(), engine.boustrophedonSteps());
  EXPECT_EQ(restored.fallbackPoints(), engine.fallbackPoints());
  EXPECT_EQ(restored.detectionWork(), engine.detectionWork());
  EXPECT_EQ(restored.fullPath(), engine.fullPath());
  // The restored list is up to date with the model: the same points as a list built from scratch on it.
  auto sorted = [](std::vector<Tile> v) {
    std::sort(v.begin(), v.end(), [](const Tile& a, const Tile& b) { return a.j != b.j ? a.j < b.j : a.i < b.i; });
    return v;
  };
  oc::BacktrackingList fresh(copy, oc::Criterion::kEq5);
  fresh.update();
  EXPECT_FALSE(fresh.corners().empty());
  EXPECT_EQ(sorted(restored.backtrackingList().corners().members()), sorted(fresh.corners().members()));
  EXPECT_EQ(sorted(restored.backtrackingList().fallback().members()), sorted(fresh.fallback().members()));
  const oc::OnlineCoverage::Progress p = engine.progress();
  // Resuming at the engine's own robot tile and stepping on gives the same run as not stopping, when the
  // robot did not move: the resume's backtrack starts where the robot is.
  const oc::CoverageStep s = restored.resumeFrom(engine.robot());
  EXPECT_NE(s.type, StepType::kComplete);
  EXPECT_EQ(s.from, engine.robot());
  EXPECT_EQ(restored.regions().size(), p.regions.size() + 1);
  EXPECT_EQ(restored.backtracks().size(), p.backtracks.size() + 1);
}

TEST(Resume, MisuseIsAnError)
{
  const oc::GroundTruth truth = oc::groundTruthFromAscii({ "#######", "#.....#", "#.#...#", "#.....#", "#######" });
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  EXPECT_THROW(engine.resumeFrom({ 1, 1 }), std::logic_error);
  oc::OnlineCoverage::Progress empty;
  EXPECT_THROW(engine.restore(empty), std::invalid_argument);
  oc::OnlineCoverage::Progress outside;
  outside.regions.push_back({ 1, { 1, 1 }, { 40, 1 }, { { 1, 1 } } });
  try
  {
    engine.restore(outside);
    ADD_FAILURE() << "no error";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("(40, 1) lies outside the 7 x 5 tile grid"), std::string::npos) << e.what();
  }
  sense(sensor, model, { 1, 1 });
  engine.start({ 1, 1 });
  EXPECT_THROW(engine.restore(engine.progress()), std::logic_error);
  // The obstacle at (2, 2) and a tile never sensed are no place to resume from.
  EXPECT_THROW(engine.resumeFrom({ 2, 2 }), std::invalid_argument);
  EXPECT_THROW(engine.resumeFrom({ 5, 3 }), std::invalid_argument);
}

TEST(Resume, AFinishedRunResumesAsComplete)
{
  const oc::GroundTruth truth = oc::groundTruthFromAscii({ "#######", "#.....#", "#.#...#", "#.....#", "#######" });
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  sense(sensor, model, { 1, 1 });
  engine.start({ 1, 1 });
  ASSERT_TRUE(runToEnd(engine, model, sensor));
  const oc::RunState state = oc::runStateFromJson(
      oc::runStateToJson(oc::captureRunState(engine, model, "ascii", "map", "neighbours", 0.1, { 1, 1 }, {})), "s");
  EXPECT_TRUE(state.progress.complete);
  oc::CoverageModel restored = oc::modelFromRunState(state);
  oc::OnlineCoverage again(restored, *planner);
  again.restore(state.progress);
  EXPECT_TRUE(again.complete());
  const oc::CoverageStep s = again.resumeFrom({ 3, 2 });
  EXPECT_EQ(s.type, StepType::kComplete);
  EXPECT_TRUE(again.complete());
  EXPECT_EQ(again.regions().size(), engine.regions().size());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
