// Offscreen snapshots: layout, region colours, validation, and the OpenGL drawing into an OSMesa context.
//
// Every layer is built on the CPU as one triangle list with per-vertex colours and drawn with one
// glDrawArrays call (client vertex arrays); the tiles are one texture of cols x rows texels on one quad. The
// picture is drawn at `supersampling` times the size and box-filtered down, which anti-aliases lines and discs
// without relying on multisampling (OSMesa has none). Text is composited afterwards with FreeType.
#include <online_coverage/render/snapshot.h>

#include "osmesa_api.h"
#include "text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <unordered_set>

namespace online_coverage
{
namespace render
{
namespace
{
constexpr int kMinWidth = 200;
constexpr int kMaxWidth = 16000;
constexpr int kMaxGlSize = 16384;  //!< llvmpipe's (and OSMesa's) largest framebuffer side [px]
constexpr double kPi = 3.14159265358979323846;
constexpr double kLaneMinTilePx = 2.5;    //!< below this, lanes would fill their tiles: tints only
constexpr double kMarkerMinTilePx = 3.0;  //!< below this, only S_1 and the last E_i are marked
constexpr double kLabelMinTilePx = 4.0;
constexpr double kGridMinTilePx = 8.0;
constexpr std::size_t kMaxLabelledRegions = 300;

struct Rgba
{
  std::uint8_t r, g, b, a;
};
constexpr Rgba rgba(const Rgb& c, std::uint8_t a = 255) { return { c.r, c.g, c.b, a }; }

using Vec = Eigen::Vector2d;

/// One layer: a triangle list with a colour per vertex, drawn by one call.
struct Mesh
{
  std::vector<float> xy;
  std::vector<std::uint8_t> colour;

  void vertex(const Vec& p, const Rgba& c)
  {
    xy.push_back(static_cast<float>(p.x()));
    xy.push_back(static_cast<float>(p.y()));
    colour.insert(colour.end(), { c.r, c.g, c.b, c.a });
  }
  void triangle(const Vec& a, const Vec& b, const Vec& c, const Rgba& col)
  {
    vertex(a, col);
    vertex(b, col);
    vertex(c, col);
  }
  void quad(const Vec& a, const Vec& b, const Vec& c, const Vec& d, const Rgba& col)
  {
    triangle(a, b, c, col);
    triangle(a, c, d, col);
  }
  void rect(double x0, double y0, double x1, double y1, const Rgba& col)
  {
    quad({ x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 }, col);
  }
  /// A square ring: outer half side h, thickness t.
  void squareRing(const Vec& c, double h, double t, const Rgba& col)
  {
    rect(c.x() - h, c.y() - h, c.x() + h, c.y() - h + t, col);
    rect(c.x() - h, c.y() + h - t, c.x() + h, c.y() + h, col);
    rect(c.x() - h, c.y() - h + t, c.x() - h + t, c.y() + h - t, col);
    rect(c.x() + h - t, c.y() - h + t, c.x() + h, c.y() + h - t, col);
  }
  void disc(const Vec& c, double r, const Rgba& col, int segments)
  {
    for (int k = 0; k < segments; ++k)
    {
      const double a0 = 2 * kPi * k / segments, a1 = 2 * kPi * (k + 1) / segments;
      triangle(c, c + r * Vec(std::cos(a0), std::sin(a0)), c + r * Vec(std::cos(a1), std::sin(a1)), col);
    }
  }
  /// A segment of a width; `extend` lengthens it at both ends (half the width gives square caps).
  void segment(const Vec& a, const Vec& b, double width, double extend, const Rgba& col)
  {
    Vec d = b - a;
    const double len = d.norm();
    if (len <= 0.0)
      return;
    d /= len;
    const Vec n(-d.y() * width / 2, d.x() * width / 2);
    const Vec a2 = a - d * extend, b2 = b + d * extend;
    quad(a2 + n, b2 + n, b2 - n, a2 - n, col);
  }
  bool empty() const { return xy.empty(); }
};

int discSegments(double r_px, int ss) { return std::clamp(static_cast<int>(std::ceil(r_px * ss * 1.2)), 8, 48); }

/// The polyline of a region or backtrack. Square caps fill the right-angle turns of lanes exactly; round joins
/// (discs at the vertices) the arbitrary angles of backtracking paths.
void polyline(Mesh& mesh, const std::vector<Vec>& pts, double width, bool round, const Rgba& col, int ss)
{
  for (std::size_t k = 1; k < pts.size(); ++k)
    mesh.segment(pts[k - 1], pts[k], width, round ? 0.0 : width / 2, col);
  if (round && width * ss >= 2.0)
    for (const Vec& p : pts)
      mesh.disc(p, width / 2, col, discSegments(width / 2, ss));
}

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

/// A scale bar length: 1, 2 or 5 x 10^k metres, the largest not above target [m].
double niceLength(double target)
{
  if (!(target > 0.0))
    return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (const double m : { 5.0, 2.0, 1.0 })
    if (m * p <= target)
      return m * p;
  return p;
}

std::string metres(double m)
{
  if (m >= 1.0)
    return fmt("%.0f m", m);
  return fmt("%.2g m", m);
}

/// RAII for the OSMesa context and its colour buffer.
class OffscreenContext
{
public:
  OffscreenContext(const OsMesaApi& gl, int width, int height)
    : gl_(gl), buffer_(static_cast<std::size_t>(width) * height * 4)
  {
    context_ = gl_.CreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    if (context_ == nullptr)
      throw SnapshotError("OSMesa: cannot create an offscreen OpenGL context");
    if (!gl_.MakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
    {
      gl_.DestroyContext(context_);
      throw SnapshotError("OSMesa: cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                          " px offscreen context current");
    }
  }
  ~OffscreenContext()
  {
    gl_.MakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    gl_.DestroyContext(context_);
  }
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// RGBA, rows bottom-up (GL's order).
  const std::vector<std::uint8_t>& buffer() const { return buffer_; }

private:
  const OsMesaApi& gl_;
  std::vector<std::uint8_t> buffer_;
  OSMesaContext context_ = nullptr;
};

void draw(const OsMesaApi& gl, const Mesh& mesh)
{
  if (mesh.empty())
    return;
  gl.VertexPointer(2, GL_FLOAT, 0, mesh.xy.data());
  gl.ColorPointer(4, GL_UNSIGNED_BYTE, 0, mesh.colour.data());
  gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.xy.size() / 2));
}

struct Label
{
  std::string text;
  Vec anchor;     //!< the marker centre [px]
  double gap;     //!< distance from the anchor to the text box corner [px]
  bool prefer_below;
  double x = 0.0, baseline = 0.0;
};

struct Box
{
  double x0, y0, x1, y1;
  double overlap(const Box& o) const
  {
    const double w = std::min(x1, o.x1) - std::max(x0, o.x0);
    const double h = std::min(y1, o.y1) - std::max(y0, o.y0);
    return w > 0 && h > 0 ? w * h : 0.0;
  }
};

/// Places labels next to their markers: the first of four corners that overlaps nothing placed so far
/// (labels and markers), else the corner with the least overlap.
void placeLabels(std::vector<Label>& labels, std::vector<Box> occupied, TextRenderer& text, double px,
                 const Box& bounds)
{
  for (Label& l : labels)
  {
    const TextExtent e = text.measure(l.text, px);
    const double w = e.width, h = e.ascent * 0.78;  // cap height of digits and capitals
    // NE, NW, SE, SW text boxes around the anchor.
    const std::array<Box, 4> candidates = { {
        { l.anchor.x() + l.gap, l.anchor.y() - l.gap - h, l.anchor.x() + l.gap + w, l.anchor.y() - l.gap },
        { l.anchor.x() - l.gap - w, l.anchor.y() - l.gap - h, l.anchor.x() - l.gap, l.anchor.y() - l.gap },
        { l.anchor.x() + l.gap, l.anchor.y() + l.gap, l.anchor.x() + l.gap + w, l.anchor.y() + l.gap + h },
        { l.anchor.x() - l.gap - w, l.anchor.y() + l.gap, l.anchor.x() - l.gap, l.anchor.y() + l.gap + h },
    } };
    const std::array<int, 4> order_above = { 0, 1, 2, 3 }, order_below = { 2, 3, 0, 1 };
    const auto& order = l.prefer_below ? order_below : order_above;
    double best = -1.0;
    Box chosen = candidates[order[0]];
    for (const int c : order)
    {
      const Box& b = candidates[c];
      double cost = 0.0;
      if (b.x0 < bounds.x0 || b.y0 < bounds.y0 || b.x1 > bounds.x1 || b.y1 > bounds.y1)
        cost += 1e9;
      for (const Box& o : occupied)
        cost += o.overlap(b);
      if (best < 0.0 || cost < best)
      {
        best = cost;
        chosen = b;
      }
      if (cost == 0.0)
        break;
    }
    l.x = chosen.x0;
    l.baseline = chosen.y1;
    occupied.push_back({ chosen.x0 - 1, chosen.y0 - 1, chosen.x1 + 1, chosen.y1 + 1 });
  }
}

/// The tile textures' colour of each tile: region tint, else free/obstacle/unknown.
std::vector<std::uint8_t> tileTexels(const RunRecord& run, const TileGrid& grid, const std::vector<Rgb>& tints)
{
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(grid.cols) * grid.rows * 3);
  for (std::size_t k = 0; k < grid.tiles.size(); ++k)
  {
    const Rgb c = grid.tiles[k] == GridTile::kObstacle ? kObstacleColour
                  : grid.tiles[k] == GridTile::kUnknown ? kUnknownColour
                                                        : kFreeColour;
    texels[3 * k] = c.r;
    texels[3 * k + 1] = c.g;
    texels[3 * k + 2] = c.b;
  }
  for (std::size_t r = 0; r < run.regions.size(); ++r)
    for (const Tile& t : run.regions[r].tiles)
    {
      const std::size_t k = static_cast<std::size_t>(t.j) * grid.cols + t.i;
      texels[3 * k] = tints[r].r;
      texels[3 * k + 1] = tints[r].g;
      texels[3 * k + 2] = tints[r].b;
    }
  return texels;
}

void warnDefault(const SnapshotOptions& options, const std::string& message)
{
  if (options.warn)
    options.warn(message);
  else
    std::cerr << "online_coverage snapshot: warning: " << message << "\n";
}

/// The bold face next to a regular one (DejaVuSans.ttf -> DejaVuSans-Bold.ttf), or the regular one.
std::string boldSibling(const std::string& regular)
{
  const std::filesystem::path p(regular);
  const std::filesystem::path bold = p.parent_path() / (p.stem().string() + "-Bold" + p.extension().string());
  std::error_code ec;
  return std::filesystem::is_regular_file(bold, ec) ? bold.string() : regular;
}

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
    g.tiles[k] = s == TileState::kObstacle ? GridTile::kObstacle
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
    throw SnapshotError("snapshot of an empty grid (" + std::to_string(cols) + "x" + std::to_string(rows) +
                        " tiles)");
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
    throw SnapshotError("the run on " + run.map + " has its grid origin at (" + fmt("%g", run.grid_origin.x()) +
                        ", " + fmt("%g", run.grid_origin.y()) + ") m, the map at (" + fmt("%g", grid.origin.x()) +
                        ", " + fmt("%g", grid.origin.y()) + ") m");
  for (const Region& r : run.regions)
  {
    const std::string name = "region " + std::to_string(r.index);
    if (!grid.contains(r.start) || !grid.contains(r.end))
      throw SnapshotError("the run on " + run.map + ": " + name + " starts or ends outside the map");
    for (const Tile& t : r.tiles)
    {
      if (!grid.contains(t))
        throw SnapshotError("the run on " + run.map + ": " + name + " has tile " + tileText(t) +
                            " outside the map");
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

Image renderSnapshot(const RunRecord& run, const TileGrid& grid, const SnapshotOptions& options)
{
  validateRun(run, grid);
  const OsMesaApi& gl = osmesa();  // fails early when OSMesa is missing
  const SnapshotLayout L = computeLayout(grid.cols, grid.rows, options);
  if (options.supersampling < 1 || options.supersampling > 4)
    throw SnapshotError("supersampling " + std::to_string(options.supersampling) + " is outside 1..4");
  const int ss = std::max(1, std::min(options.supersampling, kMaxGlSize / std::max(L.width, L.height)));
  const double tp = L.tile_px;
  const std::vector<Rgb> tints = regionColours(run);
  const bool with_unknown =
      std::find(grid.tiles.begin(), grid.tiles.end(), GridTile::kUnknown) != grid.tiles.end();

  // ---- The font (optional: without one the snapshot has no text) ----
  std::unique_ptr<TextRenderer> text, bold;
  {
    const std::string font = findFont(options.font_path);
    if (font.empty())
      warnDefault(options, "no font found (set ONLINE_COVERAGE_FONT or install fonts-dejavu-core); the snapshot "
                           "has no text");
    else
    {
      try
      {
        text = std::make_unique<TextRenderer>(font);
        bold = std::make_unique<TextRenderer>(boldSibling(font));
      }
      catch (const SnapshotError& e)
      {
        warnDefault(options, std::string(e.what()) + "; the snapshot has no text");
        text.reset();
        bold.reset();
      }
    }
  }

  // ---- Geometry, in final image pixels ----
  const Box map_box{ L.map_left, L.map_top, L.map_left + tp * grid.cols, L.map_top + tp * grid.rows };
  Mesh grid_lines, lanes, casing, backtracks, markers, legend;
  if (options.show_grid && tp >= kGridMinTilePx)
  {
    const Rgba faint{ 0, 0, 0, 22 };
    for (int i = 1; i < grid.cols; ++i)
      grid_lines.rect(L.map_left + i * tp - 0.5, map_box.y0, L.map_left + i * tp + 0.5, map_box.y1, faint);
    for (int j = 1; j < grid.rows; ++j)
      grid_lines.rect(map_box.x0, L.map_top + j * tp - 0.5, map_box.x1, L.map_top + j * tp + 0.5, faint);
  }
  const double lane_w = std::clamp(tp * 0.14, 1.0, 4.0);
  if (options.show_lanes && tp >= kLaneMinTilePx)
    for (std::size_t r = 0; r < run.regions.size(); ++r)
    {
      std::vector<Vec> pts;
      pts.reserve(run.regions[r].tiles.size());
      for (const Tile& t : run.regions[r].tiles)
        pts.push_back(L.tileCenter(t));
      polyline(lanes, pts, lane_w, false, rgba(laneColour(tints[r])), ss);
    }
  const double back_w = std::clamp(tp * 0.16, 1.0, 4.5);
  if (options.show_backtracks)
    for (const Backtrack& b : run.backtracks)
    {
      std::vector<Vec> pts;
      for (const Tile& t : b.waypoints)
        pts.push_back(L.tileCenter(t));
      if (tp >= kMarkerMinTilePx)  // a light casing keeps the path visible on every tint
        polyline(casing, pts, back_w + 2.0, true, { 255, 255, 255, 170 }, ss);
      polyline(backtracks, pts, back_w, true, rgba(kBacktrackColour), ss);
      const double dot = back_w * 1.1;
      if (tp >= kMarkerMinTilePx)
        for (std::size_t k = 1; k + 1 < pts.size(); ++k)  // the waypoints between E_i and S_i+1
          backtracks.disc(pts[k], dot, rgba(kBacktrackColour), discSegments(dot, ss));
    }
  // Markers: E_i square rings, then S_i discs on top, each with a white outline.
  // Below kMarkerMinTilePx only S_1 and the last E_i are marked, larger than their tiles so they can be found.
  const double s_r = tp >= kMarkerMinTilePx ? std::clamp(tp * 0.32, 2.5, 9.0) : 5.0;
  const double e_h = tp >= kMarkerMinTilePx ? std::clamp(tp * 0.34, 2.5, 9.0) : 5.0;
  const double e_t = std::max(1.2, e_h * 0.38);
  std::vector<std::size_t> marked;
  for (std::size_t r = 0; r < run.regions.size(); ++r)
    if (tp >= kMarkerMinTilePx || r == 0 || r + 1 == run.regions.size())
      marked.push_back(r);
  std::vector<Box> marker_boxes;
  for (const std::size_t r : marked)
  {
    const Vec e = L.tileCenter(run.regions[r].end);
    markers.squareRing(e, e_h + 1, e_t + 2, rgba(kBackgroundColour));
    markers.squareRing(e, e_h, e_t, rgba(kEndColour));
    marker_boxes.push_back({ e.x() - e_h, e.y() - e_h, e.x() + e_h, e.y() + e_h });
  }
  for (const std::size_t r : marked)
  {
    const Vec s = L.tileCenter(run.regions[r].start);
    markers.disc(s, s_r + 1.2, rgba(kBackgroundColour), discSegments(s_r + 1.2, ss));
    markers.disc(s, s_r, rgba(kStartColour), discSegments(s_r, ss));
    marker_boxes.push_back({ s.x() - s_r, s.y() - s_r, s.x() + s_r, s.y() + s_r });
  }

  // ---- Bottom band: scale bar (left), legend (right) ----
  struct LegendText
  {
    std::string text;
    double x, baseline;
  };
  std::vector<LegendText> legend_text;
  const double px = L.label_px;
  const double band_cy = L.bottom_top + std::round(px * 1.5);
  const double text_base = band_cy + px * 0.36;
  double scale_end = L.map_left;
  {
    const double map_m = grid.cols * grid.tile_size;
    const double len_m = niceLength(map_m * 0.2);
    const double bar = len_m / grid.tile_size * tp;
    const Rgba dark = rgba(kTextColour);
    const double x0 = L.map_left, x1 = L.map_left + bar;
    legend.rect(x0, band_cy - 2.5, x1, band_cy + 2.5, dark);
    legend.rect(x0 + bar / 2, band_cy - 1.2, x1 - 1.2, band_cy + 1.2, rgba(kBackgroundColour));
    legend.rect(x0, band_cy - 6, x0 + 1.5, band_cy + 6, dark);
    legend.rect(x1 - 1.5, band_cy - 6, x1, band_cy + 6, dark);
    legend.rect(x0 + bar / 2 - 0.75, band_cy - 4, x0 + bar / 2 + 0.75, band_cy + 4, dark);
    legend_text.push_back({ metres(len_m), x1 + px * 0.5, text_base });
    scale_end = x1 + px * 0.5 + (text ? text->measure(metres(len_m), px).width : 0.0);
  }
  if (options.show_legend)
  {
    struct Item
    {
      std::string text;
      int symbol;  // 0 S disc, 1 E ring, 2 lane, 3 backtrack, 4 obstacle, 5 unknown, 6 region chips
    };
    // U+1D62 (subscript i) is not in every font: "S_i" where it is missing.
    const bool sub_i = text && text->hasGlyphs("\u1d62");
    std::vector<Item> items = { { sub_i ? "S\u1d62 start" : "S_i start", 0 },
                                { sub_i ? "E\u1d62 critical point" : "E_i critical point", 1 },
                                { "lane", 2 },
                                { "backtracking", 3 },
                                { "regions", 6 },
                                { "obstacle", 4 } };
    if (!text)
      for (Item& it : items)
        it.text.clear();
    if (with_unknown)
      items.push_back({ text ? "unknown" : "", 5 });
    const double sym_w = px * 1.6, gap = px * 0.4, spacing = px * 1.2;
    auto width_of = [&](const Item& it) {
      const double chips = it.symbol == 6 ? px * 1.2 : 0.0;
      return sym_w + chips + gap + (text && !it.text.empty() ? text->measure(it.text, px).width : 0.0);
    };
    const double right = map_box.x1;
    // Drop items from the end until the legend fits beside the scale bar.
    while (!items.empty())
    {
      double total = 0.0;
      for (const Item& it : items)
        total += width_of(it) + spacing;
      if (right - total + spacing >= scale_end + px * 2)
        break;
      items.pop_back();
    }
    double total = 0.0;
    for (const Item& it : items)
      total += width_of(it) + spacing;
    double x = right - total + spacing;
    for (const Item& it : items)
    {
      const double w = it.symbol == 6 ? sym_w + px * 1.2 : sym_w;
      const Vec c(x + w / 2, band_cy);
      const double h = px * 0.45;
      switch (it.symbol)
      {
        case 0:
          legend.disc(c, std::min(s_r, h), rgba(kStartColour), discSegments(h, ss));
          break;
        case 1:
          legend.squareRing(c, std::min(e_h, h), std::max(1.2, std::min(e_h, h) * 0.38), rgba(kEndColour));
          break;
        case 2:
          legend.rect(x, band_cy - h, x + w, band_cy + h, rgba(kRegionPalette[0]));
          legend.segment({ x + 2, band_cy }, { x + w - 2, band_cy }, lane_w, 0, rgba(laneColour(kRegionPalette[0])));
          break;
        case 3:
          legend.segment({ x, band_cy }, { x + w, band_cy }, back_w, 0, rgba(kBacktrackColour));
          legend.disc(c, back_w * 1.1, rgba(kBacktrackColour), 16);
          break;
        case 4:
          legend.rect(x + w / 2 - h, band_cy - h, x + w / 2 + h, band_cy + h, rgba(kObstacleColour));
          break;
        case 5:
          legend.rect(x + w / 2 - h, band_cy - h, x + w / 2 + h, band_cy + h, rgba(kUnknownColour));
          break;
        case 6:
          for (int k = 0; k < 4; ++k)
            legend.rect(x + k * w / 4, band_cy - h, x + (k + 1) * w / 4, band_cy + h, rgba(kRegionPalette[k]));
          break;
        default:
          break;
      }
      if (!it.text.empty())
        legend_text.push_back({ it.text, x + w + gap, text_base });
      x += width_of(it) + spacing;
    }
  }

  // ---- Labels ----
  std::vector<Label> labels;
  if (text && options.show_labels && tp >= kLabelMinTilePx && run.regions.size() <= kMaxLabelledRegions)
  {
    for (const std::size_t r : marked)
    {
      const Region& reg = run.regions[r];
      labels.push_back({ "S" + std::to_string(reg.index), L.tileCenter(reg.start), s_r * 0.8, false });
      labels.push_back({ "E" + std::to_string(reg.index), L.tileCenter(reg.end), e_h * 0.9, true });
    }
    placeLabels(labels, marker_boxes, *text, px, map_box);
  }

  // ---- OpenGL ----
  const int W = L.width * ss, H = L.height * ss;
  OffscreenContext context(gl, W, H);
  GLint max_texture = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  if (grid.cols > max_texture || grid.rows > max_texture)
    throw SnapshotError("the map's " + std::to_string(grid.cols) + "x" + std::to_string(grid.rows) +
                        " tiles exceed the GL texture limit of " + std::to_string(max_texture));
  gl.Viewport(0, 0, W, H);
  gl.MatrixMode(GL_PROJECTION);
  gl.LoadIdentity();
  gl.Ortho(0, L.width, L.height, 0, -1, 1);  // image pixels, y down
  gl.MatrixMode(GL_MODELVIEW);
  gl.LoadIdentity();
  gl.Disable(GL_DEPTH_TEST);
  gl.ClearColor(kBackgroundColour.r / 255.f, kBackgroundColour.g / 255.f, kBackgroundColour.b / 255.f, 1.f);
  gl.Clear(GL_COLOR_BUFFER_BIT);

  // Tiles: one texel per tile, texture row 0 = tile row 0 (south, the bottom of the map).
  const std::vector<std::uint8_t> texels = tileTexels(run, grid, tints);
  GLuint texture = 0;
  gl.GenTextures(1, &texture);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, grid.cols, grid.rows, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.data());
  gl.Enable(GL_TEXTURE_2D);
  gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  const std::array<float, 8> quad = { float(map_box.x0), float(map_box.y1), float(map_box.x1), float(map_box.y1),
                                      float(map_box.x1), float(map_box.y0), float(map_box.x0), float(map_box.y0) };
  const std::array<float, 8> uv = { 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f, 1.f };
  gl.EnableClientState(GL_VERTEX_ARRAY);
  gl.EnableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.VertexPointer(2, GL_FLOAT, 0, quad.data());
  gl.TexCoordPointer(2, GL_FLOAT, 0, uv.data());
  gl.DrawArrays(GL_TRIANGLE_FAN, 0, 4);
  gl.DisableClientState(GL_TEXTURE_COORD_ARRAY);
  gl.Disable(GL_TEXTURE_2D);
  gl.DeleteTextures(1, &texture);

  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.EnableClientState(GL_COLOR_ARRAY);
  for (const Mesh* m : { &grid_lines, &lanes, &casing, &backtracks, &markers, &legend })
    draw(gl, *m);
  gl.DisableClientState(GL_COLOR_ARRAY);
  gl.DisableClientState(GL_VERTEX_ARRAY);
  gl.Finish();
  if (const GLenum err = gl.GetError(); err != GL_NO_ERROR)
    throw SnapshotError("OpenGL error " + std::to_string(err) + " while drawing the snapshot");

  // ---- Read back: box-filter ss x ss, flip rows (GL is bottom-up) ----
  Image image;
  image.width = L.width;
  image.height = L.height;
  image.rgb.resize(static_cast<std::size_t>(L.width) * L.height * 3);
  const std::vector<std::uint8_t>& buf = context.buffer();
  const unsigned n = static_cast<unsigned>(ss * ss);
  for (int y = 0; y < L.height; ++y)
    for (int x = 0; x < L.width; ++x)
    {
      unsigned sum[3] = { 0, 0, 0 };
      for (int dy = 0; dy < ss; ++dy)
      {
        const std::size_t gl_row = static_cast<std::size_t>(H - 1 - (y * ss + dy));
        const std::uint8_t* p = &buf[(gl_row * W + static_cast<std::size_t>(x) * ss) * 4];
        for (int dx = 0; dx < ss; ++dx, p += 4)
        {
          sum[0] += p[0];
          sum[1] += p[1];
          sum[2] += p[2];
        }
      }
      std::uint8_t* o = &image.rgb[3 * (static_cast<std::size_t>(y) * L.width + x)];
      for (int c = 0; c < 3; ++c)
        o[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }

  // ---- Text ----
  if (text)
  {
    std::string title = options.title.empty() ? defaultTitle(run) : options.title;
    double title_px = L.title_px;
    const double avail = L.width - 2 * std::max(8.0, std::round(L.width * 0.015));
    const double w = bold->measure(title, title_px).width;
    if (w > avail)
      title_px = std::max(8.0, title_px * avail / w);
    const double tw = bold->measure(title, title_px).width;
    bold->draw(image, title, std::max(0.0, (L.width - tw) / 2), L.map_top - std::round(L.title_px * 0.55), title_px,
               kTextColour);
    for (const LegendText& t : legend_text)
      text->draw(image, t.text, t.x, t.baseline, px, kTextColour);
    for (const Label& l : labels)
      text->draw(image, l.text, l.x, l.baseline, px, kTextColour, true);
  }
  return image;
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
