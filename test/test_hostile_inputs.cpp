// Hostile input: every loader survives hostile files. Each fixture of test/data/hostile/ (written by its
// make_hostile.py) reproduces one finding of the hardening probe: a crash, a silent misread, a multi-GB
// allocation or undefined behaviour. Each must now be one MapLoadError (or std::runtime_error for run
// JSON) naming the file, thrown before anything large is allocated, or a correct load where it is legal.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/limits.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/run.h>
#include <online_coverage/mapping/octomap_io.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;
using oc::testing_support::TempDir;

namespace
{
const std::string kHostile = std::string(TEST_DATA_DIR) + "/hostile/";

/// The message of the MapLoadError (or, with run_json, std::runtime_error) that f throws; a marker otherwise.
template <typename F>
std::string errorOf(F&& f, bool runtime_error_ok = false)
{
  try
  {
    f();
  }
  catch (const oc::MapLoadError& e)
  {
    return e.what();
  }
  catch (const std::runtime_error& e)
  {
    return runtime_error_ok ? e.what() : std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  catch (const std::exception& e)
  {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO EXCEPTION";
}

#define EXPECT_ERROR_MENTIONING(msg, file, what)                                                     \
  do                                                                                                 \
  {                                                                                                  \
    const std::string _m = (msg);                                                                    \
    EXPECT_EQ(_m.find("NO EXCEPTION"), std::string::npos) << (file);                                 \
    EXPECT_EQ(_m.find("WRONG EXCEPTION TYPE"), std::string::npos) << _m;                             \
    EXPECT_NE(_m.find(file), std::string::npos) << "'" << _m << "' does not name " << (file);        \
    EXPECT_NE(_m.find(what), std::string::npos) << "'" << _m << "' does not say '" << (what) << "'"; \
    EXPECT_EQ(_m.find('\n'), std::string::npos) << "not one line: " << _m;                           \
  } while (0)

// ---- map_server YAML + image ----

TEST(HostileMaps, OverlongImageNameIsAnErrorNotAFilesystemAbort)
{
  const std::string f = kHostile + "long_image_name.yaml";
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(f, 0.1); }), "long_image_name.yaml", "File name too long");
}

TEST(HostileMaps, OverlongMapPathIsAnError)
{
  const std::string f = "/tmp/" + std::string(5000, 'm') + ".yaml";
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(f, 0.1); }), "mmmm.yaml", "too long");
}

TEST(HostileMaps, TruncatedPgmIsAnErrorNotUninitialisedRows)
{
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(kHostile + "truncated.yaml", 0.1); }), "truncated.pgm",
                          "truncated: 200 bytes of pixel data, the header's 20 x 20 needs 400");
}

TEST(HostileMaps, PgmCutAnywhereIsAnErrorAndWholeIsAMap)
{
  // valid_small.pgm cut at every length short of the whole: never a load, whatever the cut.
  TempDir dir;
  const std::string whole = oc::testing_support::readText(std::string(TEST_DATA_DIR) + "/valid_small.pgm");
  std::ofstream(dir.file("m.yaml")) << "image: m.pgm\nresolution: 0.02\norigin: [0, 0, 0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  for (std::size_t keep = 0; keep < whole.size(); keep += 97)
  {
    std::ofstream(dir.file("m.pgm"), std::ios::binary) << whole.substr(0, keep);
    const std::string m = errorOf([&] { oc::loadGroundTruth(dir.file("m.yaml"), 0.1); });
    EXPECT_EQ(m.find("WRONG EXCEPTION TYPE"), std::string::npos) << m;
    EXPECT_NE(m, "NO EXCEPTION") << "kept " << keep << " of " << whole.size() << " bytes";
  }
  std::ofstream(dir.file("m.pgm"), std::ios::binary) << whole;
  EXPECT_NO_THROW(oc::loadGroundTruth(dir.file("m.yaml"), 0.1));
}

TEST(HostileMaps, DeclaredPixelsBeyondTheBudgetAreRefusedBeforeDecoding)
{
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(kHostile + "huge_declared.yaml", 0.1); }),
                          "huge_declared.pgm", "30000 x 30000 pixels is more than the limit of 100000000");
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(kHostile + "header_only.yaml", 0.1); }), "header_only.pgm",
                          "46000 x 46000 pixels is more than the limit");
}

TEST(HostileMaps, TilesBeyondTheBudgetAreRefusedBeforeAllocating)
{
  // map1.pgm at 30 m per pixel: 91650 x 92550 tiles of 0.2 m.
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(kHostile + "resolution_30.yaml", 0.1); }),
                          "resolution_30.yaml", "more than the limit of 100000000");
  // The same map at a robot radius of 6.7e-5 m (the run JSON finding).
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(std::string(MAPS_DIR) + "/map1.yaml", 6.7e-5); }),
                          "map1.yaml", "more than the limit");
}

TEST(HostileMaps, TheBudgetCanBeRaisedAndLowered)
{
  const oc::LoadLimits saved = oc::loadLimits();
  oc::LoadLimits small = saved;
  small.max_pixels = 100;  // valid_small.pgm has 140 x 100 pixels
  oc::setLoadLimits(small);
  const std::string m = errorOf([&] { oc::loadGroundTruth(std::string(TEST_DATA_DIR) + "/valid_small.yaml", 0.1); });
  oc::setLoadLimits(saved);
  EXPECT_NE(m.find("140 x 100 pixels is more than the limit of 100"), std::string::npos) << m;
  EXPECT_NO_THROW(oc::loadGroundTruth(std::string(TEST_DATA_DIR) + "/valid_small.yaml", 0.1));
}

TEST(HostileMaps, PngDataInflatingBeyondItsPixelsIsRefused)
{
  // 49 KB of deflate inflating to 50 MB for a 100 x 100 image: refused before stb_image inflates it.
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(kHostile + "png_bomb.yaml", 0.1); }), "png_bomb.png",
                          "inflates to more than its 100 x 100 pixels need");
  // Real PNGs (grey with alpha, RGB) still load.
  EXPECT_NO_THROW(oc::loadGroundTruth(std::string(MAPS_DIR) + "/test/grey_alpha_room.yaml", 0.1));
  EXPECT_NO_THROW(oc::loadGroundTruth(std::string(MAPS_DIR) + "/test/rgb_room.yaml", 0.1));
}

// A fuzzing finding (CI, fuzz_map): a 9 KB PNG whose IDAT chunk declared 1970039808 bytes; stb_image allocated the
// declared length before reading it (1.97 GB). Here a real map's first IDAT says the same: refused, named.
TEST(HostileMaps, APngChunkDeclaringMoreThanTheFileHoldsIsRefused)
{
  std::ifstream in(std::string(MAPS_DIR) + "/test/grey_alpha_room.png", std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  ASSERT_GE(idat, 4u);
  TempDir dir;
  const auto write = [&](const std::string& bytes) {
    std::ofstream(dir.file("m.png"), std::ios::binary) << bytes;
    std::ofstream(dir.file("m.yaml")) << "image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  };
  write(png);
  ASSERT_NO_THROW(oc::loadGroundTruth(dir.file("m.yaml"), 0.1));  // the untouched copy loads
  std::string bad = png;
  bad.replace(idat - 4, 4, std::string("\x75\x6c\x6c\x00", 4));  // 1970039808
  write(bad);
  const std::string m = errorOf([&] { oc::loadGroundTruth(dir.file("m.yaml"), 0.1); });
  EXPECT_ERROR_MENTIONING(m, "m.png", "chunk IDAT at byte " + std::to_string(idat - 4) + " declares 1970039808 bytes");
  // Cut short: the last chunks' declared lengths run past the end.
  write(png.substr(0, idat + 40));
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(dir.file("m.yaml"), 0.1); }), "m.png",
                          "truncated or corrupt PNG: chunk IDAT");
}

TEST(HostileMaps, OnlyPngAndBinaryPnmAreDecoded)
{
  TempDir dir;
  std::ofstream(dir.file("m.yaml")) << "image: m.gif\nresolution: 0.02\norigin: [0, 0, 0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir.file("m.gif"), std::ios::binary) << "GIF89a\x01\x00\x01\x00\x00\x00\x00;";
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::loadGroundTruth(dir.file("m.yaml"), 0.1); }), "m.gif",
                          "not a PNG or binary PGM/PPM image");
}

TEST(HostileMaps, GeneratedMapsBeyondTheBudgetAreRefused)
{
  EXPECT_ERROR_MENTIONING(errorOf([] { oc::generateFromSpec("rooms:60000x60000"); }), "60000 x 60000",
                          "more than the limit");
  EXPECT_ERROR_MENTIONING(errorOf([] { oc::generateFromSpec("rooms:99999999999x9"); }), "rooms:99999999999x9",
                          "is not rooms:COLSxROWS");
  EXPECT_NO_THROW(oc::generateFromSpec("rooms:100x80:3"));
}

// ---- OctoMap files ----

TEST(HostileOctomaps, KeysBelowZeroAfterAlignmentGiveAPaddedSlice)
{
  // 9 x 9 voxels of 0.1 m at the lowest x keys; tiles of 0.15 m align the corner to 3 voxels, below key 0.
  const oc::GroundTruth gt = ocm::loadOctomapGroundTruth(kHostile + "keys_below_zero.bt", 0.075, 0.0, 0.5);
  EXPECT_EQ(gt.image.width, 10);  // one unknown column of padding, then the 9 voxels
  EXPECT_EQ(gt.image.height, 9);
  EXPECT_NEAR(gt.origin.x(), -32769 * 0.1, 1e-9);
  EXPECT_EQ(gt.cols, 7);
  EXPECT_EQ(gt.rows, 6);
  // The walled patch has free tiles inside.
  std::size_t free = 0;
  for (auto f : gt.free)
    free += f != 0;
  EXPECT_GT(free, 0u);
}

TEST(HostileOctomaps, SliceBeyondTheBudgetIsRefusedBeforeAllocating)
{
  EXPECT_ERROR_MENTIONING(errorOf([] { ocm::loadOctomapGroundTruth(kHostile + "huge_extent.bt", 0.1, 0.0, 0.5); }),
                          "huge_extent.bt", "65536 x 65536 voxels, more than the limit of 100000000 pixels");
}

TEST(HostileOctomaps, HeaderEndsWhereOctomapSaysItEnds)
{
  // 'data' at the end of the 'res' line ends OctoMap's header there: the '#' line of 0xff bytes after it is
  // the data OctoMap reads (nesting deeper than 16 levels), whatever valid stream follows a second 'data' line.
  EXPECT_ERROR_MENTIONING(errorOf([] { ocm::readOcTree(kHostile + "data_on_res_line.bt"); }), "data_on_res_line.bt",
                          "nests deeper than 16 levels");
  // With a megabyte of 0xff OctoMap's recursive reader overflowed the stack (SIGSEGV) behind the old check.
  TempDir dir;
  std::string deep = oc::testing_support::readText(kHostile + "data_on_res_line.bt");
  const std::size_t hash = deep.find("#\xff"), end = deep.find("\ndata\n", hash);
  ASSERT_NE(hash, std::string::npos);
  deep.replace(hash + 1, end - hash - 1, std::string(1 << 20, '\xff'));
  std::ofstream(dir.file("deep.bt"), std::ios::binary) << deep;
  EXPECT_ERROR_MENTIONING(errorOf([&] { ocm::readOcTree(dir.file("deep.bt")); }), "deep.bt",
                          "nests deeper than 16 levels");
  // ...and accept the same header followed by a valid stream.
  const auto tree = ocm::readOcTree(kHostile + "data_on_res_line_valid.bt");
  EXPECT_NEAR(tree->getResolution(), 0.1, 1e-12);
  std::size_t leaves = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it)
    ++leaves;
  EXPECT_EQ(leaves, 16u);
}

TEST(HostileOctomaps, TheFullFormatControlReads)
{
  const auto tree = ocm::readOcTree(kHostile + "small_full.ot");
  std::size_t leaves = 0, occupied = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it, ++leaves)
    occupied += tree->isNodeOccupied(*it);
  EXPECT_EQ(leaves, 16u);
  EXPECT_EQ(occupied, 12u);  // the wall of the 4 x 4 square
}

TEST(HostileOctomaps, ResolutionsThatOverflowKeysAreRefused)
{
  for (const char* f : { "res_tiny.bt", "res_denormal.bt" })
    EXPECT_ERROR_MENTIONING(errorOf([&] { ocm::loadOctomapGroundTruth(kHostile + f, 0.1, 0.0, 0.5); }), f,
                            "resolution");
}

TEST(HostileOctomaps, BandsFarOutsideTheTreeDoNotOverflowKeys)
{
  const auto tree = ocm::readOcTree(kHostile + "data_on_res_line_valid.bt");
  oc::MapMetadata m;
  oc::OccupancyImage img;
  EXPECT_ERROR_MENTIONING(errorOf([&] { ocm::sliceOcTree(*tree, 1e9, 1e12, "far.bt", m, img); }), "far.bt",
                          "holds no voxel layer");
  EXPECT_NO_THROW(ocm::sliceOcTree(*tree, -1e300, 1e300, "all.bt", m, img));
  EXPECT_EQ(img.width, 4);
}

TEST(HostileOctomaps, NodeBudget)
{
  const oc::LoadLimits saved = oc::loadLimits();
  oc::LoadLimits small = saved;
  small.max_octree_nodes = 10;
  oc::setLoadLimits(small);
  const std::string m = errorOf([] { ocm::readOcTree(kHostile + "data_on_res_line_valid.bt"); });
  oc::setLoadLimits(saved);
  EXPECT_NE(m.find("more than the limit of 10"), std::string::npos) << m;
}

// ---- run JSON ----

TEST(HostileRunJson, TheValidFixtureReads)
{
  const auto runs = oc::readRunsJson(kHostile + "run_valid.json");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].cols, 14);
  ASSERT_EQ(runs[0].backtracks.size(), 1u);
  EXPECT_EQ(runs[0].backtracks[0].waypoints[0], (oc::Tile{ 6, 5 }));
}

TEST(HostileRunJson, DoublesWhereIntegersBelongAreErrorsNotCasts)
{
  const std::vector<std::pair<std::string, std::string>> cases{
    { "run_grid_size_double.json", "grid_size must be two positive integers" },
    { "run_waypoint_1e300.json", "lies outside the grid" },
    { "run_expanded_double.json", "field 'expanded' must be a non-negative integer, not 2.5" },
    { "run_index_1e10.json", "field 'index' must be an integer" },
  };
  for (const auto& [file, what] : cases)
    EXPECT_ERROR_MENTIONING(errorOf([&] { oc::readRunsJson(kHostile + file); }, true), file, what);
}

TEST(HostileRunJson, GridsBeyondTheTileBudgetAreRefused)
{
  TempDir dir;
  std::string text = oc::testing_support::readText(kHostile + "run_valid.json");
  text.replace(text.find("14,"), 3, "60000,");
  const auto pos = text.find("10\n");
  text.replace(pos, 2, "60000");
  std::ofstream(dir.file("big.json")) << text;
  EXPECT_ERROR_MENTIONING(errorOf([&] { oc::readRunsJson(dir.file("big.json")); }, true), "big.json",
                          "more tiles than the limit");
}

// ---- coordinates far outside the grid ----

TEST(HostileCoordinates, WorldToTileChecksTheRangeBeforeTheCast)
{
  const oc::CoverageModel model(10, 10, Eigen::Vector2d(0, 0), 0.2);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const Eigen::Vector2d& p : { Eigen::Vector2d(1e10, 0.5), Eigen::Vector2d(-1e300, 0.5), Eigen::Vector2d(0.5, inf),
                                    Eigen::Vector2d(nan, 0.5), Eigen::Vector2d(2.0, 0.5) })
    EXPECT_FALSE(model.worldToTile(p).has_value()) << p.transpose();
  EXPECT_EQ(*model.worldToTile(Eigen::Vector2d(1.99, 0.0)), (oc::Tile{ 9, 0 }));
  EXPECT_EQ(*model.worldToTile(Eigen::Vector2d(0.0, 0.0)), (oc::Tile{ 0, 0 }));
  EXPECT_EQ(model.worldToTileUnchecked(Eigen::Vector2d(1e10, -1e300)), (oc::Tile{ 1 << 30, -(1 << 30) }));
  EXPECT_EQ(model.worldToTileUnchecked(Eigen::Vector2d(nan, -0.1)), (oc::Tile{ -(1 << 30), -1 }));
  EXPECT_FALSE(model.contains(model.worldToTileUnchecked(Eigen::Vector2d(1e10, 0))));
}

TEST(HostileCoordinates, GroundTruthTileAt)
{
  const oc::GroundTruth gt = oc::groundTruthFromAscii({ "...", "..." }, 0.5);
  EXPECT_EQ(*gt.tileAt(Eigen::Vector2d(1.2, 0.7)), (oc::Tile{ 2, 1 }));
  EXPECT_FALSE(gt.tileAt(Eigen::Vector2d(1e300, 0)).has_value());
  EXPECT_FALSE(gt.tileAt(Eigen::Vector2d(-0.01, 0)).has_value());
}

// ---- the command-line tools on the fixtures: exit code and one line naming the file ----

using online_coverage::testing_support::CommandResult;

/// Runs a tool's command line, its stderr with its stdout.
CommandResult runTool(const std::string& command)
{
  return online_coverage::testing_support::runCommand(command, online_coverage::testing_support::Stderr::kMerge);
}

TEST(HostileCli, CoverageBenchFailsWithOneLineOnEachFixture)
{
  const std::string bench = std::string(COVERAGE_BENCH) + " --quiet --planner TWPS ";
  const std::vector<std::pair<std::string, std::string>> cases{
    { "--map " + kHostile + "long_image_name.yaml", "long_image_name.yaml" },
    { "--map /tmp/" + std::string(5000, 'm') + ".yaml", "mmm.yaml" },
    { "--map " + kHostile + "truncated.yaml", "truncated.pgm" },
    { "--map " + kHostile + "huge_declared.yaml", "huge_declared.pgm" },
    { "--map " + kHostile + "header_only.yaml", "header_only.pgm" },
    { "--map " + kHostile + "resolution_30.yaml", "resolution_30.yaml" },
    { "--map " + kHostile + "huge_extent.bt", "huge_extent.bt" },
    { "--map " + kHostile + "data_on_res_line.bt", "data_on_res_line.bt" },
    { "--map " + kHostile + "res_tiny.bt", "res_tiny.bt" },
    { "--map " + kHostile + "res_denormal.bt", "res_denormal.bt" },
    { "--generate rooms:60000x60000", "60000 x 60000" },
    { "--map " + std::string(MAPS_DIR) + "/test/empty_room.yaml --start 1e300,0", "lies outside the map" },
    { "--map " + std::string(MAPS_DIR) + "/test/empty_room.yaml --start nan,0", "is not a number" },
  };
  for (const auto& [args, needle] : cases)
  {
    const CommandResult r = runTool(bench + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
  // The padded OctoMap slice is a world the benchmark covers...
  const CommandResult ok =
      runTool(bench + "--sensor neighbours --robot-radius 0.075 --map " + kHostile + "keys_below_zero.bt");
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
  // ...where the laser, mounted above the 0.1 m voxel layer, does not see the start free: one line, exit 2.
  const CommandResult laser =
      runTool(bench + "--sensor laser --robot-radius 0.075 --map " + kHostile + "keys_below_zero.bt");
  EXPECT_EQ(laser.exit_code, 2) << laser.out;
  EXPECT_NE(laser.out.find("keys_below_zero.bt (TWPS): "), std::string::npos) << laser.out;
}

TEST(HostileCli, BudgetFlagsOfCoverageBench)
{
  const std::string bench = std::string(COVERAGE_BENCH) + " --quiet --planner TWPS ";
  const CommandResult low = runTool(bench + "--max-tiles 50 --map " + std::string(MAPS_DIR) + "/test/empty_room.yaml");
  EXPECT_EQ(low.exit_code, 2) << low.out;
  EXPECT_NE(low.out.find("more than the limit of 50"), std::string::npos) << low.out;
  const CommandResult bad = runTool(bench + "--max-pixels 0");
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
