// The execution layer in a changing world: a lane blocked ahead stops the robot, an obstacle that
// leaves lets the lane go on, a tile free again is covered later, tiles that stay blocked are reported.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/executor.h>

#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/sensor.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

namespace oc = online_coverage;
using oc::ExecutionState;
using oc::Tile;
using oc::TileState;

namespace
{
/// A world of ground-truth tiles plus tiles blocked now by something that moves in (a person, a chair).
/// sense(): reveals the tiles within `radius` tiles, with the mapper's policy (a covered tile is never made an
/// obstacle); scan(): one beam to every tile centre within the radius, a return at the centre of a blocked
/// tile, a beam without return one tile past a clear one.
struct World
{
  World(const std::vector<std::string>& ascii) : truth(oc::groundTruthFromAscii(ascii)) {}

  bool blockedNow(const Tile& t) const { return !truth.isFree(t) || blocked.count({ t.i, t.j }); }

  void sense(const Eigen::Vector2d& p, oc::CoverageModel& model) const
  {
    const auto c = model.worldToTile(p);
    if (!c)
      return;
    for (int dj = -radius; dj <= radius; ++dj)
      for (int di = -radius; di <= radius; ++di)
      {
        const Tile t{ c->i + di, c->j + dj };
        if (!model.contains(t))
          continue;
        if (!mark_blocked && blocked.count({ t.i, t.j }))
          continue;  // the map does not see it (yet)
        if (mirages.count({ t.i, t.j }))
          continue;  // below
        if (blockedNow(t))
        {
          if (model.state(t) != TileState::kCovered)
            model.observe(t, oc::Observation::kObstacle);
        }
        else
          model.observe(t, oc::Observation::kFree);
      }
    for (const auto& [i, j] : mirages)
    {
      const int d = std::max(std::abs(i - c->i), std::abs(j - c->j));
      if (d <= 1)
        model.observe({ i, j }, oc::Observation::kObstacle);
      else if (d <= mirage_range)
        model.observe({ i, j }, oc::Observation::kFree);
    }
  }

  void scan(const Eigen::Vector2d& p, const oc::CoverageModel& model, std::vector<Eigen::Vector2d>& ends,
            std::vector<std::uint8_t>& hits) const
  {
    const auto c = model.worldToTile(p);
    ends.clear();
    hits.clear();
    if (!c)
      return;
    for (int dj = -radius; dj <= radius; ++dj)
      for (int di = -radius; di <= radius; ++di)
      {
        const Tile t{ c->i + di, c->j + dj };
        if ((di == 0 && dj == 0) || !truth.isFree(t))
          continue;
        const Eigen::Vector2d centre = model.tileCenter(t);
        if (blocked.count({ t.i, t.j }))
        {
          ends.push_back(centre);
          hits.push_back(1);
        }
        else
        {
          ends.push_back(centre + (centre - p).normalized() * model.tileSize());
          hits.push_back(0);
        }
      }
    for (const Eigen::Vector2d& e : extra_hits)
    {
      ends.push_back(e);
      hits.push_back(1);
    }
  }

  oc::GroundTruth truth;
  std::set<std::pair<int, int>> blocked;
  int radius = 3;
  /// false: the map lags (an OctoMap that needs more hits): blocked tiles are seen in the scan only.
  bool mark_blocked = true;
  std::vector<Eigen::Vector2d> extra_hits;  //!< returns every scan has as well (range noise on a wall's face)
  /// Wall tiles that the map sees free from afar (up to mirage_range tiles; beams grazing the wall clear its
  /// voxels) and as obstacles from next to them, each time.
  std::set<std::pair<int, int>> mirages;
  int mirage_range = 8;
};

struct Rig
{
  Rig(const std::vector<std::string>& ascii, oc::ExecutorOptions options = {})
    : world(ascii),
      model(oc::makeModel(world.truth)),
      planner(oc::makePlanner("TWPS")),
      engine(std::make_unique<oc::OnlineCoverage>(model, *planner)),
      options(options)
  {
    this->options.wait_for_scan = false;
    exec = std::make_unique<oc::CoverageExecutor>(model, *engine, *planner, this->options);
    if (std::getenv("OC_TEST_TRACE"))
      exec->on_event = [this](const std::string& e) { std::printf("t=%.2f event: %s\n", now, e.c_str()); };
  }

  void place(const Tile& t)
  {
    p = model.tileCenter(t);
    world.sense(p, model);
  }

  void tick(double dt = 0.05)
  {
    if (goal)
    {
      const Eigen::Vector2d d = *goal - p;
      const double step = std::min(speed * dt, d.norm());
      if (d.norm() > 1e-12)
        p += d / d.norm() * step;
      if ((*goal - p).norm() < 1e-9)
        goal.reset();
    }
    now += dt;
    world.sense(p, model);
    exec->scanInserted();
    std::vector<Eigen::Vector2d> ends;
    std::vector<std::uint8_t> hits;
    world.scan(p, model, ends, hits);
    exec->observeScan(p, ends, hits, now);
    exec->update({ p.x(), p.y(), 0.0 }, now);
    if (exec->takeCancel())
      goal.reset();
    if (exec->goal() && exec->goal()->id != sent)
    {
      sent = exec->goal()->id;
      goal = exec->goal()->position;
    }
    for (const auto& b : world.blocked)
      min_clearance = std::min(min_clearance, (p - model.tileCenter({ b.first, b.second })).norm());
  }

  int runToEnd(int limit = 100000)
  {
    int k = 0;
    for (; k < limit && exec->state() != ExecutionState::kComplete; ++k)
      tick();
    return k;
  }

  /// A restart as the nodelet's ~resume_from does it: the model as saved, a fresh engine restored from the progress,
  /// a fresh executor continuing from the robot's pose, with the executor's memory (ExecutionMemory) or without.
  void restart(bool keep_memory)
  {
    const oc::OnlineCoverage::Progress progress = engine->progress();
    const oc::ExecutionMemory memory = exec->memory();
    exec.reset();
    planner = oc::makePlanner("TWPS");
    engine = std::make_unique<oc::OnlineCoverage>(model, *planner);
    engine->restore(progress);
    exec = std::make_unique<oc::CoverageExecutor>(model, *engine, *planner, options);
    exec->resumeFromRobot();
    if (keep_memory)
      exec->restoreMemory(memory);
    goal.reset();
  }

  World world;
  oc::CoverageModel model;
  std::unique_ptr<oc::BacktrackingPlanner> planner;
  std::unique_ptr<oc::OnlineCoverage> engine;
  oc::ExecutorOptions options;
  std::unique_ptr<oc::CoverageExecutor> exec;
  Eigen::Vector2d p{ 0, 0 };
  std::optional<Eigen::Vector2d> goal;
  double speed = 0.5;
  double now = 0.0;
  std::uint64_t sent = 0;
  double min_clearance = 1e9;  //!< least distance of the robot's centre to a blocked tile's centre [m]
};

// A 1-tile-wide corridor running north, 12 tiles long (rows 1..12 at column 1).
const std::vector<std::string> kCorridor = {
  "###", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "#.#", "###",
};

// An empty 8 x 6 room.
const std::vector<std::string> kRoom = {
  "##########", "#........#", "#........#", "#........#", "#........#", "#........#", "#........#", "##########",
};

std::size_t freeTiles(const oc::GroundTruth& truth)
{
  std::size_t n = 0;
  for (const auto f : truth.free)
    n += f != 0;
  return n;
}

/// Ticks until the robot is on its way north along the corridor, past the middle of tile row `row`.
void driveTo(Rig& rig, double y)
{
  for (int k = 0; k < 2000 && rig.p.y() < y; ++k)
    rig.tick();
  ASSERT_GE(rig.p.y(), y);
}

/// Drives north to tile row 3 and lets a person step in two tiles ahead, seen by the scan only (the map lags).
/// @return the robot's tile when the person stepped in
Tile personStepsInTwoTilesAhead(Rig& rig)
{
  rig.world.mark_blocked = false;  // only the scan shows it (the map lags, or the tile is covered)
  rig.place({ 1, 1 });
  driveTo(rig, rig.model.tileCenter({ 1, 3 }).y());
  const Tile robot = *rig.model.worldToTile(rig.p);
  rig.world.blocked.insert({ 1, robot.j + 2 });
  rig.tick();
  return robot;
}

}  // namespace

TEST(DynamicExecutor, OptionsAreValidated)
{
  const oc::GroundTruth truth = oc::groundTruthFromAscii(kRoom);
  oc::CoverageModel model = oc::makeModel(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  oc::ExecutorOptions o;
  o.max_redirects = -1;
  EXPECT_THROW(oc::CoverageExecutor(model, engine, *planner, o), std::invalid_argument);
  o.max_redirects = 8;
  o.max_vanished = 0;
  EXPECT_THROW(oc::CoverageExecutor(model, engine, *planner, o), std::invalid_argument);
  o.max_vanished = 2;
  o.wait_for_clear = -1.0;
  EXPECT_THROW(oc::CoverageExecutor(model, engine, *planner, o), std::invalid_argument);
  o.wait_for_clear = 5.0;
  o.lookahead = 0.0;
  EXPECT_THROW(oc::CoverageExecutor(model, engine, *planner, o), std::invalid_argument);
  o.lookahead = 0.6;
  EXPECT_NO_THROW(oc::CoverageExecutor(model, engine, *planner, o));
}

TEST(DynamicExecutor, LaneBlockedAheadStopsTheRobotBeforeContact)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 5.0;
  Rig rig(kCorridor, o);
  rig.place({ 1, 1 });
  driveTo(rig, rig.model.tileCenter({ 1, 3 }).y());
  ASSERT_TRUE(rig.exec->goal());
  ASSERT_EQ(rig.exec->goal()->kind, oc::MotionGoal::Kind::kLane);
  // A person steps into the lane two tiles ahead; the map marks the tile at once.
  const Tile robot = *rig.model.worldToTile(rig.p);
  rig.world.blocked.insert({ 1, robot.j + 2 });
  rig.tick();
  // The scan shows it within the look-ahead, on a tile that was free: the robot stops at once.
  EXPECT_EQ(rig.exec->stats().obstacle_stops, 1u);
  EXPECT_TRUE(rig.exec->waitingForClear());
  EXPECT_FALSE(rig.exec->goal());
  EXPECT_FALSE(rig.goal);
  const Eigen::Vector2d stopped = rig.p;
  for (int k = 0; k < 40; ++k)  // 2 s more, still less than the wait
    rig.tick();
  EXPECT_EQ(rig.p, stopped);
  EXPECT_TRUE(rig.exec->waitingForClear());
  // The disc (radius 0.1) never reached into the blocked tile (its centre 0.1 beyond the tile's edge).
  EXPECT_GE(rig.min_clearance, 0.2 - 1e-9);
  EXPECT_EQ(rig.exec->stats().obstacle_replans, 0u);
}

TEST(DynamicExecutor, AHitInTheCorridorTheMapDoesNotShowYetStopsTheRobotAtOnce)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 5.0;
  Rig rig(kCorridor, o);
  const Tile robot = personStepsInTwoTilesAhead(rig);
  EXPECT_EQ(rig.exec->stats().obstacle_stops, 1u);
  EXPECT_TRUE(rig.exec->waitingForClear());
  EXPECT_FALSE(rig.exec->goal());  // withdrawn: the robot stands
  EXPECT_FALSE(rig.goal);
  const Eigen::Vector2d stopped = rig.p;
  for (int k = 0; k < 60; ++k)  // 3 s, less than the wait
    rig.tick();
  EXPECT_EQ(rig.p, stopped);
  EXPECT_GE(rig.min_clearance, 0.2 - 1e-9);
  // Longer than the wait: the tile is marked blocked and the lane replanned; the rest is covered later, once
  // scans show the tile clear again.
  for (int k = 0; k < 100; ++k)
    rig.tick();
  EXPECT_EQ(rig.exec->stats().obstacle_replans, 1u);
  EXPECT_GE(rig.exec->stats().borrowed_tiles, 1u);
  EXPECT_EQ(rig.model.state({ 1, robot.j + 2 }), TileState::kObstacle);
  rig.world.blocked.clear();
  rig.runToEnd();
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_EQ(rig.model.count(TileState::kCovered), 12u);
  EXPECT_TRUE(rig.exec->blockedTiles().empty());
  EXPECT_GE(rig.min_clearance, 0.2 - 1e-9);
  EXPECT_EQ(rig.exec->stats().replan_seconds.size(), 1u);
}

// The tile the execution marked blocked to replan around a person is the execution's mark, not sensing: a restart with
// the executor's memory still holds it as borrowed (to give back once scans pass through it), and the corridor is
// covered to its end. (This test's sensor frees the tile by itself too; the laser mapper of the nodelet does not
// for a tile hit in ~confirm_scans scans, as a person standing there is, so without the memory it stayed an obstacle.)
TEST(DynamicExecutor, ARestartKeepsTheTilesMarkedBlockedAsTheExecutionsOwn)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 5.0;
  Rig rig(kCorridor, o);
  const Tile robot = personStepsInTwoTilesAhead(rig);
  for (int k = 0; k < 160; ++k)
    rig.tick();
  ASSERT_EQ(rig.exec->stats().obstacle_replans, 1u);
  const Tile marked{ 1, robot.j + 2 };
  ASSERT_EQ(rig.model.state(marked), TileState::kObstacle);
  const oc::ExecutionMemory before = rig.exec->memory();
  ASSERT_EQ(before.borrowed.size(), 1u);
  EXPECT_EQ(before.borrowed[0].tile, marked);
  EXPECT_EQ(before.borrowed[0].before, TileState::kFree);
  rig.restart(true);
  EXPECT_TRUE(rig.exec->memory() == before);
  rig.world.blocked.clear();
  rig.runToEnd();
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_EQ(rig.model.count(TileState::kCovered), 12u);
  EXPECT_TRUE(rig.exec->memory().borrowed.empty());
}

// A noisy laser: returns 1.5 cm in front of the wall the corridor ends at, inside the free tile the lane ends
// on and inside the disc there. Without the range noise they stop the robot (someone might have stepped in);
// told the noise (1 cm: 3 deviations), the executor takes them for the wall and the lane is swept to its end.
// Something deep inside a free tile still stops it.
TEST(DynamicExecutor, NoisyHitsOnAWallsFaceStopTheRobotOnlyWithoutTheRangeNoise)
{
  for (const bool told : { false, true })
  {
    oc::ExecutorOptions o;
    o.wait_for_clear = 5.0;
    Rig rig(kCorridor, o);
    if (told)
      rig.exec->setRangeNoise(0.01);
    const double face = rig.model.origin().y() + 13 * rig.model.tileSize();  // the north wall's tile starts here
    rig.world.radius = 5;  // the map shows the wall's tile before its hits come within the look-ahead
    rig.world.extra_hits = { { rig.model.tileCenter({ 1, 12 }).x() - 0.03, face - 0.015 },
                             { rig.model.tileCenter({ 1, 12 }).x() + 0.02, face - 0.01 } };
    rig.place({ 1, 1 });
    rig.runToEnd(4000);
    if (!told)
    {
      EXPECT_GE(rig.exec->stats().obstacle_stops, 1u) << "the reproduction: noisy wall hits stop the robot";
      continue;
    }
    ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
    EXPECT_EQ(rig.exec->stats().obstacle_stops, 0u);
    EXPECT_EQ(rig.model.count(TileState::kCovered), 12u);
  }
  // Told the noise, a person two tiles ahead still stops the robot.
  oc::ExecutorOptions o;
  o.wait_for_clear = 5.0;
  Rig rig(kCorridor, o);
  rig.exec->setRangeNoise(0.01);
  personStepsInTwoTilesAhead(rig);
  EXPECT_EQ(rig.exec->stats().obstacle_stops, 1u);
  EXPECT_TRUE(rig.exec->waitingForClear());
}

TEST(DynamicExecutor, AnObstacleThatLeavesLetsTheLaneContinue)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 5.0;
  Rig rig(kCorridor, o);
  rig.place({ 1, 1 });
  driveTo(rig, rig.model.tileCenter({ 1, 3 }).y());
  const Tile robot = *rig.model.worldToTile(rig.p);
  rig.world.blocked.insert({ 1, robot.j + 2 });
  for (int k = 0; k < 40; ++k)  // 2 s standing
    rig.tick();
  ASSERT_TRUE(rig.exec->waitingForClear());
  rig.world.blocked.clear();  // the person walks on
  rig.runToEnd();
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_GE(rig.exec->stats().cleared_waits, 1u);
  EXPECT_EQ(rig.exec->stats().obstacle_replans, 0u);
  // The lane went on: one region, every tile of the corridor covered, nothing blocked.
  EXPECT_EQ(rig.engine->regions().size(), 1u);
  EXPECT_EQ(rig.model.count(TileState::kCovered), 12u);
  EXPECT_TRUE(rig.exec->blockedTiles().empty());
}

TEST(DynamicExecutor, ATileFreeAgainIsCoveredLaterBeforeCompletion)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 2.0;
  Rig rig(kRoom, o);
  rig.place({ 1, 1 });
  // A chair pushed into the first lane (column 1, going north) once the tile has been seen free, for 8 s:
  // longer than the wait, so the lane is replanned and the tile left behind.
  rig.tick();
  ASSERT_EQ(rig.model.state({ 1, 4 }), TileState::kFree);
  rig.world.blocked.insert({ 1, 4 });
  for (int k = 0; k < 160; ++k)
    rig.tick();
  ASSERT_NE(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_EQ(rig.model.state({ 1, 4 }), TileState::kObstacle);
  EXPECT_EQ(rig.exec->stats().obstacle_stops + rig.exec->stats().lane_waits, 1u);  // one wait, then replanned
  EXPECT_EQ(rig.exec->stats().obstacle_replans, 1u);
  EXPECT_EQ(rig.model.count(TileState::kUnreachable), 0u);
  EXPECT_EQ(rig.exec->blockedTiles(), (std::vector<Tile>{ Tile{ 1, 4 } }));
  rig.world.blocked.clear();  // moved away again
  rig.runToEnd();
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_EQ(rig.model.state({ 1, 4 }), TileState::kCovered);
  EXPECT_EQ(rig.model.count(TileState::kCovered), freeTiles(rig.world.truth));
  EXPECT_TRUE(rig.exec->blockedTiles().empty());
}

TEST(DynamicExecutor, ALaneCutLongerThanTheWaitIsReplannedAndItsRestCoveredLater)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 2.0;
  Rig rig(kCorridor, o);
  rig.place({ 1, 1 });
  driveTo(rig, rig.model.tileCenter({ 1, 3 }).y());
  const Tile robot = *rig.model.worldToTile(rig.p);
  const Tile cut{ 1, robot.j + 2 };
  rig.world.blocked.insert({ cut.i, cut.j });
  for (int k = 0; k < 70; ++k)  // 3.5 s: longer than the wait at the cut; the robot then waits before completing
    rig.tick();
  EXPECT_EQ(rig.exec->stats().obstacle_stops + rig.exec->stats().lane_waits, 1u);
  EXPECT_EQ(rig.exec->stats().obstacle_replans, 1u);
  ASSERT_NE(rig.exec->state(), ExecutionState::kComplete);
  rig.world.blocked.clear();
  rig.runToEnd();
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_EQ(rig.model.count(TileState::kCovered), 12u);
  EXPECT_GE(rig.min_clearance, 0.2 - 1e-9);
}

TEST(DynamicExecutor, TilesThatStayBlockedAreReportedNotDropped)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 2.0;
  Rig rig(kRoom, o);
  rig.place({ 1, 1 });
  // Seen free first, then a box is put on it for good.
  for (int k = 0; k < 10; ++k)
    rig.tick();
  ASSERT_EQ(rig.model.state({ 4, 3 }), TileState::kFree);
  rig.world.blocked.insert({ 4, 3 });
  rig.runToEnd();
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  const std::vector<Tile> blocked = rig.exec->blockedTiles();
  ASSERT_EQ(blocked.size(), 1u);
  EXPECT_EQ(blocked[0], (Tile{ 4, 3 }));
  EXPECT_EQ(rig.model.count(TileState::kCovered), freeTiles(rig.world.truth) - 1);
}

TEST(DynamicExecutor, WithoutScansNothingChanges)
{
  // No observeScan: the corridor is not watched, no wait, and the static coverage is as before.
  oc::ExecutorOptions o;
  const oc::GroundTruth truth = oc::groundTruthFromAscii(kRoom);
  oc::CoverageModel model = oc::makeModel(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  o.wait_for_scan = false;
  oc::CoverageExecutor exec(model, engine, *planner, o);
  oc::NeighbourSensor sensor(truth);
  Eigen::Vector2d p = model.tileCenter({ 1, 1 });
  sensor.sense({ p.x(), p.y(), 0 }, model);
  double now = 0.0;
  std::optional<Eigen::Vector2d> goal;
  std::uint64_t sent = 0;
  for (int k = 0; k < 100000 && exec.state() != ExecutionState::kComplete; ++k)
  {
    if (goal)
    {
      const Eigen::Vector2d d = *goal - p;
      p += d.norm() > 0.025 ? Eigen::Vector2d(d / d.norm() * 0.025) : d;
    }
    now += 0.05;
    sensor.sense({ p.x(), p.y(), 0 }, model);
    exec.update({ p.x(), p.y(), 0 }, now);
    if (exec.goal() && exec.goal()->id != sent)
    {
      sent = exec.goal()->id;
      goal = exec.goal()->position;
    }
  }
  ASSERT_EQ(exec.state(), ExecutionState::kComplete);
  EXPECT_EQ(model.count(TileState::kCovered), freeTiles(truth));
  EXPECT_EQ(exec.stats().obstacle_stops, 0u);
  EXPECT_EQ(exec.stats().lane_waits, 0u);
}

// The loop of the door and corridor runs of the dynamic bench: a backtrack that new sensing blocks each time the robot
// comes close was replanned forever. Here a person always steps onto the backtrack's path 1-2 tiles ahead of the
// robot and leaves once the path was replanned (for 60 replans, then for good): the target must be given up after
// max_redirects replans, its tiles reported as blocked while given up, and the coverage end.
TEST(DynamicExecutor, ABacktrackBlockedAgainAfterEveryReplanIsGivenUpNotReplannedForever)
{
  // A corridor two tiles wide; the coverage starts in its middle, covers the east half, then backtracks west.
  const std::vector<std::string> kWide = {
    "##################",
    "#................#",
    "#................#",
    "##################",
  };
  oc::ExecutorOptions o;
  o.wait_for_clear = 0.5;
  o.max_redirects = 4;
  Rig rig(kWide, o);
  rig.place({ 8, 1 });
  std::size_t seen_redirects = 0;
  bool adversary = true;
  bool reported_while_given_up = false;
  int k = 0;
  for (; k < 200000 && rig.exec->state() != ExecutionState::kComplete; ++k)
  {
    const std::size_t redirects = rig.exec->stats().redirects;
    if (redirects != seen_redirects)
    {
      seen_redirects = redirects;
      rig.world.blocked.clear();  // the path was replanned: the person steps away
    }
    if (redirects >= 60)
      adversary = false;
    if (rig.exec->stats().redirect_give_ups == 1 && rig.model.count(TileState::kUnreachable) > 0)
      reported_while_given_up = reported_while_given_up || !rig.exec->blockedTiles().empty();
    if (adversary && rig.world.blocked.empty() && rig.exec->state() == ExecutionState::kBacktracking &&
        rig.exec->goal() && rig.exec->goal()->path.size() >= 2)
    {
      // The point 2 tiles ahead along the goal's path, unless it is on the backtrack's last tile.
      const auto& path = rig.exec->goal()->path;
      const auto own = rig.model.worldToTile(rig.p);
      const auto last = rig.model.worldToTile(path.back());
      double left = 2.0 * rig.model.tileSize();
      for (std::size_t v = 0; v + 1 < path.size(); ++v)
      {
        const double len = (path[v + 1] - path[v]).norm();
        if (len < left)
        {
          left -= len;
          continue;
        }
        const auto t = rig.model.worldToTile(path[v] + (path[v + 1] - path[v]) * (left / len));
        if (t && own && last && *t != *own && *t != *last)
          rig.world.blocked.insert({ t->i, t->j });
        break;
      }
    }
    rig.tick();
  }
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete) << "after " << k << " ticks";
  EXPECT_GE(rig.exec->stats().redirect_give_ups, 1u);
  EXPECT_LT(rig.exec->stats().redirects, 60u);  // before the bound: 60, the person's patience
  // While given up, its tile was reported blocked; offered again before completion (the person gone), it was
  // covered: every free tile is covered or reported.
  EXPECT_TRUE(reported_while_given_up);
  EXPECT_EQ(rig.model.count(TileState::kCovered) + rig.exec->blockedTiles().size(), freeTiles(rig.world.truth));
}

// The loop of the executor's static runs with 360 beams (coverage_bench --dynamic static.yaml on map6): wall tiles that
// the OctoMap sees free from afar (grazing beams clear a wall's voxels) and as obstacles from next to them. Each one
// made the covered tile beside it a backtracking point again as soon as the robot was away; the robot drove there,
// found the wall, and went to the next one, for good (20000 simulated seconds, "complete NO", every free tile covered).
// A tile found an obstacle on arrival this often must no longer be selected: it is marked unreachable, and the coverage
// ends.
TEST(DynamicExecutor, WallTilesSeenFreeFromAfarAndBlockedOnEveryApproachDoNotKeepTheCoverageGoing)
{
  oc::ExecutorOptions o;
  Rig rig(kRoom, o);
  rig.world.mirages = { { 0, 3 }, { 9, 3 } };  // in the west and east walls, mid-height
  rig.place({ 4, 3 });
  const int ticks = rig.runToEnd(60000);
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete)
      << "after " << ticks << " ticks, " << rig.engine->regions().size() << " regions";
  // Every free tile covered; the two mirages are what is reported unreachable, nothing else.
  EXPECT_EQ(rig.model.count(TileState::kCovered), freeTiles(rig.world.truth));
  EXPECT_EQ(rig.exec->stats().vanished_on_arrival, rig.exec->stats().vanished_given_up * o.max_vanished);
  EXPECT_EQ(rig.exec->stats().vanished_given_up, 2u);
  for (const Tile& m : { Tile{ 0, 3 }, Tile{ 9, 3 } })
    EXPECT_NE(rig.model.state(m), TileState::kFree) << m.i << ", " << m.j;
  // Bounded: a few futile trips to each mirage, not one every few seconds.
  EXPECT_LE(rig.engine->regions().size(), 20u);
}

// A restart keeps what the executor learnt: resumed with its memory, the run does not count the mirage's first arrival
// again (3 more arrivals for the two mirages' 4), and the memory it ends with holds both as vanished twice. Resumed
// without it, as before the memory was saved, the mirage is tried from the start (4 more).
TEST(DynamicExecutor, ARestartKeepsTheVanishedCountsWithTheExecutionMemory)
{
  for (const bool keep : { true, false })
  {
    Rig rig(kRoom);
    rig.world.mirages = { { 0, 3 }, { 9, 3 } };
    rig.place({ 4, 3 });
    int k = 0;
    for (; k < 60000 && rig.exec->stats().vanished_on_arrival < 1; ++k)
      rig.tick();
    ASSERT_EQ(rig.exec->stats().vanished_on_arrival, 1u) << "after " << k << " ticks";
    const oc::ExecutionMemory before = rig.exec->memory();
    ASSERT_EQ(before.vanished.size(), 1u);
    rig.restart(keep);
    EXPECT_EQ(rig.exec->memory() == before, keep);
    rig.runToEnd(60000);
    ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete) << (keep ? "with" : "without") << " the memory";
    EXPECT_EQ(rig.model.count(TileState::kCovered), freeTiles(rig.world.truth));
    EXPECT_EQ(rig.exec->stats().vanished_on_arrival, keep ? 3u : 4u) << (keep ? "with" : "without") << " the memory";
    const oc::ExecutionMemory after = rig.exec->memory();
    ASSERT_EQ(after.vanished.size(), 2u);
    EXPECT_EQ(after.vanished[0].count, 2);
    EXPECT_EQ(after.vanished[1].count, 2);
  }
}

// The bound does not give up a tile that something covered once as the robot came (a person stood there): found an
// obstacle on one arrival, and free again, it is still covered. With max_vanished = 1 it would be given up.
TEST(DynamicExecutor, ATileBlockedOnOneArrivalIsStillCoveredWhenItIsFreeAgain)
{
  const std::vector<std::string> kTwoRooms = {
    "####################", "#........#.........#", "#........#.........#", "#..................#",
    "#........#.........#", "#........#.........#", "####################",
  };
  for (const int limit : { 2, 1 })
  {
    oc::ExecutorOptions o;
    o.max_vanished = limit;
    Rig rig(kTwoRooms, o);
    rig.world.mirages = { { 13, 1 } };  // in the east room: an obstacle from next to it, until the first arrival
    rig.place({ 1, 3 });
    bool left = false;
    int k = 0;
    for (; k < 60000 && rig.exec->state() != ExecutionState::kComplete; ++k)
    {
      if (!left && rig.exec->stats().vanished_on_arrival == 1)
      {
        rig.world.mirages.clear();  // the person leaves: the tile is sensed as it is, free
        left = true;
      }
      rig.tick();
    }
    ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete) << "after " << k << " ticks";
    ASSERT_TRUE(left);
    if (limit == 2)
    {
      EXPECT_EQ(rig.exec->stats().vanished_given_up, 0u);
      EXPECT_EQ(rig.model.state({ 13, 1 }), TileState::kCovered);
      EXPECT_EQ(rig.model.count(TileState::kCovered), freeTiles(rig.world.truth));
    }
    else
    {
      EXPECT_EQ(rig.exec->stats().vanished_given_up, 1u);
      EXPECT_EQ(rig.model.state({ 13, 1 }), TileState::kUnreachable);
      EXPECT_EQ(rig.model.count(TileState::kCovered) + 1, freeTiles(rig.world.truth));
    }
  }
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// The rostest's endless lane (person_crossing.test): a robot stopped for a person, then moved (braking, pushed, a
// retreat), may stand on its lane's line past the loop's next tile when the way clears. The lane then ran from there to
// its end: the robot's disc never swept the next tile, so the lane never went on; the robot stood at the lane's end,
// and each stop for the passing person gave the goal a fresh progress clock, so it stood there for good. It must join
// the lane at the loop's tile first.
TEST(DynamicExecutor, ARobotPastTheNextTileOfItsLaneJoinsTheLaneFirst)
{
  oc::ExecutorOptions o;
  o.wait_for_clear = 10.0;
  Rig rig(kRoom, o);
  rig.place({ 1, 1 });
  // On the first lane, north along column 1, a person walks in at (1, 4): the lane is cut short, the robot stops.
  for (int k = 0; k < 2000 && !(rig.engine->robot() == Tile{ 1, 2 }); ++k)
    rig.tick();
  ASSERT_EQ(rig.engine->peekMove(), (Tile{ 1, 3 }));
  rig.world.blocked.insert({ 1, 4 });
  for (int k = 0; k < 100 && !rig.exec->waitingForClear(); ++k)
    rig.tick();
  ASSERT_TRUE(rig.exec->waitingForClear());
  const Tile at = rig.engine->robot();
  ASSERT_EQ(at, (Tile{ 1, 2 }));
  // Moved while it waits (paused meanwhile, so that no join is planned on the way), without sweeping the next
  // tile: aside to column 3, north, back onto column 1 at the lane's last tile, (1, 6); the person walks on.
  std::string why;
  ASSERT_TRUE(rig.exec->pause(why)) << why;
  rig.speed = 0.0;
  for (const Tile& t : { at, Tile{ 3, at.j }, Tile{ 3, 6 }, Tile{ 1, 6 } })
  {
    rig.p = rig.model.tileCenter(t);
    rig.tick();
  }
  rig.world.blocked.clear();
  rig.tick();
  ASSERT_TRUE(rig.exec->resume(rig.now, why)) << why;
  ASSERT_TRUE(rig.exec->waitingForClear());
  ASSERT_EQ(rig.engine->robot(), at) << "the moves swept the next tile: the test does not test this";
  for (int k = 0; k < 3; ++k)
    rig.tick();
  ASSERT_FALSE(rig.exec->waitingForClear());
  ASSERT_TRUE(rig.exec->goal());
  EXPECT_EQ(rig.exec->goal()->kind, oc::MotionGoal::Kind::kJoin)
      << "a " << oc::toString(rig.exec->goal()->kind) << " goal to (" << rig.exec->goal()->position.x() << ", "
      << rig.exec->goal()->position.y() << ") from (" << rig.p.x() << ", " << rig.p.y()
      << "), past the lane's next tile";
  rig.speed = 0.5;
  rig.runToEnd(20000);
  ASSERT_EQ(rig.exec->state(), ExecutionState::kComplete);
  EXPECT_EQ(rig.model.count(TileState::kCovered), freeTiles(rig.world.truth));
  EXPECT_EQ(rig.exec->stats().failures, 0u) << "the lane waited for its next tile until the progress timeout";
}
