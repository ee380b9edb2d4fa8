// Run states as JSON (state.json): writing the payload, and reading it back with one clear error per mismatch.
#include <online_coverage/core/run_state.h>

#include "run_state_detail.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace online_coverage
{
using nlohmann::json;
using run_state_detail::bad;
using run_state_detail::kMaxTiles;
using run_state_detail::num;

namespace
{
std::string tileText(const Tile& t) { return "(" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")"; }

json tileJson(const Tile& t) { return json::array({ t.i, t.j }); }

// Region tiles are consecutive 4-neighbours (boustrophedon moves): one letter per move.
constexpr char kMoveLetters[4] = { 'N', 'S', 'E', 'W' };

std::optional<std::string> movesOf(const std::vector<Tile>& tiles)
{
  std::string moves;
  moves.reserve(tiles.size());
  for (std::size_t k = 1; k < tiles.size(); ++k)
  {
    const Tile d{ tiles[k].i - tiles[k - 1].i, tiles[k].j - tiles[k - 1].j };
    bool found = false;
    for (std::size_t m = 0; m < kBoustrophedonOrder.size(); ++m)
      if (kBoustrophedonOrder[m] == d)
      {
        moves.push_back(kMoveLetters[m]);
        found = true;
      }
    if (!found)
      return std::nullopt;
  }
  return moves;
}

json flatTiles(const std::vector<Tile>& tiles)
{
  json out = json::array();
  for (const Tile& t : tiles)
  {
    out.push_back(t.i);
    out.push_back(t.j);
  }
  return out;
}

json metricsJson(const CoverageMetrics& m)
{
  return { { "coverage_length", m.coverage_length },
           { "boustrophedon_length", m.boustrophedon_length },
           { "backtracking_length", m.backtracking_length },
           { "regions", m.regions },
           { "backtracks", m.backtracks },
           { "covered_tiles", m.covered_tiles },
           { "reachable_tiles", m.reachable_tiles },
           { "coverage_rate", m.coverage_rate },
           { "expanded", m.expanded },
           { "peak_held", m.peak_held },
           { "planner_seconds", m.planner_seconds },
           { "total_seconds", m.total_seconds },
           { "turns", m.turns },
           { "fallback_points", m.fallback_points },
           { "unreachable_points", m.unreachable_points },
           { "selection_expanded", m.selection_expanded },
           { "skipped_readings", m.skipped_readings } };
}

json payloadJson(const RunState& s)
{
  const OnlineCoverage::Progress& p = s.progress;
  json regions = json::array();
  for (const Region& r : p.regions)
  {
    json g = { { "index", r.index }, { "start", tileJson(r.start) }, { "end", tileJson(r.end) } };
    if (r.tiles.empty())
      g["first"] = nullptr;
    else
      g["first"] = tileJson(r.tiles.front());
    if (auto moves = movesOf(r.tiles))
      g["moves"] = *moves;
    else
      g["tiles"] = flatTiles(r.tiles);
    regions.push_back(std::move(g));
  }
  json backtracks = json::array();
  for (const Backtrack& b : p.backtracks)
    backtracks.push_back({ { "from", tileJson(b.from) },
                           { "to", tileJson(b.to) },
                           { "waypoints", flatTiles(b.waypoints) },
                           { "length", b.length },
                           { "expanded", b.stats.expanded },
                           { "peak_held", b.stats.peak_held },
                           { "seconds", b.stats.seconds },
                           { "fallback", b.fallback } });
  json engine = { { "robot", tileJson(p.robot) },
                  { "heading", p.heading },
                  { "complete", p.complete },
                  { "boustrophedon_steps", p.boustrophedon_steps },
                  { "fallback_points", p.fallback_points },
                  { "unreachable_points", p.unreachable_points },
                  { "detection_work", p.detection_work },
                  { "selection_expanded", p.selection_expanded } };
  json out = { { "map", s.map },
               { "frame", s.frame },
               { "planner", s.planner },
               { "sensor", s.sensor },
               { "criterion", toString(s.criterion) },
               { "selection", toString(s.selection) },
               { "fallback", s.fallback },
               { "robot_radius", s.robot_radius },
               { "grid",
                 { { "size", json::array({ s.cols, s.rows }) },
                   { "origin", json::array({ s.origin.x(), s.origin.y() }) },
                   { "tile_size", s.tile_size } } },
               { "tiles", { { "encoding", "rle" }, { "runs", encodeTileRuns(s.tiles) } } },
               { "start", tileJson(s.start) },
               { "engine", std::move(engine) },
               { "regions", std::move(regions) },
               { "backtracks", std::move(backtracks) },
               { "metrics", metricsJson(s.metrics) } };
  if (s.robot_pose)
    out["robot_pose"] = json::array({ s.robot_pose->x, s.robot_pose->y, s.robot_pose->yaw });
  else
    out["robot_pose"] = nullptr;
  if (!s.execution.empty())  // only when an executor learnt something: a state without it keeps its bytes
    out["execution"] = run_state_detail::executionJson(s.execution);
  if (s.octomap.empty())
    out["octomap"] = nullptr;
  else
    out["octomap"] = { { "file", s.octomap }, { "bytes", s.octomap_bytes }, { "checksum", s.octomap_checksum } };
  return out;
}

// ---- reading, with one clear error per mismatch ----

const json& member(const json& j, const char* key, const std::string& where)
{
  if (!j.is_object())
    bad(where, "expected a JSON object");
  const auto it = j.find(key);
  if (it == j.end())
    bad(where, std::string("missing field '") + key + "'");
  return *it;
}

template <typename T>
T get(const json& j, const char* key, const std::string& where)
{
  const json& v = member(j, key, where);
  if constexpr (std::is_same_v<T, bool>)
  {
    if (!v.is_boolean())
      bad(where, std::string("field '") + key + "' must be true or false");
    return v.get<bool>();
  }
  else if constexpr (std::is_same_v<T, std::string>)
  {
    if (!v.is_string())
      bad(where, std::string("field '") + key + "' must be a string");
    return v.get<std::string>();
  }
  else if constexpr (std::is_floating_point_v<T>)
  {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      bad(where, std::string("field '") + key + "' must be a finite number");
    return v.get<T>();
  }
  else if constexpr (std::is_unsigned_v<T>)
  {
    if (!v.is_number_unsigned())
      bad(where, std::string("field '") + key + "' must be a non-negative integer");
    return v.get<T>();
  }
  else
  {
    if (!v.is_number_integer() || v.get<long long>() < std::numeric_limits<int>::min() ||
        v.get<long long>() > std::numeric_limits<int>::max())
      bad(where, std::string("field '") + key + "' must be an integer");
    return v.get<T>();
  }
}

Tile tileFrom(const json& v, const std::string& where, const std::string& what)
{
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer())
    bad(where, what + " must be [column, row]");
  const long long i = v[0].get<long long>(), j = v[1].get<long long>();
  if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max() ||
      j < std::numeric_limits<int>::min() || j > std::numeric_limits<int>::max())
    bad(where, what + " is out of range");
  return { static_cast<int>(i), static_cast<int>(j) };
}

Tile tileIn(const json& v, const std::string& where, const std::string& what, int cols, int rows)
{
  const Tile t = tileFrom(v, where, what);
  if (t.i < 0 || t.j < 0 || t.i >= cols || t.j >= rows)
    bad(where, what + " " + tileText(t) + " lies outside the " + std::to_string(cols) + " x " + std::to_string(rows) +
                   " tile grid");
  return t;
}

std::vector<Tile> flatTilesFrom(const json& v, const std::string& where, const std::string& what, int cols, int rows)
{
  if (!v.is_array() || v.size() % 2 != 0)
    bad(where, what + " must be a flat array [i0, j0, i1, j1, ...]");
  std::vector<Tile> out;
  out.reserve(v.size() / 2);
  for (std::size_t k = 0; k < v.size(); k += 2)
    out.push_back(tileIn(json::array({ v[k], v[k + 1] }), where, what, cols, rows));
  return out;
}

CoverageMetrics metricsFrom(const json& m, const std::string& w)
{
  CoverageMetrics out;
  out.coverage_length = get<double>(m, "coverage_length", w);
  out.boustrophedon_length = get<double>(m, "boustrophedon_length", w);
  out.backtracking_length = get<double>(m, "backtracking_length", w);
  out.regions = get<std::size_t>(m, "regions", w);
  out.backtracks = get<std::size_t>(m, "backtracks", w);
  out.covered_tiles = get<std::size_t>(m, "covered_tiles", w);
  out.reachable_tiles = get<std::size_t>(m, "reachable_tiles", w);
  out.coverage_rate = get<double>(m, "coverage_rate", w);
  out.expanded = get<std::size_t>(m, "expanded", w);
  out.peak_held = get<std::size_t>(m, "peak_held", w);
  out.planner_seconds = get<double>(m, "planner_seconds", w);
  out.total_seconds = get<double>(m, "total_seconds", w);
  out.turns = get<std::size_t>(m, "turns", w);
  out.fallback_points = get<std::size_t>(m, "fallback_points", w);
  out.unreachable_points = get<std::size_t>(m, "unreachable_points", w);
  out.selection_expanded = get<std::size_t>(m, "selection_expanded", w);
  out.skipped_readings = get<std::size_t>(m, "skipped_readings", w);
  return out;
}

/// The run's identity: map, frame, planner, sensor, criterion, selection, fallback, robot radius.
void identityFrom(const json& j, const std::string& where, RunState& s)
{
  s.map = get<std::string>(j, "map", where);
  s.frame = get<std::string>(j, "frame", where);
  s.planner = get<std::string>(j, "planner", where);
  s.sensor = get<std::string>(j, "sensor", where);
  const std::string criterion = get<std::string>(j, "criterion", where);
  const auto c = parseCriterion(criterion);
  if (!c)
    bad(where, "criterion '" + criterion + "' is not eq2 or eq5");
  s.criterion = *c;
  const std::string selection = get<std::string>(j, "selection", where);
  const auto sel = parseSelection(selection);
  if (!sel)
    bad(where, "selection '" + selection + "' is not euclidean or geodesic");
  s.selection = *sel;
  s.fallback = get<bool>(j, "fallback", where);
  s.robot_radius = get<double>(j, "robot_radius", where);
  if (!(s.robot_radius > 0.0))
    bad(where, "robot_radius " + num(s.robot_radius) + " must be positive");
}

/// "grid": size, origin and tile size.
void gridFrom(const json& j, const std::string& where, RunState& s)
{
  const std::string gw = where + ": grid";
  const json& grid = member(j, "grid", where);
  const json& size = member(grid, "size", gw);
  const json& origin = member(grid, "origin", gw);
  if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer() ||
      size[0].get<long long>() <= 0 || size[1].get<long long>() <= 0 ||
      static_cast<std::uint64_t>(size[0].get<long long>()) * static_cast<std::uint64_t>(size[1].get<long long>()) >
          kMaxTiles)
    bad(gw, "size must be [columns, rows], both positive, at most " + std::to_string(kMaxTiles) + " tiles in all");
  if (!origin.is_array() || origin.size() != 2 || !origin[0].is_number() || !origin[1].is_number() ||
      !std::isfinite(origin[0].get<double>()) || !std::isfinite(origin[1].get<double>()))
    bad(gw, "origin must be [x, y] in metres");
  s.cols = size[0].get<int>();
  s.rows = size[1].get<int>();
  s.origin = { origin[0].get<double>(), origin[1].get<double>() };
  s.tile_size = get<double>(grid, "tile_size", gw);
  if (!(s.tile_size > 0.0))
    bad(gw, "tile_size " + num(s.tile_size) + " must be positive");
}

/// "tiles": the run-length encoded states of the grid's tiles.
void tileRunsFrom(const json& j, const std::string& where, RunState& s)
{
  const std::string tw = where + ": tiles";
  const json& tiles = member(j, "tiles", where);
  if (get<std::string>(tiles, "encoding", tw) != "rle")
    bad(tw, "encoding must be 'rle'");
  const json& runs = member(tiles, "runs", tw);
  if (!runs.is_array())
    bad(tw, "runs must be an array");
  std::vector<std::uint64_t> values;
  values.reserve(runs.size());
  for (const json& v : runs)
  {
    if (!v.is_number_unsigned())
      bad(tw, "runs must hold non-negative integers");
    values.push_back(v.get<std::uint64_t>());
  }
  s.tiles = decodeTileRuns(values, static_cast<std::size_t>(s.cols) * static_cast<std::size_t>(s.rows), tw);
}

/// "engine": the coverage engine's progress counters and the robot's tile.
void engineFrom(const json& j, const std::string& where, RunState& s)
{
  const std::string ew = where + ": engine";
  const json& engine = member(j, "engine", where);
  OnlineCoverage::Progress& p = s.progress;
  p.robot = tileIn(member(engine, "robot", ew), ew, "robot", s.cols, s.rows);
  p.heading = get<double>(engine, "heading", ew);
  p.complete = get<bool>(engine, "complete", ew);
  p.boustrophedon_steps = get<std::size_t>(engine, "boustrophedon_steps", ew);
  p.fallback_points = get<std::size_t>(engine, "fallback_points", ew);
  p.unreachable_points = get<std::size_t>(engine, "unreachable_points", ew);
  p.detection_work = get<std::size_t>(engine, "detection_work", ew);
  p.selection_expanded = get<std::size_t>(engine, "selection_expanded", ew);
}

/// One region: its tiles listed ("tiles") or as a first tile and moves ("first", "moves").
Region regionFrom(const json& g, const std::string& rw, int cols, int rows)
{
  Region r;
  r.index = get<int>(g, "index", rw);
  r.start = tileIn(member(g, "start", rw), rw, "start", cols, rows);
  r.end = tileIn(member(g, "end", rw), rw, "end", cols, rows);
  const json& first = member(g, "first", rw);
  if (g.contains("tiles"))
    r.tiles = flatTilesFrom(g.at("tiles"), rw, "tiles", cols, rows);
  else if (!first.is_null())
  {
    Tile t = tileIn(first, rw, "first", cols, rows);
    r.tiles.push_back(t);
    const std::string moves = get<std::string>(g, "moves", rw);
    r.tiles.reserve(moves.size() + 1);
    for (const char c : moves)
    {
      std::size_t m = 0;
      while (m < 4 && kMoveLetters[m] != c)
        ++m;
      if (m == 4)
        bad(rw, std::string("moves hold '") + c + "', not one of N, S, E, W");
      t = t + kBoustrophedonOrder[m];
      if (t.i < 0 || t.j < 0 || t.i >= cols || t.j >= rows)
        bad(rw, "moves leave the tile grid at " + tileText(t));
      r.tiles.push_back(t);
    }
  }
  return r;
}

/// "regions", at least one.
void regionsFrom(const json& j, const std::string& where, RunState& s)
{
  OnlineCoverage::Progress& p = s.progress;
  const json& regions = member(j, "regions", where);
  if (!regions.is_array())
    bad(where, "regions must be an array");
  for (std::size_t k = 0; k < regions.size(); ++k)
    p.regions.push_back(regionFrom(regions[k], where + ": region " + std::to_string(k), s.cols, s.rows));
  if (p.regions.empty())
    bad(where, "regions: a state holds at least one region (S_1)");
}

/// "backtracks": one fewer than the regions, or as many when the run is complete.
void backtracksFrom(const json& j, const std::string& where, RunState& s)
{
  OnlineCoverage::Progress& p = s.progress;
  const json& backtracks = member(j, "backtracks", where);
  if (!backtracks.is_array())
    bad(where, "backtracks must be an array");
  for (std::size_t k = 0; k < backtracks.size(); ++k)
  {
    const std::string bw = where + ": backtrack " + std::to_string(k);
    const json& b = backtracks[k];
    Backtrack bt;
    bt.from = tileIn(member(b, "from", bw), bw, "from", s.cols, s.rows);
    bt.to = tileIn(member(b, "to", bw), bw, "to", s.cols, s.rows);
    bt.waypoints = flatTilesFrom(member(b, "waypoints", bw), bw, "waypoints", s.cols, s.rows);
    bt.length = get<double>(b, "length", bw);
    bt.stats.expanded = get<std::size_t>(b, "expanded", bw);
    bt.stats.peak_held = get<std::size_t>(b, "peak_held", bw);
    bt.stats.seconds = get<double>(b, "seconds", bw);
    bt.fallback = get<bool>(b, "fallback", bw);
    p.backtracks.push_back(std::move(bt));
  }
  if (p.backtracks.size() + 1 < p.regions.size() || p.backtracks.size() > p.regions.size())
    bad(where,
        std::to_string(p.regions.size()) + " regions and " + std::to_string(p.backtracks.size()) +
            " backtracks do not alternate (a run has one backtrack fewer than regions, or as many when complete)");
}

/// The optional "robot_pose" and "octomap".
void poseAndOctomapFrom(const json& j, const std::string& where, RunState& s)
{
  const json& pose = member(j, "robot_pose", where);
  if (!pose.is_null())
  {
    if (!pose.is_array() || pose.size() != 3 || !pose[0].is_number() || !pose[1].is_number() || !pose[2].is_number())
      bad(where, "robot_pose must be [x, y, yaw] or null");
    s.robot_pose = Pose2D{ pose[0].get<double>(), pose[1].get<double>(), pose[2].get<double>() };
  }
  const json& octomap = member(j, "octomap", where);
  if (!octomap.is_null())
  {
    const std::string ow = where + ": octomap";
    s.octomap = get<std::string>(octomap, "file", ow);
    s.octomap_bytes = get<std::uint64_t>(octomap, "bytes", ow);
    s.octomap_checksum = get<std::string>(octomap, "checksum", ow);
    if (s.octomap.empty() || s.octomap.find('/') != std::string::npos || s.octomap == "." || s.octomap == "..")
      bad(ow, "file '" + s.octomap + "' must be a file name in the state's folder");
  }
}

RunState payloadFrom(const json& j, const std::string& where)
{
  RunState s;
  identityFrom(j, where, s);
  gridFrom(j, where, s);
  tileRunsFrom(j, where, s);
  s.start = tileIn(member(j, "start", where), where, "start", s.cols, s.rows);
  engineFrom(j, where, s);
  regionsFrom(j, where, s);
  backtracksFrom(j, where, s);
  s.metrics = metricsFrom(member(j, "metrics", where), where + ": metrics");
  poseAndOctomapFrom(j, where, s);
  if (const auto it = j.find("execution"); it != j.end() && !it->is_null())  // absent in older states: empty
    s.execution = run_state_detail::executionFrom(*it, s.cols, s.rows, where + ": execution");
  return s;
}

}  // namespace

std::string runStateToJson(const RunState& s)
{
  const std::string payload = payloadJson(s).dump();
  // One line per top-level field; the payload stays compact (a 1000 x 1000 grid would be mostly whitespace).
  return std::string("{\n\"format\": ") + json(kRunStateFormat).dump() +
         ",\n\"version\": " + std::to_string(kRunStateVersion) +
         ",\n\"checksum\": " + json(contentChecksum(payload)).dump() + ",\n\"state\": " + payload + "\n}\n";
}

RunState runStateFromJson(const std::string& text, const std::string& where)
{
  json j;
  try
  {
    j = json::parse(text);
  }
  catch (const json::parse_error& e)
  {
    bad(where, "truncated or not valid JSON (" + std::to_string(text.size()) + " bytes; " + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("format") || j.at("format") != kRunStateFormat)
    bad(where, std::string("not a run state (no \"format\": \"") + kRunStateFormat + "\")");
  const json& version = member(j, "version", where);
  if (!version.is_number_integer())
    bad(where, "field 'version' must be an integer");
  if (version.get<long long>() != kRunStateVersion)
    bad(where, "run state version " + version.dump() + ", this build reads version " +
                   std::to_string(kRunStateVersion) + " only");
  const std::string checksum = get<std::string>(j, "checksum", where);
  const json& state = member(j, "state", where);
  const std::string actual = contentChecksum(state.dump());
  if (actual != checksum)
    bad(where, "corrupted: the content's checksum is " + actual + ", the file says " + checksum);
  return payloadFrom(state, where);
}

}  // namespace online_coverage
