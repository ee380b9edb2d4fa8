#include <online_coverage/core/run_state.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace online_coverage
{
using nlohmann::json;
namespace fs = std::filesystem;

namespace
{
/// The largest grid a state may describe: guards the allocation against a corrupted size [tiles].
constexpr std::uint64_t kMaxTiles = 100'000'000;
constexpr const char* kTempInfix = ".tmp.";
constexpr const char* kOctomapPrefix = "octomap-";
constexpr const char* kOctomapSuffix = ".bt";

std::string num(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string tileText(const Tile& t) { return "(" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")"; }

bool isValidState(unsigned value) { return std::strcmp(toString(static_cast<TileState>(value)), "invalid") != 0; }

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
  if (s.octomap.empty())
    out["octomap"] = nullptr;
  else
    out["octomap"] = { { "file", s.octomap }, { "bytes", s.octomap_bytes }, { "checksum", s.octomap_checksum } };
  return out;
}

// ---- reading, with one clear error per mismatch ----

[[noreturn]] void bad(const std::string& where, const std::string& what) { throw RunStateError(where + ": " + what); }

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

RunState payloadFrom(const json& j, const std::string& where)
{
  RunState s;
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

  s.start = tileIn(member(j, "start", where), where, "start", s.cols, s.rows);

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

  const json& regions = member(j, "regions", where);
  if (!regions.is_array())
    bad(where, "regions must be an array");
  for (std::size_t k = 0; k < regions.size(); ++k)
  {
    const std::string rw = where + ": region " + std::to_string(k);
    const json& g = regions[k];
    Region r;
    r.index = get<int>(g, "index", rw);
    r.start = tileIn(member(g, "start", rw), rw, "start", s.cols, s.rows);
    r.end = tileIn(member(g, "end", rw), rw, "end", s.cols, s.rows);
    const json& first = member(g, "first", rw);
    if (g.contains("tiles"))
      r.tiles = flatTilesFrom(g.at("tiles"), rw, "tiles", s.cols, s.rows);
    else if (!first.is_null())
    {
      Tile t = tileIn(first, rw, "first", s.cols, s.rows);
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
        if (t.i < 0 || t.j < 0 || t.i >= s.cols || t.j >= s.rows)
          bad(rw, "moves leave the tile grid at " + tileText(t));
        r.tiles.push_back(t);
      }
    }
    p.regions.push_back(std::move(r));
  }
  if (p.regions.empty())
    bad(where, "regions: a state holds at least one region (S_1)");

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
    bad(where, std::to_string(p.regions.size()) + " regions and " + std::to_string(p.backtracks.size()) +
                   " backtracks do not alternate (a run has one backtrack fewer than regions, or as many when complete)");

  s.metrics = metricsFrom(member(j, "metrics", where), where + ": metrics");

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
  return s;
}

std::string readAll(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw RunStateError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad())
    throw RunStateError(path + ": read failed");
  return text;
}

bool isTempName(const std::string& name, const std::string& base)
{
  return name.rfind(base + kTempInfix, 0) == 0;
}

}  // namespace

std::string contentChecksum(const std::string& bytes)
{
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : bytes)
  {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::uint64_t> encodeTileRuns(const std::vector<TileState>& tiles)
{
  std::vector<std::uint64_t> runs;
  for (std::size_t k = 0; k < tiles.size();)
  {
    std::size_t e = k + 1;
    while (e < tiles.size() && tiles[e] == tiles[k])
      ++e;
    runs.push_back(static_cast<std::uint8_t>(tiles[k]));
    runs.push_back(e - k);
    k = e;
  }
  return runs;
}

std::vector<TileState> decodeTileRuns(const std::vector<std::uint64_t>& runs, std::size_t expected,
                                      const std::string& where)
{
  if (runs.size() % 2 != 0)
    bad(where, "runs must hold pairs [state, count]");
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < runs.size(); k += 2)
  {
    if (runs[k] > 255 || !isValidState(static_cast<unsigned>(runs[k])))
      bad(where, "run " + std::to_string(k / 2) + " has tile state " + std::to_string(runs[k]) +
                     ", not a tile state of this build");
    if (runs[k + 1] == 0)
      bad(where, "run " + std::to_string(k / 2) + " has a count of 0");
    if (runs[k + 1] > expected || total + runs[k + 1] > expected)
      bad(where, "the runs hold more tiles than the " + std::to_string(expected) + " of the grid");
    total += runs[k + 1];
  }
  if (total != expected)
    bad(where, "the runs hold " + std::to_string(total) + " tiles, the grid " + std::to_string(expected));
  std::vector<TileState> tiles;
  tiles.reserve(expected);
  for (std::size_t k = 0; k < runs.size(); k += 2)
    tiles.insert(tiles.end(), static_cast<std::size_t>(runs[k + 1]), static_cast<TileState>(runs[k]));
  return tiles;
}

RunState captureRunState(const OnlineCoverage& engine, const CoverageModel& model, const std::string& map,
                         const std::string& frame, const std::string& sensor, double robot_radius, const Tile& start,
                         const CoverageMetrics& metrics)
{
  RunState s;
  s.map = map;
  s.frame = frame;
  s.planner = engine.planner().name();
  s.sensor = sensor;
  s.criterion = engine.options().criterion;
  s.selection = engine.options().selection;
  s.fallback = engine.options().fallback;
  s.robot_radius = robot_radius;
  s.cols = model.cols();
  s.rows = model.rows();
  s.origin = model.origin();
  s.tile_size = model.tileSize();
  s.tiles.resize(model.size());
  for (std::size_t k = 0; k < model.size(); ++k)
    s.tiles[k] = model.stateAt(static_cast<int>(k));
  s.start = start;
  s.progress = engine.progress();
  s.metrics = metrics;
  return s;
}

CoverageModel modelFromRunState(const RunState& s)
{
  CoverageModel model(s.cols, s.rows, s.origin, s.tile_size);
  if (s.tiles.size() != model.size())
    throw RunStateError("run state: " + std::to_string(s.tiles.size()) + " tile states for a grid of " +
                        std::to_string(model.size()) + " tiles");
  for (std::size_t k = 0; k < s.tiles.size(); ++k)
    if (s.tiles[k] != TileState::kUnknown)
      model.setState(model.tileAt(static_cast<int>(k)), s.tiles[k]);
  return model;
}

RunRecord runRecordFromState(const RunState& s)
{
  RunRecord r;
  r.map = s.map;
  r.planner = s.planner;
  r.sensor = s.sensor;
  r.criterion = s.criterion;
  r.selection = s.selection;
  r.robot_radius = s.robot_radius;
  r.tile_size = s.tile_size;
  r.grid_origin = s.origin;
  r.cols = s.cols;
  r.rows = s.rows;
  r.start = s.start;
  r.regions = s.progress.regions;
  r.backtracks = s.progress.backtracks;
  r.metrics = s.metrics;
  r.tile_states = s.tiles;
  return r;
}

void checkRunStateFits(const RunState& s, const RunStateGrid& g, const std::string& where)
{
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({ 1.0, std::abs(a), std::abs(b) }); };
  if (s.cols != g.cols || s.rows != g.rows)
    bad(where, "the saved grid has " + std::to_string(s.cols) + " x " + std::to_string(s.rows) +
                   " tiles, the parameters give " + std::to_string(g.cols) + " x " + std::to_string(g.rows) +
                   " (~grid_size, ~robot_radius)");
  if (!near(s.tile_size, g.tile_size))
    bad(where, "the saved tile side is " + num(s.tile_size) + " m, the parameters give " + num(g.tile_size) +
                   " m (2 x ~robot_radius)");
  if (!near(s.origin.x(), g.origin.x()) || !near(s.origin.y(), g.origin.y()))
    bad(where, "the saved grid origin is (" + num(s.origin.x()) + ", " + num(s.origin.y()) +
                   "), the parameters give (" + num(g.origin.x()) + ", " + num(g.origin.y()) + ") (~grid_origin)");
  if (!g.frame.empty() && s.frame != g.frame)
    bad(where, "the state is in frame '" + s.frame + "', the parameters use '" + g.frame + "' (~map_frame)");
}

std::string runStateToJson(const RunState& s)
{
  const std::string payload = payloadJson(s).dump();
  // One line per top-level field; the payload stays compact (a 1000 x 1000 grid would be mostly whitespace).
  return std::string("{\n\"format\": ") + json(kRunStateFormat).dump() + ",\n\"version\": " +
         std::to_string(kRunStateVersion) + ",\n\"checksum\": " + json(contentChecksum(payload)).dump() +
         ",\n\"state\": " + payload + "\n}\n";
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

void writeFileAtomic(const std::string& path, const std::string& bytes)
{
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = path + kTempInfix + "XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0)
    throw RunStateError(path + ": cannot create a temporary file in " + folder.string() + " (" +
                        std::strerror(errno) + ")");
  const std::string temp(name.data());
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw RunStateError(path + ": " + what + " (" + std::strerror(err) + "); the previous file is intact");
  };
  std::size_t done = 0;
  while (done < bytes.size())
  {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0)
    {
      if (errno == EINTR)
        continue;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0)
    fail("chmod failed");
  if (::fsync(fd) != 0)
    fail("fsync failed");
  if (::close(fd) != 0)
  {
    const int err = errno;
    ::unlink(temp.c_str());
    throw RunStateError(path + ": close failed (" + std::string(std::strerror(err)) + ")");
  }
  if (::rename(temp.c_str(), path.c_str()) != 0)
  {
    const int err = errno;
    ::unlink(temp.c_str());
    throw RunStateError(path + ": rename failed (" + std::string(std::strerror(err)) + "); the previous file is intact");
  }
  // The rename itself is durable only once the folder is synced.
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0)
  {
    ::fsync(dfd);
    ::close(dfd);
  }
}

RunStateFiles saveRunState(const std::string& folder, const RunState& state, const std::string* octomap)
{
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw RunStateError(folder + ": cannot create the state folder (" + ec.message() + ")");
  // Temporary files of a save that was killed: never a state, safe to drop.
  for (const auto& e : fs::directory_iterator(folder, ec))
  {
    const std::string name = e.path().filename().string();
    if (isTempName(name, kRunStateManifest) ||
        (name.rfind(kOctomapPrefix, 0) == 0 && name.find(std::string(kOctomapSuffix) + kTempInfix) != std::string::npos))
      fs::remove(e.path(), ec);
  }
  RunState s = state;
  RunStateFiles files;
  files.manifest = (fs::path(folder) / kRunStateManifest).string();
  if (octomap)
  {
    s.octomap_checksum = contentChecksum(*octomap);
    s.octomap_bytes = octomap->size();
    s.octomap = kOctomapPrefix + s.octomap_checksum.substr(s.octomap_checksum.find(':') + 1) + kOctomapSuffix;
    files.octomap = (fs::path(folder) / s.octomap).string();
    writeFileAtomic(files.octomap, *octomap);
  }
  else
  {
    s.octomap.clear();
    s.octomap_bytes = 0;
    s.octomap_checksum.clear();
  }
  const std::string text = runStateToJson(s);
  writeFileAtomic(files.manifest, text);
  files.bytes = text.size() + s.octomap_bytes;
  // Older OctoMaps: the manifest just written no longer refers to them.
  for (const auto& e : fs::directory_iterator(folder, ec))
  {
    const std::string name = e.path().filename().string();
    if (name != s.octomap && name.rfind(kOctomapPrefix, 0) == 0 && name.size() > std::strlen(kOctomapSuffix) &&
        name.compare(name.size() - std::strlen(kOctomapSuffix), std::string::npos, kOctomapSuffix) == 0)
      fs::remove(e.path(), ec);
  }
  return files;
}

LoadedRunState loadRunState(const std::string& path)
{
  LoadedRunState out;
  std::error_code ec;
  out.manifest = fs::is_directory(path, ec) ? (fs::path(path) / kRunStateManifest).string() : path;
  if (!fs::is_regular_file(out.manifest, ec))
    throw RunStateError(out.manifest + ": no such run state file");
  out.state = runStateFromJson(readAll(out.manifest), out.manifest);
  if (!out.state.octomap.empty())
  {
    out.octomap = (fs::path(out.manifest).parent_path() / out.state.octomap).string();
    if (!fs::is_regular_file(out.octomap, ec))
      throw RunStateError(out.manifest + ": its OctoMap " + out.octomap + " is missing");
    const std::string bytes = readAll(out.octomap);
    if (bytes.size() != out.state.octomap_bytes)
      throw RunStateError(out.octomap + ": " + std::to_string(bytes.size()) + " bytes, " + out.manifest + " says " +
                          std::to_string(out.state.octomap_bytes) + " (truncated?)");
    const std::string sum = contentChecksum(bytes);
    if (sum != out.state.octomap_checksum)
      throw RunStateError(out.octomap + ": corrupted: checksum " + sum + ", " + out.manifest + " says " +
                          out.state.octomap_checksum);
  }
  return out;
}

}  // namespace online_coverage
