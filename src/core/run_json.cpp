// Runs as JSON (coverage_bench --json, the nodelet's run.json): writing, and reading with one error per mismatch.
#include <online_coverage/core/run.h>

#include <online_coverage/core/limits.h>
#include <online_coverage/core/run_state.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace online_coverage
{
using nlohmann::json;

namespace
{
json tileJson(const Tile& t) { return json::array({ t.i, t.j }); }

json regionJson(const Region& g)
{
  json tiles = json::array();
  for (const Tile& t : g.tiles)
    tiles.push_back(tileJson(t));
  return {
    { "index", g.index }, { "start", tileJson(g.start) }, { "end", tileJson(g.end) }, { "tiles", std::move(tiles) }
  };
}

json backtrackJson(const Backtrack& b, const RunRecord& r)
{
  json wps = json::array();
  for (const Tile& t : b.waypoints)
    wps.push_back(
        json::array({ r.grid_origin.x() + (t.i + 0.5) * r.tile_size, r.grid_origin.y() + (t.j + 0.5) * r.tile_size }));
  return { { "from", tileJson(b.from) },   { "to", tileJson(b.to) },         { "waypoints", std::move(wps) },
           { "length", b.length },         { "expanded", b.stats.expanded }, { "peak_held", b.stats.peak_held },
           { "seconds", b.stats.seconds }, { "fallback", b.fallback } };
}

/// The run's JSON object without "regions" and "backtracks" (writeRunJson streams those).
json runJson(const RunRecord& r)
{
  const CoverageMetrics& m = r.metrics;
  json metrics = { { "coverage_length", m.coverage_length },
                   { "boustrophedon_length", m.boustrophedon_length },
                   { "backtracking_length", m.backtracking_length },
                   { "regions", m.regions },
                   { "backtracks", m.backtracks },
                   { "covered_tiles", m.covered_tiles },
                   { "reachable_tiles", m.reachable_tiles },
                   { "coverage_rate", m.coverage_rate },
                   { "lower_bound_ratio", m.lowerBoundRatio() },
                   { "expanded", m.expanded },
                   { "peak_held", m.peak_held },
                   { "planner_seconds", m.planner_seconds },
                   { "total_seconds", m.total_seconds },
                   { "turns", m.turns },
                   { "fallback_points", m.fallback_points },
                   { "unreachable_points", m.unreachable_points },
                   { "unreachable_tiles", m.unreachable_tiles },
                   { "selection_expanded", m.selection_expanded },
                   { "skipped_readings", m.skipped_readings } };
  json out = { { "map", r.map },
               { "planner", r.planner },
               { "sensor", r.sensor },
               { "criterion", toString(r.criterion) },
               { "selection", toString(r.selection) },
               { "robot_radius", r.robot_radius },
               { "tile_size", r.tile_size },
               { "grid_origin", json::array({ r.grid_origin.x(), r.grid_origin.y() }) },
               { "grid_size", json::array({ r.cols, r.rows }) },
               { "start", tileJson(r.start) },
               { "metrics", std::move(metrics) } };
  if (r.strategy != Strategy::kPaper)
    out["strategy"] = toString(r.strategy);
  if (!r.tile_states.empty())
    out["tile_states"] = { { "encoding", "rle" }, { "runs", encodeTileRuns(r.tile_states) } };
  return out;
}

/// A JSON value as T, strictly: integers must be JSON integers within T's range (a double such as 2.5 or
/// 1e300 is an error, never a truncating cast), floating point any finite number. Empty on a mismatch.
template <typename T>
std::optional<T> strictValue(const json& v)
{
  if constexpr (std::is_same_v<T, bool>)
  {
    if (v.is_boolean())
      return v.get<bool>();
    return std::nullopt;
  }
  else if constexpr (std::is_integral_v<T>)
  {
    if (v.is_number_unsigned())
    {
      const auto u = v.get<std::uint64_t>();
      if (u <= static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
        return static_cast<T>(u);
    }
    else if (v.is_number_integer())
    {
      const auto i = v.get<std::int64_t>();
      if (std::is_signed_v<T> && i >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
          i <= static_cast<std::int64_t>(std::numeric_limits<T>::max()))
        return static_cast<T>(i);
    }
    return std::nullopt;
  }
  else if constexpr (std::is_floating_point_v<T>)
  {
    if (v.is_number() && std::isfinite(v.get<double>()))
      return static_cast<T>(v.get<double>());
    return std::nullopt;
  }
  else
  {
    if (v.is_string())
      return v.get<std::string>();
    return std::nullopt;
  }
}

template <typename T>
const char* typeName()
{
  if constexpr (std::is_same_v<T, bool>)
    return "a boolean";
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>)
    return "a non-negative integer";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else if constexpr (std::is_floating_point_v<T>)
    return "a finite number";
  else
    return "a string";
}

std::string shortDump(const json& v)
{
  const std::string d = v.dump();
  return d.size() > 40 ? d.substr(0, 40) + "..." : d;
}

template <typename T>
T field(const json& j, const char* key, const std::string& where)
{
  if (!j.is_object() || !j.contains(key))
    throw std::runtime_error(where + ": missing field '" + key + "'");
  const json& v = j.at(key);
  if (auto t = strictValue<T>(v))
    return *t;
  throw std::runtime_error(where + ": field '" + key + "' must be " + typeName<T>() + ", not " + shortDump(v));
}

/// An optional field: the default when it is absent, an error when it has the wrong type.
template <typename T>
T optionalField(const json& j, const char* key, const T& fallback, const std::string& where)
{
  if (!j.contains(key))
    return fallback;
  return field<T>(j, key, where);
}

const json& member(const json& j, const char* key, const std::string& where, bool array)
{
  if (!j.is_object() || !j.contains(key))
    throw std::runtime_error(where + ": missing field '" + key + "'");
  const json& v = j.at(key);
  if (array ? !v.is_array() : !v.is_object())
    throw std::runtime_error(where + ": field '" + key + "' must be " + (array ? "an array" : "an object"));
  return v;
}

/// A [column, row] pair within the run's grid.
Tile tileFrom(const json& j, const std::string& what, int cols, int rows)
{
  if (!j.is_array() || j.size() != 2)
    throw std::runtime_error(what + " must be [column, row]");
  const auto i = strictValue<int>(j[0]), r = strictValue<int>(j[1]);
  if (!i || !r)
    throw std::runtime_error(what + " must be [column, row] of integers, not " + shortDump(j));
  if (*i < 0 || *r < 0 || *i >= cols || *r >= rows)
    throw std::runtime_error(what + " " + shortDump(j) + " lies outside the " + std::to_string(cols) + " x " +
                             std::to_string(rows) + " grid");
  return { *i, *r };
}

double finiteAt(const json& a, std::size_t k, const std::string& what)
{
  if (!a.is_array() || k >= a.size())
    throw std::runtime_error(what + " is too short");
  if (auto v = strictValue<double>(a[k]))
    return *v;
  throw std::runtime_error(what + " must hold finite numbers, not " + shortDump(a[k]));
}

/// The optional "tile_states" of a run: {"encoding": "rle", "runs": [state, count, ...]}.
std::vector<TileState> tileStatesFrom(const json& t, std::size_t tiles, const std::string& where)
{
  const std::string w = where + ": tile_states";
  if (!t.is_object() || t.value("encoding", std::string()) != "rle" || !t.contains("runs") || !t.at("runs").is_array())
    throw std::runtime_error(w + " must be {\"encoding\": \"rle\", \"runs\": [state, count, ...]}");
  std::vector<std::uint64_t> runs;
  for (const json& v : t.at("runs"))
  {
    if (!v.is_number_unsigned())
      throw std::runtime_error(w + ": runs must hold non-negative integers");
    runs.push_back(v.get<std::uint64_t>());
  }
  return decodeTileRuns(runs, tiles, w);
}

RunRecord runFrom(const json& j, const std::string& where)
{
  if (!j.is_object())
    throw std::runtime_error(where + ": a run must be a JSON object");
  RunRecord r;
  r.map = field<std::string>(j, "map", where);
  r.planner = field<std::string>(j, "planner", where);
  r.sensor = optionalField<std::string>(j, "sensor", "neighbours", where);
  const auto crit = parseCriterion(field<std::string>(j, "criterion", where));
  if (!crit)
    throw std::runtime_error(where + ": criterion must be eq2 or eq5");
  r.criterion = *crit;
  const auto sel = parseSelection(optionalField<std::string>(j, "selection", "euclidean", where));
  if (!sel)
    throw std::runtime_error(where + ": selection must be euclidean or geodesic");
  r.selection = *sel;
  const auto strategy = parseStrategy(optionalField<std::string>(j, "strategy", "paper", where));
  if (!strategy)
    throw std::runtime_error(where + ": strategy must be paper or adaptive");
  r.strategy = *strategy;
  r.robot_radius = field<double>(j, "robot_radius", where);
  r.tile_size = field<double>(j, "tile_size", where);
  if (!(r.robot_radius > 0.0) || !(r.tile_size > 0.0))
    throw std::runtime_error(where + ": robot_radius and tile_size must be positive");
  const json& origin = member(j, "grid_origin", where, true);
  const json& size = member(j, "grid_size", where, true);
  if (origin.size() != 2 || size.size() != 2)
    throw std::runtime_error(where + ": grid_origin must be [x, y] and grid_size [columns, rows]");
  r.grid_origin = { finiteAt(origin, 0, where + ": grid_origin"), finiteAt(origin, 1, where + ": grid_origin") };
  const auto cols = strictValue<int>(size[0]), rows = strictValue<int>(size[1]);
  if (!cols || !rows || *cols <= 0 || *rows <= 0)
    throw std::runtime_error(where + ": grid_size must be two positive integers, not " + shortDump(size));
  if (static_cast<std::uint64_t>(*cols) * static_cast<std::uint64_t>(*rows) > loadLimits().max_tiles)
    throw std::runtime_error(where + ": grid_size " + std::to_string(*cols) + " x " + std::to_string(*rows) +
                             " is more tiles than the limit of " + std::to_string(loadLimits().max_tiles));
  r.cols = *cols;
  r.rows = *rows;
  r.start = tileFrom(member(j, "start", where, true), where + ": start", r.cols, r.rows);
  for (const json& g : member(j, "regions", where, true))
  {
    Region region;
    region.index = field<int>(g, "index", where + ": region");
    region.start = tileFrom(member(g, "start", where, true), where + ": region start", r.cols, r.rows);
    region.end = tileFrom(member(g, "end", where, true), where + ": region end", r.cols, r.rows);
    for (const json& t : member(g, "tiles", where, true))
      region.tiles.push_back(tileFrom(t, where + ": region tile", r.cols, r.rows));
    r.regions.push_back(std::move(region));
  }
  for (const json& b : member(j, "backtracks", where, true))
  {
    Backtrack bt;
    bt.from = tileFrom(member(b, "from", where, true), where + ": backtrack from", r.cols, r.rows);
    bt.to = tileFrom(member(b, "to", where, true), where + ": backtrack to", r.cols, r.rows);
    for (const json& p : member(b, "waypoints", where, true))
    {
      if (!p.is_array() || p.size() != 2)
        throw std::runtime_error(where + ": a waypoint must be [x, y]");
      // Tile of the waypoint, range-checked on the doubles before the cast.
      const auto i =
          floorToInt((finiteAt(p, 0, where + ": waypoint") - r.grid_origin.x()) / r.tile_size, 0, r.cols - 1);
      const auto k =
          floorToInt((finiteAt(p, 1, where + ": waypoint") - r.grid_origin.y()) / r.tile_size, 0, r.rows - 1);
      if (!i || !k)
        throw std::runtime_error(where + ": waypoint " + shortDump(p) + " lies outside the grid");
      bt.waypoints.push_back({ *i, *k });
    }
    bt.length = field<double>(b, "length", where);
    bt.stats.expanded = optionalField<std::size_t>(b, "expanded", 0, where);
    bt.stats.peak_held = optionalField<std::size_t>(b, "peak_held", 0, where);
    bt.stats.seconds = optionalField<double>(b, "seconds", 0.0, where);
    bt.fallback = optionalField<bool>(b, "fallback", false, where);
    r.backtracks.push_back(std::move(bt));
  }
  const json& metrics = member(j, "metrics", where, false);
  const std::string mw = where + ": metrics";
  CoverageMetrics& m = r.metrics;
  m.coverage_length = field<double>(metrics, "coverage_length", mw);
  m.boustrophedon_length = optionalField<double>(metrics, "boustrophedon_length", 0.0, mw);
  m.backtracking_length = optionalField<double>(metrics, "backtracking_length", 0.0, mw);
  m.regions = optionalField<std::size_t>(metrics, "regions", r.regions.size(), mw);
  m.backtracks = optionalField<std::size_t>(metrics, "backtracks", r.backtracks.size(), mw);
  m.covered_tiles = optionalField<std::size_t>(metrics, "covered_tiles", 0, mw);
  m.reachable_tiles = optionalField<std::size_t>(metrics, "reachable_tiles", 0, mw);
  m.coverage_rate = optionalField<double>(metrics, "coverage_rate", 0.0, mw);
  m.expanded = optionalField<std::size_t>(metrics, "expanded", 0, mw);
  m.peak_held = optionalField<std::size_t>(metrics, "peak_held", 0, mw);
  m.planner_seconds = optionalField<double>(metrics, "planner_seconds", 0.0, mw);
  m.total_seconds = optionalField<double>(metrics, "total_seconds", 0.0, mw);
  m.turns = optionalField<std::size_t>(metrics, "turns", 0, mw);
  m.fallback_points = optionalField<std::size_t>(metrics, "fallback_points", 0, mw);
  m.unreachable_points = optionalField<std::size_t>(metrics, "unreachable_points", 0, mw);
  m.unreachable_tiles = optionalField<std::size_t>(metrics, "unreachable_tiles", 0, mw);
  m.selection_expanded = optionalField<std::size_t>(metrics, "selection_expanded", 0, mw);
  m.skipped_readings = optionalField<std::size_t>(metrics, "skipped_readings", 0, mw);
  if (j.contains("tile_states"))
    r.tile_states = tileStatesFrom(j.at("tile_states"), static_cast<std::size_t>(r.cols) * r.rows, where);
  return r;
}

}  // namespace

void writeRunJson(std::ostream& out, const RunRecord& r)
{
  // The object without its two long lists, then the lists one element a line: the JSON of one region or
  // backtrack at a time is all that is built (a tree of the whole run costs ~100 bytes per tile).
  std::string head = runJson(r).dump();
  head.pop_back();  // the closing brace; the object has fields, so a comma follows
  out << head << ",\n\"regions\": [";
  for (std::size_t k = 0; k < r.regions.size(); ++k)
    out << (k ? ",\n " : "\n ") << regionJson(r.regions[k]);
  out << "],\n\"backtracks\": [";
  for (std::size_t k = 0; k < r.backtracks.size(); ++k)
    out << (k ? ",\n " : "\n ") << backtrackJson(r.backtracks[k], r);
  out << "]}";
}

namespace
{
void writeRuns(std::ostream& out, const std::vector<RunRecord>& runs)
{
  out << "[";
  for (std::size_t k = 0; k < runs.size(); ++k)
  {
    out << (k ? ",\n" : "\n");
    writeRunJson(out, runs[k]);
  }
  out << "\n]";
}
}  // namespace

std::string runsToJson(const std::vector<RunRecord>& runs)
{
  std::ostringstream out;
  writeRuns(out, runs);
  return out.str();
}

void writeRunsJson(const std::string& path, const std::vector<RunRecord>& runs)
{
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error(path + ": cannot open for writing");
  writeRuns(f, runs);
  f << '\n';
  f.flush();
  if (!f)
    throw std::runtime_error(path + ": write failed");
}

std::vector<RunRecord> readRunsJson(const std::string& path)
{
  std::string why;
  const auto bytes = regularFileSize(path, why);
  if (!bytes)
    throw std::runtime_error(path + ": " + why);
  if (*bytes > loadLimits().max_json_bytes)
    throw std::runtime_error(path + ": " + std::to_string(*bytes) + " bytes is more than a run JSON may have (" +
                             std::to_string(loadLimits().max_json_bytes) + ")");
  std::ifstream f(path);
  if (!f)
    throw std::runtime_error(path + ": cannot open");
  json j;
  try
  {
    j = json::parse(f);
  }
  catch (const json::exception& e)
  {
    throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
  }
  std::vector<RunRecord> runs;
  if (j.is_array())
  {
    for (std::size_t k = 0; k < j.size(); ++k)
      runs.push_back(runFrom(j[k], path + " run " + std::to_string(k)));
  }
  else
    runs.push_back(runFrom(j, path));
  return runs;
}

}  // namespace online_coverage
