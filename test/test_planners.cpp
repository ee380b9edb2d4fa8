// The backtracking planners: one conformance suite over every planner, plus TWPS and D* Lite specifics.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace oc = online_coverage;
using oc::PlanStatus;
using oc::Tile;
using oc::TileState;

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.4142135623730951;

/**
 * A hand-made world: the ground truth from ASCII ('#' obstacle, anything else free) and a coverage model
 * with every tile set from it: obstacles obstacle, free tiles free or (in a fixed pattern) covered, and
 * '?' tiles unknown. Marks 'S' and 'G' give the start and the goal.
 */
struct Scene
{
  explicit Scene(std::vector<std::string> ascii)
    : rows(std::move(ascii)), truth(oc::groundTruthFromAscii(rows)), model(oc::makeModel(truth))
  {
    const int h = static_cast<int>(rows.size());
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < static_cast<int>(rows[r].size()); ++c)
      {
        const Tile t{ c, h - 1 - r };
        if (rows[r][c] == '?')
          model.setState(t, TileState::kUnknown);
        else if (!truth.isFree(t))
          model.setState(t, TileState::kObstacle);
        else
          model.setState(t, (c * 7 + r * 3) % 4 == 0 ? TileState::kCovered : TileState::kFree);
      }
  }
  Tile mark(char c) const { return oc::findMark(rows, c); }

  std::vector<std::string> rows;
  oc::GroundTruth truth;
  oc::CoverageModel model;
};

bool traversable(const oc::CoverageModel& m, const Tile& t)
{
  const TileState s = m.state(t);
  return s == TileState::kFree || s == TileState::kCovered;
}

/// The legal moves, written independently of the core: target traversable; a diagonal needs both
/// orthogonal tiles it passes traversable.
bool legalStep(const oc::CoverageModel& m, const Tile& a, const Tile& b)
{
  const int di = b.i - a.i, dj = b.j - a.j;
  if (std::abs(di) > 1 || std::abs(dj) > 1 || (di == 0 && dj == 0) || !traversable(m, b))
    return false;
  if (di != 0 && dj != 0)
    return traversable(m, { a.i + di, a.j }) && traversable(m, { a.i, a.j + dj });
  return true;
}

/// Brute-force Dijkstra: the optimal 8-connected cost from s to g (costs 1 and sqrt 2), inf when none.
double dijkstra(const oc::CoverageModel& m, const Tile& s, const Tile& g)
{
  if (!traversable(m, s) || !traversable(m, g))
    return kInf;
  std::vector<double> dist(m.size(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[m.index(s)] = 0.0;
  open.push({ 0.0, m.index(s) });
  while (!open.empty())
  {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u])
      continue;
    const Tile ut = m.tileAt(u);
    if (ut == g)
      return d;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
      {
        const Tile v{ ut.i + di, ut.j + dj };
        if (!legalStep(m, ut, v))
          continue;
        const double nd = d + ((di != 0 && dj != 0) ? kSqrt2 : 1.0);
        if (nd < dist[m.index(v)])
        {
          dist[m.index(v)] = nd;
          open.push({ nd, m.index(v) });
        }
      }
  }
  return kInf;
}

Eigen::Vector2d centre(const Tile& t) { return { t.i + 0.5, t.j + 0.5 }; }

bool isRawPlanner(const std::string& name) { return name == "AStar" || name == "DStarLite"; }

/// Every property a solved path must have; `raw` adds the grid-path ones.
void expectValidPath(const oc::CoverageModel& m, const oc::PlanResult& r, const Tile& s, const Tile& g, bool raw,
                     const std::string& context)
{
  SCOPED_TRACE(context);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  ASSERT_FALSE(r.waypoints.empty());
  EXPECT_EQ(r.waypoints.front(), s);
  EXPECT_EQ(r.waypoints.back(), g);
  double length = 0.0;
  for (std::size_t k = 0; k < r.waypoints.size(); ++k)
  {
    const Tile& b = r.waypoints[k];
    EXPECT_TRUE(traversable(m, b)) << "waypoint " << k << " (" << b.i << ", " << b.j << ") is "
                                   << oc::toString(m.state(b));
    if (k == 0)
      continue;
    const Tile& a = r.waypoints[k - 1];
    EXPECT_TRUE(oc::segmentClear(m, centre(a), centre(b), oc::kRobotRadiusInTiles))
        << "segment " << k << " (" << a.i << ", " << a.j << ") -> (" << b.i << ", " << b.j << ") is not clear";
    if (raw)
    {
      EXPECT_TRUE(legalStep(m, a, b)) << "step " << k << " (" << a.i << ", " << a.j << ") -> (" << b.i << ", " << b.j
                                      << ") is not a legal 8-neighbour move";
    }
    length += std::hypot(b.i - a.i, b.j - a.j);
  }
  EXPECT_NEAR(r.length, oc::polylineLength(r.waypoints), 1e-9);
  EXPECT_NEAR(r.length, length, 1e-9);
}

// ---------------------------------------------------------------- the conformance suite

class PlannerConformance : public testing::TestWithParam<std::string>
{
protected:
  void SetUp() override
  {
    planner_ = oc::makePlanner(GetParam());
    ASSERT_EQ(planner_->name(), GetParam());
  }

  bool raw() const { return isRawPlanner(GetParam()); }
  bool optimal() const { return isRawPlanner(GetParam()); }

  /// Plans and checks everything that holds for a solved query; returns the result.
  oc::PlanResult solve(const oc::CoverageModel& m, const Tile& s, const Tile& g, const std::string& what)
  {
    const oc::PlanResult r = planner_->plan(m, s, g);
    expectValidPath(m, r, s, g, raw(), GetParam() + " " + what);
    if (!r.solved())
      return r;
    const double best = dijkstra(m, s, g);
    if (optimal())
    {
      EXPECT_NEAR(r.length, best, 1e-9) << what;
    }
    else
    {
      EXPECT_GE(r.length, std::hypot(g.i - s.i, g.j - s.j) - 1e-9) << what;
      // Smoothing an optimal grid path only shortcuts it. (TWPS smooths a greedy path, which can stay
      // longer than the raw A* path: see TWPSVariants.JoinedPathCanBeLongerThanTheRawAStarPath.)
      if (GetParam() == "AStarSPT")
      {
        oc::AStarPlanner astar;
        const oc::PlanResult grid = astar.plan(m, s, g);
        EXPECT_LE(r.length, grid.length + 1e-9) << what << ": smoothed path longer than the raw A* path";
      }
    }
    if (s != g)
    {
      const auto* dstar = dynamic_cast<const oc::DStarLitePlanner*>(planner_.get());
      if (!dstar || !dstar->lastQueryReused())
      {
        EXPECT_GT(r.stats.expanded, 0u) << what;
      }
      EXPECT_GT(r.stats.peak_held, 0u) << what;
    }
    EXPECT_GE(r.stats.seconds, 0.0);
    return r;
  }

  void expectStatus(const oc::CoverageModel& m, const Tile& s, const Tile& g, PlanStatus expected,
                    const std::string& what)
  {
    const oc::PlanResult r = planner_->plan(m, s, g);
    EXPECT_EQ(r.status, expected) << GetParam() << " " << what << ": got " << oc::toString(r.status);
    EXPECT_FALSE(r.solved());
    EXPECT_TRUE(r.waypoints.empty()) << what;
    EXPECT_EQ(r.length, 0.0) << what;
  }

  std::unique_ptr<oc::BacktrackingPlanner> planner_;
};

TEST_P(PlannerConformance, StraightLine)
{
  const Scene scene({
      "#######",  //
      "#S...G#",  //
      "#######",  //
  });
  const auto r = solve(scene.model, scene.mark('S'), scene.mark('G'), "east");
  EXPECT_NEAR(r.length, 4.0, 1e-12);
  EXPECT_EQ(r.waypoints.size(), raw() ? 5u : 2u);
  const auto back = solve(scene.model, scene.mark('G'), scene.mark('S'), "west");
  EXPECT_NEAR(back.length, 4.0, 1e-12);
  EXPECT_EQ(back.waypoints.size(), raw() ? 5u : 2u);
}

TEST_P(PlannerConformance, StraightDiagonalInAnOpenRoom)
{
  const Scene scene({
      "#######",  //
      "#....G#",  //
      "#.....#",  //
      "#.....#",  //
      "#.....#",  //
      "#S....#",  //
      "#######",  //
  });
  const auto r = solve(scene.model, scene.mark('S'), scene.mark('G'), "diagonal");
  EXPECT_NEAR(r.length, 4 * kSqrt2, 1e-9);
  EXPECT_EQ(r.waypoints.size(), raw() ? 5u : 2u);
}

TEST_P(PlannerConformance, UShapedTraps)
{
  // S sits in a U open to the west, G in one open to the east: greedy passes from either end are trapped.
  const Scene scene({
      "################",  //
      "#..............#",  //
      "#.####....####.#",  //
      "#.S..#....#..G.#",  //
      "#.####....####.#",  //
      "#..............#",  //
      "################",  //
  });
  solve(scene.model, scene.mark('S'), scene.mark('G'), "out of the trap");
  solve(scene.model, scene.mark('G'), scene.mark('S'), "back");
}

TEST_P(PlannerConformance, CorridorOneTileWide)
{
  const Scene scene({
      "#########",  //
      "#S......#",  //
      "#######.#",  //
      "#G......#",  //
      "#########",  //
  });
  // No corner can be cut in a corridor one tile wide: 6 east, 2 south, 6 west for every planner.
  const auto r = solve(scene.model, scene.mark('S'), scene.mark('G'), "corridor");
  EXPECT_NEAR(r.length, 14.0, 1e-9);
  for (const Tile& t : r.waypoints)
    EXPECT_NE(scene.model.state(t), TileState::kObstacle);
}

TEST_P(PlannerConformance, DiagonalGapIsImpassable)
{
  // The two areas touch only at the corner between S and G.
  const Scene scene({
      "######",  //
      "#..###",  //
      "#.S###",  //
      "###G.#",  //
      "###..#",  //
      "######",  //
  });
  ASSERT_EQ(dijkstra(scene.model, scene.mark('S'), scene.mark('G')), kInf);
  expectStatus(scene.model, scene.mark('S'), scene.mark('G'), PlanStatus::kNoPath, "diagonal gap");
  expectStatus(scene.model, scene.mark('G'), scene.mark('S'), PlanStatus::kNoPath, "diagonal gap back");
}

TEST_P(PlannerConformance, UnreachableGoal)
{
  const Scene scene({
      "#########",  //
      "#S..#...#",  //
      "#...#.G.#",  //
      "#...#...#",  //
      "#########",  //
  });
  expectStatus(scene.model, scene.mark('S'), scene.mark('G'), PlanStatus::kNoPath, "closed room");
  // And the planner still works afterwards.
  solve(scene.model, scene.mark('S'), { 3, 1 }, "same room");
}

TEST_P(PlannerConformance, InvalidStartAndGoal)
{
  const Scene scene({
      "#######",  //
      "#S.?.G#",  //
      "#.....#",  //
      "#.#...#",  //
      "#######",  //
  });
  const Tile s = scene.mark('S'), g = scene.mark('G'), unknown{ 3, 3 }, wall{ 2, 1 }, outside{ -1, 1 };
  ASSERT_EQ(scene.model.state(unknown), TileState::kUnknown);
  ASSERT_EQ(scene.model.state(wall), TileState::kObstacle);
  expectStatus(scene.model, wall, g, PlanStatus::kInvalidStart, "obstacle start");
  expectStatus(scene.model, unknown, g, PlanStatus::kInvalidStart, "unknown start");
  expectStatus(scene.model, outside, g, PlanStatus::kInvalidStart, "start outside");
  expectStatus(scene.model, { 7, 1 }, g, PlanStatus::kInvalidStart, "start outside east");
  expectStatus(scene.model, s, wall, PlanStatus::kInvalidGoal, "obstacle goal");
  expectStatus(scene.model, s, unknown, PlanStatus::kInvalidGoal, "unknown goal");
  expectStatus(scene.model, s, outside, PlanStatus::kInvalidGoal, "goal outside");
  expectStatus(scene.model, s, { 1, 9 }, PlanStatus::kInvalidGoal, "goal outside north");
  expectStatus(scene.model, wall, unknown, PlanStatus::kInvalidStart, "both invalid");
  solve(scene.model, s, g, "valid after invalid queries");
}

TEST_P(PlannerConformance, StartEqualsGoal)
{
  const Scene scene({
      "#####",  //
      "#.S.#",  //
      "#####",  //
  });
  const Tile s = scene.mark('S');
  const auto r = solve(scene.model, s, s, "start = goal");
  EXPECT_EQ(r.waypoints, std::vector<Tile>{ s });
  EXPECT_EQ(r.length, 0.0);
}

TEST_P(PlannerConformance, UnknownTilesAreNeverCrossed)
{
  // An unknown band with one gap at the bottom: the straight way is unknown, not blocked in truth.
  const Scene open({
      "###########",  //
      "#S...?....#",  //
      "#....?....#",  //
      "#....?..G.#",  //
      "#.........#",  //
      "###########",  //
  });
  const auto r = solve(open.model, open.mark('S'), open.mark('G'), "through the gap");
  // The only way east is through the gap (5, 1).
  EXPECT_GT(r.length, 7.0 + 1e-9);
  for (const Tile& t : r.waypoints)
    EXPECT_NE(open.model.state(t), TileState::kUnknown);
  const Scene closed({
      "###########",  //
      "#S...?....#",  //
      "#....?....#",  //
      "#....?..G.#",  //
      "#....?....#",  //
      "###########",  //
  });
  expectStatus(closed.model, closed.mark('S'), closed.mark('G'), PlanStatus::kNoPath, "closed unknown band");
  // A single unknown tile on the diagonal: the diagonal step next to it is no longer legal either.
  const Scene corner({
      "#####",  //
      "#..G#",  //
      "#.?.#",  //
      "#S..#",  //
      "#####",  //
  });
  const auto c = solve(corner.model, corner.mark('S'), corner.mark('G'), "around an unknown tile");
  EXPECT_NEAR(c.length, 4.0, 1e-9);  // no corner of the unknown tile can be cut
}

TEST_P(PlannerConformance, RandomMapsAgreeWithBruteForce)
{
  std::mt19937 rng(1234567);
  std::bernoulli_distribution wall(0.25), unknown(0.05);
  int solved = 0, unsolved = 0;
  for (int map = 0; map < 50; ++map)
  {
    oc::CoverageModel m(20, 20, Eigen::Vector2d::Zero(), 0.2);
    std::vector<Tile> open_tiles;
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i)
      {
        TileState s = wall(rng) ? TileState::kObstacle : TileState::kFree;
        if (s == TileState::kFree && map % 2 == 1 && unknown(rng))
          s = TileState::kUnknown;
        if (s == TileState::kFree && (i + j) % 3 == 0)
          s = TileState::kCovered;
        m.setState({ i, j }, s);
        if (isTraversable(s))
          open_tiles.push_back({ i, j });
      }
    planner_ = oc::makePlanner(GetParam());  // a fresh planner per map; queries on one map share it
    std::uniform_int_distribution<std::size_t> pick(0, open_tiles.size() - 1);
    for (int q = 0; q < 6; ++q)
    {
      const Tile s = open_tiles[pick(rng)], g = open_tiles[pick(rng)];
      const double best = dijkstra(m, s, g);
      const std::string what = "map " + std::to_string(map) + " query " + std::to_string(q) + " (" +
                               std::to_string(s.i) + "," + std::to_string(s.j) + ") -> (" + std::to_string(g.i) + "," +
                               std::to_string(g.j) + ")";
      if (best == kInf)
      {
        expectStatus(m, s, g, PlanStatus::kNoPath, what);
        ++unsolved;
      }
      else
      {
        solve(m, s, g, what);
        ++solved;
      }
    }
  }
  // The sample exercises both outcomes.
  EXPECT_GT(solved, 50);
  EXPECT_GT(unsolved, 10);
}

TEST_P(PlannerConformance, Deterministic)
{
  const Scene scene({
      "############",  //
      "#S.........#",  //
      "#.##.#.###.#",  //
      "#.#..#...#.#",  //
      "#.#.####.#.#",  //
      "#...#..G...#",  //
      "############",  //
  });
  const auto a = oc::makePlanner(GetParam())->plan(scene.model, scene.mark('S'), scene.mark('G'));
  const auto b = oc::makePlanner(GetParam())->plan(scene.model, scene.mark('S'), scene.mark('G'));
  ASSERT_TRUE(a.solved());
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
  EXPECT_EQ(a.stats.peak_held, b.stats.peak_held);
}

INSTANTIATE_TEST_SUITE_P(EveryPlanner, PlannerConformance, testing::ValuesIn(oc::allPlannerNames()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

// ---------------------------------------------------------------- TWPS

/// The greedy pass of Algorithm 2 written independently: each step to the legal neighbour (v1..v8
/// order on ties) strictly nearest to `to`; fails on a local minimum; stops early on a tile in `stop`.
bool greedy(const oc::CoverageModel& m, const Tile& from, const Tile& to, std::vector<Tile>& pass,
            const std::vector<Tile>* stop = nullptr)
{
  pass.assign(1, from);
  Tile cur = from;
  while (cur != to)
  {
    std::optional<Tile> best;
    for (const Tile& d : oc::kNeighbourOffsets)
    {
      const Tile n = cur + d;
      if (legalStep(m, cur, n) && (!best || oc::squaredDistance(n, to) < oc::squaredDistance(*best, to)))
        best = n;
    }
    if (!best || oc::squaredDistance(*best, to) >= oc::squaredDistance(cur, to))
      return false;
    cur = *best;
    pass.push_back(cur);
    if (stop && std::find(stop->begin(), stop->end(), cur) != stop->end())
      return true;
  }
  return true;
}

using Outcome = oc::TWPSPlanner::Outcome;

/// Which outcome Algorithm 2 should report for a solvable query.
Outcome expectedOutcome(const oc::CoverageModel& m, const Tile& s, const Tile& g)
{
  std::vector<Tile> forward, reverse;
  if (greedy(m, s, g, forward))
    return Outcome::kForward;
  if (std::find(forward.begin(), forward.end(), g) != forward.end())
    return Outcome::kJoined;
  if (greedy(m, g, s, reverse, &forward))
    return reverse.back() == s ? Outcome::kReverse : Outcome::kJoined;
  return Outcome::kBreadthFirst;
}

const char* outcomeName(Outcome o)
{
  switch (o)
  {
    case Outcome::kNone:
      return "none";
    case Outcome::kForward:
      return "forward";
    case Outcome::kReverse:
      return "reverse";
    case Outcome::kJoined:
      return "joined";
    case Outcome::kBreadthFirst:
      return "breadth-first";
  }
  return "?";
}

class TWPSVariants : public testing::TestWithParam<std::string>
{
protected:
  std::unique_ptr<oc::TWPSPlanner> make() const
  {
    auto p = oc::makePlanner(GetParam());
    auto* twps = dynamic_cast<oc::TWPSPlanner*>(p.get());
    EXPECT_NE(twps, nullptr);
    p.release();
    return std::unique_ptr<oc::TWPSPlanner>(twps);
  }
};

TEST_P(TWPSVariants, UTrapFallsBackToTheExhaustiveSearch)
{
  const Scene scene({
      "################",  //
      "#..............#",  //
      "#.####....####.#",  //
      "#.S..#....#..G.#",  //
      "#.####....####.#",  //
      "#..............#",  //
      "################",  //
  });
  const Tile s = scene.mark('S'), g = scene.mark('G');
  // The design: the forward pass from S stops at the bottom of its U, the reverse pass from G at the
  // bottom of the other.
  std::vector<Tile> forward, reverse;
  ASSERT_FALSE(greedy(scene.model, s, g, forward));
  EXPECT_EQ(forward.back(), (Tile{ 4, 3 }));
  ASSERT_FALSE(greedy(scene.model, g, s, reverse, &forward));
  EXPECT_EQ(reverse.back(), (Tile{ 11, 3 }));
  auto twps = make();
  const auto r = twps->plan(scene.model, s, g);
  EXPECT_EQ(twps->lastOutcome(), Outcome::kBreadthFirst) << outcomeName(twps->lastOutcome());
  expectValidPath(scene.model, r, s, g, false, GetParam());
  // The search ran beyond the two greedy passes.
  EXPECT_GT(r.stats.expanded, forward.size() + reverse.size());
  EXPECT_GE(r.stats.peak_held, forward.size() + reverse.size());
}

TEST_P(TWPSVariants, OpenSpaceNeedsOnlyTheForwardPass)
{
  const Scene scene({
      "##########",  //
      "#S.......#",  //
      "#........#",  //
      "#.......G#",  //
      "##########",  //
  });
  auto twps = make();
  const auto r = twps->plan(scene.model, scene.mark('S'), scene.mark('G'));
  EXPECT_EQ(twps->lastOutcome(), Outcome::kForward);
  expectValidPath(scene.model, r, scene.mark('S'), scene.mark('G'), false, GetParam());
  EXPECT_EQ(r.waypoints.size(), 2u);
  EXPECT_NEAR(r.length, std::hypot(7.0, 2.0), 1e-9);
  // The forward pass expands one tile per step: 7 steps (2 diagonal, 5 east).
  EXPECT_EQ(r.stats.expanded, 7u);
  EXPECT_EQ(r.stats.peak_held, 8u);
}

TEST_P(TWPSVariants, OutcomesOnRandomMapsFollowAlgorithm2)
{
  std::mt19937 rng(777);
  std::bernoulli_distribution wall(0.3);
  std::set<Outcome> seen;
  for (int map = 0; map < 200 && seen.size() < 4; ++map)
  {
    oc::CoverageModel m(16, 16, Eigen::Vector2d::Zero(), 0.2);
    std::vector<Tile> open_tiles;
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i)
      {
        const bool w = wall(rng);
        m.setState({ i, j }, w ? TileState::kObstacle : TileState::kFree);
        if (!w)
          open_tiles.push_back({ i, j });
      }
    std::uniform_int_distribution<std::size_t> pick(0, open_tiles.size() - 1);
    auto twps = make();
    for (int q = 0; q < 10; ++q)
    {
      const Tile s = open_tiles[pick(rng)], g = open_tiles[pick(rng)];
      if (dijkstra(m, s, g) == kInf)
        continue;
      const auto r = twps->plan(m, s, g);
      const Outcome expected = expectedOutcome(m, s, g);
      EXPECT_EQ(twps->lastOutcome(), expected)
          << "map " << map << " (" << s.i << "," << s.j << ") -> (" << g.i << "," << g.j << "): got "
          << outcomeName(twps->lastOutcome()) << ", expected " << outcomeName(expected);
      expectValidPath(m, r, s, g, false, GetParam() + " map " + std::to_string(map));
      seen.insert(twps->lastOutcome());
    }
  }
  EXPECT_EQ(seen.size(), 4u) << "not every outcome occurred";
}

TEST_P(TWPSVariants, JoinedPathCanBeLongerThanTheRawAStarPath)
{
  // Algorithm 2 is greedy: here the forward pass from S dies at (5, 5) under the walls (4..5, 6), the reverse pass
  // from G runs down column 3 and east along row 4 until it meets the forward pass at (7, 4). The
  // joined path S (7, 4) (3, 4) G cannot be shortcut (walls at (4, 5) and (4, 6)): 2 + 4 + 3 = 9, longer
  // than even the raw A* grid path (7 + sqrt 2) up column 6. A*SPT gets 8.16.
  const Scene scene({
      "###########",  //
      "#.....#...#",  //
      "#.#G......#",  //
      "#...##..#.#",  //
      "#...#...#.#",  //
      "##........#",  //
      "#...#.#..##",  //
      "#....#.S..#",  //
      "#..#...#.##",  //
      "###########",  //
  });
  const Tile s = scene.mark('S'), g = scene.mark('G');
  auto twps = make();
  const auto r = twps->plan(scene.model, s, g);
  EXPECT_EQ(twps->lastOutcome(), Outcome::kJoined) << outcomeName(twps->lastOutcome());
  EXPECT_EQ(expectedOutcome(scene.model, s, g), Outcome::kJoined);
  expectValidPath(scene.model, r, s, g, false, GetParam());
  EXPECT_EQ(r.waypoints, (std::vector<Tile>{ { 7, 2 }, { 7, 4 }, { 3, 4 }, { 3, 7 } }));
  EXPECT_NEAR(r.length, 9.0, 1e-9);
  oc::AStarPlanner astar;
  EXPECT_NEAR(astar.plan(scene.model, s, g).length, 7.0 + kSqrt2, 1e-9);
  oc::AStarSPTPlanner spt;
  EXPECT_LT(spt.plan(scene.model, s, g).length, 8.2);
}

INSTANTIATE_TEST_SUITE_P(TwoFallbacks, TWPSVariants, testing::Values("TWPS", "TWPSAStar"),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

// ---------------------------------------------------------------- D* Lite

class DStarLite : public testing::Test
{
protected:
  static oc::CoverageModel openRoom(int w, int h)
  {
    oc::CoverageModel m(w, h, Eigen::Vector2d::Zero(), 0.2);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        m.setState({ i, j }, (i == 0 || j == 0 || i == w - 1 || j == h - 1) ? TileState::kObstacle : TileState::kFree);
    return m;
  }
  oc::PlanResult plan(const oc::CoverageModel& m, const Tile& s, const Tile& g, const std::string& what)
  {
    const auto r = planner_.plan(m, s, g);
    expectValidPath(m, r, s, g, true, what);
    EXPECT_NEAR(r.length, dijkstra(m, s, g), 1e-9) << what;
    return r;
  }
  oc::DStarLitePlanner planner_;
};

TEST_F(DStarLite, ReusesTheSearchWithAMovedStartAndAChangedTile)
{
  oc::CoverageModel m = openRoom(14, 12);
  const Tile goal{ 12, 10 };
  const auto first = plan(m, { 1, 1 }, goal, "first");
  EXPECT_FALSE(planner_.lastQueryReused());
  ASSERT_GE(first.waypoints.size(), 6u);
  // A wall across the previous path, through its middle tile, leaving a gap at the west end.
  const Tile blocked = first.waypoints[first.waypoints.size() / 2];
  for (int i = 2; i < 13; ++i)
    m.setState({ i, blocked.j }, TileState::kObstacle);
  ASSERT_EQ(m.state(blocked), TileState::kObstacle);
  const Tile moved = first.waypoints[1];
  const auto second = plan(m, moved, goal, "second");
  EXPECT_TRUE(planner_.lastQueryReused());
  for (const Tile& t : second.waypoints)
    EXPECT_NE(t, blocked);
  EXPECT_GT(second.length, dijkstra(openRoom(14, 12), moved, goal) + 1.0);  // the detour is real
  // A tile opening up again is seen too: the blocked tile reopens, the path gets shorter than the
  // detour and stays optimal.
  const oc::CoverageModel closed = m;
  m.setState(blocked, TileState::kFree);
  const Tile s3 = second.waypoints[1];
  const auto third = plan(m, s3, goal, "third");
  EXPECT_TRUE(planner_.lastQueryReused());
  EXPECT_LT(third.length, dijkstra(closed, s3, goal) - 1e-9);
}

TEST_F(DStarLite, AnotherGoalOrAResetStartsAfresh)
{
  oc::CoverageModel m = openRoom(10, 10);
  plan(m, { 1, 1 }, { 8, 8 }, "first");
  EXPECT_FALSE(planner_.lastQueryReused());
  plan(m, { 2, 2 }, { 8, 8 }, "same goal");
  EXPECT_TRUE(planner_.lastQueryReused());
  plan(m, { 2, 2 }, { 8, 1 }, "another goal");
  EXPECT_FALSE(planner_.lastQueryReused());
  planner_.reset();
  plan(m, { 3, 2 }, { 8, 1 }, "after reset");
  EXPECT_FALSE(planner_.lastQueryReused());
  const oc::CoverageModel other = m;
  plan(other, { 3, 2 }, { 8, 1 }, "another model");
  EXPECT_FALSE(planner_.lastQueryReused());
}

TEST_F(DStarLite, RandomChangesBetweenQueriesKeepItOptimal)
{
  std::mt19937 rng(31337);
  oc::CoverageModel m(24, 18, Eigen::Vector2d::Zero(), 0.2);
  std::bernoulli_distribution wall(0.2);
  for (int j = 0; j < 18; ++j)
    for (int i = 0; i < 24; ++i)
      m.setState({ i, j }, wall(rng) ? TileState::kObstacle : TileState::kFree);
  const Tile goal{ 20, 14 };
  m.setState(goal, TileState::kFree);
  Tile start{ 2, 2 };
  m.setState(start, TileState::kFree);
  const TileState states[] = { TileState::kObstacle, TileState::kFree, TileState::kCovered, TileState::kUnknown };
  int reused = 0, solved = 0;
  for (int round = 0; round < 150; ++round)
  {
    const auto r = planner_.plan(m, start, goal);
    reused += planner_.lastQueryReused();
    const double best = dijkstra(m, start, goal);
    if (best == kInf)
    {
      EXPECT_EQ(r.status, PlanStatus::kNoPath) << "round " << round;
    }
    else
    {
      expectValidPath(m, r, start, goal, true, "round " + std::to_string(round));
      EXPECT_NEAR(r.length, best, 1e-9) << "round " << round;
      ++solved;
      // The robot moves a few tiles along the path.
      start = r.waypoints[std::min<std::size_t>(r.waypoints.size() - 1, 3)];
      if (start == goal)
        start = { 2, 2 };
    }
    // A few tiles change, never the goal or the start.
    const int changes = std::uniform_int_distribution<int>(1, 6)(rng);
    for (int c = 0; c < changes; ++c)
    {
      const Tile t{ std::uniform_int_distribution<int>(0, 23)(rng), std::uniform_int_distribution<int>(0, 17)(rng) };
      if (t != goal && t != start)
        m.setState(t, states[std::uniform_int_distribution<int>(0, 3)(rng)]);
    }
    if (!m.traversable(start))
      m.setState(start, TileState::kFree);
  }
  EXPECT_GT(reused, 100);
  EXPECT_GT(solved, 50);
}

TEST_F(DStarLite, AFreshModelAtTheSameAddressIsAnotherModel)
{
  // A model replaced in place (the same object slot, as a node restarting coverage would do) must not
  // be mistaken for the previous one: the second world has a wall the first search never saw.
  oc::CoverageModel first = openRoom(12, 8);
  oc::CoverageModel second = openRoom(12, 8);
  for (int j = 1; j < 6; ++j)
    second.setState({ 6, j }, TileState::kObstacle);
  // Give both the same journal length, so that only the identity of the model tells them apart.
  for (bool covered = false; first.journal().size() < second.journal().size(); covered = !covered)
    first.setState({ 1, 1 }, covered ? TileState::kFree : TileState::kCovered);
  ASSERT_EQ(first.journal().size(), second.journal().size());
  std::optional<oc::CoverageModel> slot;
  slot.emplace(first);
  const Tile s{ 2, 3 }, g{ 10, 3 };
  plan(*slot, s, g, "first world");
  slot.emplace(second);
  plan(*slot, s, g, "second world in the same slot");
}

// ---------------------------------------------------------------- the factory and the shared geometry

TEST(Factory, EveryNameAndThePluginPrefix)
{
  for (const std::string& name : oc::allPlannerNames())
  {
    EXPECT_EQ(oc::makePlanner(name)->name(), name);
    EXPECT_EQ(oc::makePlanner(oc::pluginName(name))->name(), name);
    EXPECT_EQ(oc::pluginName(name), "online_coverage/" + name);
  }
  EXPECT_EQ(oc::makePlanner("online_coverage/TWPS")->name(), "TWPS");
  for (const std::string& name : oc::plannerNames())
    EXPECT_NE(std::find(oc::allPlannerNames().begin(), oc::allPlannerNames().end(), name), oc::allPlannerNames().end());
  EXPECT_EQ(oc::plannerNames(), (std::vector<std::string>{ "AStar", "AStarSPT", "DStarLite", "TWPS" }));
}

TEST(Factory, UnknownNameListsTheAvailablePlanners)
{
  for (const std::string bad : { "Dijkstra", "twps", "online_coverage/", "", "other_pkg/TWPS" })
  {
    try
    {
      oc::makePlanner(bad);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    }
    catch (const std::invalid_argument& e)
    {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("'" + bad + "'"), std::string::npos) << msg;
      for (const std::string& name : oc::allPlannerNames())
        EXPECT_NE(msg.find(name), std::string::npos) << msg << " lacks " << name;
    }
  }
}

TEST(Geometry, SegmentClearForTheRobotDisc)
{
  const Scene scene({
      "#####",  //
      "#...#",  //
      "#.#.#",  //
      "#...#",  //
      "#####",  //
  });
  const auto& m = scene.model;
  // Along a corridor centre line the disc touches the walls' boundary only: clear.
  EXPECT_TRUE(oc::segmentClear(m, centre({ 1, 1 }), centre({ 3, 1 }), 0.5));
  EXPECT_TRUE(oc::segmentClear(m, centre({ 1, 1 }), centre({ 1, 3 }), 0.5));
  // Across the centre pillar: not clear, nor a diagonal that grazes it.
  EXPECT_FALSE(oc::segmentClear(m, centre({ 1, 1 }), centre({ 3, 3 }), 0.5));
  EXPECT_FALSE(oc::segmentClear(m, centre({ 1, 1 }), centre({ 3, 2 }), 0.5));
  EXPECT_DOUBLE_EQ(oc::segmentBoxDistance({ 0, 0 }, { 4, 0 }, { 1, 1 }, { 2, 2 }), 1.0);
  EXPECT_DOUBLE_EQ(oc::segmentBoxDistance({ 0, 0 }, { 4, 0 }, { 1, -1 }, { 2, 2 }), 0.0);
  EXPECT_NEAR(oc::segmentBoxDistance({ 0, 0 }, { 0, 4 }, { 1, 5 }, { 2, 6 }), std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(oc::polylineLength({ { 0, 0 }, { 3, 4 }, { 3, 5 } }), 6.0);
  EXPECT_EQ(oc::polylineLength({}), 0.0);
  EXPECT_NEAR(oc::octileDistance({ 0, 0 }, { 3, 5 }), 5 + 3 * (kSqrt2 - 1), 1e-12);
}

TEST(Geometry, SegmentClearMatchesDenseSampling)
{
  // segmentClear against a brute force: the least distance from densely sampled points of the segment to
  // every blocked tile (obstacle, unknown, or outside the grid) near it. Cases within the sampling error
  // of the radius are skipped.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> coord(-1.5, 13.5);
  const double radii[] = { 0.0, 0.25, 0.5, 0.75 };
  int compared = 0, blocked_cases = 0;
  for (int map = 0; map < 20; ++map)
  {
    oc::CoverageModel m(12, 12, Eigen::Vector2d::Zero(), 0.2);
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i)
      {
        const int roll = std::uniform_int_distribution<int>(0, 99)(rng);
        m.setState({ i, j }, roll < 12 ? TileState::kObstacle : roll < 16 ? TileState::kUnknown : TileState::kFree);
      }
    for (int q = 0; q < 25; ++q)
    {
      const Eigen::Vector2d p(coord(rng), coord(rng));
      // Short and long segments, some axis-parallel, some degenerate.
      Eigen::Vector2d e(coord(rng), coord(rng));
      if (q % 5 == 1)
        e = p + Eigen::Vector2d(std::uniform_real_distribution<double>(-2, 2)(rng), 0.0);
      if (q % 5 == 2)
        e = p + Eigen::Vector2d(0.0, std::uniform_real_distribution<double>(-2, 2)(rng));
      if (q % 5 == 3)
        e = p;
      const double r = radii[q % 4];
      const int samples = 2000;
      double least = kInf;
      const int x0 = static_cast<int>(std::floor(std::min(p.x(), e.x()) - r)) - 1;
      const int x1 = static_cast<int>(std::floor(std::max(p.x(), e.x()) + r)) + 1;
      const int y0 = static_cast<int>(std::floor(std::min(p.y(), e.y()) - r)) - 1;
      const int y1 = static_cast<int>(std::floor(std::max(p.y(), e.y()) + r)) + 1;
      for (int x = x0; x <= x1; ++x)
        for (int y = y0; y <= y1; ++y)
        {
          if (traversable(m, { x, y }))
            continue;
          for (int k = 0; k <= samples; ++k)
          {
            const Eigen::Vector2d c = p + (e - p) * (static_cast<double>(k) / samples);
            const double dx = std::max({ x - c.x(), 0.0, c.x() - (x + 1) });
            const double dy = std::max({ y - c.y(), 0.0, c.y() - (y + 1) });
            least = std::min(least, std::hypot(dx, dy));
          }
        }
      const double error = (e - p).norm() / samples;
      if (std::abs(least - r) <= error + 1e-6)
        continue;
      ++compared;
      const bool expected = least > r;
      blocked_cases += !expected;
      EXPECT_EQ(oc::segmentClear(m, p, e, r), expected)
          << "map " << map << " segment (" << p.x() << ", " << p.y() << ") -> (" << e.x() << ", " << e.y()
          << ") radius " << r << ": least distance " << least;
    }
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(blocked_cases, 100);
  EXPECT_LT(blocked_cases, compared - 50);
}

TEST(Geometry, SmoothPathKeepsEndsAndShortcutsOnlyClearSegments)
{
  const Scene scene({
      "#######",  //
      "#.....#",  //
      "#.###.#",  //
      "#.....#",  //
      "#######",  //
  });
  // A staircase grid path around the block.
  const std::vector<Tile> path{ { 1, 1 }, { 1, 2 }, { 1, 3 }, { 2, 3 }, { 3, 3 }, { 4, 3 }, { 5, 3 } };
  const auto smooth = oc::smoothPath(scene.model, path, 0.5);
  EXPECT_EQ(smooth, (std::vector<Tile>{ { 1, 1 }, { 1, 3 }, { 5, 3 } }));
  EXPECT_EQ(oc::smoothPath(scene.model, { { 1, 1 } }, 0.5), (std::vector<Tile>{ { 1, 1 } }));
  EXPECT_EQ(oc::smoothPath(scene.model, { { 1, 1 }, { 2, 1 } }, 0.5), (std::vector<Tile>{ { 1, 1 }, { 2, 1 } }));
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
