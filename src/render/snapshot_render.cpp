// renderSnapshot, one function per stage: the fonts, the layers (grid lines, lanes, backtracks, markers, the
// bottom band's scale bar and legend), the labels' places, the OpenGL pass (raster.cpp), the text.
//
// Every layer is built on the CPU as one triangle list with per-vertex colours and drawn with one
// glDrawArrays call (client vertex arrays); the tiles are one texture of cols x rows texels on one quad. The
// picture is drawn at `supersampling` times the size and box-filtered down, which anti-aliases lines and discs
// without relying on multisampling (OSMesa has none). Text is composited afterwards with FreeType.
#include <online_coverage/render/snapshot.h>

#include "labels.h"
#include "mesh.h"
#include "osmesa_api.h"
#include "raster.h"
#include "text.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace online_coverage
{
namespace render
{
namespace
{
constexpr double kLaneMinTilePx = 2.5;    //!< below this, lanes would fill their tiles: tints only
constexpr double kMarkerMinTilePx = 3.0;  //!< below this, only S_1 and the last E_i are marked
constexpr double kLabelMinTilePx = 4.0;
constexpr double kGridMinTilePx = 8.0;
constexpr std::size_t kMaxLabelledRegions = 300;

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
  char buf[64];
  std::snprintf(buf, sizeof buf, m >= 1.0 ? "%.0f m" : "%.2g m", m);
  return buf;
}

/// The tile textures' colour of each tile: region tint, else free/obstacle/unknown.
std::vector<std::uint8_t> tileTexels(const RunRecord& run, const TileGrid& grid, const std::vector<Rgb>& tints)
{
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(grid.cols) * grid.rows * 3);
  for (std::size_t k = 0; k < grid.tiles.size(); ++k)
  {
    const Rgb c = grid.tiles[k] == GridTile::kObstacle  ? kObstacleColour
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

/// The regular and bold faces; both empty when there is no font (the snapshot then has no text).
struct Fonts
{
  std::unique_ptr<TextRenderer> text, bold;
};

Fonts loadFonts(const SnapshotOptions& options)
{
  Fonts fonts;
  const std::string font = findFont(options.font_path);
  if (font.empty())
  {
    warnDefault(options,
                "no font found (set ONLINE_COVERAGE_FONT or install fonts-dejavu-core); the snapshot "
                "has no text");
    return fonts;
  }
  try
  {
    fonts.text = std::make_unique<TextRenderer>(font);
    fonts.bold = std::make_unique<TextRenderer>(boldSibling(font));
  }
  catch (const SnapshotError& e)
  {
    warnDefault(options, std::string(e.what()) + "; the snapshot has no text");
    fonts.text.reset();
    fonts.bold.reset();
  }
  return fonts;
}

/// The sizes of a snapshot's strokes and markers, from its tile size [px] and supersampling.
struct Strokes
{
  explicit Strokes(double tile_px, int supersampling)
    : tp(tile_px),
      ss(supersampling),
      lane_w(std::clamp(tp * 0.14, 1.0, 4.0)),
      back_w(std::clamp(tp * 0.16, 1.0, 4.5)),
      // Below kMarkerMinTilePx only S_1 and the last E_i are marked, larger than their tiles so they can be found.
      s_r(tp >= kMarkerMinTilePx ? std::clamp(tp * 0.32, 2.5, 9.0) : 5.0),
      e_h(tp >= kMarkerMinTilePx ? std::clamp(tp * 0.34, 2.5, 9.0) : 5.0),
      e_t(std::max(1.2, e_h * 0.38))
  {}
  double tp;      //!< tile side [px]
  int ss;         //!< supersampling factor
  double lane_w;  //!< lane width [px]
  double back_w;  //!< backtracking path width [px]
  double s_r;     //!< S_i disc radius [px]
  double e_h;     //!< E_i ring half side [px]
  double e_t;     //!< E_i ring thickness [px]
};

/// The layers in drawing order, above the tiles.
struct Layers
{
  Mesh grid_lines, lanes, casing, backtracks, markers, legend;
  std::vector<const Mesh*> inOrder() const { return { &grid_lines, &lanes, &casing, &backtracks, &markers, &legend }; }
};

/// A line of text of the bottom band (the scale bar's length, the legend's entries).
struct LegendText
{
  std::string text;
  double x, baseline;
};

void addGridLines(Mesh& mesh, const TileGrid& grid, const SnapshotLayout& L, const Box& map_box)
{
  const double tp = L.tile_px;
  const Rgba faint{ 0, 0, 0, 22 };
  for (int i = 1; i < grid.cols; ++i)
    mesh.rect(L.map_left + i * tp - 0.5, map_box.y0, L.map_left + i * tp + 0.5, map_box.y1, faint);
  for (int j = 1; j < grid.rows; ++j)
    mesh.rect(map_box.x0, L.map_top + j * tp - 0.5, map_box.x1, L.map_top + j * tp + 0.5, faint);
}

void addLanes(Mesh& mesh, const RunRecord& run, const SnapshotLayout& L, const std::vector<Rgb>& tints,
              const Strokes& st)
{
  for (std::size_t r = 0; r < run.regions.size(); ++r)
  {
    std::vector<Vec> pts;
    pts.reserve(run.regions[r].tiles.size());
    for (const Tile& t : run.regions[r].tiles)
      pts.push_back(L.tileCenter(t));
    polyline(mesh, pts, st.lane_w, false, rgba(laneColour(tints[r])), st.ss);
  }
}

void addBacktracks(Mesh& casing, Mesh& paths, const RunRecord& run, const SnapshotLayout& L, const Strokes& st)
{
  for (const Backtrack& b : run.backtracks)
  {
    std::vector<Vec> pts;
    for (const Tile& t : b.waypoints)
      pts.push_back(L.tileCenter(t));
    if (st.tp >= kMarkerMinTilePx)  // a light casing keeps the path visible on every tint
      polyline(casing, pts, st.back_w + 2.0, true, { 255, 255, 255, 170 }, st.ss);
    polyline(paths, pts, st.back_w, true, rgba(kBacktrackColour), st.ss);
    const double dot = st.back_w * 1.1;
    if (st.tp >= kMarkerMinTilePx)
      for (std::size_t k = 1; k + 1 < pts.size(); ++k)  // the waypoints between E_i and S_i+1
        paths.disc(pts[k], dot, rgba(kBacktrackColour), discSegments(dot, st.ss));
  }
}

/// The regions whose S_i and E_i are marked: all, or below kMarkerMinTilePx only the first and the last.
std::vector<std::size_t> markedRegions(const RunRecord& run, const Strokes& st)
{
  std::vector<std::size_t> marked;
  for (std::size_t r = 0; r < run.regions.size(); ++r)
    if (st.tp >= kMarkerMinTilePx || r == 0 || r + 1 == run.regions.size())
      marked.push_back(r);
  return marked;
}

/// E_i square rings, then S_i discs on top, each with a white outline. @return the markers' boxes
std::vector<Box> addMarkers(Mesh& mesh, const RunRecord& run, const std::vector<std::size_t>& marked,
                            const SnapshotLayout& L, const Strokes& st)
{
  std::vector<Box> boxes;
  for (const std::size_t r : marked)
  {
    const Vec e = L.tileCenter(run.regions[r].end);
    mesh.squareRing(e, st.e_h + 1, st.e_t + 2, rgba(kBackgroundColour));
    mesh.squareRing(e, st.e_h, st.e_t, rgba(kEndColour));
    boxes.push_back({ e.x() - st.e_h, e.y() - st.e_h, e.x() + st.e_h, e.y() + st.e_h });
  }
  for (const std::size_t r : marked)
  {
    const Vec s = L.tileCenter(run.regions[r].start);
    mesh.disc(s, st.s_r + 1.2, rgba(kBackgroundColour), discSegments(st.s_r + 1.2, st.ss));
    mesh.disc(s, st.s_r, rgba(kStartColour), discSegments(st.s_r, st.ss));
    boxes.push_back({ s.x() - st.s_r, s.y() - st.s_r, s.x() + st.s_r, s.y() + st.s_r });
  }
  return boxes;
}

/// The vertical centre of the bottom band and the baseline of its text [px].
struct Band
{
  explicit Band(const SnapshotLayout& L)
    : px(L.label_px), centre(L.bottom_top + std::round(px * 1.5)), baseline(centre + px * 0.36)
  {}
  double px;
  double centre;
  double baseline;
};

/// The scale bar at the bottom left. @return where its text ends [px]
double addScaleBar(Mesh& mesh, std::vector<LegendText>& texts, const TileGrid& grid, const SnapshotLayout& L,
                   const Band& band, TextRenderer* text)
{
  const double px = band.px, band_cy = band.centre;
  const double map_m = grid.cols * grid.tile_size;
  const double len_m = niceLength(map_m * 0.2);
  const double bar = len_m / grid.tile_size * L.tile_px;
  const Rgba dark = rgba(kTextColour);
  const double x0 = L.map_left, x1 = L.map_left + bar;
  mesh.rect(x0, band_cy - 2.5, x1, band_cy + 2.5, dark);
  mesh.rect(x0 + bar / 2, band_cy - 1.2, x1 - 1.2, band_cy + 1.2, rgba(kBackgroundColour));
  mesh.rect(x0, band_cy - 6, x0 + 1.5, band_cy + 6, dark);
  mesh.rect(x1 - 1.5, band_cy - 6, x1, band_cy + 6, dark);
  mesh.rect(x0 + bar / 2 - 0.75, band_cy - 4, x0 + bar / 2 + 0.75, band_cy + 4, dark);
  texts.push_back({ metres(len_m), x1 + px * 0.5, band.baseline });
  return x1 + px * 0.5 + (text ? text->measure(metres(len_m), px).width : 0.0);
}

/// One entry of the legend: its text and its symbol.
struct LegendItem
{
  enum Symbol
  {
    kStart,      //!< S disc
    kEnd,        //!< E ring
    kLane,       //!< a lane on a region tint
    kBacktrack,  //!< a backtracking path
    kObstacle,
    kUnknown,
    kRegions,  //!< region chips
  };
  std::string text;
  Symbol symbol;
};

/// The legend's entries: those a snapshot of the grid has, without text when there is no font.
std::vector<LegendItem> legendItems(TextRenderer* text, bool with_unknown)
{
  // U+1D62 (subscript i) is not in every font: "S_i" where it is missing.
  const bool sub_i = text && text->hasGlyphs("\u1d62");
  std::vector<LegendItem> items = { { sub_i ? "S\u1d62 start" : "S_i start", LegendItem::kStart },
                                    { sub_i ? "E\u1d62 critical point" : "E_i critical point", LegendItem::kEnd },
                                    { "lane", LegendItem::kLane },
                                    { "backtracking", LegendItem::kBacktrack },
                                    { "regions", LegendItem::kRegions },
                                    { "obstacle", LegendItem::kObstacle } };
  if (!text)
    for (LegendItem& it : items)
      it.text.clear();
  if (with_unknown)
    items.push_back({ text ? "unknown" : "", LegendItem::kUnknown });
  return items;
}

/// The symbol of a legend entry, w wide, centred on the band at x + w / 2.
void addLegendSymbol(Mesh& mesh, LegendItem::Symbol symbol, double x, double w, const Band& band, const Strokes& st)
{
  const double band_cy = band.centre;
  const Vec c(x + w / 2, band_cy);
  const double h = band.px * 0.45;
  switch (symbol)
  {
    case LegendItem::kStart:
      mesh.disc(c, std::min(st.s_r, h), rgba(kStartColour), discSegments(h, st.ss));
      break;
    case LegendItem::kEnd:
      mesh.squareRing(c, std::min(st.e_h, h), std::max(1.2, std::min(st.e_h, h) * 0.38), rgba(kEndColour));
      break;
    case LegendItem::kLane:
      mesh.rect(x, band_cy - h, x + w, band_cy + h, rgba(kRegionPalette[0]));
      mesh.segment({ x + 2, band_cy }, { x + w - 2, band_cy }, st.lane_w, 0, rgba(laneColour(kRegionPalette[0])));
      break;
    case LegendItem::kBacktrack:
      mesh.segment({ x, band_cy }, { x + w, band_cy }, st.back_w, 0, rgba(kBacktrackColour));
      mesh.disc(c, st.back_w * 1.1, rgba(kBacktrackColour), 16);
      break;
    case LegendItem::kObstacle:
      mesh.rect(x + w / 2 - h, band_cy - h, x + w / 2 + h, band_cy + h, rgba(kObstacleColour));
      break;
    case LegendItem::kUnknown:
      mesh.rect(x + w / 2 - h, band_cy - h, x + w / 2 + h, band_cy + h, rgba(kUnknownColour));
      break;
    case LegendItem::kRegions:
      for (int k = 0; k < 4; ++k)
        mesh.rect(x + k * w / 4, band_cy - h, x + (k + 1) * w / 4, band_cy + h, rgba(kRegionPalette[k]));
      break;
  }
}

/// The legend at the bottom right, its entries dropped from the end until it fits beside the scale bar.
void addLegend(Mesh& mesh, std::vector<LegendText>& texts, const Box& map_box, double scale_end, const Band& band,
               const Strokes& st, TextRenderer* text, bool with_unknown)
{
  const double px = band.px;
  std::vector<LegendItem> items = legendItems(text, with_unknown);
  const double sym_w = px * 1.6, gap = px * 0.4, spacing = px * 1.2;
  auto width_of = [&](const LegendItem& it) {
    const double chips = it.symbol == LegendItem::kRegions ? px * 1.2 : 0.0;
    return sym_w + chips + gap + (text && !it.text.empty() ? text->measure(it.text, px).width : 0.0);
  };
  const double right = map_box.x1;
  while (!items.empty())
  {
    double total = 0.0;
    for (const LegendItem& it : items)
      total += width_of(it) + spacing;
    if (right - total + spacing >= scale_end + px * 2)
      break;
    items.pop_back();
  }
  double total = 0.0;
  for (const LegendItem& it : items)
    total += width_of(it) + spacing;
  double x = right - total + spacing;
  for (const LegendItem& it : items)
  {
    const double w = it.symbol == LegendItem::kRegions ? sym_w + px * 1.2 : sym_w;
    addLegendSymbol(mesh, it.symbol, x, w, band, st);
    if (!it.text.empty())
      texts.push_back({ it.text, x + w + gap, band.baseline });
    x += width_of(it) + spacing;
  }
}

/// The S_i and E_i labels of the marked regions, placed clear of the markers and of each other.
std::vector<Label> markerLabels(const RunRecord& run, const std::vector<std::size_t>& marked,
                                const std::vector<Box>& marker_boxes, const SnapshotLayout& L, const Strokes& st,
                                TextRenderer& text, const Box& map_box)
{
  std::vector<Label> labels;
  for (const std::size_t r : marked)
  {
    const Region& reg = run.regions[r];
    labels.push_back({ "S" + std::to_string(reg.index), L.tileCenter(reg.start), st.s_r * 0.8, false });
    labels.push_back({ "E" + std::to_string(reg.index), L.tileCenter(reg.end), st.e_h * 0.9, true });
  }
  placeLabels(labels, marker_boxes, text, L.label_px, map_box);
  return labels;
}

/// The title (bold, shrunk to fit the width), the bottom band's text and the labels, composited on the image.
void drawText(Image& image, const Fonts& fonts, const std::string& title, const SnapshotLayout& L,
              const std::vector<LegendText>& legend_text, const std::vector<Label>& labels)
{
  double title_px = L.title_px;
  const double avail = L.width - 2 * std::max(8.0, std::round(L.width * 0.015));
  const double w = fonts.bold->measure(title, title_px).width;
  if (w > avail)
    title_px = std::max(8.0, title_px * avail / w);
  const double tw = fonts.bold->measure(title, title_px).width;
  fonts.bold->draw(image, title, std::max(0.0, (L.width - tw) / 2), L.map_top - std::round(L.title_px * 0.55), title_px,
                   kTextColour);
  for (const LegendText& t : legend_text)
    fonts.text->draw(image, t.text, t.x, t.baseline, L.label_px, kTextColour);
  for (const Label& l : labels)
    fonts.text->draw(image, l.text, l.x, l.baseline, L.label_px, kTextColour, true);
}

}  // namespace

Image renderSnapshot(const RunRecord& run, const TileGrid& grid, const SnapshotOptions& options)
{
  validateRun(run, grid);
  const OsMesaApi& gl = osmesa();  // fails early when OSMesa is missing
  const SnapshotLayout L = computeLayout(grid.cols, grid.rows, options);
  if (options.supersampling < 1 || options.supersampling > 4)
    throw SnapshotError("supersampling " + std::to_string(options.supersampling) + " is outside 1..4");
  const Strokes st(L.tile_px, std::max(1, std::min(options.supersampling, kMaxGlSize / std::max(L.width, L.height))));
  const std::vector<Rgb> tints = regionColours(run);
  const bool with_unknown = std::find(grid.tiles.begin(), grid.tiles.end(), GridTile::kUnknown) != grid.tiles.end();
  const Fonts fonts = loadFonts(options);

  // The layers, in final image pixels.
  const Box map_box{ L.map_left, L.map_top, L.map_left + L.tile_px * grid.cols, L.map_top + L.tile_px * grid.rows };
  Layers layers;
  if (options.show_grid && L.tile_px >= kGridMinTilePx)
    addGridLines(layers.grid_lines, grid, L, map_box);
  if (options.show_lanes && L.tile_px >= kLaneMinTilePx)
    addLanes(layers.lanes, run, L, tints, st);
  if (options.show_backtracks)
    addBacktracks(layers.casing, layers.backtracks, run, L, st);
  const std::vector<std::size_t> marked = markedRegions(run, st);
  const std::vector<Box> marker_boxes = addMarkers(layers.markers, run, marked, L, st);
  // The bottom band: scale bar (left), legend (right).
  std::vector<LegendText> legend_text;
  const Band band(L);
  const double scale_end = addScaleBar(layers.legend, legend_text, grid, L, band, fonts.text.get());
  if (options.show_legend)
    addLegend(layers.legend, legend_text, map_box, scale_end, band, st, fonts.text.get(), with_unknown);
  std::vector<Label> labels;
  if (fonts.text && options.show_labels && L.tile_px >= kLabelMinTilePx && run.regions.size() <= kMaxLabelledRegions)
    labels = markerLabels(run, marked, marker_boxes, L, st, *fonts.text, map_box);

  Image image = rasterise(gl, L, st.ss, grid.cols, grid.rows, tileTexels(run, grid, tints), map_box, layers.inOrder());
  if (fonts.text)
    drawText(image, fonts, options.title.empty() ? defaultTitle(run) : options.title, L, legend_text, labels);
  return image;
}

}  // namespace render
}  // namespace online_coverage
