// Map loading: map_server semantics, the tiling rule, CoverageModel transforms, defaultStart, bad input.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/sensor.h>

#include <gtest/gtest.h>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#include "test_support.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace oc = online_coverage;
namespace fs = std::filesystem;

namespace
{
/// A temporary directory for this suite's files.
class TempDir : public online_coverage::testing_support::TempDir
{
public:
  TempDir() : online_coverage::testing_support::TempDir("oc_map_io") {}
};

void writePgm(const std::string& path, int w, int h, const std::vector<unsigned char>& px)
{
  ASSERT_EQ(px.size(), static_cast<std::size_t>(w) * h);
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << w << " " << h << "\n255\n";
  f.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size()));
  ASSERT_TRUE(f.good());
}

void writePng(const std::string& path, int w, int h, int comp, const std::vector<unsigned char>& px)
{
  ASSERT_EQ(px.size(), static_cast<std::size_t>(w) * h * comp);
  ASSERT_NE(stbi_write_png(path.c_str(), w, h, comp, px.data(), w * comp), 0);
}

struct YamlSpec
{
  std::string image;
  double resolution = 0.02;
  double ox = 0.0, oy = 0.0;
  int negate = 0;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  // empty: no mode key
};

void writeYaml(const std::string& path, const YamlSpec& s)
{
  std::ofstream f(path);
  f.precision(17);
  f << "image: " << s.image << "\nresolution: " << s.resolution << "\norigin: [" << s.ox << ", " << s.oy
    << ", 0.0]\nnegate: " << s.negate << "\noccupied_thresh: " << s.occupied_thresh
    << "\nfree_thresh: " << s.free_thresh << "\n";
  if (!s.mode.empty())
    f << "mode: " << s.mode << "\n";
  ASSERT_TRUE(f.good());
}

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream f(path);
  f << text;
  ASSERT_TRUE(f.good());
}

/// An in-memory occupancy image; rows given top (north) first, '#' occupied, '?' unknown, else free.
oc::OccupancyImage imageFromAscii(const std::vector<std::string>& rows)
{
  oc::OccupancyImage img;
  img.height = static_cast<int>(rows.size());
  img.width = static_cast<int>(rows.front().size());
  for (const auto& r : rows)
    for (char c : r)
      img.cells.push_back(c == '#' ? 100 : (c == '?' ? -1 : 0));
  return img;
}

oc::MapMetadata metadata(double resolution, const std::string& name = "in_memory.yaml")
{
  oc::MapMetadata m;
  m.yaml_path = name;
  m.resolution = resolution;
  return m;
}

/// The tile pattern as a string per row, north first: '.' free, '#' not free.
std::vector<std::string> pattern(const oc::GroundTruth& gt)
{
  std::vector<std::string> out;
  for (int j = gt.rows - 1; j >= 0; --j)
  {
    std::string row;
    for (int i = 0; i < gt.cols; ++i)
      row += gt.isFree({ i, j }) ? '.' : '#';
    out.push_back(row);
  }
  return out;
}

template <typename F>
std::string thrownMessage(F&& f)
{
  try
  {
    f();
  }
  catch (const oc::MapLoadError& e)
  {
    return e.what();
  }
  catch (const std::exception& e)
  {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO EXCEPTION";
}

#define EXPECT_MAP_LOAD_ERROR_MENTIONING(statement, needle)                                                   \
  do                                                                                                          \
  {                                                                                                           \
    const std::string _msg = thrownMessage([&] { statement; });                                               \
    EXPECT_NE(_msg, "NO EXCEPTION") << #statement;                                                            \
    EXPECT_EQ(_msg.find("WRONG EXCEPTION TYPE"), std::string::npos) << _msg;                                  \
    EXPECT_NE(_msg.find(needle), std::string::npos) << "message '" << _msg << "' lacks '" << (needle) << "'"; \
  } while (0)

class MapIoTest : public testing::Test
{
protected:
  /// Writes a one-row grey PGM of the given values with a YAML and returns the decoded occupancy row.
  std::vector<int> decodeGreyRow(const std::vector<unsigned char>& values, YamlSpec spec)
  {
    const std::string img = dir_.file("row.pgm"), yaml = dir_.file("row.yaml");
    writePgm(img, static_cast<int>(values.size()), 1, values);
    spec.image = "row.pgm";
    writeYaml(yaml, spec);
    return cellsOf(oc::loadOccupancyImage(oc::loadMapMetadata(yaml)));
  }
  std::vector<int> decodePngRow(const std::vector<unsigned char>& px, int comp, YamlSpec spec = {})
  {
    const std::string img = dir_.file("row.png"), yaml = dir_.file("row_png.yaml");
    writePng(img, static_cast<int>(px.size() / comp), 1, comp, px);
    spec.image = "row.png";
    writeYaml(yaml, spec);
    return cellsOf(oc::loadOccupancyImage(oc::loadMapMetadata(yaml)));
  }
  static std::vector<int> cellsOf(const oc::OccupancyImage& img)
  {
    return std::vector<int>(img.cells.begin(), img.cells.end());
  }
  /// A valid 40 x 40 px all-free map (4 x 4 tiles at 0.1 m radius) with its YAML; returns the YAML path.
  std::string validMap(const std::string& stem = "valid")
  {
    writePgm(dir_.file(stem + ".pgm"), 40, 40, std::vector<unsigned char>(1600, 254));
    YamlSpec s;
    s.image = stem + ".pgm";
    writeYaml(dir_.file(stem + ".yaml"), s);
    return dir_.file(stem + ".yaml");
  }

  TempDir dir_;
};

// ---------------------------------------------------------------- map_server pixel semantics

TEST_F(MapIoTest, TrinaryThresholdsAreStrict)
{
  YamlSpec s;
  s.free_thresh = 0.2;      // 204 -> occ exactly 0.2: not free
  s.occupied_thresh = 0.6;  // 102 -> occ exactly 0.6: not occupied
  const auto cells = decodeGreyRow({ 254, 0, 205, 204, 102, 101, 255, 128 }, s);
  EXPECT_EQ(cells, (std::vector<int>{ 0, 100, 0, -1, -1, 100, 0, -1 }));
}

TEST_F(MapIoTest, DefaultThresholdsMakeMapServerGreyUnknown)
{
  // The map_server convention: 254 free, 0 occupied, 205 unknown with 0.196 / 0.65.
  const auto cells = decodeGreyRow({ 254, 0, 205, 206, 89, 90 }, YamlSpec{});
  // 206: occ 0.1922 < 0.196 free; 89: occ 0.651 > 0.65 occupied; 90: occ 0.647 unknown.
  EXPECT_EQ(cells, (std::vector<int>{ 0, 100, -1, 0, 100, -1 }));
}

TEST_F(MapIoTest, NegateSwapsBlackAndWhite)
{
  YamlSpec s;
  s.negate = 1;
  const auto cells = decodeGreyRow({ 254, 0, 1, 205, 128 }, s);
  EXPECT_EQ(cells, (std::vector<int>{ 100, 0, 0, 100, -1 }));
}

TEST_F(MapIoTest, ModeKeyIsOptionalAndTrinaryByDefault)
{
  YamlSpec s;
  s.mode = "";
  const auto cells = decodeGreyRow({ 254, 0, 128 }, s);
  EXPECT_EQ(cells, (std::vector<int>{ 0, 100, -1 }));
}

TEST_F(MapIoTest, RgbChannelsAreAveraged)
{
  const auto cells = decodePngRow(
      {
          254, 254, 254,  // free
          255, 255, 0,    // mean 170: occ 0.333 -> unknown (the red channel alone would be free)
          255, 0, 0,      // mean 85: occ 0.667 -> occupied (red alone would be free)
          0, 255, 255,    // mean 170: unknown (red alone would be occupied)
          0, 0, 0,        // occupied
          250, 255, 255,  // mean 253.3: free
      },
      3);
  EXPECT_EQ(cells, (std::vector<int>{ 0, -1, 100, -1, 100, 0 }));
}

TEST_F(MapIoTest, AlphaIsNotAveragedInRgba)
{
  const auto cells = decodePngRow(
      {
          254, 254, 254, 0,    // free; alpha averaged in would give mean 190.5 -> unknown
          0, 0, 0, 255,        // occupied
          128, 128, 128, 0,    // unknown
          254, 254, 254, 128,  // free (trinary ignores alpha)
      },
      4);
  EXPECT_EQ(cells, (std::vector<int>{ 0, 100, -1, 0 }));
}

TEST_F(MapIoTest, AlphaIsNotAveragedInGreyAlpha)
{
  const auto cells = decodePngRow(
      {
          254, 0,    // free; averaged with alpha: 127 -> unknown
          0, 255,    // occupied; averaged with alpha: 127.5 -> unknown
          205, 255,  // unknown
      },
      2);
  EXPECT_EQ(cells, (std::vector<int>{ 0, 100, -1 }));
}

TEST_F(MapIoTest, TrinaryGivesOnlyThreeValues)
{
  std::vector<unsigned char> all(256);
  for (int v = 0; v < 256; ++v)
    all[v] = static_cast<unsigned char>(v);
  for (int c : decodeGreyRow(all, YamlSpec{}))
    EXPECT_TRUE(c == -1 || c == 0 || c == 100) << c;
}

TEST_F(MapIoTest, ScaleModeScalesBetweenThresholds)
{
  YamlSpec s;
  s.mode = "scale";
  // 128: occ 0.498 -> 1 + 98 * (0.498 - 0.196) / (0.65 - 0.196) = 66.2 -> 66 (map_server truncates).
  const auto cells = decodeGreyRow({ 254, 0, 128 }, s);
  EXPECT_EQ(cells, (std::vector<int>{ 0, 100, 66 }));
}

// map_server (and map_io.h: "scale ... alpha 0 unknown") makes a pixel between the thresholds unknown
// only when its alpha is 0; a half-transparent pixel is still scaled.
TEST_F(MapIoTest, ScaleModeOnlyFullyTransparentIsUnknown)
{
  YamlSpec s;
  s.mode = "scale";
  const auto cells = decodePngRow({ 128, 128, 128, 128, 128, 128, 128, 0, 128, 128, 128, 255 }, 4, s);
  EXPECT_EQ(cells, (std::vector<int>{ 66, -1, 66 }));
}

TEST_F(MapIoTest, RawModeIsTheAveragedValue)
{
  YamlSpec s;
  s.mode = "raw";
  const auto cells = decodeGreyRow({ 0, 10, 100 }, s);
  EXPECT_EQ(cells, (std::vector<int>{ 0, 10, 100 }));
}

// map_server applies negate before raw mode (color_avg = 255 - color_avg, then value = color_avg):
// 245 becomes 10 and 155 becomes 100.
TEST_F(MapIoTest, RawModeAppliesNegateLikeMapServer)
{
  YamlSpec s;
  s.mode = "raw";
  s.negate = 1;
  const auto cells = decodeGreyRow({ 245, 155 }, s);
  EXPECT_EQ(cells, (std::vector<int>{ 10, 100 }));
}

// ---------------------------------------------------------------- metadata

TEST_F(MapIoTest, MetadataIsReadAndImageResolvedRelativeToYaml)
{
  YamlSpec s;
  s.image = "sub/pic.pgm";
  s.resolution = 0.05;
  s.ox = -3.5;
  s.oy = 1.25;
  s.negate = 1;
  s.occupied_thresh = 0.7;
  s.free_thresh = 0.1;
  s.mode = "raw";
  writeYaml(dir_.file("meta.yaml"), s);
  const oc::MapMetadata m = oc::loadMapMetadata(dir_.file("meta.yaml"));
  EXPECT_EQ(m.yaml_path, dir_.file("meta.yaml"));
  EXPECT_EQ(fs::path(m.image_path), fs::path(dir_.file("sub/pic.pgm")));
  EXPECT_DOUBLE_EQ(m.resolution, 0.05);
  EXPECT_DOUBLE_EQ(m.origin.x(), -3.5);
  EXPECT_DOUBLE_EQ(m.origin.y(), 1.25);
  EXPECT_TRUE(m.negate);
  EXPECT_DOUBLE_EQ(m.occupied_thresh, 0.7);
  EXPECT_DOUBLE_EQ(m.free_thresh, 0.1);
  EXPECT_EQ(m.mode, oc::MapMode::kRaw);
}

TEST_F(MapIoTest, AbsoluteImagePathIsKept)
{
  TempDir other;
  writePgm(other.file("abs.pgm"), 20, 20, std::vector<unsigned char>(400, 254));
  YamlSpec s;
  s.image = other.file("abs.pgm");
  writeYaml(dir_.file("abs.yaml"), s);
  const auto gt = oc::loadGroundTruth(dir_.file("abs.yaml"), 0.1);
  EXPECT_EQ(gt.metadata.image_path, other.file("abs.pgm"));
  EXPECT_EQ(gt.cols, 2);
  EXPECT_EQ(gt.rows, 2);
}

// ---------------------------------------------------------------- the tiling rule

TEST(Tiling, ImageRowZeroIsNorth)
{
  // 40 x 20 px at 0.02 m/px, tiles of 0.2 m: 4 x 2 tiles. One occupied pixel in image row 3 (the top
  // tile row), column 25 (tile column 2); one in the bottom image row, column 5.
  std::vector<std::string> rows(20, std::string(40, '.'));
  rows[3][25] = '#';
  rows[19][5] = '#';
  const auto gt = oc::tileMap(metadata(0.02), imageFromAscii(rows), 0.2);
  ASSERT_EQ(gt.cols, 4);
  ASSERT_EQ(gt.rows, 2);
  EXPECT_EQ(pattern(gt), (std::vector<std::string>{ "..#.", "#..." }));
  EXPECT_FALSE(gt.isFree({ 2, 1 }));
  EXPECT_FALSE(gt.isFree({ 0, 0 }));
  EXPECT_TRUE(gt.isFree({ 2, 0 }));
  EXPECT_TRUE(gt.isFree({ 0, 1 }));
}

TEST(Tiling, TilesReachingPastTheImageAreObstacles)
{
  // 25 x 15 px = 0.5 x 0.3 m: 3 x 2 tiles of 0.2 m; column 2 and row 1 reach past the image.
  const std::vector<std::string> rows(15, std::string(25, '.'));
  const auto gt = oc::tileMap(metadata(0.02), imageFromAscii(rows), 0.2);
  ASSERT_EQ(gt.cols, 3);
  ASSERT_EQ(gt.rows, 2);
  EXPECT_EQ(pattern(gt), (std::vector<std::string>{ "###", "..#" }));
}

TEST(Tiling, OnlyPixelsWhoseCentreLiesInTheTileCount)
{
  // 0.03 m pixels, 0.08 m tiles: pixel columns 0-2 have centres in tile 0 (pixel 2 spans [0.06, 0.09],
  // overlapping tile 1), 3-4 in tile 1, 5-7 in tile 2. Rows likewise, counted from the bottom.
  std::vector<std::string> rows(8, std::string(8, '.'));
  rows[0][2] = '#';  // top image row, column 2: tile (0, 2)
  rows[7][3] = '#';  // bottom image row, column 3: tile (1, 0)
  rows[2][7] = '#';  // image row 2 (centre y = 0.165): tile row 2, column 7: tile (2, 2)
  const auto gt = oc::tileMap(metadata(0.03), imageFromAscii(rows), 0.08);
  ASSERT_EQ(gt.cols, 3);
  ASSERT_EQ(gt.rows, 3);
  EXPECT_EQ(pattern(gt), (std::vector<std::string>{ "#.#", "...", ".#." }));
}

TEST(Tiling, OneUnknownOrOccupiedPixelBlocksTheTile)
{
  std::vector<std::string> rows(20, std::string(20, '.'));
  rows[0][0] = '?';    // unknown pixel in tile (0, 1)
  rows[19][19] = '#';  // occupied pixel in tile (1, 0)
  const auto gt = oc::tileMap(metadata(0.02), imageFromAscii(rows), 0.2);
  EXPECT_EQ(pattern(gt), (std::vector<std::string>{ "#.", ".#" }));
}

TEST(Tiling, GridOriginAndTileSizeComeFromMetadata)
{
  oc::MapMetadata m = metadata(0.02);
  m.origin = Eigen::Vector3d(-1.0, 2.0, 0.0);
  const auto gt = oc::tileMap(m, imageFromAscii(std::vector<std::string>(20, std::string(40, '.'))), 0.2);
  EXPECT_DOUBLE_EQ(gt.origin.x(), -1.0);
  EXPECT_DOUBLE_EQ(gt.origin.y(), 2.0);
  EXPECT_DOUBLE_EQ(gt.tile_size, 0.2);
  EXPECT_NEAR(gt.tileCenter({ 3, 1 }).x(), -1.0 + 0.7, 1e-12);
  EXPECT_NEAR(gt.tileCenter({ 3, 1 }).y(), 2.0 + 0.3, 1e-12);
}

TEST(Tiling, TileWithoutPixelCentreThrows)
{
  // 0.02 m pixels, 0.015 m tiles: pixel centres 0.01, 0.03, 0.05 fall in tiles 0, 2, 3; tile 1 has none.
  const std::string msg = thrownMessage([] {
    oc::tileMap(metadata(0.02, "tiny.yaml"), imageFromAscii({ "...", "...", "..." }), 0.015);
  });
  EXPECT_NE(msg.find("tiny.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.015"), std::string::npos) << msg;
}

TEST(Tiling, NonPositiveTileSizeThrows)
{
  const auto img = imageFromAscii({ "..", ".." });
  EXPECT_THROW(oc::tileMap(metadata(0.02), img, 0.0), oc::MapLoadError);
  EXPECT_THROW(oc::tileMap(metadata(0.02), img, -0.2), oc::MapLoadError);
  EXPECT_THROW(oc::tileMap(metadata(0.02), img, std::numeric_limits<double>::quiet_NaN()), oc::MapLoadError);
}

TEST_F(MapIoTest, LoadGroundTruthUsesTwiceTheRobotRadius)
{
  // 60 x 40 px = 1.2 x 0.8 m; robot radius 0.2 -> 0.4 m tiles (3 x 2), radius 0.1 -> 0.2 m tiles (6 x 4).
  std::vector<unsigned char> px(60 * 40, 254);
  px[0 * 60 + 59] = 0;  // top-right pixel
  writePgm(dir_.file("r.pgm"), 60, 40, px);
  YamlSpec s;
  s.image = "r.pgm";
  s.ox = 0.5;
  s.oy = -0.25;
  writeYaml(dir_.file("r.yaml"), s);
  const auto big = oc::loadGroundTruth(dir_.file("r.yaml"), 0.2);
  EXPECT_EQ(big.cols, 3);
  EXPECT_EQ(big.rows, 2);
  EXPECT_DOUBLE_EQ(big.tile_size, 0.4);
  EXPECT_EQ(pattern(big), (std::vector<std::string>{ "..#", "..." }));
  EXPECT_DOUBLE_EQ(big.origin.x(), 0.5);
  EXPECT_DOUBLE_EQ(big.origin.y(), -0.25);
  const auto small = oc::loadGroundTruth(dir_.file("r.yaml"), 0.1);
  EXPECT_EQ(small.cols, 6);
  EXPECT_EQ(small.rows, 4);
  EXPECT_DOUBLE_EQ(small.tile_size, 0.2);
  EXPECT_FALSE(small.isFree({ 5, 3 }));
  EXPECT_TRUE(small.isFree({ 4, 3 }));
  EXPECT_TRUE(small.isFree({ 5, 2 }));
}

TEST_F(MapIoTest, PixelsMapIntoTheModelTileThatContainsThem)
{
  // Random obstacle pixels: the model tile containing each occupied pixel centre is not free.
  const int w = 57, h = 43;
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h, 254);
  std::srand(7);
  for (int k = 0; k < 60; ++k)
    px[static_cast<std::size_t>(std::rand() % (w * h))] = 0;
  writePgm(dir_.file("rnd.pgm"), w, h, px);
  YamlSpec s;
  s.image = "rnd.pgm";
  s.ox = -0.3;
  s.oy = 0.7;
  writeYaml(dir_.file("rnd.yaml"), s);
  const auto gt = oc::loadGroundTruth(dir_.file("rnd.yaml"), 0.1);
  const oc::CoverageModel model = oc::makeModel(gt);
  int free_pixels_in_blocked_tiles = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const Eigen::Vector2d p(-0.3 + (c + 0.5) * 0.02, 0.7 + (h - 1 - r + 0.5) * 0.02);
      const auto t = model.worldToTile(p);
      ASSERT_TRUE(t.has_value());
      if (px[static_cast<std::size_t>(r) * w + c] == 0)
        EXPECT_FALSE(gt.isFree(*t)) << "pixel " << c << "," << r;
      else if (!gt.isFree(*t))
        ++free_pixels_in_blocked_tiles;
    }
  EXPECT_GT(free_pixels_in_blocked_tiles, 0);
  // Every free tile: all its pixels are free (the converse).
  for (int j = 0; j < gt.rows; ++j)
    for (int i = 0; i < gt.cols; ++i)
    {
      if (!gt.isFree({ i, j }))
        continue;
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
        {
          const Eigen::Vector2d p(-0.3 + (c + 0.5) * 0.02, 0.7 + (h - 1 - r + 0.5) * 0.02);
          if (*model.worldToTile(p) == oc::Tile{ i, j })
          {
            EXPECT_NE(px[static_cast<std::size_t>(r) * w + c], 0);
          }
        }
    }
}

// ---------------------------------------------------------------- the package's fixture maps

/// The tiling rule computed independently from the image file (trinary, no negate, integer ratio not assumed).
std::vector<std::string> referenceTiling(const std::string& yaml, double tile)
{
  const oc::MapMetadata m = oc::loadMapMetadata(yaml);
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(m.image_path.c_str(), &w, &h, &n, 0);
  if (!data)
    return {};
  const int colours = (n == 2 || n == 4) ? n - 1 : n;
  const int cols = static_cast<int>(std::ceil(w * m.resolution / tile - 1e-9));
  const int rows = static_cast<int>(std::ceil(h * m.resolution / tile - 1e-9));
  std::vector<std::string> out(rows, std::string(cols, '.'));  // out[row from north]
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const unsigned char* p = data + (static_cast<std::size_t>(r) * w + c) * n;
      double sum = 0;
      for (int k = 0; k < colours; ++k)
        sum += p[k];
      double occ = (255.0 - sum / colours) / 255.0;
      if (m.negate)
        occ = 1.0 - occ;
      const int i = static_cast<int>(std::floor((c + 0.5) * m.resolution / tile + 1e-9));
      const int j = static_cast<int>(std::floor((h - 1 - r + 0.5) * m.resolution / tile + 1e-9));
      if (!(occ < m.free_thresh))
        out[rows - 1 - j][i] = '#';
    }
  stbi_image_free(data);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      if ((i + 1) * tile > w * m.resolution + 1e-9 || (j + 1) * tile > h * m.resolution + 1e-9)
        out[rows - 1 - j][i] = '#';
  return out;
}

class FixtureMap : public testing::TestWithParam<std::string>
{};

TEST_P(FixtureMap, TilingMatchesAnIndependentComputation)
{
  const std::string yaml = std::string(MAPS_DIR) + "/" + GetParam();
  if (!fs::exists(yaml))
    GTEST_SKIP() << yaml << " does not exist";
  const auto gt = oc::loadGroundTruth(yaml, 0.1);
  const auto expected = referenceTiling(yaml, 0.2);
  ASSERT_FALSE(expected.empty()) << "stb cannot read the image of " << yaml;
  EXPECT_EQ(pattern(gt), expected);
  std::size_t free_tiles = 0;
  for (auto f : gt.free)
    free_tiles += f != 0;
  EXPECT_GT(free_tiles, 0u);
  // The default start is a free tile.
  EXPECT_TRUE(gt.isFree(oc::defaultStart(gt)));
}

INSTANTIATE_TEST_SUITE_P(PackageMaps, FixtureMap,
                         testing::Values("test/empty_room.yaml", "test/u_trap.yaml", "test/corridor_1tile.yaml",
                                         "test/diagonal_gap.yaml", "test/two_rooms_closed.yaml", "test/rgb_room.yaml",
                                         "test/grey_alpha_room.yaml", "map1.yaml", "map8.yaml"),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string n = fs::path(info.param).stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c)))
                               c = '_';
                           return n;
                         });

// ---------------------------------------------------------------- CoverageModel transforms and states

TEST(CoverageModelTransforms, TileCentresAndWorldToTile)
{
  const oc::CoverageModel m(4, 3, Eigen::Vector2d(-1.5, 2.0), 0.25);
  EXPECT_EQ(m.cols(), 4);
  EXPECT_EQ(m.rows(), 3);
  EXPECT_EQ(m.size(), 12u);
  EXPECT_DOUBLE_EQ(m.tileCenter({ 0, 0 }).x(), -1.375);
  EXPECT_DOUBLE_EQ(m.tileCenter({ 0, 0 }).y(), 2.125);
  EXPECT_DOUBLE_EQ(m.tileCenter({ 3, 2 }).x(), -0.625);
  EXPECT_DOUBLE_EQ(m.tileCenter({ 3, 2 }).y(), 2.625);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i)
    {
      const auto t = m.worldToTile(m.tileCenter({ i, j }));
      ASSERT_TRUE(t.has_value());
      EXPECT_EQ(*t, (oc::Tile{ i, j }));
      EXPECT_EQ(m.tileAt(m.index({ i, j })), (oc::Tile{ i, j }));
    }
  // Lower-left corners belong to the tile, upper-right edges to the next one.
  EXPECT_EQ(*m.worldToTile(Eigen::Vector2d(-1.5, 2.0)), (oc::Tile{ 0, 0 }));
  EXPECT_EQ(*m.worldToTile(Eigen::Vector2d(-1.25, 2.25)), (oc::Tile{ 1, 1 }));
  EXPECT_EQ(*m.worldToTile(Eigen::Vector2d(-0.5 - 1e-9, 2.75 - 1e-9)), (oc::Tile{ 3, 2 }));
  EXPECT_FALSE(m.worldToTile(Eigen::Vector2d(-0.5, 2.5)).has_value());   // x at the east edge
  EXPECT_FALSE(m.worldToTile(Eigen::Vector2d(-1.0, 2.75)).has_value());  // y at the north edge
  EXPECT_FALSE(m.worldToTile(Eigen::Vector2d(-1.5 - 1e-9, 2.1)).has_value());
  EXPECT_FALSE(m.worldToTile(Eigen::Vector2d(-1.0, 2.0 - 1e-9)).has_value());
  EXPECT_FALSE(m.worldToTile(Eigen::Vector2d(std::nan(""), 2.1)).has_value());
  EXPECT_FALSE(m.worldToTile(Eigen::Vector2d(-1.0, std::numeric_limits<double>::infinity())).has_value());
  EXPECT_EQ(m.worldToTileUnchecked(Eigen::Vector2d(-1.6, 1.9)), (oc::Tile{ -1, -1 }));
  EXPECT_EQ(m.worldToTileUnchecked(Eigen::Vector2d(0.0, 3.0)), (oc::Tile{ 6, 4 }));
}

TEST(CoverageModelTransforms, OutsideTilesAreObstacles)
{
  const oc::CoverageModel m(2, 2, Eigen::Vector2d::Zero(), 0.2);
  EXPECT_EQ(m.state({ 0, 0 }), oc::TileState::kUnknown);
  EXPECT_EQ(m.state({ -1, 0 }), oc::TileState::kObstacle);
  EXPECT_EQ(m.state({ 0, 2 }), oc::TileState::kObstacle);
  EXPECT_FALSE(m.traversable({ 2, 2 }));
}

TEST(CoverageModelTransforms, InvalidSizesThrow)
{
  EXPECT_THROW(oc::CoverageModel(0, 3, Eigen::Vector2d::Zero(), 0.2), std::invalid_argument);
  EXPECT_THROW(oc::CoverageModel(3, -1, Eigen::Vector2d::Zero(), 0.2), std::invalid_argument);
  EXPECT_THROW(oc::CoverageModel(3, 3, Eigen::Vector2d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(oc::CoverageModel(3, 3, Eigen::Vector2d::Zero(), std::nan("")), std::invalid_argument);
}

TEST(CoverageModelStates, ObserveMarkCoveredAndJournal)
{
  oc::CoverageModel m(3, 1, Eigen::Vector2d::Zero(), 0.2);
  EXPECT_TRUE(m.observe({ 0, 0 }, oc::Observation::kFree));
  EXPECT_FALSE(m.observe({ 0, 0 }, oc::Observation::kFree));
  EXPECT_TRUE(m.markCovered({ 0, 0 }));
  EXPECT_FALSE(m.markCovered({ 0, 0 }));
  EXPECT_FALSE(m.observe({ 0, 0 }, oc::Observation::kFree));  // covered stays covered
  EXPECT_EQ(m.state({ 0, 0 }), oc::TileState::kCovered);
  EXPECT_FALSE(m.markCovered({ 1, 0 }));  // unknown: not covered
  EXPECT_TRUE(m.observe({ 1, 0 }, oc::Observation::kObstacle));
  EXPECT_TRUE(m.observe({ 1, 0 }, oc::Observation::kFree));  // obstacle -> free on a free reading
  EXPECT_TRUE(m.observe({ 0, 0 }, oc::Observation::kObstacle));
  EXPECT_FALSE(m.observe({ 5, 0 }, oc::Observation::kFree));
  EXPECT_EQ(m.count(oc::TileState::kUnknown), 1u);
  EXPECT_EQ(m.count(oc::TileState::kFree), 1u);
  EXPECT_EQ(m.count(oc::TileState::kObstacle), 1u);
  EXPECT_EQ(m.count(oc::TileState::kCovered), 0u);
  ASSERT_EQ(m.journal().size(), 5u);
  EXPECT_EQ(m.journal()[0].index, 0);
  EXPECT_EQ(m.journal()[0].before, oc::TileState::kUnknown);
  EXPECT_EQ(m.journal()[0].after, oc::TileState::kFree);
  EXPECT_EQ(m.journal()[1].after, oc::TileState::kCovered);
  EXPECT_EQ(m.journal()[4].before, oc::TileState::kCovered);
  EXPECT_EQ(m.journal()[4].after, oc::TileState::kObstacle);
}

// ---------------------------------------------------------------- ASCII maps and defaultStart

TEST(AsciiMaps, FirstStringIsNorth)
{
  const std::vector<std::string> rows{ "#S.", "..G" };
  const auto gt = oc::groundTruthFromAscii(rows, 0.2);
  EXPECT_EQ(gt.cols, 3);
  EXPECT_EQ(gt.rows, 2);
  EXPECT_FALSE(gt.isFree({ 0, 1 }));
  EXPECT_TRUE(gt.isFree({ 0, 0 }));
  EXPECT_EQ(oc::findMark(rows, 'S'), (oc::Tile{ 1, 1 }));
  EXPECT_EQ(oc::findMark(rows, 'G'), (oc::Tile{ 2, 0 }));
  EXPECT_THROW(oc::findMark(rows, 'X'), oc::MapLoadError);
}

TEST(DefaultStart, LargestComponentNearestTheCentre)
{
  // Two 2-tile rooms lie next to the grid centre; the 24-tile ring around them is the largest
  // component, so the start is the ring tile nearest the centre.
  const std::vector<std::string> rows{
    "###########",  //
    "#.........#",  //
    "#.#######.#",  //
    "#.#..#..#.#",  //
    "#.#######.#",  //
    "#.........#",  //
    "###########",  //
  };
  const auto gt = oc::groundTruthFromAscii(rows);
  // The grid centre is the centre of tile (5, 3); ring tiles (5, 1) and (5, 5) are both 2 tiles away
  // from it: the tie goes to the smaller row.
  EXPECT_EQ(oc::defaultStart(gt), (oc::Tile{ 5, 1 }));
}

TEST(DefaultStart, TiesGoToSmallestRowThenColumn)
{
  const auto gt = oc::groundTruthFromAscii({ "....", "....", "....", "...." });
  EXPECT_EQ(oc::defaultStart(gt), (oc::Tile{ 1, 1 }));
  // Diagonal contact does not join components: the 3-tile L beats the 2-tile bar.
  const auto gt2 = oc::groundTruthFromAscii({ "..##", "##.#", "##..", "####" });
  // Components: {(0,3),(1,3)} size 2 and {(2,2),(2,1),(3,1)} size 3; (2,1) and (2,2) are equally
  // near the centre (2, 2) in tile-corner units: the smaller row wins.
  EXPECT_EQ(oc::defaultStart(gt2), (oc::Tile{ 2, 1 }));
}

TEST(DefaultStart, NoFreeTileThrows)
{
  const auto gt = oc::groundTruthFromAscii({ "###", "###" });
  EXPECT_THROW(oc::defaultStart(gt), oc::MapLoadError);
}

// ---------------------------------------------------------------- bad input

TEST_F(MapIoTest, MissingYamlFile)
{
  const std::string path = dir_.file("nope/does_not_exist.yaml");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(path, 0.1), path);
}

TEST_F(MapIoTest, MalformedYaml)
{
  writePgm(dir_.file("ok.pgm"), 20, 20, std::vector<unsigned char>(400, 254));
  writeText(dir_.file("bad.yaml"), "image: ok.pgm\nresolution: 0.02\norigin: [0.0, 0.0, 0.0\nnegate: 0\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("bad.yaml"), 0.1), dir_.file("bad.yaml"));
  writeText(dir_.file("scalar.yaml"), "just a string\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("scalar.yaml"), 0.1), dir_.file("scalar.yaml"));
  writeText(dir_.file("empty.yaml"), "");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("empty.yaml"), 0.1), dir_.file("empty.yaml"));
}

TEST_F(MapIoTest, MissingKeyIsNamed)
{
  writePgm(dir_.file("ok.pgm"), 20, 20, std::vector<unsigned char>(400, 254));
  const std::string base =
      "image: ok.pgm\nresolution: 0.02\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  for (const std::string key : { "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh" })
  {
    std::string text;
    std::size_t pos = 0;
    while (pos < base.size())
    {
      const std::size_t end = base.find('\n', pos);
      const std::string line = base.substr(pos, end - pos + 1);
      if (line.rfind(key + ":", 0) != 0)
        text += line;
      pos = end + 1;
    }
    const std::string yaml = dir_.file("no_" + key + ".yaml");
    writeText(yaml, text);
    const std::string msg = thrownMessage([&] { oc::loadGroundTruth(yaml, 0.1); });
    EXPECT_NE(msg.find(yaml), std::string::npos) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
  }
}

TEST_F(MapIoTest, InvalidValuesAreNamed)
{
  writePgm(dir_.file("ok.pgm"), 20, 20, std::vector<unsigned char>(400, 254));
  const std::string head = "image: ok.pgm\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n";
  writeText(dir_.file("res.yaml"), head + "resolution: -0.02\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("res.yaml"), 0.1), "resolution");
  writeText(dir_.file("resx.yaml"), head + "resolution: abc\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("resx.yaml"), 0.1), "abc");
  writeText(dir_.file("thr.yaml"), head + "resolution: 0.02\noccupied_thresh: 0.1\nfree_thresh: 0.5\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("thr.yaml"), 0.1), "thr.yaml");
  writeText(dir_.file("mode.yaml"),
            head + "resolution: 0.02\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: fancy\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("mode.yaml"), 0.1), "fancy");
  writeText(dir_.file("orig.yaml"),
            "image: ok.pgm\norigin: [0.0, 0.0]\nnegate: 0\nresolution: 0.02\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\n");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("orig.yaml"), 0.1), "origin");
}

TEST_F(MapIoTest, MissingImage)
{
  YamlSpec s;
  s.image = "ghost.pgm";
  writeYaml(dir_.file("ghost.yaml"), s);
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("ghost.yaml"), 0.1), "ghost.pgm");
}

TEST_F(MapIoTest, NotAnImage)
{
  writeText(dir_.file("text.png"), "This is a text file, not an image.\n");
  YamlSpec s;
  s.image = "text.png";
  writeYaml(dir_.file("text.yaml"), s);
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(dir_.file("text.yaml"), 0.1), "text.png");
}

TEST_F(MapIoTest, NonPositiveRobotRadius)
{
  const std::string yaml = validMap();
  EXPECT_NO_THROW(oc::loadGroundTruth(yaml, 0.1));
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(yaml, 0.0), "robot radius");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(yaml, -1.0), "-1");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(yaml, std::nan("")), "robot radius");
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(yaml, std::numeric_limits<double>::infinity()), "robot radius");
}

TEST_F(MapIoTest, RobotRadiusTooSmallForThePixels)
{
  const std::string yaml = validMap();
  // 0.002 m tiles at 0.02 m/px: most tiles hold no pixel centre.
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(yaml, 0.001), yaml);
  EXPECT_MAP_LOAD_ERROR_MENTIONING(oc::loadGroundTruth(yaml, 0.001), "0.002");
  // Exactly one pixel per tile is fine.
  const auto gt = oc::loadGroundTruth(yaml, 0.01);
  EXPECT_EQ(gt.cols, 40);
  EXPECT_EQ(gt.rows, 40);
}

TEST(SharedBadInputFixtures, EachThrowsNamingTheFile)
{
  const std::string dir = TEST_DATA_DIR;
  const std::vector<std::pair<std::string, std::string>> cases{
    { "malformed.yaml", "malformed.yaml" },
    { "missing_image.yaml", "does_not_exist" },
    { "not_an_image.yaml", "not_an_image.png" },
    { "missing_key.yaml", "resolution" },
  };
  int checked = 0;
  for (const auto& [file, needle] : cases)
  {
    const std::string path = dir + "/" + file;
    if (!fs::exists(path))
      continue;
    ++checked;
    const std::string msg = thrownMessage([&] { oc::loadGroundTruth(path, 0.1); });
    EXPECT_NE(msg, "NO EXCEPTION") << path;
    EXPECT_EQ(msg.find("WRONG EXCEPTION TYPE"), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }
  if (checked == 0)
    GTEST_SKIP() << "no fixtures in " << dir;
  if (fs::exists(dir + "/valid_small.yaml"))
  {
    EXPECT_NO_THROW(oc::loadGroundTruth(dir + "/valid_small.yaml", 0.1));
  }
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
