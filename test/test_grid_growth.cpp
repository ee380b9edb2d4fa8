// The tile grid that grows as the map grows: CoverageModel::grow / growToInclude, the shift every
// holder of tiles applies once, the amortised cost of growth, the tile budget, and a whole coverage run on a
// growing grid against the same run on a grid that was large from the start.
#include <online_coverage/core/backtracking_points.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/executor.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace oc = online_coverage;
using oc::CoverageModel;
using oc::GridShift;
using oc::Tile;
using oc::TileState;

namespace
{
/// Records every shift it is told about.
struct Recorder : oc::GridListener
{
  explicit Recorder(const CoverageModel& m) : model(m) { model.addListener(this); }
  ~Recorder() override { model.removeListener(this); }
  void gridShifted(const GridShift& s) override { shifts.push_back(s); }
  const CoverageModel& model;
  std::vector<GridShift> shifts;
};

oc::GrowthPolicy growing(int chunk, std::uint64_t max_tiles = 0)
{
  oc::GrowthPolicy p;
  p.enabled = true;
  p.chunk = chunk;
  p.max_tiles = max_tiles;
  return p;
}

bool sameWorld(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm() < 1e-9; }

}  // namespace

TEST(GridGrowth, GrowKeepsEveryTileWhereItIsInTheMapFrame)
{
  CoverageModel m(4, 3, { 1.0, -2.0 }, 0.5);
  m.setState({ 0, 0 }, TileState::kFree);
  m.setState({ 3, 2 }, TileState::kObstacle);
  m.setState({ 1, 1 }, TileState::kFree);
  m.markCovered({ 1, 1 });
  const Eigen::Vector2d c00 = m.tileCenter({ 0, 0 }), c32 = m.tileCenter({ 3, 2 }), c11 = m.tileCenter({ 1, 1 });
  Recorder rec(m);

  const GridShift s = m.grow(2, 1, 3, 4);  // west, south, east, north
  EXPECT_EQ(s.di, 2);
  EXPECT_EQ(s.dj, 1);
  EXPECT_EQ(m.cols(), 9);
  EXPECT_EQ(m.rows(), 8);
  EXPECT_EQ(m.size(), 72u);
  EXPECT_TRUE(sameWorld(m.origin(), Eigen::Vector2d(0.0, -2.5)));
  EXPECT_EQ(m.state({ 2, 1 }), TileState::kFree);
  EXPECT_EQ(m.state({ 5, 3 }), TileState::kObstacle);
  EXPECT_EQ(m.state({ 3, 2 }), TileState::kCovered);
  EXPECT_TRUE(sameWorld(m.tileCenter({ 2, 1 }), c00));
  EXPECT_TRUE(sameWorld(m.tileCenter({ 5, 3 }), c32));
  EXPECT_TRUE(sameWorld(m.tileCenter({ 3, 2 }), c11));
  EXPECT_EQ(m.count(TileState::kUnknown), 72u - 3u);
  EXPECT_EQ(m.count(TileState::kCovered), 1u);
  EXPECT_EQ(m.tilesCopied(), 12u);
  EXPECT_EQ(m.layoutEpoch(), 1u);
  ASSERT_EQ(rec.shifts.size(), 1u);
  EXPECT_EQ(rec.shifts[0].old_cols, 4);
  EXPECT_EQ(rec.shifts[0].cols, 9);

  // The journal now speaks of the new grid: the same changes, at the shifted tiles.
  const std::vector<Tile> expected = { { 2, 1 }, { 5, 3 }, { 3, 2 }, { 3, 2 } };
  ASSERT_EQ(m.journal().size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_EQ(m.tileAt(m.journal()[k].index), expected[k]) << "entry " << k;
  EXPECT_EQ(m.journalRewritten(), 4u);

  EXPECT_THROW(m.grow(-1, 0, 0, 0), std::invalid_argument);
}

TEST(GridGrowth, GrowsOnlyTheSidesItMustInEveryDirection)
{
  struct Case
  {
    const char* name;
    Tile lo, hi;
    bool west, south, east, north;
  };
  const Case cases[] = {
    { "east", { 5, 3 }, { 10, 4 }, false, false, true, false },
    { "west", { -3, 3 }, { 2, 4 }, true, false, false, false },
    { "north", { 3, 5 }, { 4, 9 }, false, false, false, true },
    { "south", { 3, -7 }, { 4, 2 }, false, true, false, false },
    { "north-west", { -1, 2 }, { 3, 8 }, true, false, false, true },
    { "all", { -2, -2 }, { 9, 9 }, true, true, true, true },
  };
  for (const Case& c : cases)
  {
    CoverageModel m(8, 8, { 0.0, 0.0 }, 0.2);
    m.setGrowthPolicy(growing(4));
    m.setState({ 3, 3 }, TileState::kFree);  // something sensed: the grid grows, it does not move
    const Eigen::Vector2d lo_world = m.tileCenter(c.lo), hi_world = m.tileCenter(c.hi);
    const Eigen::Vector2d known = m.tileCenter({ 3, 3 });
    const auto s = m.growToInclude(c.lo, c.hi);
    ASSERT_TRUE(s) << c.name;
    EXPECT_EQ(s->di > 0, c.west) << c.name;
    EXPECT_EQ(s->dj > 0, c.south) << c.name;
    EXPECT_EQ(s->cols - s->old_cols - s->di > 0, c.east) << c.name;
    EXPECT_EQ(s->rows - s->old_rows - s->dj > 0, c.north) << c.name;
    // The box and one ring around it are in the grid now.
    const Tile lo = s->apply(c.lo), hi = s->apply(c.hi);
    EXPECT_TRUE(m.contains({ lo.i - 1, lo.j - 1 })) << c.name;
    EXPECT_TRUE(m.contains({ hi.i + 1, hi.j + 1 })) << c.name;
    EXPECT_TRUE(sameWorld(m.tileCenter(lo), lo_world)) << c.name;
    EXPECT_TRUE(sameWorld(m.tileCenter(hi), hi_world)) << c.name;
    EXPECT_EQ(m.state(s->apply({ 3, 3 })), TileState::kFree) << c.name;
    EXPECT_TRUE(sameWorld(m.tileCenter(s->apply({ 3, 3 })), known)) << c.name;
    // Already inside: nothing more.
    EXPECT_FALSE(m.growToInclude(lo, hi)) << c.name;
  }
}

TEST(GridGrowth, AFixedGridNeverGrows)
{
  CoverageModel m(8, 8, { 0.0, 0.0 }, 0.2);
  EXPECT_FALSE(m.growthPolicy().enabled);
  EXPECT_FALSE(m.growToInclude(Tile{ -5, -5 }, Tile{ 20, 20 }));
  EXPECT_EQ(m.cols(), 8);
  EXPECT_EQ(m.layoutEpoch(), 0u);
  oc::GrowthPolicy bad = growing(0);
  EXPECT_THROW(m.setGrowthPolicy(bad), std::invalid_argument);
}

TEST(GridGrowth, GrowthCostsAmortisedLinearTimeInTheFinalSize)
{
  // A robot walking 3000 tiles in one direction, sensing one tile ahead: the tiles copied in all stay within a
  // small multiple of the final grid, and the number of growths is logarithmic, in each of the four directions.
  const Tile steps[] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } };
  for (const Tile& d : steps)
  {
    CoverageModel m(4, 4, { 0.0, 0.0 }, 0.2);
    m.setGrowthPolicy(growing(8));
    m.setState({ 1, 1 }, TileState::kFree);
    Tile robot{ 1, 1 };
    std::size_t journal_at_growths = 0;
    for (int k = 0; k < 3000; ++k)
    {
      const Tile ahead = robot + d;
      const std::size_t journal = m.journal().size();
      if (const auto s = m.growToInclude(ahead, ahead))
      {
        robot = s->apply(robot);
        journal_at_growths += journal;
      }
      robot = robot + d;
      m.observe(robot, oc::Observation::kFree);
      ASSERT_EQ(m.state(robot), TileState::kFree);
    }
    EXPECT_LE(m.tilesCopied(), 3 * m.size()) << "direction " << d.i << ", " << d.j;
    EXPECT_LE(m.layoutEpoch(), 20u) << "direction " << d.i << ", " << d.j;
    EXPECT_EQ(m.journalRewritten(), journal_at_growths);
    EXPECT_LE(m.journalRewritten(), 3 * m.journal().size());
    // Memory proportional to what is known: a 4-tile-wide strip of 3000 tiles, not a square.
    EXPECT_LE(m.size(), 2u * 3004u * 8u);
    EXPECT_EQ(m.count(TileState::kFree), 3001u);
  }
}

TEST(GridGrowth, AModelWithNothingSensedMovesInsteadOfGrowing)
{
  CoverageModel m(8, 8, { 0.0, 0.0 }, 0.2);
  m.setGrowthPolicy(growing(16));
  Recorder rec(m);
  const Tile far{ 5000, -3000 };
  const Eigen::Vector2d far_world = m.tileCenter(far);
  const auto s = m.growToInclude(far, far);
  ASSERT_TRUE(s);
  EXPECT_EQ(m.cols(), 16);
  EXPECT_EQ(m.rows(), 16);
  EXPECT_EQ(m.tilesCopied(), 0u);
  const Tile there = s->apply(far);
  ASSERT_TRUE(m.contains(there));
  EXPECT_TRUE(sameWorld(m.tileCenter(there), far_world));
  EXPECT_EQ(m.count(TileState::kUnknown), m.size());
  ASSERT_EQ(rec.shifts.size(), 1u);
}

TEST(GridGrowth, ATileBudgetStopsGrowthOnceAndKeepsTheGrid)
{
  CoverageModel m(10, 10, { 0.0, 0.0 }, 0.2);
  m.setGrowthPolicy(growing(10, 400));
  m.setState({ 5, 5 }, TileState::kFree);
  // The amortised growth would exceed 400 tiles; the least growth (to 13 x 10 + ring) still fits.
  auto s = m.growToInclude(Tile{ 5, 5 }, Tile{ 11, 5 });
  ASSERT_TRUE(s);
  EXPECT_LE(m.size(), 400u);
  EXPECT_FALSE(m.growthStopped());
  // A box that cannot fit at all: growth stops, with one sentence naming the budget, and the grid is kept.
  const std::size_t size = m.size();
  EXPECT_FALSE(m.growToInclude(Tile{ -100, 0 }, Tile{ 0, 0 }));
  EXPECT_TRUE(m.growthStopped());
  EXPECT_NE(m.growthWarning().find("budget of 400 tiles"), std::string::npos) << m.growthWarning();
  EXPECT_EQ(m.size(), size);
  EXPECT_EQ(m.state(s->apply({ 5, 5 })), TileState::kFree);
  // Stopped for good: a box that would fit is refused too, without a new warning.
  const std::string warning = m.growthWarning();
  EXPECT_FALSE(m.growToInclude(Tile{ 0, 0 }, Tile{ 0, 11 }));
  EXPECT_EQ(m.growthWarning(), warning);
  // Hostile coordinates (a pose at 1e300 m) saturate and are refused, never overflow.
  CoverageModel h(10, 10, { 0.0, 0.0 }, 0.2);
  h.setGrowthPolicy(growing(10));
  h.setState({ 5, 5 }, TileState::kFree);
  EXPECT_FALSE(h.growToInclude(Eigen::Vector2d(1e300, 0.0), Eigen::Vector2d(1e300, 1.0)));
  EXPECT_TRUE(h.growthStopped());
  EXPECT_EQ(h.size(), 100u);
  CoverageModel n(10, 10, { 0.0, 0.0 }, 0.2);
  n.setGrowthPolicy(growing(10));
  EXPECT_FALSE(n.growToInclude(Eigen::Vector2d(NAN, 0.0), Eigen::Vector2d(1.0, 1.0)));
  EXPECT_FALSE(n.growthStopped());
}

TEST(GridGrowth, TileSetFollowsTheShift)
{
  CoverageModel m(6, 5, { 0.0, 0.0 }, 0.2);
  oc::TileSet set(6, 5, 2);
  set.insert(m.index({ 0, 0 }));
  set.insert(m.index({ 5, 4 }));
  set.insert(m.index({ 2, 3 }));
  GridShift s;
  s.di = 3;
  s.dj = 1;
  s.old_cols = 6;
  s.old_rows = 5;
  s.cols = 12;
  s.rows = 9;
  set.gridShifted(s);
  std::vector<Tile> got = set.members();
  auto less = [](const Tile& a, const Tile& b) { return std::make_pair(a.j, a.i) < std::make_pair(b.j, b.i); };
  std::sort(got.begin(), got.end(), less);
  const std::vector<Tile> want = { { 3, 1 }, { 5, 4 }, { 8, 5 } };
  EXPECT_EQ(got, want);
  EXPECT_TRUE(set.contains(4 * 12 + 5));
  EXPECT_EQ(set.nearest({ 11, 8 }), Tile({ 8, 5 }));
  EXPECT_TRUE(set.erase(1 * 12 + 3));
  EXPECT_EQ(set.size(), 2u);
}

// ---------------------------------------------------------------- a coverage run on a growing grid

namespace
{
struct RunResult
{
  std::vector<Eigen::Vector2d> path;                   //!< fullPath() in the map frame
  std::vector<std::pair<int, Eigen::Vector2d>> steps;  //!< each step's type and target in the map frame
  std::size_t regions = 0;
  std::size_t covered = 0;
  std::size_t growths = 0;
  bool grew_west = false, grew_south = false, grew_east = false, grew_north = false;
  bool grew_in_lane = false, grew_in_backtrack = false;
  std::size_t final_size = 0;
};

/// The model of a run: the whole ground-truth grid, or (grow) one 8 x 8 chunk around the start that grows.
CoverageModel startModel(const oc::GroundTruth& truth, const Tile& start, bool grow)
{
  if (!grow)
    return oc::makeModel(truth);
  CoverageModel model(8, 8, truth.tileCenter(start) - Eigen::Vector2d(4.5, 4.5) * truth.tile_size, truth.tile_size);
  model.setGrowthPolicy(growing(8));
  return model;
}

/**
 * Runs the coverage with the neighbour sensor. With `grow`, the model starts as one 8 x 8 chunk around the
 * start and grows; besides the sensor's growth, it is grown by hand in the middle of the first long lane and
 * while the robot follows the first backtrack (which is then replanned with redirect(), in both runs).
 */
RunResult run(const oc::GroundTruth& truth, const Tile& start_tile, const std::string& planner_name, bool grow)
{
  const Eigen::Vector2d start_world = truth.tileCenter(start_tile);
  CoverageModel model = startModel(truth, start_tile, grow);
  Recorder rec(model);
  auto planner = oc::makePlanner(planner_name);
  oc::NeighbourSensor sensor(truth);
  oc::OnlineCoverage engine(model, *planner);
  RunResult r;
  auto sense = [&](const Tile& t) {
    const Eigen::Vector2d c = model.tileCenter(t);
    sensor.sense({ c.x(), c.y(), 0.0 }, model);
  };
  sense(*model.worldToTile(start_world));
  engine.start(*model.worldToTile(start_world));
  bool lane_growth_done = false, backtrack_growth_done = false;
  std::size_t lane_moves = 0;
  for (std::size_t steps = 0; steps < 4 * truth.free.size() + 10; ++steps)
  {
    const std::size_t before = rec.shifts.size();
    const oc::CoverageStep s = engine.step();
    r.steps.push_back({ static_cast<int>(s.type), model.tileCenter(s.to) });
    if (s.type == oc::StepType::kComplete)
      break;
    if (s.type == oc::StepType::kMove && ++lane_moves == 6 && engine.peekMove())
    {
      if (grow)
        model.grow(1, 2, 3, 1);
      lane_growth_done = true;
    }
    if (s.type == oc::StepType::kBacktrack && !backtrack_growth_done && s.backtrack->waypoints.size() >= 3)
    {
      EXPECT_TRUE(engine.followingBacktrack());
      if (grow)
        model.grow(3, 1, 2, 4);
      backtrack_growth_done = true;
      // Replan from the critical point (it has moved with the grid): the same target in both runs.
      const Tile from = engine.backtracks().back().from;
      const oc::CoverageStep again = engine.redirect(from, { from });
      EXPECT_EQ(again.type, oc::StepType::kBacktrack);
      sense(again.to);
    }
    else
      sense(engine.robot());
    for (std::size_t k = before; k < rec.shifts.size(); ++k)
    {
      const GridShift& g = rec.shifts[k];
      r.grew_west |= g.di > 0;
      r.grew_south |= g.dj > 0;
      r.grew_east |= g.cols - g.old_cols - g.di > 0;
      r.grew_north |= g.rows - g.old_rows - g.dj > 0;
      r.grew_in_lane |= s.type == oc::StepType::kMove && engine.peekMove().has_value();
      r.grew_in_backtrack |= s.type == oc::StepType::kBacktrack;
    }
  }
  EXPECT_TRUE(engine.complete());
  EXPECT_TRUE(lane_growth_done);
  EXPECT_TRUE(backtrack_growth_done);
  for (const Tile& t : engine.fullPath())
    r.path.push_back(model.tileCenter(t));
  r.regions = engine.regions().size();
  r.covered = model.count(TileState::kCovered);
  r.growths = rec.shifts.size();
  r.final_size = model.size();
  // The engine's own tiles are consistent with the model after all the shifts.
  for (const oc::Region& g : engine.regions())
    for (const Tile& t : g.tiles)
      EXPECT_EQ(model.state(t), TileState::kCovered);
  return r;
}
}  // namespace

class GrowingCoverage : public testing::TestWithParam<std::string>
{};

TEST_P(GrowingCoverage, SameRunAsOnAGridLargeFromTheStart)
{
  const oc::GroundTruth truth = oc::generateRooms(72, 60, 3, 24, 0.2);
  // A free tile near the centre.
  Tile start{ truth.cols / 2, truth.rows / 2 };
  while (!truth.isFree(start))
    ++start.i;
  const RunResult fixed = run(truth, start, GetParam(), false);
  const RunResult grown = run(truth, start, GetParam(), true);

  const auto reachable = oc::reachableFrom(truth, start);
  const std::size_t n_reachable = static_cast<std::size_t>(std::count(reachable.begin(), reachable.end(), 1));
  EXPECT_EQ(fixed.covered, n_reachable);
  EXPECT_EQ(grown.covered, fixed.covered);
  // The first step that differs, if any (a diagnostic for the path comparison below).
  for (std::size_t k = 0; k < std::min(grown.steps.size(), fixed.steps.size()); ++k)
    if (grown.steps[k].first != fixed.steps[k].first || !sameWorld(grown.steps[k].second, fixed.steps[k].second))
    {
      ADD_FAILURE() << "step " << k << " differs: type " << grown.steps[k].first << " to ("
                    << grown.steps[k].second.transpose() << ") on the growing grid, type " << fixed.steps[k].first
                    << " to (" << fixed.steps[k].second.transpose() << ") on the fixed one";
      break;
    }
  EXPECT_EQ(grown.regions, fixed.regions);
  ASSERT_EQ(grown.path.size(), fixed.path.size());
  for (std::size_t k = 0; k < fixed.path.size(); ++k)
    ASSERT_TRUE(sameWorld(grown.path[k], fixed.path[k])) << "path vertex " << k;

  EXPECT_GT(grown.growths, 4u);
  EXPECT_TRUE(grown.grew_west && grown.grew_south && grown.grew_east && grown.grew_north);
  EXPECT_TRUE(grown.grew_in_lane);
  EXPECT_TRUE(grown.grew_in_backtrack);
  EXPECT_EQ(fixed.growths, 0u);
}

INSTANTIATE_TEST_SUITE_P(Planners, GrowingCoverage,
                         testing::Values("AStar", "AStarSPT", "DStarLite", "TWPS", "TWPSAStar"),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(GrowingCoverage, SaveAndResumeOnAGrownGridAndTheRunJsonDescribesTheFinalGrid)
{
  const oc::GroundTruth truth = oc::generateRooms(72, 60, 5, 24, 0.2);
  const Tile start = oc::defaultStart(truth);
  const auto reach = oc::reachableFrom(truth, start);
  const std::size_t reachable = static_cast<std::size_t>(std::count(reach.begin(), reach.end(), 1));
  oc::NeighbourSensor sensor(truth);
  auto senseAt = [&](CoverageModel& m, const Tile& t) {
    const Eigen::Vector2d c = m.tileCenter(t);
    sensor.sense({ c.x(), c.y(), 0.0 }, m);
  };
  const Eigen::Vector2d start_world = truth.tileCenter(start);
  std::string saved;
  {
    CoverageModel model = startModel(truth, start, true);
    auto planner = oc::makePlanner("TWPS");
    oc::OnlineCoverage engine(model, *planner);
    senseAt(model, *model.worldToTile(start_world));
    engine.start(*model.worldToTile(start_world));
    while (model.count(TileState::kCovered) < reachable / 3)
    {
      const oc::CoverageStep s = engine.step();
      ASSERT_NE(s.type, oc::StepType::kComplete);
      senseAt(model, s.to);
    }
    ASSERT_GT(model.layoutEpoch(), 0u);
    const oc::CoverageMetrics m =
        oc::computeMetrics(engine, model, oc::knownReachable(model, engine.regions().front().start), 0.0);
    saved = oc::runStateToJson(
        oc::captureRunState(engine, model, "rooms", "map", sensor.name(), 0.1, engine.regions().front().start, m));
  }
  // The restart: the saved (grown) grid, growing on.
  const oc::RunState state = oc::runStateFromJson(saved, "saved");
  CoverageModel model = oc::modelFromRunState(state);
  model.setGrowthPolicy(growing(8));
  const std::uint64_t epoch_at_resume = model.layoutEpoch();
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  engine.restore(state.progress);
  const Tile robot = engine.robot();
  senseAt(model, robot);
  oc::CoverageStep s = engine.resumeFrom(engine.robot());
  for (std::size_t k = 0; k < 4 * truth.free.size() && s.type != oc::StepType::kComplete; ++k)
  {
    senseAt(model, s.to);
    s = engine.step();
  }
  ASSERT_TRUE(engine.complete());
  EXPECT_GT(model.layoutEpoch(), epoch_at_resume) << "the grid did not grow after the resume";
  EXPECT_EQ(model.count(TileState::kCovered), reachable);
  // Every covered tile lies where the ground truth has a reachable one.
  for (std::size_t k = 0; k < model.size(); ++k)
    if (model.stateAt(static_cast<int>(k)) == TileState::kCovered)
    {
      const auto t = truth.tileAt(model.tileCenter(model.tileAt(static_cast<int>(k))));
      ASSERT_TRUE(t);
      EXPECT_TRUE(reach[static_cast<std::size_t>(t->j) * truth.cols + t->i]);
    }

  // The run JSON is of the final grid: it reads back, every tile of it inside that grid.
  const Tile start_now = *model.worldToTile(start_world);
  const oc::RunRecord rec = oc::makeRunRecord(engine, model, "rooms", sensor.name(), 0.1, start_now);
  EXPECT_EQ(rec.cols, model.cols());
  EXPECT_EQ(rec.rows, model.rows());
  EXPECT_TRUE(sameWorld(rec.grid_origin, model.origin()));
  oc::testing_support::TempDir dir("oc_grow");
  oc::writeRunsJson(dir.file("run.json"), { rec });
  const std::vector<oc::RunRecord> back = oc::readRunsJson(dir.file("run.json"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].cols, model.cols());
  EXPECT_EQ(back[0].regions.size(), engine.regions().size());
  EXPECT_EQ(back[0].start, start_now);
}

// ---------------------------------------------------------------- the executor on a growing grid

namespace
{
struct ExecutionResult
{
  double travelled = 0.0;
  std::vector<std::string> goals;  //!< every goal sent: time, kind, position
  std::size_t covered = 0;
  std::size_t unreachable = 0;
  std::size_t growths_exploring = 0, growths_backtracking = 0;
  bool complete = false;
};

/// The executor driving a point robot (0.5 m/s, straight to each goal) that senses the tiles within 3 of its
/// own; with `grow` the model starts as one 8 x 8 chunk and the sensor grows it.
ExecutionResult execute(const oc::GroundTruth& truth, const Tile& start, bool grow)
{
  const Eigen::Vector2d start_world = truth.tileCenter(start);
  CoverageModel model = startModel(truth, start, grow);
  Recorder rec(model);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  oc::ExecutorOptions options;
  options.wait_for_scan = false;
  oc::CoverageExecutor exec(model, engine, *planner, options);
  ExecutionResult r;
  auto sense = [&](const Eigen::Vector2d& p) {
    Tile c = model.worldToTileUnchecked(p);
    if (const auto s = model.growToInclude(Tile{ c.i - 3, c.j - 3 }, Tile{ c.i + 3, c.j + 3 }))
      c = s->apply(c);
    for (int dj = -3; dj <= 3; ++dj)
      for (int di = -3; di <= 3; ++di)
      {
        const Tile t{ c.i + di, c.j + dj };
        if (!model.contains(t))
          continue;
        const auto g = truth.tileAt(model.tileCenter(t));
        model.observe(t, g && truth.isFree(*g) ? oc::Observation::kFree : oc::Observation::kObstacle);
      }
  };
  Eigen::Vector2d p = start_world, goal = p;
  std::uint64_t goal_id = 0;
  bool active = false;
  bool injected = false;
  double now = 0.0;
  for (int k = 0; k < 400000 && exec.state() != oc::ExecutionState::kComplete; ++k)
  {
    if (active)
    {
      const Eigen::Vector2d d = goal - p;
      // Not a whole fraction of the tile: from a tile centre the robot never lands exactly on a tile edge, where
      // the two grids' last bits (their tile centres differ there) would put it on either side.
      const double step = 0.4937 * 0.05;
      if (d.norm() <= step)
      {
        p = goal;
        active = false;
        exec.reportOutcome(goal_id, oc::MotionOutcome::kSucceeded, now);
      }
      else
        p += d / d.norm() * step;
    }
    const std::size_t before = rec.shifts.size();
    sense(p);
    if (rec.shifts.size() > before)
    {
      r.growths_exploring += exec.state() == oc::ExecutionState::kExploring;
      r.growths_backtracking += exec.state() == oc::ExecutionState::kBacktracking;
    }
    now += 0.05;
    exec.update({ p.x(), p.y(), 0.0 }, now);
    if (grow && !injected && exec.state() == oc::ExecutionState::kBacktracking)
    {
      // Growth on every side while the robot follows its first backtrack (the sensor alone may not reach
      // the grid's edge then).
      injected = true;
      model.grow(2, 3, 1, 2);
      ++r.growths_backtracking;
    }
    if (exec.goal() && exec.goal()->id != goal_id)
    {
      r.goals.push_back(std::to_string(now) + " " + oc::toString(exec.goal()->kind) + " " +
                        std::to_string(exec.goal()->position.x()) + " " + std::to_string(exec.goal()->position.y()));
      goal_id = exec.goal()->id;
      goal = exec.goal()->position;
      active = true;
    }
    if (exec.takeCancel())
      active = false;
  }
  r.complete = exec.state() == oc::ExecutionState::kComplete;
  r.travelled = exec.stats().travelled;
  r.covered = model.count(TileState::kCovered);
  r.unreachable = model.count(TileState::kUnreachable);
  return r;
}
}  // namespace

TEST(GrowingExecution, TheExecutorDrivesTheSameRunOnAGrowingGrid)
{
  const oc::GroundTruth truth = oc::generateRooms(56, 48, 7, 24, 0.2);
  const Tile start = oc::defaultStart(truth);
  const auto reach = oc::reachableFrom(truth, start);
  const std::size_t reachable = static_cast<std::size_t>(std::count(reach.begin(), reach.end(), 1));
  const ExecutionResult fixed = execute(truth, start, false);
  const ExecutionResult grown = execute(truth, start, true);
  ASSERT_TRUE(fixed.complete);
  ASSERT_TRUE(grown.complete);
  EXPECT_EQ(fixed.covered + fixed.unreachable, reachable);
  EXPECT_EQ(grown.covered, fixed.covered);
  EXPECT_EQ(grown.unreachable, fixed.unreachable);
  // The grid grew while the robot swept lanes and while it followed backtracks.
  EXPECT_GT(grown.growths_exploring, 0u);
  EXPECT_GT(grown.growths_backtracking, 0u);
  // Same decisions: the same goals at the same times (positions to the micrometre).
  for (std::size_t k = 0; k < std::min(grown.goals.size(), fixed.goals.size()); ++k)
    if (grown.goals[k] != fixed.goals[k])
    {
      ADD_FAILURE() << "goal " << k << " differs: " << grown.goals[k] << " on the growing grid, " << fixed.goals[k]
                    << " on the fixed one" << (k > 0 ? "; the one before: " + fixed.goals[k - 1] : "");
      break;
    }
  EXPECT_EQ(grown.goals.size(), fixed.goals.size());
  // The robot's path: the same length (its samples may differ, as tile centres differ in the last bits).
  EXPECT_NEAR(grown.travelled, fixed.travelled, 1e-6 * fixed.travelled);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
