// Offscreen snapshots: the grids, the layout, region colours, titles and file names, validation, the fonts. The
// drawing itself is in snapshot_render.cpp (its stages) and raster.cpp (the OpenGL pass).
#include <online_coverage/render/snapshot.h>

#include "raster.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace online_coverage
{
namespace render
{
namespace
{
constexpr int kMinWidth = 200;
constexpr int kMaxWidth = 16000;

std::string prettyPlanner(const std::string& p)
{
  if (p == "AStar")
    return "A*";
  if (p == "AStarSPT")
    return "A*SPT";
  if (p == "DStarLite")
    return "D* Lite";
  if (p == "TWPSAStar")
    return "TWPS-A*";
  return p;
}

std::string mapStem(const std::string& map)
{
  if (map.rfind("generated:", 0) == 0)
    return map.substr(10);
  const std::string stem = std::filesystem::path(map).stem().string();
  return stem.empty() ? map : stem;
}

std::string fmt(const char* f, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string tileText(const Tile& t) { return "(" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")"; }

}  // namespace

Rgb laneColour(const Rgb& tint)
{
  auto dark = [](std::uint8_t v) { return static_cast<std::uint8_t>(v * 45 / 100); };
  return { dark(tint.r), dark(tint.g), dark(tint.b) };
}

TileGrid gridFromGroundTruth(const GroundTruth& truth)
{
  TileGrid g;
  g.cols = truth.cols;
  g.rows = truth.rows;
  g.origin = truth.origin;
  g.tile_size = truth.tile_size;
  g.tiles.resize(truth.free.size());
  for (std::size_t k = 0; k < truth.free.size(); ++k)
    g.tiles[k] = truth.free[k] != 0 ? GridTile::kFree : GridTile::kObstacle;
  return g;
}

TileGrid gridFromModel(const CoverageModel& model)
{
  TileGrid g;
  g.cols = model.cols();
  g.rows = model.rows();
  g.origin = model.origin();
  g.tile_size = model.tileSize();
  g.tiles.resize(model.size());
  for (std::size_t k = 0; k < model.size(); ++k)
  {
    const TileState s = model.stateAt(static_cast<int>(k));
    g.tiles[k] = s == TileState::kObstacle  ? GridTile::kObstacle
                 : s == TileState::kUnknown ? GridTile::kUnknown
                                            : GridTile::kFree;
  }
  return g;
}

SnapshotLayout computeLayout(int cols, int rows, const SnapshotOptions& options)
{
  if (options.width < kMinWidth || options.width > kMaxWidth)
    throw SnapshotError("snapshot width " + std::to_string(options.width) + " px is outside " +
                        std::to_string(kMinWidth) + ".." + std::to_string(kMaxWidth));
  if (cols <= 0 || rows <= 0)
    throw SnapshotError("snapshot of an empty grid (" + std::to_string(cols) + "x" + std::to_string(rows) + " tiles)");
  SnapshotLayout l;
  l.cols = cols;
  l.rows = rows;
  l.width = options.width;
  const double margin = std::max(8.0, std::round(options.width * 0.015));
  l.title_px = std::clamp(options.width / 58.0, 11.0, 28.0);
  l.label_px = std::clamp(options.width / 95.0, 9.0, 18.0);
  const double title_band = margin + std::round(l.title_px * 1.6);
  const double bottom_band = std::round(l.label_px * 3.0);
  const double map_w = options.width - 2 * margin;
  // Tall maps are capped at twice the width, and centred.
  l.tile_px = std::min(map_w / cols, 2.0 * options.width / rows);
  l.map_left = std::round(margin + (map_w - l.tile_px * cols) / 2);
  l.map_top = title_band;
  l.bottom_top = l.map_top + l.tile_px * rows;
  l.height = static_cast<int>(std::ceil(l.bottom_top + bottom_band + margin / 2));
  if (l.height > kMaxGlSize)
    throw SnapshotError("snapshot of " + std::to_string(cols) + "x" + std::to_string(rows) + " tiles at " +
                        std::to_string(options.width) + " px wide would be " + std::to_string(l.height) +
                        " px tall, above " + std::to_string(kMaxGlSize));
  return l;
}

std::vector<Rgb> regionColours(const RunRecord& run)
{
  const std::size_t n = run.regions.size();
  std::vector<Rgb> colours(n);
  if (n == 0)
    return colours;
  // Which region owns each tile (-1: none), on the run's grid grown to hold every region tile.
  int cols = run.cols, rows = run.rows;
  for (const Region& r : run.regions)
    for (const Tile& t : r.tiles)
    {
      cols = std::max(cols, t.i + 1);
      rows = std::max(rows, t.j + 1);
    }
  std::vector<int> owner(static_cast<std::size_t>(cols) * rows, -1);
  for (std::size_t r = 0; r < n; ++r)
    for (const Tile& t : run.regions[r].tiles)
      if (t.i >= 0 && t.j >= 0)
        owner[static_cast<std::size_t>(t.j) * cols + t.i] = static_cast<int>(r);
  std::vector<std::vector<int>> adjacent(n);
  auto link = [&](int a, int b) {
    if (a >= 0 && b >= 0 && a != b)
    {
      adjacent[a].push_back(b);
      adjacent[b].push_back(a);
    }
  };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
    {
      const int a = owner[static_cast<std::size_t>(j) * cols + i];
      if (i + 1 < cols)
        link(a, owner[static_cast<std::size_t>(j) * cols + i + 1]);
      if (j + 1 < rows)
        link(a, owner[static_cast<std::size_t>(j + 1) * cols + i]);
    }
  std::vector<std::size_t> used(kRegionPalette.size(), 0);
  std::vector<int> chosen(n, -1);
  for (std::size_t r = 0; r < n; ++r)
  {
    std::array<bool, kRegionPalette.size()> forbidden{};
    for (const int a : adjacent[r])
      if (chosen[a] >= 0)
        forbidden[chosen[a]] = true;
    int best = -1;
    for (int pass = 0; pass < 2 && best < 0; ++pass)  // pass 1: every colour is taken by a neighbour
      for (std::size_t c = 0; c < kRegionPalette.size(); ++c)
        if ((pass == 1 || !forbidden[c]) && (best < 0 || used[c] < used[best]))
          best = static_cast<int>(c);
    chosen[r] = best;
    ++used[best];
    colours[r] = kRegionPalette[best];
  }
  return colours;
}

std::string defaultTitle(const RunRecord& run)
{
  const auto& m = run.metrics;
  std::ostringstream t;
  t << mapStem(run.map) << "  |  " << prettyPlanner(run.planner) << "  |  "
    << (run.criterion == Criterion::kEq2 ? "Eq. 2" : "Eq. 5");
  if (run.selection == Selection::kGeodesic)
    t << ", geodesic";
  t << "  |  length " << fmt("%.1f", m.coverage_length) << " tiles (" << fmt("%.1f", m.coverage_length * run.tile_size)
    << " m)  |  " << run.regions.size() << (run.regions.size() == 1 ? " region" : " regions") << "  |  coverage "
    << fmt("%.2f", 100.0 * m.coverage_rate) << " %";
  return t.str();
}

std::string snapshotFileName(const RunRecord& run)
{
  std::string name = mapStem(run.map) + "_" + toString(run.criterion);
  if (run.selection != Selection::kEuclidean)
    name += std::string("_") + toString(run.selection);
  name += "_" + run.planner;
  if (run.strategy != Strategy::kPaper)
    name += std::string("_") + toString(run.strategy);
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      c = '_';
  return name + ".png";
}

void validateRun(const RunRecord& run, const TileGrid& grid)
{
  if (run.regions.empty())
    throw SnapshotError("the run on " + run.map + " has no regions: nothing to draw");
  if (grid.tiles.size() != static_cast<std::size_t>(grid.cols) * grid.rows || grid.cols <= 0 || grid.rows <= 0)
    throw SnapshotError("the tile grid is empty or inconsistent (" + std::to_string(grid.cols) + "x" +
                        std::to_string(grid.rows) + " tiles)");
  if (run.cols != grid.cols || run.rows != grid.rows)
    throw SnapshotError("the run on " + run.map + " has a " + std::to_string(run.cols) + "x" +
                        std::to_string(run.rows) + " tile grid, the map " + std::to_string(grid.cols) + "x" +
                        std::to_string(grid.rows));
  if (std::abs(run.tile_size - grid.tile_size) > 1e-6 * std::max(1.0, grid.tile_size))
    throw SnapshotError("the run on " + run.map + " has tiles of " + fmt("%g", run.tile_size) + " m, the map " +
                        fmt("%g", grid.tile_size) + " m");
  if ((run.grid_origin - grid.origin).cwiseAbs().maxCoeff() > 1e-3 * grid.tile_size)
    throw SnapshotError("the run on " + run.map + " has its grid origin at (" + fmt("%g", run.grid_origin.x()) + ", " +
                        fmt("%g", run.grid_origin.y()) + ") m, the map at (" + fmt("%g", grid.origin.x()) + ", " +
                        fmt("%g", grid.origin.y()) + ") m");
  for (const Region& r : run.regions)
  {
    const std::string name = "region " + std::to_string(r.index);
    if (!grid.contains(r.start) || !grid.contains(r.end))
      throw SnapshotError("the run on " + run.map + ": " + name + " starts or ends outside the map");
    for (const Tile& t : r.tiles)
    {
      if (!grid.contains(t))
        throw SnapshotError("the run on " + run.map + ": " + name + " has tile " + tileText(t) + " outside the map");
      if (grid.at(t) == GridTile::kObstacle)
        throw SnapshotError("the run on " + run.map + ": " + name + " covers tile " + tileText(t) +
                            ", an obstacle of the map (wrong map?)");
    }
  }
  for (std::size_t k = 0; k < run.backtracks.size(); ++k)
    for (const Tile& t : run.backtracks[k].waypoints)
      if (!grid.contains(t))
        throw SnapshotError("the run on " + run.map + ": backtrack " + std::to_string(k + 1) + " has waypoint " +
                            tileText(t) + " outside the map");
}

Image renderSnapshot(const RunRecord& run, const GroundTruth& truth, const SnapshotOptions& options)
{
  return renderSnapshot(run, gridFromGroundTruth(truth), options);
}

Image renderSnapshot(const RunRecord& run, const CoverageModel& model, const SnapshotOptions& options)
{
  return renderSnapshot(run, gridFromModel(model), options);
}

const std::vector<std::string>& fontSearchPath()
{
  static const std::vector<std::string> path = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",  // Debian, Ubuntu (fonts-dejavu-core)
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",           // Fedora
    "/usr/share/fonts/TTF/DejaVuSans.ttf",              // Arch
    "/usr/local/share/fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
  };
  return path;
}

std::string findFont(const std::string& override_path)
{
  std::error_code ec;
  if (!override_path.empty())
    return std::filesystem::is_regular_file(override_path, ec) ? override_path : std::string();
  if (const char* env = std::getenv("ONLINE_COVERAGE_FONT"); env != nullptr && *env != '\0')
    return std::filesystem::is_regular_file(env, ec) ? std::string(env) : std::string();
  for (const std::string& p : fontSearchPath())
    if (std::filesystem::is_regular_file(p, ec))
      return p;
  return {};
}

}  // namespace render
}  // namespace online_coverage
