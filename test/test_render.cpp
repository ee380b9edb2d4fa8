// Offscreen snapshots: rendering with no display, the PNG, the colours where the layout puts things, bad input,
// and the coverage_snapshot CLI's exit codes.
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/render/snapshot.h>

#include "test_support.h"

#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace oc = online_coverage;
namespace ocr = online_coverage::render;
namespace fs = std::filesystem;
using oc::Tile;

namespace
{
constexpr int kTolerance = 3;  //!< per channel, for the box filter's rounding

::testing::AssertionResult near(const ocr::Rgb& got, const ocr::Rgb& want, int tolerance = kTolerance)
{
  if (std::abs(got.r - want.r) <= tolerance && std::abs(got.g - want.g) <= tolerance &&
      std::abs(got.b - want.b) <= tolerance)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got (" << int(got.r) << ", " << int(got.g) << ", " << int(got.b)
                                       << "), want (" << int(want.r) << ", " << int(want.g) << ", " << int(want.b)
                                       << ")";
}

ocr::Rgb pixelAt(const ocr::Image& image, const Eigen::Vector2d& p)
{
  return image.at(static_cast<int>(p.x()), static_cast<int>(p.y()));
}

fs::path tempPath() { return fs::temp_directory_path() / ("test_render_" + std::to_string(::getpid())); }

fs::path tempDir()
{
  fs::create_directories(tempPath());
  return tempPath();
}

/// One TWPS run on the u-trap test map, shared by the tests (the coverage is deterministic).
class RenderTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    ::unsetenv("DISPLAY");  // the snapshot must not need a display
    map_path_ = std::string(MAPS_DIR) + "/test/u_trap.yaml";
    truth_ = std::make_unique<oc::GroundTruth>(oc::loadGroundTruth(map_path_, 0.1));
    oc::NeighbourSensor sensor(*truth_);
    auto planner = oc::makePlanner("TWPS");
    run_ = std::make_unique<oc::RunRecord>(
        oc::simulateCoverage(*truth_, map_path_, sensor, *planner, oc::defaultStart(*truth_)));
  }
  static void TearDownTestSuite()
  {
    run_.reset();
    truth_.reset();
    std::error_code ec;
    fs::remove_all(tempPath(), ec);
  }

  /// Options with no warnings to stderr; the test fails on any warning unless it expects one.
  static ocr::SnapshotOptions quietOptions()
  {
    ocr::SnapshotOptions o;
    o.warn = [](const std::string& w) { ADD_FAILURE() << "unexpected warning: " << w; };
    return o;
  }

  /// A region tile that is neither the region's S nor E, with a free tile of the region on each side along
  /// its lane (the middle of a lane).
  static std::optional<Tile> laneMiddle(const oc::Region& r)
  {
    for (std::size_t k = 1; k + 1 < r.tiles.size(); ++k)
    {
      const Tile a = r.tiles[k - 1], t = r.tiles[k], b = r.tiles[k + 1];
      if (t != r.start && t != r.end && a.i == t.i && b.i == t.i)
        return t;
    }
    return std::nullopt;
  }

  static std::string map_path_;
  static std::unique_ptr<oc::GroundTruth> truth_;
  static std::unique_ptr<oc::RunRecord> run_;
};
std::string RenderTest::map_path_;
std::unique_ptr<oc::GroundTruth> RenderTest::truth_;
std::unique_ptr<oc::RunRecord> RenderTest::run_;

TEST_F(RenderTest, RendersWithoutDisplayAndThePngDecodes)
{
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  ASSERT_GE(run_->regions.size(), 2u);
  const ocr::SnapshotOptions options = quietOptions();
  const ocr::Image image = ocr::renderSnapshot(*run_, *truth_, options);
  const ocr::SnapshotLayout layout = ocr::computeLayout(truth_->cols, truth_->rows, options);
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.width, layout.width);
  EXPECT_EQ(image.height, layout.height);

  const fs::path png = tempDir() / "u_trap.png";
  ocr::writePng(png.string(), image);
  int w = 0, h = 0, channels = 0;
  std::unique_ptr<unsigned char, void (*)(void*)> decoded(stbi_load(png.c_str(), &w, &h, &channels, 3),
                                                          stbi_image_free);
  ASSERT_NE(decoded, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, image.width);
  EXPECT_EQ(h, image.height);
  EXPECT_EQ(channels, 3);
  // The PNG holds exactly the image, rows top-down.
  EXPECT_TRUE(std::equal(image.rgb.begin(), image.rgb.end(), decoded.get()));
}

TEST_F(RenderTest, TilesHaveTheirColours)
{
  ocr::SnapshotOptions options = quietOptions();
  options.show_labels = false;
  options.show_lanes = false;
  options.show_backtracks = false;
  const ocr::Image image = ocr::renderSnapshot(*run_, *truth_, options);
  const ocr::SnapshotLayout layout = ocr::computeLayout(truth_->cols, truth_->rows, options);
  const std::vector<ocr::Rgb> colours = ocr::regionColours(*run_);

  // An obstacle tile in the middle of the map (the u-trap's wall), not a border tile.
  std::optional<Tile> obstacle;
  for (int j = 1; j + 1 < truth_->rows && !obstacle; ++j)
    for (int i = 1; i + 1 < truth_->cols && !obstacle; ++i)
      if (!truth_->isFree({ i, j }))
        obstacle = Tile{ i, j };
  ASSERT_TRUE(obstacle);
  EXPECT_TRUE(near(pixelAt(image, layout.tileCenter(*obstacle)), ocr::kObstacleColour));
  // And a border tile (every border tile of the u-trap is wall).
  EXPECT_TRUE(near(pixelAt(image, layout.tileCenter({ 0, 0 })), ocr::kObstacleColour));

  // Region 1 and 2 tiles away from their markers carry their tints, which differ.
  for (std::size_t r = 0; r < 2; ++r)
  {
    const auto t = laneMiddle(run_->regions[r]);
    ASSERT_TRUE(t) << "region " << r + 1 << " has no lane middle";
    EXPECT_TRUE(near(pixelAt(image, layout.tileCenter(*t)), colours[r])) << "region " << r + 1;
  }
  EXPECT_EQ(colours[0], ocr::kRegionPalette[0]);
  EXPECT_NE(colours[0], colours[1]);
}

TEST_F(RenderTest, LanesAndMarkersHaveTheirColours)
{
  const ocr::SnapshotOptions options = quietOptions();  // labels, lanes, backtracks: everything on
  const ocr::Image image = ocr::renderSnapshot(*run_, *truth_, options);
  const ocr::SnapshotLayout layout = ocr::computeLayout(truth_->cols, truth_->rows, options);
  const std::vector<ocr::Rgb> colours = ocr::regionColours(*run_);
  const oc::Region& r1 = run_->regions[0];

  // S1 is a filled disc of kStartColour over the start tile.
  EXPECT_EQ(r1.start, run_->start);
  ASSERT_NE(r1.start, r1.end);
  EXPECT_TRUE(near(pixelAt(image, layout.tileCenter(r1.start)), ocr::kStartColour));
  // E1 is a ring: its border is kEndColour (a quarter tile from its centre on the ring's left side).
  const Eigen::Vector2d e1 = layout.tileCenter(r1.end);
  const double half = std::clamp(layout.tile_px * 0.34, 2.5, 9.0), thickness = std::max(1.2, half * 0.38);
  const double ring = half - thickness / 2;  // the middle of the ring's band
  EXPECT_TRUE(near(pixelAt(image, e1 - Eigen::Vector2d(ring, 0)), ocr::kEndColour, 12));

  // The lane runs through the centres of region 1's tiles in its darkened tint; beside it, the tint.
  bool checked = false;
  for (std::size_t k = 1; k + 1 < r1.tiles.size() && !checked; ++k)
  {
    const Tile t = r1.tiles[k];
    bool on_backtrack = false;
    for (const oc::Backtrack& b : run_->backtracks)
      for (const Tile& w : b.waypoints)
        on_backtrack |= std::abs(w.i - t.i) <= 2 && std::abs(w.j - t.j) <= 2;
    if (t == r1.start || t == r1.end || on_backtrack || r1.tiles[k - 1].i != t.i || r1.tiles[k + 1].i != t.i)
      continue;
    const Eigen::Vector2d c = layout.tileCenter(t);
    EXPECT_TRUE(near(pixelAt(image, c), ocr::laneColour(colours[0])));
    EXPECT_TRUE(near(pixelAt(image, c + Eigen::Vector2d(layout.tile_px * 0.3, 0)), colours[0]));
    checked = true;
  }
  EXPECT_TRUE(checked) << "no lane tile of region 1 away from markers and backtracks";

  // The title is drawn: dark pixels above the map.
  std::size_t dark = 0;
  for (int y = 0; y < static_cast<int>(layout.map_top); ++y)
    for (int x = 0; x < image.width; ++x)
      dark += image.at(x, y).r < 80;
  EXPECT_GT(dark, 200u);
}

TEST_F(RenderTest, RegionColoursAreSpreadAndNeighboursDiffer)
{
  const std::vector<ocr::Rgb> colours = ocr::regionColours(*run_);
  ASSERT_EQ(colours.size(), run_->regions.size());
  // Distinct while the palette lasts.
  std::set<std::array<int, 3>> first;
  for (std::size_t r = 0; r < std::min(colours.size(), ocr::kRegionPalette.size()); ++r)
    first.insert({ colours[r].r, colours[r].g, colours[r].b });
  EXPECT_EQ(first.size(), std::min(colours.size(), ocr::kRegionPalette.size()));
  // Regions sharing a tile border never share a colour.
  std::vector<int> owner(static_cast<std::size_t>(run_->cols) * run_->rows, -1);
  for (std::size_t r = 0; r < run_->regions.size(); ++r)
    for (const Tile& t : run_->regions[r].tiles)
      owner[t.j * run_->cols + t.i] = static_cast<int>(r);
  for (int j = 0; j < run_->rows; ++j)
    for (int i = 0; i + 1 < run_->cols; ++i)
    {
      const int a = owner[j * run_->cols + i], b = owner[j * run_->cols + i + 1];
      if (a >= 0 && b >= 0 && a != b)
      {
        EXPECT_NE(colours[a], colours[b]) << "regions " << a + 1 << " and " << b + 1;
      }
    }

  // With more regions than colours, adjacent ones still differ: a strip of 30 one-column regions.
  oc::RunRecord strip;
  strip.cols = 30;
  strip.rows = 3;
  for (int r = 0; r < 30; ++r)
    strip.regions.push_back({ r + 1, { r, 0 }, { r, 2 }, { { r, 0 }, { r, 1 }, { r, 2 } } });
  const std::vector<ocr::Rgb> c = ocr::regionColours(strip);
  for (int r = 0; r + 1 < 30; ++r)
    EXPECT_NE(c[r], c[r + 1]);
}

TEST_F(RenderTest, DrawsUnknownTilesOfAModel)
{
  // The live model: the truth's obstacles sensed, the rest of the west half unknown.
  oc::CoverageModel model(truth_->cols, truth_->rows, truth_->origin, truth_->tile_size);
  for (int j = 0; j < truth_->rows; ++j)
    for (int i = 0; i < truth_->cols; ++i)
      model.setState({ i, j }, truth_->isFree({ i, j }) ? oc::TileState::kFree : oc::TileState::kObstacle);
  oc::RunRecord run = *run_;
  run.regions.resize(1);
  run.backtracks.clear();
  std::set<std::pair<int, int>> region1;
  for (const Tile& t : run.regions[0].tiles)
    region1.insert({ t.i, t.j });
  std::optional<Tile> unknown;
  for (int j = 1; j + 1 < truth_->rows && !unknown; ++j)
    for (int i = 1; i + 1 < truth_->cols && !unknown; ++i)
      if (truth_->isFree({ i, j }) && !region1.count({ i, j }))
        unknown = Tile{ i, j };
  ASSERT_TRUE(unknown);
  model.setState(*unknown, oc::TileState::kUnknown);
  ocr::SnapshotOptions options = quietOptions();
  options.show_labels = false;
  const ocr::Image image = ocr::renderSnapshot(run, model, options);
  const ocr::SnapshotLayout layout = ocr::computeLayout(model.cols(), model.rows(), options);
  EXPECT_TRUE(near(pixelAt(image, layout.tileCenter(*unknown)), ocr::kUnknownColour));
}

TEST_F(RenderTest, WithoutAFontItWarnsAndDrawsNoText)
{
  ocr::SnapshotOptions options;
  options.font_path = "/nonexistent/font.ttf";
  std::vector<std::string> warnings;
  options.warn = [&](const std::string& w) { warnings.push_back(w); };
  const ocr::Image image = ocr::renderSnapshot(*run_, *truth_, options);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no font"), std::string::npos) << warnings[0];
  const ocr::SnapshotLayout layout = ocr::computeLayout(truth_->cols, truth_->rows, options);
  for (int y = 0; y < static_cast<int>(layout.map_top) - 1; ++y)
    for (int x = 0; x < image.width; ++x)
      ASSERT_EQ(image.at(x, y), ocr::kBackgroundColour) << "text at " << x << ", " << y;
}

TEST_F(RenderTest, FindsTheFont)
{
  EXPECT_EQ(ocr::findFont("/nonexistent/font.ttf"), "");
  const std::string found = ocr::findFont();
  ASSERT_FALSE(found.empty()) << "install fonts-dejavu-core";
  EXPECT_TRUE(fs::is_regular_file(found));
  EXPECT_EQ(ocr::findFont(found), found);
}

TEST_F(RenderTest, BadInputGivesTheDocumentedError)
{
  auto expectError = [](const auto& call, const std::string& fragment) {
    try
    {
      call();
      ADD_FAILURE() << "no SnapshotError; expected one containing '" << fragment << "'";
    }
    catch (const ocr::SnapshotError& e)
    {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const oc::GroundTruth& truth = *truth_;
  const ocr::SnapshotOptions options = quietOptions();

  oc::RunRecord empty = *run_;
  empty.regions.clear();
  empty.backtracks.clear();
  expectError([&] { ocr::renderSnapshot(empty, truth, options); }, "no regions");

  // A run of another map.
  const oc::GroundTruth other = oc::loadGroundTruth(std::string(MAPS_DIR) + "/test/empty_room.yaml", 0.1);
  expectError([&] { ocr::renderSnapshot(*run_, other, options); }, "tile grid");
  // Same size, but a region tile on an obstacle.
  oc::RunRecord shifted = *run_;
  shifted.regions[0].tiles.push_back({ 0, 0 });
  expectError([&] { ocr::renderSnapshot(shifted, truth, options); }, "obstacle");
  oc::RunRecord outside = *run_;
  outside.regions[0].tiles.push_back({ truth.cols, 0 });
  expectError([&] { ocr::renderSnapshot(outside, truth, options); }, "outside the map");
  oc::RunRecord resized = *run_;
  resized.tile_size = 0.3;
  expectError([&] { ocr::renderSnapshot(resized, truth, options); }, "tiles of 0.3 m");

  ocr::SnapshotOptions narrow = options;
  narrow.width = 10;
  expectError([&] { ocr::renderSnapshot(*run_, truth, narrow); }, "width 10 px");

  // Output folders that cannot be written (as root too: a missing folder, a file in place of one).
  expectError([&] { ocr::writeSnapshot("/nonexistent_folder_oc/x.png", *run_, truth, options); },
              "/nonexistent_folder_oc does not exist");
  const fs::path file = tempDir() / "a_file";
  std::ofstream(file) << "x";
  expectError([&] { ocr::writeSnapshot((file / "x.png").string(), *run_, truth, options); }, "is not a folder");
  expectError([&] { ocr::prepareOutputFolder((file / "sub").string()); }, "cannot be created");
  expectError([&] { ocr::writeSnapshot(tempDir().string(), *run_, truth, options); }, "is a folder");
}

TEST_F(RenderTest, FileNameOfABenchmarkRun)
{
  oc::RunRecord r;
  r.map = "/some/where/map1.yaml";
  r.planner = "TWPS";
  EXPECT_EQ(ocr::snapshotFileName(r), "map1_eq5_TWPS.png");
  r.selection = oc::Selection::kGeodesic;
  r.criterion = oc::Criterion::kEq2;
  r.map = "generated:rooms:100x80:3";
  EXPECT_EQ(ocr::snapshotFileName(r), "rooms_100x80_3_eq2_geodesic_TWPS.png");
}

// ---- The coverage_snapshot CLI ----

using oc::testing_support::CommandResult;
using oc::testing_support::Stderr;

/// Runs coverage_snapshot with args (and environment assignments "NAME=value ..." before it), stderr into out.
CommandResult runCli(const std::string& args, const std::string& env = "")
{
  return oc::testing_support::runCommand(env + " " + std::string(COVERAGE_SNAPSHOT) + " " + args, Stderr::kMerge);
}

class SnapshotCliTest : public RenderTest
{
protected:
  void SetUp() override
  {
    dir_ = tempDir() / "cli";
    fs::create_directories(dir_);
    json_ = (dir_ / "run.json").string();
    oc::writeRunsJson(json_, { *run_ });
  }
  fs::path dir_;
  std::string json_;
};

TEST_F(SnapshotCliTest, WritesAPng)
{
  const std::string out = (dir_ / "ok.png").string();
  const CommandResult r = runCli("--json " + json_ + " --out " + out + " --width 600");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  int w = 0, h = 0, c = 0;
  ASSERT_TRUE(stbi_info(out.c_str(), &w, &h, &c)) << out;
  EXPECT_EQ(w, 600);
}

TEST_F(SnapshotCliTest, BadInputExitsWithOneClearError)
{
  const std::string out = (dir_ / "bad.png").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "--json " + (dir_ / "missing.json").string() + " --out " + out, "missing.json: no such file" },
    { "--json " + json_ + " --out /nonexistent_folder_oc/x.png", "/nonexistent_folder_oc does not exist" },
    { "--json " + json_ + " --out " + out + " --run 5", "--run 5" },
    { "--json " + json_ + " --out " + out + " --width 5", "--width: '5'" },
    { "--json " + json_ + " --out " + out + " --map " + std::string(MAPS_DIR) + "/test/empty_room.yaml", "tile grid" },
    { "--json " + json_ + " --out " + out + " --map /nonexistent/map.yaml", "/nonexistent/map.yaml" },
    { "--json " + json_, "--out FILE.png is required" },
    { "--out " + out, "exactly one of --json" },
    { "--json " + json_ + " --out " + out + " --bogus", "unknown option '--bogus'" },
  };
  for (const auto& [args, fragment] : cases)
  {
    const CommandResult r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(fragment), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SnapshotCliTest, NoOsMesaIsAClearError)
{
  const std::string out = (dir_ / "no_osmesa.png").string();
  for (const auto& [env, fragment] : std::vector<std::pair<std::string, std::string>>{
           { "ONLINE_COVERAGE_OSMESA=/nonexistent/libOSMesa.so.8", "OSMesa is not available" },
           { "GALLIUM_DRIVER=no_such_driver", "GALLIUM_DRIVER=no_such_driver" } })
  {
    const CommandResult r = runCli("--json " + json_ + " --out " + out, env);
    EXPECT_EQ(r.exit_code, 2) << env << "\n" << r.out;
    EXPECT_NE(r.out.find(fragment), std::string::npos) << env << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SnapshotCliTest, MalformedOrEmptyJson)
{
  const std::string out = (dir_ / "bad.png").string();
  const fs::path malformed = dir_ / "malformed.json";
  std::ofstream(malformed) << "[{\"map\": ";
  const fs::path schema = dir_ / "schema.json";
  std::ofstream(schema) << "[{\"map\": 3, \"planner\": \"TWPS\"}]";
  oc::RunRecord empty = *run_;
  empty.regions.clear();
  empty.backtracks.clear();
  const std::string empty_json = (dir_ / "empty.json").string();
  oc::writeRunsJson(empty_json, { empty });
  const std::string none_json = (dir_ / "none.json").string();
  std::ofstream(none_json) << "[]";
  for (const auto& [json, fragment] :
       std::vector<std::pair<std::string, std::string>>{ { malformed.string(), "malformed.json" },
                                                         { schema.string(), "schema.json" },
                                                         { empty_json, "no regions" },
                                                         { none_json, "holds no runs" } })
  {
    const CommandResult r = runCli("--json " + json + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << json << "\n" << r.out;
    EXPECT_NE(r.out.find(fragment), std::string::npos) << json << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(out));
}

/// The u-trap coverage as a saved state under a map name that names no file: only its tile states can draw it.
oc::RunState uTrapState(const oc::GroundTruth& truth)
{
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  auto sense = [&](const Tile& t) {
    const Eigen::Vector2d c = model.tileCenter(t);
    sensor.sense({ c.x(), c.y(), 0.0 }, model);
  };
  const Tile start = oc::defaultStart(truth);
  sense(start);
  engine.start(start);
  for (int k = 0; k < 60; ++k)  // part of the way: unknown tiles are left
  {
    const oc::CoverageStep s = engine.step();
    if (s.type == oc::StepType::kComplete)
      break;
    sense(s.to);
  }
  return oc::captureRunState(engine, model, "/nonexistent/u_trap_live.yaml", "map", "ros", 0.1, start,
                             oc::computeMetrics(engine, model, oc::knownReachable(model, start), 1.0));
}

TEST_F(SnapshotCliTest, DrawsASavedStateOnItsOwnWithTheMapNameInTheTitle)
{
  const oc::RunState state = uTrapState(*truth_);
  const std::string folder = (dir_ / "state").string();
  oc::saveRunState(folder, state);
  for (const std::string& args : { "--state " + folder, "--state " + folder + "/state.json", "--json " + folder,
                                   "--json " + folder + "/state.json" })
  {
    const std::string out = (dir_ / "state.png").string();
    fs::remove(out);
    const CommandResult r = runCli(args + " --out " + out + " --width 400");
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.out;
    int w = 0, h = 0, c = 0;
    ASSERT_TRUE(stbi_info(out.c_str(), &w, &h, &c)) << args;
    EXPECT_EQ(w, 400);
  }
  const oc::RunRecord run = oc::runRecordFromState(oc::loadRunState(folder).state);
  EXPECT_EQ(run.tile_states.size(), static_cast<std::size_t>(run.cols) * run.rows);
  EXPECT_EQ(ocr::defaultTitle(run).rfind("u_trap_live  |  TWPS", 0), 0u) << ocr::defaultTitle(run);
  // Drawn from the states, the unknown tiles are grey: the run stopped part of the way.
  const oc::CoverageModel model = oc::modelFromRunState(oc::loadRunState(folder).state);
  ASSERT_GT(model.count(oc::TileState::kUnknown), 0u);
  const ocr::Image image = ocr::renderSnapshot(run, model, quietOptions());
  const ocr::SnapshotLayout layout = ocr::computeLayout(run.cols, run.rows, quietOptions());
  for (std::size_t k = 0; k < model.size(); ++k)
    if (model.stateAt(static_cast<int>(k)) == oc::TileState::kUnknown)
    {
      EXPECT_TRUE(near(pixelAt(image, layout.tileCenter(model.tileAt(static_cast<int>(k)))), ocr::kUnknownColour));
      break;
    }
}

TEST_F(SnapshotCliTest, DrawsARunJsonWithTileStatesWithoutItsMap)
{
  oc::RunRecord run = oc::runRecordFromState(uTrapState(*truth_));
  run.map = "ros:map";  // what the nodelet's run.json said before: no file of that name
  const std::string json = (dir_ / "nodelet_run.json").string();
  oc::writeRunsJson(json, { run });
  const std::vector<oc::RunRecord> back = oc::readRunsJson(json);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].tile_states, run.tile_states);
  const std::string out = (dir_ / "nodelet_run.png").string();
  const CommandResult r = runCli("--json " + json + " --out " + out + " --width 400");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(out));
  // Without tile states the map is needed, as before.
  run.tile_states.clear();
  oc::writeRunsJson(json, { run });
  const CommandResult no_states = runCli("--json " + json + " --out " + out);
  EXPECT_EQ(no_states.exit_code, 2);
  EXPECT_NE(no_states.out.find("'ros:map' is found neither"), std::string::npos) << no_states.out;
}

TEST_F(SnapshotCliTest, ABadStateIsOneClearErrorAndIsKept)
{
  const std::string folder = (dir_ / "bad_state").string();
  oc::saveRunState(folder, uTrapState(*truth_));
  const std::string manifest = folder + "/state.json";
  std::string text;
  {
    std::ifstream f(manifest);
    text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  std::ofstream(manifest, std::ios::trunc) << text.substr(0, text.size() / 2);
  const std::string out = (dir_ / "bad_state.png").string();
  const CommandResult r = runCli("--state " + folder + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(manifest + ": truncated"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(out));
  std::ifstream f(manifest);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()),
            text.substr(0, text.size() / 2));
  const CommandResult missing = runCli("--state " + (dir_ / "no_state_here").string() + " --out " + out);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.out.find("no_state_here"), std::string::npos) << missing.out;
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
