// The JSON form of coverage runs (runsToJson / writeRunsJson / readRunsJson) and countTurns.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace oc = online_coverage;
namespace fs = std::filesystem;
using nlohmann::json;
using oc::Tile;

namespace
{
/// A temporary directory for this suite's files.
class TempDir : public online_coverage::testing_support::TempDir
{
public:
  TempDir() : online_coverage::testing_support::TempDir("oc_run_json") {}
};

using online_coverage::testing_support::readText;

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream f(path);
  f << text;
}

/// A record with a distinct value in every field, so that a swapped or dropped field shows.
oc::RunRecord handMadeRecord()
{
  oc::RunRecord r;
  r.map = "/some/where/map9.yaml";
  r.planner = "TWPS";
  r.sensor = "neighbours";
  r.criterion = oc::Criterion::kEq2;
  r.selection = oc::Selection::kGeodesic;
  r.robot_radius = 0.15;
  r.tile_size = 0.3;
  r.grid_origin = Eigen::Vector2d(-1.25, 2.5);
  r.cols = 7;
  r.rows = 5;
  r.start = { 1, 2 };
  r.regions.push_back({ 1, { 1, 2 }, { 1, 4 }, { { 1, 2 }, { 1, 3 }, { 1, 4 } } });
  r.regions.push_back({ 2, { 3, 1 }, { 4, 1 }, { { 3, 1 }, { 4, 1 } } });
  oc::Backtrack b;
  b.from = { 1, 4 };
  b.to = { 3, 1 };
  b.waypoints = { { 1, 4 }, { 2, 3 }, { 3, 1 } };
  b.length = oc::polylineLength(b.waypoints);
  b.stats.expanded = 17;
  b.stats.peak_held = 9;
  b.stats.seconds = 0.00125;
  b.fallback = true;
  r.backtracks.push_back(b);
  oc::CoverageMetrics& m = r.metrics;
  m.boustrophedon_length = 3.0;
  m.backtracking_length = b.length;
  m.coverage_length = 3.0 + b.length;
  m.regions = 2;
  m.backtracks = 1;
  m.covered_tiles = 5;
  m.reachable_tiles = 6;
  m.coverage_rate = 5.0 / 6.0;
  m.expanded = 17;
  m.peak_held = 9;
  m.planner_seconds = 0.00125;
  m.total_seconds = 0.5;
  m.turns = 3;
  m.fallback_points = 1;
  m.unreachable_points = 2;
  m.selection_expanded = 11;
  return r;
}

void expectSameRecord(const oc::RunRecord& a, const oc::RunRecord& b)
{
  EXPECT_EQ(a.map, b.map);
  EXPECT_EQ(a.planner, b.planner);
  EXPECT_EQ(a.sensor, b.sensor);
  EXPECT_EQ(a.criterion, b.criterion);
  EXPECT_EQ(a.selection, b.selection);
  EXPECT_DOUBLE_EQ(a.robot_radius, b.robot_radius);
  EXPECT_DOUBLE_EQ(a.tile_size, b.tile_size);
  EXPECT_DOUBLE_EQ(a.grid_origin.x(), b.grid_origin.x());
  EXPECT_DOUBLE_EQ(a.grid_origin.y(), b.grid_origin.y());
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.start, b.start);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (std::size_t k = 0; k < a.regions.size(); ++k)
  {
    EXPECT_EQ(a.regions[k].index, b.regions[k].index);
    EXPECT_EQ(a.regions[k].start, b.regions[k].start);
    EXPECT_EQ(a.regions[k].end, b.regions[k].end);
    EXPECT_EQ(a.regions[k].tiles, b.regions[k].tiles);
  }
  ASSERT_EQ(a.backtracks.size(), b.backtracks.size());
  for (std::size_t k = 0; k < a.backtracks.size(); ++k)
  {
    EXPECT_EQ(a.backtracks[k].from, b.backtracks[k].from);
    EXPECT_EQ(a.backtracks[k].to, b.backtracks[k].to);
    EXPECT_EQ(a.backtracks[k].waypoints, b.backtracks[k].waypoints);
    EXPECT_DOUBLE_EQ(a.backtracks[k].length, b.backtracks[k].length);
    EXPECT_EQ(a.backtracks[k].stats.expanded, b.backtracks[k].stats.expanded);
    EXPECT_EQ(a.backtracks[k].stats.peak_held, b.backtracks[k].stats.peak_held);
    EXPECT_DOUBLE_EQ(a.backtracks[k].stats.seconds, b.backtracks[k].stats.seconds);
    EXPECT_EQ(a.backtracks[k].fallback, b.backtracks[k].fallback);
  }
  const oc::CoverageMetrics &m = a.metrics, &n = b.metrics;
  EXPECT_DOUBLE_EQ(m.coverage_length, n.coverage_length);
  EXPECT_DOUBLE_EQ(m.boustrophedon_length, n.boustrophedon_length);
  EXPECT_DOUBLE_EQ(m.backtracking_length, n.backtracking_length);
  EXPECT_EQ(m.regions, n.regions);
  EXPECT_EQ(m.backtracks, n.backtracks);
  EXPECT_EQ(m.covered_tiles, n.covered_tiles);
  EXPECT_EQ(m.reachable_tiles, n.reachable_tiles);
  EXPECT_DOUBLE_EQ(m.coverage_rate, n.coverage_rate);
  EXPECT_EQ(m.expanded, n.expanded);
  EXPECT_EQ(m.peak_held, n.peak_held);
  EXPECT_DOUBLE_EQ(m.planner_seconds, n.planner_seconds);
  EXPECT_DOUBLE_EQ(m.total_seconds, n.total_seconds);
  EXPECT_EQ(m.turns, n.turns);
  EXPECT_EQ(m.fallback_points, n.fallback_points);
  EXPECT_EQ(m.unreachable_points, n.unreachable_points);
  EXPECT_EQ(m.selection_expanded, n.selection_expanded);
}

template <typename F>
std::string runtimeErrorOf(F&& f)
{
  try
  {
    f();
  }
  catch (const std::runtime_error& e)
  {
    return e.what();
  }
  catch (const std::exception& e)
  {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO EXCEPTION";
}

class RunJson : public testing::Test
{
protected:
  /// Writes the hand-made record's JSON with `edit` applied and returns readRunsJson's error.
  template <typename Edit>
  std::string errorAfter(Edit edit)
  {
    json j = json::parse(oc::runsToJson({ handMadeRecord() }));
    edit(j[0]);
    const std::string path = dir_.file("edited.json");
    writeText(path, j.dump());
    return runtimeErrorOf([&] { oc::readRunsJson(path); });
  }
  TempDir dir_;
};

// ---------------------------------------------------------------- the schema

TEST_F(RunJson, FieldsFollowTheSchema)
{
  const oc::RunRecord r = handMadeRecord();
  const json all = json::parse(oc::runsToJson({ r }));
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 1u);
  const json& j = all[0];
  EXPECT_EQ(j.at("map"), "/some/where/map9.yaml");
  EXPECT_EQ(j.at("planner"), "TWPS");
  EXPECT_EQ(j.at("criterion"), "eq2");
  EXPECT_DOUBLE_EQ(j.at("robot_radius").get<double>(), 0.15);
  EXPECT_DOUBLE_EQ(j.at("tile_size").get<double>(), 0.3);
  EXPECT_EQ(j.at("grid_origin"), json::array({ -1.25, 2.5 }));
  EXPECT_EQ(j.at("grid_size"), json::array({ 7, 5 }));
  EXPECT_EQ(j.at("start"), json::array({ 1, 2 }));

  const json& regions = j.at("regions");
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_EQ(regions[0].at("index"), 1);
  EXPECT_EQ(regions[0].at("start"), json::array({ 1, 2 }));
  EXPECT_EQ(regions[0].at("end"), json::array({ 1, 4 }));
  EXPECT_EQ(regions[0].at("tiles"), json::parse("[[1,2],[1,3],[1,4]]"));
  EXPECT_EQ(regions[1].at("index"), 2);
  EXPECT_EQ(regions[1].at("tiles"), json::parse("[[3,1],[4,1]]"));

  const json& backtracks = j.at("backtracks");
  ASSERT_EQ(backtracks.size(), 1u);
  const json& b = backtracks[0];
  EXPECT_EQ(b.at("from"), json::array({ 1, 4 }));
  EXPECT_EQ(b.at("to"), json::array({ 3, 1 }));
  // Waypoints in metres at tile centres: origin + (index + 0.5) * tile size.
  const json& wps = b.at("waypoints");
  ASSERT_EQ(wps.size(), 3u);
  const double expected[3][2] = { { -1.25 + 1.5 * 0.3, 2.5 + 4.5 * 0.3 },
                                  { -1.25 + 2.5 * 0.3, 2.5 + 3.5 * 0.3 },
                                  { -1.25 + 3.5 * 0.3, 2.5 + 1.5 * 0.3 } };
  for (int k = 0; k < 3; ++k)
  {
    ASSERT_EQ(wps[k].size(), 2u);
    EXPECT_NEAR(wps[k][0].get<double>(), expected[k][0], 1e-12);
    EXPECT_NEAR(wps[k][1].get<double>(), expected[k][1], 1e-12);
  }
  EXPECT_DOUBLE_EQ(b.at("length").get<double>(), std::sqrt(2.0) + std::sqrt(5.0));
  EXPECT_EQ(b.at("expanded"), 17);
  EXPECT_EQ(b.at("peak_held"), 9);
  EXPECT_DOUBLE_EQ(b.at("seconds").get<double>(), 0.00125);

  const json& m = j.at("metrics");
  EXPECT_DOUBLE_EQ(m.at("coverage_length").get<double>(), 3.0 + std::sqrt(2.0) + std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(m.at("boustrophedon_length").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(m.at("backtracking_length").get<double>(), std::sqrt(2.0) + std::sqrt(5.0));
  EXPECT_EQ(m.at("regions"), 2);
  EXPECT_EQ(m.at("covered_tiles"), 5);
  EXPECT_EQ(m.at("reachable_tiles"), 6);
  EXPECT_DOUBLE_EQ(m.at("coverage_rate").get<double>(), 5.0 / 6.0);
  EXPECT_EQ(m.at("expanded"), 17);
  EXPECT_EQ(m.at("peak_held"), 9);
  EXPECT_DOUBLE_EQ(m.at("planner_seconds").get<double>(), 0.00125);
  EXPECT_DOUBLE_EQ(m.at("total_seconds").get<double>(), 0.5);
  EXPECT_EQ(m.at("turns"), 3);
  EXPECT_EQ(m.at("fallback_points"), 1);
}

TEST_F(RunJson, EmptyListIsAnEmptyArray)
{
  EXPECT_EQ(json::parse(oc::runsToJson({})), json::array());
  const std::string path = dir_.file("empty.json");
  oc::writeRunsJson(path, {});
  EXPECT_TRUE(oc::readRunsJson(path).empty());
}

TEST_F(RunJson, WriteReadRoundTrip)
{
  oc::RunRecord second = handMadeRecord();
  second.planner = "AStar";
  second.criterion = oc::Criterion::kEq5;
  second.selection = oc::Selection::kEuclidean;
  second.grid_origin = Eigen::Vector2d(0.0, 0.0);
  second.backtracks[0].fallback = false;
  const std::string path = dir_.file("runs.json");
  oc::writeRunsJson(path, { handMadeRecord(), second });
  EXPECT_EQ(json::parse(readText(path)), json::parse(oc::runsToJson({ handMadeRecord(), second })));
  const auto back = oc::readRunsJson(path);
  ASSERT_EQ(back.size(), 2u);
  expectSameRecord(back[0], handMadeRecord());
  expectSameRecord(back[1], second);
  // Written again, the text is the same.
  const std::string again = dir_.file("again.json");
  oc::writeRunsJson(again, back);
  EXPECT_EQ(readText(again), readText(path));
}

TEST_F(RunJson, ASingleObjectIsAcceptedAndOptionalFieldsDefault)
{
  json j = json::parse(oc::runsToJson({ handMadeRecord() }))[0];
  j.erase("selection");
  j.erase("sensor");
  const std::string path = dir_.file("single.json");
  writeText(path, j.dump(2));
  const auto runs = oc::readRunsJson(path);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].planner, "TWPS");
  EXPECT_EQ(runs[0].selection, oc::Selection::kEuclidean);
  EXPECT_EQ(runs[0].sensor, "neighbours");
}

TEST_F(RunJson, ARealRunRoundTripsAndItsWaypointsSitAtTileCentres)
{
  const auto truth = oc::groundTruthFromAscii(
      {
          "##########",  //
          "#....#...#",  //
          "#.##.#.#.#",  //
          "#.#......#",  //
          "#...##.#.#",  //
          "##########",  //
      },
      0.25);
  auto planner = oc::makePlanner("AStarSPT");
  oc::NeighbourSensor sensor(truth);
  const oc::RunRecord run = oc::simulateCoverage(truth, "ascii", sensor, *planner, { 4, 2 });
  ASSERT_GE(run.backtracks.size(), 1u);
  EXPECT_EQ(run.metrics.coverage_rate, 1.0);
  const json j = json::parse(oc::runsToJson({ run }))[0];
  const double ox = run.grid_origin.x(), oy = run.grid_origin.y(), s = run.tile_size;
  EXPECT_DOUBLE_EQ(s, 0.25);
  EXPECT_DOUBLE_EQ(j.at("robot_radius").get<double>(), 0.125);
  ASSERT_EQ(j.at("backtracks").size(), run.backtracks.size());
  for (std::size_t k = 0; k < run.backtracks.size(); ++k)
  {
    const json& b = j.at("backtracks")[k];
    const json& wps = b.at("waypoints");
    ASSERT_GE(wps.size(), 2u);
    const Tile from{ b.at("from")[0].get<int>(), b.at("from")[1].get<int>() };
    const Tile to{ b.at("to")[0].get<int>(), b.at("to")[1].get<int>() };
    EXPECT_NEAR(wps.front()[0].get<double>(), ox + (from.i + 0.5) * s, 1e-12);
    EXPECT_NEAR(wps.front()[1].get<double>(), oy + (from.j + 0.5) * s, 1e-12);
    EXPECT_NEAR(wps.back()[0].get<double>(), ox + (to.i + 0.5) * s, 1e-12);
    EXPECT_NEAR(wps.back()[1].get<double>(), oy + (to.j + 0.5) * s, 1e-12);
    for (const json& p : wps)
    {
      const double fi = (p[0].get<double>() - ox) / s - 0.5, fj = (p[1].get<double>() - oy) / s - 0.5;
      EXPECT_NEAR(fi, std::round(fi), 1e-9);
      EXPECT_NEAR(fj, std::round(fj), 1e-9);
    }
    EXPECT_EQ(from, run.backtracks[k].from);
    EXPECT_EQ(to, run.backtracks[k].to);
  }
  const std::string path = dir_.file("real.json");
  oc::writeRunsJson(path, { run });
  const auto back = oc::readRunsJson(path);
  ASSERT_EQ(back.size(), 1u);
  expectSameRecord(back[0], run);
}

// ---------------------------------------------------------------- errors

TEST_F(RunJson, MissingFileNamesIt)
{
  const std::string path = dir_.file("no/such/file.json");
  const std::string msg = runtimeErrorOf([&] { oc::readRunsJson(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST_F(RunJson, InvalidJsonNamesTheFile)
{
  for (const std::string text : { "[{", "not json", "", "[1, 2,]" })
  {
    const std::string path = dir_.file("invalid.json");
    writeText(path, text);
    const std::string msg = runtimeErrorOf([&] { oc::readRunsJson(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << "'" << text << "': " << msg;
  }
}

TEST_F(RunJson, MissingFieldIsNamed)
{
  for (const std::string key : { "map", "planner", "criterion", "robot_radius", "tile_size", "grid_origin", "grid_size",
                                 "start", "regions", "backtracks", "metrics" })
  {
    const std::string msg = errorAfter([&](json& j) { j.erase(key); });
    EXPECT_NE(msg.find(dir_.file("edited.json")), std::string::npos) << key << ": " << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << key << ": " << msg;
  }
  for (const std::string key : { "index", "start", "end", "tiles" })
  {
    const std::string msg = errorAfter([&](json& j) { j["regions"][0].erase(key); });
    EXPECT_NE(msg.find(key), std::string::npos) << "region " << key << ": " << msg;
  }
  for (const std::string key : { "from", "to", "waypoints", "length" })
  {
    const std::string msg = errorAfter([&](json& j) { j["backtracks"][0].erase(key); });
    EXPECT_NE(msg.find(key), std::string::npos) << "backtrack " << key << ": " << msg;
  }
  const std::string msg = errorAfter([&](json& j) { j["metrics"].erase("coverage_length"); });
  EXPECT_NE(msg.find("coverage_length"), std::string::npos) << msg;
}

TEST_F(RunJson, WrongValuesAreRejected)
{
  EXPECT_NE(errorAfter([](json& j) { j["robot_radius"] = "abc"; }).find("robot_radius"), std::string::npos);
  EXPECT_NE(errorAfter([](json& j) { j["criterion"] = "eq7"; }).find("criterion"), std::string::npos);
  EXPECT_NE(errorAfter([](json& j) { j["start"] = json::array({ 1 }); }).find("start"), std::string::npos);
  EXPECT_NE(errorAfter([](json& j) { j["grid_size"] = json::array({ 0, 5 }); }), "NO EXCEPTION");
  EXPECT_NE(errorAfter([](json& j) { j["backtracks"][0]["waypoints"][1] = json::array({ 1.0 }); }), "NO EXCEPTION");
  EXPECT_NE(errorAfter([](json& j) { j = json::array({ 1, 2 }); }), "NO EXCEPTION");
}

TEST_F(RunJson, UnwritablePathIsNamed)
{
  const std::string path = dir_.file("missing_folder/out.json");
  const std::string msg = runtimeErrorOf([&] { oc::writeRunsJson(path, { handMadeRecord() }); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

// ---------------------------------------------------------------- countTurns

TEST(CountTurns, HandMadePolylines)
{
  using P = std::vector<Tile>;
  EXPECT_EQ(oc::countTurns(P{}), 0u);
  EXPECT_EQ(oc::countTurns(P{ { 3, 3 } }), 0u);
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 0 } }), 0u);
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 0 }, { 2, 0 }, { 3, 0 } }), 0u);            // straight
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 2, 0 }, { 3, 0 } }), 0u);                      // collinear, uneven steps
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 1 }, { 3, 3 } }), 0u);                      // diagonal, collinear
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 0 }, { 1, 1 } }), 1u);                      // L
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 0 }, { 0, 0 } }), 1u);                      // U-turn on the spot
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 1 }, { 2, 1 } }), 1u);                      // diagonal then east
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 0, 0 }, { 1, 0 }, { 1, 0 }, { 2, 0 } }), 0u);  // repeats ignored
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 1, 0 }, { 1, 0 }, { 1, 1 } }), 1u);            // a repeat at the corner
  // Boustrophedon lanes: up, right, down, right, up: four turns.
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 0, 1 }, { 0, 2 }, { 1, 2 }, { 1, 1 }, { 1, 0 }, { 2, 0 }, { 2, 1 } }), 4u);
  // A square loop: three corners, back at the start.
  EXPECT_EQ(oc::countTurns(P{ { 0, 0 }, { 2, 0 }, { 2, 2 }, { 0, 2 }, { 0, 0 } }), 3u);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
