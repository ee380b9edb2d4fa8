// Offscreen snapshots of a coverage run (OSMesa, no display): the paper's Fig. 6-8 as a PNG.
//
// ROS-free: reads core types only (RunRecord, GroundTruth, CoverageModel). The drawing is OpenGL into an
// OSMesa context (llvmpipe, software), text is rasterised with FreeType, the PNG written with libpng.
#pragma once

#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/run.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace online_coverage
{
namespace render
{
/// A snapshot that could not be made; what() names the file, the value or the missing facility.
class SnapshotError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// An 8-bit sRGB colour.
struct Rgb
{
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  constexpr bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  constexpr bool operator!=(const Rgb& o) const { return !(*this == o); }
};

// The colours of a snapshot (exposed so tests and other renderers can match them).
constexpr Rgb kBackgroundColour{ 255, 255, 255 };  //!< page around the map
constexpr Rgb kObstacleColour{ 45, 45, 48 };       //!< obstacle tiles, and tiles outside the workspace
constexpr Rgb kUnknownColour{ 150, 150, 150 };     //!< unknown tiles (only when drawn from a CoverageModel)
constexpr Rgb kFreeColour{ 246, 246, 242 };        //!< free tiles that no region covered
constexpr Rgb kBacktrackColour{ 214, 25, 28 };     //!< backtracking paths and their waypoints
constexpr Rgb kStartColour{ 20, 120, 60 };         //!< the filled disc of S_i
constexpr Rgb kEndColour{ 100, 40, 140 };          //!< the square ring of E_i
constexpr Rgb kTextColour{ 20, 20, 20 };           //!< title, labels, scale bar

/// The region tints: light, well-separated hues, none near the obstacle, unknown or backtracking colours.
/// Regions get them in order while no neighbour uses the same (see regionColours()).
constexpr std::array<Rgb, 12> kRegionPalette = { {
    { 120, 170, 225 },  // blue
    { 245, 180, 100 },  // orange
    { 145, 205, 120 },  // green
    { 190, 160, 225 },  // lavender
    { 250, 225, 110 },  // yellow
    { 110, 210, 200 },  // teal
    { 245, 160, 195 },  // pink
    { 200, 215, 100 },  // lime
    { 215, 170, 130 },  // tan
    { 160, 200, 245 },  // sky
    { 230, 140, 110 },  // salmon
    { 175, 225, 175 },  // mint
} };

/// The lane colour of a region: its tint darkened, so the lane stays visible on its own tiles.
Rgb laneColour(const Rgb& tint);

/// State of one tile of the grid a snapshot is drawn on.
enum class GridTile : std::uint8_t
{
  kFree,
  kObstacle,
  kUnknown,
};

/// The obstacle/known-tile grid under a run: from a ground truth (saved runs, the benchmark) or from the
/// live coverage model (the nodelet). Tile (i, j) is tiles[j * cols + i]; row j grows north.
struct TileGrid
{
  int cols = 0;
  int rows = 0;
  Eigen::Vector2d origin{ 0, 0 };  //!< lower-left corner of tile (0, 0) [m]
  double tile_size = 0.0;          //!< [m]
  std::vector<GridTile> tiles;

  GridTile at(const Tile& t) const { return tiles[static_cast<std::size_t>(t.j) * cols + t.i]; }
  bool contains(const Tile& t) const { return t.i >= 0 && t.j >= 0 && t.i < cols && t.j < rows; }
};

/// Free and obstacle tiles of a ground truth.
TileGrid gridFromGroundTruth(const GroundTruth& truth);
/// Free (free or covered), obstacle and unknown tiles of the coverage model M.
TileGrid gridFromModel(const CoverageModel& model);

/// What a snapshot shows, and how large it is.
struct SnapshotOptions
{
  int width = 1200;             //!< image width [px], 200..16000; the height follows the map's aspect
  std::string title;            //!< title line; empty: "<map> | <planner> | <criterion> | length, regions, coverage"
  bool show_labels = true;      //!< "S1", "E1", ... next to the markers (when tiles are at least 4 px)
  bool show_lanes = true;       //!< the boustrophedon lanes (when tiles are at least 2.5 px)
  bool show_backtracks = true;  //!< backtracking paths and their waypoints
  bool show_grid = true;        //!< faint tile borders (when tiles are at least 8 px)
  bool show_legend = true;      //!< scale bar and legend under the map (the scale bar is always drawn)
  int supersampling = 2;        //!< render at this factor and box-filter down (1 = off), 1..4
  /// A TrueType font; empty: $ONLINE_COVERAGE_FONT, then the search path of findFont().
  std::string font_path;
  /// Receives warnings (no font found: the snapshot is drawn without text). Empty: written to stderr.
  std::function<void(const std::string&)> warn;
};

/// An 8-bit RGB image, rows top-down (row 0 is the top of the picture).
struct Image
{
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  //!< rgb[3 * (y * width + x) + c]

  Rgb at(int x, int y) const
  {
    const std::size_t k = 3 * (static_cast<std::size_t>(y) * width + x);
    return { rgb[k], rgb[k + 1], rgb[k + 2] };
  }
};

/// Where things land in a snapshot [px, image coordinates: x right, y down, from the top-left corner].
struct SnapshotLayout
{
  int width = 0;
  int height = 0;
  double map_left = 0.0;  //!< left edge of tile column 0
  double map_top = 0.0;   //!< top edge of tile row rows-1
  double tile_px = 0.0;   //!< side of a tile
  int cols = 0;
  int rows = 0;
  double title_px = 0.0;    //!< title font size
  double label_px = 0.0;    //!< label font size
  double bottom_top = 0.0;  //!< top of the band with the scale bar and legend

  /// The pixel centre of a tile.
  Eigen::Vector2d tileCenter(const Tile& t) const
  {
    return { map_left + (t.i + 0.5) * tile_px, map_top + (rows - 1 - t.j + 0.5) * tile_px };
  }
  /// The pixel of a map-frame point, given the grid origin [m] and the tile size [m].
  Eigen::Vector2d worldToPixel(const Eigen::Vector2d& p, const Eigen::Vector2d& origin, double tile_size) const
  {
    return { map_left + (p.x() - origin.x()) / tile_size * tile_px,
             map_top + (rows - (p.y() - origin.y()) / tile_size) * tile_px };
  }
};

/// The layout of a cols x rows grid at the options' width. @throws SnapshotError for a bad width or grid
SnapshotLayout computeLayout(int cols, int rows, const SnapshotOptions& options = {});

/**
 * A colour per region (result[k] for run.regions[k]): kRegionPalette in order, skipping colours of regions
 * that share a tile border with it, then the least used one, so two regions share a colour only when the
 * palette is exhausted, and adjacent regions never do while the palette allows.
 */
std::vector<Rgb> regionColours(const RunRecord& run);

/// The default title line of a run.
std::string defaultTitle(const RunRecord& run);

/// The file name coverage_bench --snapshots gives a run: "<map>_<criterion>[_<selection>]_<planner>.png".
std::string snapshotFileName(const RunRecord& run);

/**
 * Checks that a run can be drawn on a grid: it has regions, its grid size, origin and tile size match, every
 * region and backtrack tile lies in the grid and no region tile is an obstacle.
 * @throws SnapshotError naming the first mismatch
 */
void validateRun(const RunRecord& run, const TileGrid& grid);

/**
 * Draws a run on its grid in an OSMesa context. Needs no display.
 * @throws SnapshotError when the run does not fit the grid (validateRun), the options are out of range, or no
 *         OSMesa context can be created
 */
Image renderSnapshot(const RunRecord& run, const TileGrid& grid, const SnapshotOptions& options = {});
Image renderSnapshot(const RunRecord& run, const GroundTruth& truth, const SnapshotOptions& options = {});
Image renderSnapshot(const RunRecord& run, const CoverageModel& model, const SnapshotOptions& options = {});

/// Writes an RGB image as PNG. @throws SnapshotError naming the file when its folder is missing or unwritable
void writePng(const std::string& path, const Image& image);

/// Checks, before any rendering, that a PNG can be written at path (its folder exists and is writable).
/// @throws SnapshotError naming the folder
void checkWritable(const std::string& path);

/// Creates a folder (and its parents) for snapshots and checks it is writable. @throws SnapshotError
void prepareOutputFolder(const std::string& folder);

/// renderSnapshot + writePng, checking the output folder first. @throws SnapshotError
void writeSnapshot(const std::string& path, const RunRecord& run, const TileGrid& grid,
                   const SnapshotOptions& options = {});
void writeSnapshot(const std::string& path, const RunRecord& run, const GroundTruth& truth,
                   const SnapshotOptions& options = {});

/// The default font search path: DejaVuSans.ttf of Debian's fonts-dejavu-core, then the same font where other
/// distributions put it.
const std::vector<std::string>& fontSearchPath();

/**
 * The TrueType font a snapshot uses: override if not empty, else $ONLINE_COVERAGE_FONT if set, else the first
 * file of fontSearchPath() that exists. @return empty when none exists (the snapshot then has no text)
 */
std::string findFont(const std::string& override_path = {});

}  // namespace render
}  // namespace online_coverage
