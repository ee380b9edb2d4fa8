// Full coverage runs on the package's maps and on generated buildings, with every planner and criterion.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace oc = online_coverage;
namespace fs = std::filesystem;
using oc::Tile;

namespace
{
Eigen::Vector2d centre(const Tile& t) { return { t.i + 0.5, t.j + 0.5 }; }

/// A world to cover: a map file of the package (map1 ... map8) or a generated building (rooms:SEED).
struct World
{
  std::string name;
  oc::GroundTruth truth;
  Tile start;
};

std::optional<World> loadWorld(const std::string& source)
{
  if (source.rfind("rooms:", 0) == 0)
  {
    const auto seed = static_cast<std::uint32_t>(std::stoul(source.substr(6)));
    World w{ source, oc::generateRooms(60, 60, seed), {} };
    w.start = oc::defaultStart(w.truth);
    return w;
  }
  const std::string path = std::string(MAPS_DIR) + "/" + source + ".yaml";
  if (!fs::exists(path))
    return std::nullopt;
  World w{ path, oc::loadGroundTruth(path, 0.1), {} };
  w.start = oc::defaultStart(w.truth);
  return w;
}

/**
 * What the robot knew when: a second coverage model fed by its own neighbour sensor at the same poses
 * as the run's, inside the on_step callback. At a kBacktrack step it equals (up to covered / free,
 * which are both traversable) the model the planner just planned on.
 */
class Shadow
{
public:
  Shadow(const oc::GroundTruth& truth, const Tile& start) : model_(oc::makeModel(truth)), sensor_(truth)
  {
    sense(start);
  }

  void onStep(const oc::OnlineCoverage&, const oc::CoverageStep& s)
  {
    if (s.type == oc::StepType::kBacktrack)
    {
      ++backtracks_;
      const auto& wps = s.backtrack->waypoints;
      for (std::size_t k = 0; k < wps.size(); ++k)
      {
        if (!model_.traversable(wps[k]))
          violation("waypoint (" + std::to_string(wps[k].i) + ", " + std::to_string(wps[k].j) + ") was " +
                    oc::toString(model_.state(wps[k])) + " when planned");
        if (k > 0 && !oc::segmentClear(model_, centre(wps[k - 1]), centre(wps[k]), oc::kRobotRadiusInTiles))
          violation("segment " + std::to_string(k) + " was not clear when planned");
      }
    }
    if (s.type != oc::StepType::kComplete)
      sense(s.to);
  }

  const oc::CoverageModel& model() const { return model_; }
  std::size_t violations() const { return violations_; }
  const std::string& firstViolation() const { return first_; }
  std::size_t backtracks() const { return backtracks_; }

private:
  void sense(const Tile& t)
  {
    const Eigen::Vector2d c = model_.tileCenter(t);
    sensor_.sense(oc::Pose2D{ c.x(), c.y(), 0.0 }, model_);
  }
  void violation(const std::string& what)
  {
    if (violations_++ == 0)
      first_ = what;
  }

  oc::CoverageModel model_;
  oc::NeighbourSensor sensor_;
  std::size_t violations_ = 0;
  std::size_t backtracks_ = 0;
  std::string first_;
};

struct CheckedRun
{
  oc::RunRecord record;
  std::unique_ptr<Shadow> shadow;
};

CheckedRun runCoverage(const World& w, const std::string& planner_name, oc::Criterion criterion,
                       oc::Selection selection)
{
  CheckedRun out;
  out.shadow = std::make_unique<Shadow>(w.truth, w.start);
  auto planner = oc::makePlanner(planner_name);
  oc::NeighbourSensor sensor(w.truth);
  oc::SimulationOptions options;
  options.coverage.criterion = criterion;
  options.coverage.selection = selection;
  Shadow* shadow = out.shadow.get();
  options.on_step = [shadow](const oc::OnlineCoverage& e, const oc::CoverageStep& s) { shadow->onStep(e, s); };
  out.record = oc::simulateCoverage(w.truth, w.name, sensor, *planner, w.start, options);
  return out;
}

/// The whole path as OnlineCoverage::fullPath() builds it, from the record.
std::vector<Tile> fullPath(const oc::RunRecord& r)
{
  std::vector<Tile> path;
  auto append = [&](const std::vector<Tile>& part) {
    for (const Tile& t : part)
      if (path.empty() || path.back() != t)
        path.push_back(t);
  };
  for (std::size_t k = 0; k < r.regions.size(); ++k)
  {
    append(r.regions[k].tiles);
    if (k < r.backtracks.size())
      append(r.backtracks[k].waypoints);
  }
  return path;
}

/// Every property of a finished run that does not depend on the planner's choices.
void checkRun(const World& w, const CheckedRun& run, const std::string& label)
{
  SCOPED_TRACE(label);
  const oc::RunRecord& r = run.record;
  const oc::CoverageMetrics& m = r.metrics;
  // Complete coverage of the reachable tiles.
  EXPECT_EQ(m.coverage_rate, 1.0);
  EXPECT_GT(m.reachable_tiles, 0u);
  EXPECT_EQ(m.covered_tiles, m.reachable_tiles);
  EXPECT_EQ(m.unreachable_points, 0u);
  EXPECT_EQ(r.start, w.start);
  EXPECT_EQ(r.cols, w.truth.cols);
  EXPECT_EQ(r.rows, w.truth.rows);

  // Regions: 4-neighbour moves between ground-truth free tiles. Every tile is covered once: a region
  // after the first starts on its backtracking point, a tile an earlier region covered.
  ASSERT_FALSE(r.regions.empty());
  EXPECT_EQ(r.regions.front().start, w.start);
  std::vector<std::uint8_t> seen(w.truth.free.size(), 0);
  std::size_t tiles = 0;
  double bm_length = 0.0;
  for (std::size_t k = 0; k < r.regions.size(); ++k)
  {
    const oc::Region& g = r.regions[k];
    EXPECT_EQ(g.index, static_cast<int>(k) + 1);
    ASSERT_FALSE(g.tiles.empty());
    EXPECT_EQ(g.tiles.front(), g.start);
    EXPECT_EQ(g.tiles.back(), g.end);
    for (std::size_t n = 0; n < g.tiles.size(); ++n)
    {
      const Tile& t = g.tiles[n];
      ASSERT_TRUE(w.truth.isFree(t)) << "region " << g.index << " tile " << n;
      auto& s = seen[static_cast<std::size_t>(t.j) * w.truth.cols + t.i];
      if (n == 0 && k > 0)
      {
        EXPECT_EQ(s, 1) << "region " << g.index << " starts on a tile no earlier region covered";
      }
      else
      {
        EXPECT_EQ(s, 0) << "tile (" << t.i << ", " << t.j << ") covered twice";
      }
      s = 1;
      if (n > 0)
      {
        const Tile& p = g.tiles[n - 1];
        EXPECT_EQ(std::abs(t.i - p.i) + std::abs(t.j - p.j), 1) << "region " << g.index << " step " << n;
      }
    }
    tiles += g.tiles.size();
    bm_length += static_cast<double>(g.tiles.size() - 1);
  }
  EXPECT_EQ(tiles - (r.regions.size() - 1), m.covered_tiles);

  // Backtracks join E_k to S_{k+1} along disc-clear segments of the final model.
  ASSERT_EQ(r.backtracks.size() + 1, r.regions.size());
  double bt_length = 0.0;
  std::size_t expanded = 0, peak = 0, fallbacks = 0;
  for (std::size_t k = 0; k < r.backtracks.size(); ++k)
  {
    const oc::Backtrack& b = r.backtracks[k];
    EXPECT_EQ(b.from, r.regions[k].end) << "backtrack " << k;
    EXPECT_EQ(b.to, r.regions[k + 1].start) << "backtrack " << k;
    ASSERT_FALSE(b.waypoints.empty());
    EXPECT_EQ(b.waypoints.front(), b.from);
    EXPECT_EQ(b.waypoints.back(), b.to);
    for (std::size_t n = 1; n < b.waypoints.size(); ++n)
      EXPECT_TRUE(oc::segmentClear(run.shadow->model(), centre(b.waypoints[n - 1]), centre(b.waypoints[n]),
                                   oc::kRobotRadiusInTiles))
          << "backtrack " << k << " segment " << n;
    EXPECT_NEAR(b.length, oc::polylineLength(b.waypoints), 1e-9);
    bt_length += b.length;
    expanded += b.stats.expanded;
    peak = std::max(peak, b.stats.peak_held);
    fallbacks += b.fallback;
  }
  // Planners never used a tile that was unknown when they planned.
  EXPECT_EQ(run.shadow->violations(), 0u) << run.shadow->firstViolation();
  EXPECT_EQ(run.shadow->backtracks(), r.backtracks.size());

  // Metrics.
  EXPECT_EQ(m.regions, r.regions.size());
  EXPECT_EQ(m.backtracks, r.backtracks.size());
  EXPECT_DOUBLE_EQ(m.boustrophedon_length, bm_length);
  EXPECT_NEAR(m.backtracking_length, bt_length, 1e-9);
  EXPECT_NEAR(m.coverage_length, m.boustrophedon_length + m.backtracking_length, 1e-9);
  EXPECT_EQ(m.expanded, expanded);
  EXPECT_EQ(m.peak_held, peak);
  EXPECT_EQ(m.fallback_points, fallbacks);
  EXPECT_EQ(m.turns, oc::countTurns(fullPath(r)));
  EXPECT_GE(m.lowerBoundRatio(), 1.0);
}

using Param = std::tuple<std::string, oc::Criterion, oc::Selection>;

class FullCoverage : public testing::TestWithParam<Param>
{};

TEST_P(FullCoverage, EveryPlannerCoversEverythingTheSameWay)
{
  const auto& [source, criterion, selection] = GetParam();
  const auto world = loadWorld(source);
  if (!world)
    GTEST_SKIP() << source << " does not exist yet";
  std::map<std::string, CheckedRun> runs;
  for (const std::string& name : oc::allPlannerNames())
  {
    runs[name] = runCoverage(*world, name, criterion, selection);
    checkRun(*world, runs[name], name);
    EXPECT_EQ(runs[name].record.planner, name);
    EXPECT_EQ(runs[name].record.criterion, criterion);
    EXPECT_EQ(runs[name].record.selection, selection);
  }
  // Boustrophedon regions do not depend on the planner with this sensor (it senses only where the
  // robot stops, and every planner reaches the same targets).
  const oc::RunRecord& ref = runs.at("AStar").record;
  for (const auto& [name, run] : runs)
  {
    ASSERT_EQ(run.record.regions.size(), ref.regions.size()) << name;
    for (std::size_t k = 0; k < ref.regions.size(); ++k)
      ASSERT_EQ(run.record.regions[k].tiles, ref.regions[k].tiles) << name << " region " << k + 1;
    EXPECT_DOUBLE_EQ(run.record.metrics.boustrophedon_length, ref.metrics.boustrophedon_length) << name;
  }
  // A* and D* Lite are both optimal on the same queries.
  const oc::RunRecord& dstar = runs.at("DStarLite").record;
  EXPECT_NEAR(dstar.metrics.coverage_length, ref.metrics.coverage_length, 1e-6);
  for (std::size_t k = 0; k < ref.backtracks.size(); ++k)
    EXPECT_NEAR(dstar.backtracks[k].length, ref.backtracks[k].length, 1e-6) << "backtrack " << k;
  // Smoothing an A* path never makes it longer.
  const oc::RunRecord& spt = runs.at("AStarSPT").record;
  for (std::size_t k = 0; k < ref.backtracks.size(); ++k)
    EXPECT_LE(spt.backtracks[k].length, ref.backtracks[k].length + 1e-9) << "backtrack " << k;
  EXPECT_LE(spt.metrics.coverage_length, ref.metrics.coverage_length + 1e-9);
}

std::string paramName(const testing::TestParamInfo<Param>& info)
{
  std::string n = std::get<0>(info.param);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c)))
      c = '_';
  return n + "_" + oc::toString(std::get<1>(info.param)) + "_" + oc::toString(std::get<2>(info.param));
}

INSTANTIATE_TEST_SUITE_P(PackageMaps, FullCoverage,
                         testing::Combine(testing::Values("map1", "map2", "map3", "map4", "map5", "map6", "map7",
                                                          "map8"),
                                          testing::Values(oc::Criterion::kEq2, oc::Criterion::kEq5),
                                          testing::Values(oc::Selection::kEuclidean, oc::Selection::kGeodesic)),
                         paramName);
INSTANTIATE_TEST_SUITE_P(GeneratedBuildings, FullCoverage,
                         testing::Combine(testing::Values("rooms:1", "rooms:2", "rooms:3"),
                                          testing::Values(oc::Criterion::kEq2, oc::Criterion::kEq5),
                                          testing::Values(oc::Selection::kEuclidean, oc::Selection::kGeodesic)),
                         paramName);

// ---------------------------------------------------------------- determinism

/// The run's JSON without its wall-clock fields.
nlohmann::json withoutTimes(nlohmann::json j)
{
  if (j.is_object())
  {
    for (const char* key : { "seconds", "planner_seconds", "total_seconds" })
      j.erase(key);
    for (auto& [key, value] : j.items())
      value = withoutTimes(value);
  }
  else if (j.is_array())
    for (auto& value : j)
      value = withoutTimes(value);
  return j;
}

TEST(Determinism, TwoRunsGiveTheSameJsonApartFromTimes)
{
  std::vector<std::string> sources{ "rooms:7" };
  if (fs::exists(std::string(MAPS_DIR) + "/map2.yaml"))
    sources.push_back("map2");
  for (const auto& source : sources)
  {
    const auto world = loadWorld(source);
    ASSERT_TRUE(world.has_value());
    for (const std::string& name : oc::allPlannerNames())
    {
      const auto a = runCoverage(*world, name, oc::Criterion::kEq5, oc::Selection::kEuclidean);
      const auto b = runCoverage(*world, name, oc::Criterion::kEq5, oc::Selection::kEuclidean);
      const auto ja = withoutTimes(nlohmann::json::parse(oc::runsToJson({ a.record })));
      const auto jb = withoutTimes(nlohmann::json::parse(oc::runsToJson({ b.record })));
      EXPECT_EQ(ja, jb) << source << " " << name;
      // The times are there, and were removed only for the comparison.
      const auto full = nlohmann::json::parse(oc::runsToJson({ a.record }));
      EXPECT_TRUE(full[0]["metrics"].contains("total_seconds"));
      EXPECT_FALSE(ja[0]["metrics"].contains("total_seconds"));
    }
  }
}

// ---------------------------------------------------------------- smaller worlds

TEST(GeneratedRooms, DeterministicAndValidated)
{
  const auto a = oc::generateRooms(60, 50, 9), b = oc::generateRooms(60, 50, 9), c = oc::generateRooms(60, 50, 10);
  EXPECT_EQ(a.free, b.free);
  EXPECT_NE(a.free, c.free);
  EXPECT_EQ(a.cols, 60);
  EXPECT_EQ(a.rows, 50);
  EXPECT_DOUBLE_EQ(a.tile_size, 0.2);
  for (int i = 0; i < 60; ++i)
  {
    EXPECT_FALSE(a.isFree({ i, 0 }));
    EXPECT_FALSE(a.isFree({ i, 49 }));
  }
  EXPECT_THROW(oc::generateRooms(7, 50, 1), oc::MapLoadError);
  EXPECT_THROW(oc::generateRooms(50, 7, 1), oc::MapLoadError);
  EXPECT_THROW(oc::generateRooms(50, 50, 1, 5), oc::MapLoadError);
}

// map_generator.h: rooms "joined by doorways 2-4 tiles wide in every inner wall". A building whose last
// row or column of rooms is narrow (30 = 24 + 6, 100 = 4 * 24 + 4 tiles) gets no doorway into that
// room, so free tiles are sealed off from the rest.
TEST(GeneratedRooms, EveryFreeTileIsReachable)
{
  for (const int size : { 60, 30, 100 })
    for (std::uint32_t seed = 1; seed <= 3; ++seed)
    {
      const auto gt = oc::generateRooms(size, size, seed);
      const auto reach = oc::reachableFrom(gt, oc::defaultStart(gt));
      std::size_t free = 0, reachable = 0;
      for (std::size_t k = 0; k < gt.free.size(); ++k)
      {
        free += gt.free[k] != 0;
        reachable += reach[k] != 0;
      }
      EXPECT_EQ(reachable, free) << size << " x " << size << " seed " << seed << ": " << free - reachable
                                 << " free tiles are sealed off";
    }
}

TEST(SmallWorlds, ClosedRoomsCoverOnlyTheStartRoom)
{
  const auto truth = oc::groundTruthFromAscii({
      "###########",  //
      "#....#....#",  //
      "#....#....#",  //
      "#.S..#....#",  //
      "###########",  //
  });
  const Tile s = oc::findMark({ "###########", "#....#....#", "#....#....#", "#.S..#....#", "###########" }, 'S');
  auto planner = oc::makePlanner("TWPS");
  oc::NeighbourSensor sensor(truth);
  const auto run = oc::simulateCoverage(truth, "closed", sensor, *planner, s);
  EXPECT_EQ(run.metrics.reachable_tiles, 12u);
  EXPECT_EQ(run.metrics.covered_tiles, 12u);
  EXPECT_EQ(run.metrics.coverage_rate, 1.0);
}

TEST(SmallWorlds, BadStartThrows)
{
  const auto truth = oc::groundTruthFromAscii({ "####", "#..#", "####" });
  auto planner = oc::makePlanner("AStar");
  oc::NeighbourSensor sensor(truth);
  EXPECT_THROW(oc::simulateCoverage(truth, "m", sensor, *planner, { 0, 0 }), std::invalid_argument);
  EXPECT_THROW(oc::simulateCoverage(truth, "m", sensor, *planner, { 9, 9 }), std::invalid_argument);
  EXPECT_NO_THROW(oc::simulateCoverage(truth, "m", sensor, *planner, { 1, 1 }));
}

TEST(SmallWorlds, PackageTestMapsAreCoveredCompletely)
{
  int ran = 0;
  for (const char* name :
       { "empty_room", "u_trap", "corridor_1tile", "diagonal_gap", "two_rooms_closed", "rgb_room", "grey_alpha_room" })
  {
    const std::string path = std::string(MAPS_DIR) + "/test/" + name + ".yaml";
    if (!fs::exists(path))
      continue;
    ++ran;
    World w{ path, oc::loadGroundTruth(path, 0.1), {} };
    w.start = oc::defaultStart(w.truth);
    for (const std::string& planner : oc::allPlannerNames())
      checkRun(w, runCoverage(w, planner, oc::Criterion::kEq5, oc::Selection::kEuclidean),
               std::string(name) + " " + planner);
  }
  if (ran == 0)
    GTEST_SKIP() << "no test maps in " << MAPS_DIR << "/test";
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
