#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <stdexcept>

namespace online_coverage
{
using nlohmann::json;

CoverageMetrics computeMetrics(const OnlineCoverage& engine, const CoverageModel& model,
                               const std::vector<std::uint8_t>& reach, double total_seconds)
{
  CoverageMetrics m;
  m.boustrophedon_length = static_cast<double>(engine.boustrophedonSteps());
  for (const Backtrack& bt : engine.backtracks())
  {
    m.backtracking_length += bt.length;
    m.expanded += bt.stats.expanded;
    m.peak_held = std::max(m.peak_held, bt.stats.peak_held);
    m.planner_seconds += bt.stats.seconds;
  }
  m.coverage_length = m.boustrophedon_length + m.backtracking_length;
  m.regions = engine.regions().size();
  m.backtracks = engine.backtracks().size();
  m.covered_tiles = model.count(TileState::kCovered);
  std::size_t covered_reachable = 0;
  for (std::size_t k = 0; k < reach.size() && k < model.size(); ++k)
  {
    if (!reach[k])
      continue;
    ++m.reachable_tiles;
    if (model.stateAt(static_cast<int>(k)) == TileState::kCovered)
      ++covered_reachable;
    else if (model.stateAt(static_cast<int>(k)) == TileState::kUnreachable)
      ++m.unreachable_tiles;
  }
  m.coverage_rate = m.reachable_tiles ? static_cast<double>(covered_reachable) / m.reachable_tiles : 0.0;
  m.total_seconds = total_seconds;
  m.turns = countTurns(engine.fullPath());
  m.fallback_points = engine.fallbackPoints();
  m.unreachable_points = engine.unreachablePoints();
  m.selection_expanded = engine.selectionExpanded();
  return m;
}

CoverageMetrics computeMetrics(const OnlineCoverage& engine, const CoverageModel& model, const GroundTruth& truth,
                               const Tile& start, double total_seconds)
{
  return computeMetrics(engine, model, reachableFrom(truth, start), total_seconds);
}

std::vector<std::uint8_t> knownReachable(const CoverageModel& model, const Tile& start)
{
  std::vector<std::uint8_t> seen(model.size(), 0);
  if (!model.traversable(start))
    return seen;
  std::vector<Tile> stack{ start };
  seen[model.index(start)] = 1;
  while (!stack.empty())
  {
    const Tile t = stack.back();
    stack.pop_back();
    for (const Tile& d : kBoustrophedonOrder)
    {
      const Tile n = t + d;
      // Unreachable tiles are sensed free: they count as reachable (and are reported), as do tiles behind them.
      const TileState s = model.state(n);
      if ((!isTraversable(s) && s != TileState::kUnreachable) || seen[model.index(n)])
        continue;
      seen[model.index(n)] = 1;
      stack.push_back(n);
    }
  }
  return seen;
}

RunRecord makeRunRecord(const OnlineCoverage& engine, const CoverageModel& model, const std::string& map_name,
                        const std::string& sensor, double robot_radius, const Tile& start)
{
  RunRecord r;
  r.map = map_name;
  r.planner = engine.planner().name();
  r.sensor = sensor;
  r.criterion = engine.options().criterion;
  r.selection = engine.options().selection;
  r.tile_size = model.tileSize();
  r.robot_radius = robot_radius;
  r.grid_origin = model.origin();
  r.cols = model.cols();
  r.rows = model.rows();
  r.start = start;
  r.regions = engine.regions();
  r.backtracks = engine.backtracks();
  return r;
}

RunRecord simulateCoverage(const GroundTruth& truth, const std::string& map_name, Sensor& sensor,
                           BacktrackingPlanner& planner, const Tile& start, const SimulationOptions& options)
{
  if (!truth.isFree(start))
    throw std::invalid_argument(map_name + ": start tile (" + std::to_string(start.i) + ", " + std::to_string(start.j) +
                                ") is " + (truth.contains(start) ? "an obstacle" : "outside the map"));
  const auto t0 = std::chrono::steady_clock::now();
  CoverageModel model = makeModel(truth);
  OnlineCoverage engine(model, planner, options.coverage);
  auto poseAt = [&](const Tile& t, double heading) {
    const Eigen::Vector2d c = model.tileCenter(t);
    return Pose2D{ c.x(), c.y(), heading };
  };
  std::size_t skipped = sensor.sense(poseAt(start, 0.0), model).skipped_readings;
  engine.start(start);
  // Each step covers a tile or backtracks next to a free one, so a run ends within 2 steps per tile.
  const std::size_t max_steps = 2 * model.size() + 2;
  std::size_t steps = 0;
  while (true)
  {
    const CoverageStep s = engine.step();
    if (options.on_step)
      options.on_step(engine, s);
    if (s.type == StepType::kComplete)
      break;
    skipped += sensor.sense(poseAt(s.to, s.heading), model).skipped_readings;
    if (++steps > max_steps)
      throw std::logic_error(map_name + ": coverage did not finish within " + std::to_string(max_steps) + " steps");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.on_finish)
    options.on_finish(engine, model);

  RunRecord r = makeRunRecord(engine, model, map_name, sensor.name(), truth.tile_size / 2.0, start);
  r.metrics = computeMetrics(engine, model, truth, start, seconds);
  r.metrics.skipped_readings = skipped;
  return r;
}

namespace
{
json tileJson(const Tile& t) { return json::array({ t.i, t.j }); }

json runJson(const RunRecord& r)
{
  json regions = json::array();
  for (const Region& g : r.regions)
  {
    json tiles = json::array();
    for (const Tile& t : g.tiles)
      tiles.push_back(tileJson(t));
    regions.push_back({ { "index", g.index }, { "start", tileJson(g.start) }, { "end", tileJson(g.end) },
                        { "tiles", std::move(tiles) } });
  }
  json backtracks = json::array();
  for (const Backtrack& b : r.backtracks)
  {
    json wps = json::array();
    for (const Tile& t : b.waypoints)
      wps.push_back(json::array({ r.grid_origin.x() + (t.i + 0.5) * r.tile_size,
                                  r.grid_origin.y() + (t.j + 0.5) * r.tile_size }));
    backtracks.push_back({ { "from", tileJson(b.from) },
                           { "to", tileJson(b.to) },
                           { "waypoints", std::move(wps) },
                           { "length", b.length },
                           { "expanded", b.stats.expanded },
                           { "peak_held", b.stats.peak_held },
                           { "seconds", b.stats.seconds },
                           { "fallback", b.fallback } });
  }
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
           { "regions", std::move(regions) },
           { "backtracks", std::move(backtracks) },
           { "metrics", std::move(metrics) } };
  if (!r.tile_states.empty())
    out["tile_states"] = { { "encoding", "rle" }, { "runs", encodeTileRuns(r.tile_states) } };
  return out;
}

Tile tileFrom(const json& j, const std::string& what)
{
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
    throw std::runtime_error(what + " must be [column, row]");
  return { j[0].get<int>(), j[1].get<int>() };
}

template <typename T>
T field(const json& j, const char* key, const std::string& where)
{
  if (!j.contains(key))
    throw std::runtime_error(where + ": missing field '" + key + "'");
  try
  {
    return j.at(key).get<T>();
  }
  catch (const json::exception&)
  {
    throw std::runtime_error(where + ": field '" + key + "' has the wrong type");
  }
}

/// The optional "tile_states" of a run (issue 9): {"encoding": "rle", "runs": [state, count, ...]}.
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
  r.sensor = j.value("sensor", std::string("neighbours"));
  const auto crit = parseCriterion(field<std::string>(j, "criterion", where));
  if (!crit)
    throw std::runtime_error(where + ": criterion must be eq2 or eq5");
  r.criterion = *crit;
  const auto sel = parseSelection(j.value("selection", std::string("euclidean")));
  if (!sel)
    throw std::runtime_error(where + ": selection must be euclidean or geodesic");
  r.selection = *sel;
  r.robot_radius = field<double>(j, "robot_radius", where);
  r.tile_size = field<double>(j, "tile_size", where);
  const auto origin = field<std::vector<double>>(j, "grid_origin", where);
  const auto size = field<std::vector<int>>(j, "grid_size", where);
  if (origin.size() != 2 || size.size() != 2 || size[0] <= 0 || size[1] <= 0 || !(r.tile_size > 0))
    throw std::runtime_error(where + ": grid_origin, grid_size or tile_size is invalid");
  r.grid_origin = { origin[0], origin[1] };
  r.cols = size[0];
  r.rows = size[1];
  r.start = tileFrom(field<json>(j, "start", where), where + ": start");
  for (const json& g : field<json>(j, "regions", where))
  {
    Region region;
    region.index = field<int>(g, "index", where + ": region");
    region.start = tileFrom(field<json>(g, "start", where), where + ": region start");
    region.end = tileFrom(field<json>(g, "end", where), where + ": region end");
    for (const json& t : field<json>(g, "tiles", where))
      region.tiles.push_back(tileFrom(t, where + ": region tile"));
    r.regions.push_back(std::move(region));
  }
  for (const json& b : field<json>(j, "backtracks", where))
  {
    Backtrack bt;
    bt.from = tileFrom(field<json>(b, "from", where), where + ": backtrack from");
    bt.to = tileFrom(field<json>(b, "to", where), where + ": backtrack to");
    for (const auto& p : field<std::vector<std::vector<double>>>(b, "waypoints", where))
    {
      if (p.size() != 2)
        throw std::runtime_error(where + ": a waypoint must be [x, y]");
      bt.waypoints.push_back({ static_cast<int>(std::floor((p[0] - r.grid_origin.x()) / r.tile_size)),
                               static_cast<int>(std::floor((p[1] - r.grid_origin.y()) / r.tile_size)) });
    }
    bt.length = field<double>(b, "length", where);
    bt.stats.expanded = b.value("expanded", std::size_t{ 0 });
    bt.stats.peak_held = b.value("peak_held", std::size_t{ 0 });
    bt.stats.seconds = b.value("seconds", 0.0);
    bt.fallback = b.value("fallback", false);
    r.backtracks.push_back(std::move(bt));
  }
  const json metrics = field<json>(j, "metrics", where);
  CoverageMetrics& m = r.metrics;
  m.coverage_length = field<double>(metrics, "coverage_length", where);
  m.boustrophedon_length = metrics.value("boustrophedon_length", 0.0);
  m.backtracking_length = metrics.value("backtracking_length", 0.0);
  m.regions = metrics.value("regions", r.regions.size());
  m.backtracks = metrics.value("backtracks", r.backtracks.size());
  m.covered_tiles = metrics.value("covered_tiles", std::size_t{ 0 });
  m.reachable_tiles = metrics.value("reachable_tiles", std::size_t{ 0 });
  m.coverage_rate = metrics.value("coverage_rate", 0.0);
  m.expanded = metrics.value("expanded", std::size_t{ 0 });
  m.peak_held = metrics.value("peak_held", std::size_t{ 0 });
  m.planner_seconds = metrics.value("planner_seconds", 0.0);
  m.total_seconds = metrics.value("total_seconds", 0.0);
  m.turns = metrics.value("turns", std::size_t{ 0 });
  m.fallback_points = metrics.value("fallback_points", std::size_t{ 0 });
  m.unreachable_points = metrics.value("unreachable_points", std::size_t{ 0 });
  m.unreachable_tiles = metrics.value("unreachable_tiles", std::size_t{ 0 });
  m.selection_expanded = metrics.value("selection_expanded", std::size_t{ 0 });
  m.skipped_readings = metrics.value("skipped_readings", std::size_t{ 0 });
  if (j.contains("tile_states"))
    r.tile_states = tileStatesFrom(j.at("tile_states"), static_cast<std::size_t>(r.cols) * r.rows, where);
  return r;
}

}  // namespace

std::string runsToJson(const std::vector<RunRecord>& runs)
{
  json out = json::array();
  for (const RunRecord& r : runs)
    out.push_back(runJson(r));
  return out.dump(1);
}

void writeRunsJson(const std::string& path, const std::vector<RunRecord>& runs)
{
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error(path + ": cannot open for writing");
  f << runsToJson(runs) << '\n';
  if (!f)
    throw std::runtime_error(path + ": write failed");
}

std::vector<RunRecord> readRunsJson(const std::string& path)
{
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
