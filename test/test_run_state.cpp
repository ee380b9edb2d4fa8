// The run state file: format, round trip, atomic writes, and one clear error per bad file.
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/run_state.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace oc = online_coverage;
namespace fs = std::filesystem;
using oc::RunState;
using oc::RunStateError;
using oc::Tile;
using oc::TileState;
using oc::testing_support::readText;
using oc::testing_support::TempDir;

namespace
{
void writeText(const std::string& path, const std::string& text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

/// A coverage of map1 stopped after a share of its reachable tiles, with its model, engine and ground truth.
class Map1Run : public ::testing::Test
{
protected:
  void SetUp() override
  {
    truth_ = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map1.yaml", 0.1);
    model_ = std::make_unique<oc::CoverageModel>(oc::makeModel(truth_));
    planner_ = oc::makePlanner("TWPS");
    engine_ = std::make_unique<oc::OnlineCoverage>(*model_, *planner_);
    sensor_ = std::make_unique<oc::NeighbourSensor>(truth_);
    start_ = oc::defaultStart(truth_);
    sense(start_);
    engine_->start(start_);
    std::size_t reach = 0;
    for (auto r : oc::reachableFrom(truth_, start_))
      reach += r != 0;
    while (model_->count(TileState::kCovered) < reach / 2)
    {
      const oc::CoverageStep s = engine_->step();
      ASSERT_NE(s.type, oc::StepType::kComplete);
      sense(s.to);
    }
  }
  void sense(const Tile& t)
  {
    const Eigen::Vector2d c = model_->tileCenter(t);
    sensor_->sense({ c.x(), c.y(), 0.0 }, *model_);
  }
  RunState capture() const
  {
    oc::CoverageMetrics m = oc::computeMetrics(*engine_, *model_, truth_, start_, 1.25);
    RunState s = oc::captureRunState(*engine_, *model_, "maps/map1.yaml", "map", "neighbours", 0.1, start_, m);
    s.robot_pose = oc::Pose2D{ 1.5, -2.25, 0.5 };
    return s;
  }

  oc::GroundTruth truth_;
  std::unique_ptr<oc::CoverageModel> model_;
  std::unique_ptr<oc::BacktrackingPlanner> planner_;
  std::unique_ptr<oc::OnlineCoverage> engine_;
  std::unique_ptr<oc::NeighbourSensor> sensor_;
  Tile start_;
  TempDir dir_{ "oc_run_state" };
  const std::string octomap_ = std::string("# Octomap OcTree binary file\nnot really, but bytes\0\x01\x02", 50);
};

/// Expects loadRunState(path) to fail with a message holding every one of `parts`, and every file untouched.
void expectLoadError(const std::string& path, const std::vector<std::string>& parts)
{
  std::vector<std::pair<std::string, std::string>> before;
  const fs::path folder = fs::is_directory(path) ? fs::path(path) : fs::path(path).parent_path();
  for (const auto& e : fs::directory_iterator(folder))
    before.emplace_back(e.path().string(), readText(e.path().string()));
  try
  {
    oc::loadRunState(path);
    ADD_FAILURE() << "loading " << path << " did not fail";
  }
  catch (const RunStateError& e)
  {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "'" << e.what() << "' lacks '" << p << "'";
  }
  std::size_t count = 0;
  for (const auto& e : fs::directory_iterator(folder))
  {
    (void)e;
    ++count;
  }
  EXPECT_EQ(count, before.size()) << "a file was added or removed";
  for (const auto& [file, text] : before)
    EXPECT_EQ(readText(file), text) << file << " was changed";
}

}  // namespace

TEST(TileRuns, EncodeAndDecodeAnyKnownState)
{
  std::vector<TileState> tiles(1000, TileState::kUnknown);
  for (int k = 100; k < 400; ++k)
    tiles[k] = TileState::kFree;
  tiles[500] = TileState::kObstacle;
  tiles[501] = TileState::kCovered;
  tiles[999] = TileState::kCovered;
  const auto runs = oc::encodeTileRuns(tiles);
  EXPECT_EQ(runs, (std::vector<std::uint64_t>{ 0, 100, 1, 300, 0, 100, 3, 1, 2, 1, 0, 497, 2, 1 }));
  EXPECT_EQ(oc::decodeTileRuns(runs, tiles.size(), "x"), tiles);
  EXPECT_TRUE(oc::encodeTileRuns({}).empty());
}

TEST(TileRuns, TheEncodingIsGenericOverTheByte)
{
  // A state value this build does not know is still encoded as its byte; decoding names it.
  const std::vector<TileState> tiles{ static_cast<TileState>(200), static_cast<TileState>(200), TileState::kFree };
  EXPECT_EQ(oc::encodeTileRuns(tiles), (std::vector<std::uint64_t>{ 200, 2, 1, 1 }));
  EXPECT_THROW(
      {
        try
        {
          oc::decodeTileRuns({ 200, 2, 1, 1 }, 3, "f.json: tiles");
        }
        catch (const RunStateError& e)
        {
          EXPECT_NE(std::string(e.what()).find("f.json: tiles: run 0 has tile state 200"), std::string::npos)
              << e.what();
          throw;
        }
      },
      RunStateError);
}

TEST(TileRuns, CountsMustAddUpToTheGrid)
{
  EXPECT_THROW(oc::decodeTileRuns({ 1, 5 }, 6, "w"), RunStateError);
  EXPECT_THROW(oc::decodeTileRuns({ 1, 7 }, 6, "w"), RunStateError);
  EXPECT_THROW(oc::decodeTileRuns({ 1, 0, 1, 6 }, 6, "w"), RunStateError);
  EXPECT_THROW(oc::decodeTileRuns({ 1 }, 6, "w"), RunStateError);
  EXPECT_THROW(oc::decodeTileRuns({ 1, 3, 256, 3 }, 6, "w"), RunStateError);
  EXPECT_EQ(oc::decodeTileRuns({ 1, 3, 3, 3 }, 6, "w").size(), 6u);
}

TEST_F(Map1Run, SaveLoadSaveGivesTheSameBytes)
{
  const RunState s = capture();
  const oc::RunStateFiles files = oc::saveRunState(dir_.file("a"), s, &octomap_);
  EXPECT_EQ(files.manifest, dir_.file("a") + "/state.json");
  ASSERT_FALSE(files.octomap.empty());
  EXPECT_EQ(readText(files.octomap), octomap_);
  const std::string first = readText(files.manifest);
  EXPECT_EQ(files.bytes, first.size() + octomap_.size());

  const oc::LoadedRunState loaded = oc::loadRunState(dir_.file("a"));
  EXPECT_EQ(loaded.manifest, files.manifest);
  EXPECT_EQ(loaded.octomap, files.octomap);
  EXPECT_EQ(oc::runStateToJson(loaded.state), first);

  // Saved again from what was loaded, into another folder: the same two files, byte for byte.
  const std::string again_octomap = readText(loaded.octomap);
  const oc::RunStateFiles again = oc::saveRunState(dir_.file("b"), loaded.state, &again_octomap);
  EXPECT_EQ(readText(again.manifest), first);
  EXPECT_EQ(fs::path(again.octomap).filename(), fs::path(files.octomap).filename());
  EXPECT_EQ(readText(again.octomap), octomap_);
}

TEST_F(Map1Run, TheStateHoldsEverythingNeededToContinue)
{
  const RunState s = capture();
  oc::saveRunState(dir_.path().string(), s, &octomap_);
  const RunState r = oc::loadRunState(dir_.file("state.json")).state;
  EXPECT_EQ(r.map, "maps/map1.yaml");
  EXPECT_EQ(r.frame, "map");
  EXPECT_EQ(r.planner, "TWPS");
  EXPECT_EQ(r.sensor, "neighbours");
  EXPECT_EQ(r.criterion, oc::Criterion::kEq5);
  EXPECT_EQ(r.selection, oc::Selection::kEuclidean);
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.cols, model_->cols());
  EXPECT_EQ(r.rows, model_->rows());
  EXPECT_EQ(r.origin, model_->origin());
  EXPECT_EQ(r.tile_size, model_->tileSize());
  EXPECT_EQ(r.start, start_);
  ASSERT_TRUE(r.robot_pose);
  EXPECT_EQ(r.robot_pose->y, -2.25);

  // Every tile's state.
  const oc::CoverageModel m = oc::modelFromRunState(r);
  ASSERT_EQ(m.size(), model_->size());
  for (std::size_t k = 0; k < m.size(); ++k)
    ASSERT_EQ(m.stateAt(static_cast<int>(k)), model_->stateAt(static_cast<int>(k))) << "tile " << k;
  for (int st = 0; st < 4; ++st)
    EXPECT_EQ(m.count(static_cast<TileState>(st)), model_->count(static_cast<TileState>(st)));

  // The path, the backtracks and the engine's counters.
  const oc::OnlineCoverage::Progress& p = r.progress;
  ASSERT_EQ(p.regions.size(), engine_->regions().size());
  for (std::size_t k = 0; k < p.regions.size(); ++k)
  {
    EXPECT_EQ(p.regions[k].index, engine_->regions()[k].index);
    EXPECT_EQ(p.regions[k].start, engine_->regions()[k].start);
    EXPECT_EQ(p.regions[k].end, engine_->regions()[k].end);
    EXPECT_EQ(p.regions[k].tiles, engine_->regions()[k].tiles);
  }
  ASSERT_EQ(p.backtracks.size(), engine_->backtracks().size());
  ASSERT_GT(p.backtracks.size(), 2u);
  for (std::size_t k = 0; k < p.backtracks.size(); ++k)
  {
    EXPECT_EQ(p.backtracks[k].waypoints, engine_->backtracks()[k].waypoints);
    EXPECT_EQ(p.backtracks[k].length, engine_->backtracks()[k].length);
    EXPECT_EQ(p.backtracks[k].stats.expanded, engine_->backtracks()[k].stats.expanded);
    EXPECT_EQ(p.backtracks[k].fallback, engine_->backtracks()[k].fallback);
  }
  EXPECT_EQ(p.robot, engine_->robot());
  EXPECT_EQ(p.boustrophedon_steps, engine_->boustrophedonSteps());
  EXPECT_EQ(p.fallback_points, engine_->fallbackPoints());
  EXPECT_EQ(p.detection_work, engine_->detectionWork());
  EXPECT_FALSE(p.complete);
  EXPECT_EQ(r.metrics.covered_tiles, model_->count(TileState::kCovered));
  EXPECT_EQ(r.metrics.total_seconds, 1.25);

  const oc::RunRecord rec = oc::runRecordFromState(r);
  EXPECT_EQ(rec.map, "maps/map1.yaml");
  EXPECT_EQ(rec.regions.size(), p.regions.size());
  EXPECT_EQ(rec.cols, r.cols);
}

TEST_F(Map1Run, TheManifestNamesItsFormatVersionAndOctomap)
{
  oc::saveRunState(dir_.path().string(), capture(), &octomap_);
  const std::string text = readText(dir_.file("state.json"));
  EXPECT_EQ(text.rfind("{\n\"format\": \"online_coverage/run_state\",\n\"version\": 1,\n\"checksum\": \"fnv1a64:", 0),
            0u)
      << text.substr(0, 200);
  const std::string bt = "octomap-" + oc::contentChecksum(octomap_).substr(8) + ".bt";
  EXPECT_NE(text.find("\"file\":\"" + bt + "\""), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir_.file(bt)));
}

TEST_F(Map1Run, ASecondSaveReplacesTheOctomapAndLeavesNoTemporaryFile)
{
  const std::string folder = dir_.path().string();
  oc::saveRunState(folder, capture(), &octomap_);
  const std::string other = octomap_ + "more";
  const oc::RunStateFiles second = oc::saveRunState(folder, capture(), &other);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{ fs::path(second.octomap).filename().string(), "state.json" }));
  EXPECT_EQ(readText(oc::loadRunState(folder).octomap), other);

  // Without an OctoMap the manifest refers to none, and the old .bt goes.
  oc::saveRunState(folder, capture());
  EXPECT_TRUE(oc::loadRunState(folder).octomap.empty());
  EXPECT_FALSE(fs::exists(second.octomap));
}

TEST_F(Map1Run, AKilledSaveLeavesThePreviousStateIntact)
{
  const std::string folder = dir_.path().string();
  const oc::RunStateFiles first = oc::saveRunState(folder, capture(), &octomap_);
  const std::string manifest = readText(first.manifest);
  // What a kill -9 in the middle of the next save leaves: half-written temporary files, and (killed between
  // the two renames) the next .bt already in place but no manifest referring to it.
  writeText(folder + "/state.json.tmp.Ab12Cd", manifest.substr(0, manifest.size() / 3));
  writeText(folder + "/octomap-0123456789abcdef.bt.tmp.Xy34Zw", "partial");
  writeText(folder + "/octomap-0123456789abcdef.bt", "a newer octomap");
  const oc::LoadedRunState loaded = oc::loadRunState(folder);
  EXPECT_EQ(loaded.octomap, first.octomap);
  EXPECT_EQ(readText(loaded.octomap), octomap_);
  EXPECT_EQ(oc::runStateToJson(loaded.state), manifest);
  // The next save cleans up what the killed one left.
  oc::saveRunState(folder, capture(), &octomap_);
  EXPECT_FALSE(fs::exists(folder + "/state.json.tmp.Ab12Cd"));
  EXPECT_FALSE(fs::exists(folder + "/octomap-0123456789abcdef.bt.tmp.Xy34Zw"));
  EXPECT_FALSE(fs::exists(folder + "/octomap-0123456789abcdef.bt"));
  EXPECT_TRUE(fs::exists(first.octomap));
}

TEST_F(Map1Run, ASaveThatCannotWriteThrowsAndKeepsThePreviousState)
{
  const std::string folder = dir_.path().string();
  const oc::RunStateFiles first = oc::saveRunState(folder, capture(), &octomap_);
  const std::string manifest = readText(first.manifest);
  // The next .bt cannot be renamed into place (a folder of that name is in the way, which stops root too).
  const std::string other = octomap_ + "x";
  const std::string blocked = folder + "/octomap-" + oc::contentChecksum(other).substr(8) + ".bt";
  fs::create_directories(blocked + "/inside");
  try
  {
    oc::saveRunState(folder, capture(), &other);
    ADD_FAILURE() << "the save did not fail";
  }
  catch (const RunStateError& e)
  {
    EXPECT_NE(std::string(e.what()).find(blocked), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("previous file is intact"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readText(first.manifest), manifest);
  EXPECT_EQ(readText(oc::loadRunState(folder).octomap), octomap_);
}

TEST_F(Map1Run, ATruncatedStateIsAClearErrorAndIsKept)
{
  const oc::RunStateFiles f = oc::saveRunState(dir_.path().string(), capture(), &octomap_);
  const std::string text = readText(f.manifest);
  for (const std::size_t keep : { std::size_t{ 0 }, std::size_t{ 10 }, text.size() / 2, text.size() - 3 })
  {
    writeText(f.manifest, text.substr(0, keep));
    expectLoadError(f.manifest, { f.manifest, "truncated" });
  }
}

TEST_F(Map1Run, ACorruptedStateIsAClearErrorAndIsKept)
{
  const oc::RunStateFiles f = oc::saveRunState(dir_.path().string(), capture(), &octomap_);
  std::string text = readText(f.manifest);
  // One digit of the tile runs changed: still valid JSON, but not what was written.
  const std::size_t runs = text.find("\"runs\":[");
  ASSERT_NE(runs, std::string::npos);
  std::size_t digit = runs + 8;
  while (!std::isdigit(static_cast<unsigned char>(text[digit + 2])))
    ++digit;
  text[digit + 2] = text[digit + 2] == '9' ? '8' : static_cast<char>(text[digit + 2] + 1);
  writeText(f.manifest, text);
  expectLoadError(dir_.path().string(), { f.manifest, "corrupted", "checksum" });
}

TEST_F(Map1Run, AStateWhoseFieldsAreWrongButChecksummedIsStillRejected)
{
  // Someone edits the file and fixes the checksum: the content is still checked field by field.
  RunState s = capture();
  s.start = { s.cols + 3, 1 };
  const std::string path = dir_.file("state.json");
  writeText(path, oc::runStateToJson(s));
  expectLoadError(path, { path, "start (", "outside the" });
}

TEST_F(Map1Run, AStateOfAnotherVersionIsAClearErrorAndIsKept)
{
  const oc::RunStateFiles f = oc::saveRunState(dir_.path().string(), capture(), &octomap_);
  std::string text = readText(f.manifest);
  const std::string v1 = "\"version\": 1,";
  ASSERT_NE(text.find(v1), std::string::npos);
  text.replace(text.find(v1), v1.size(), "\"version\": 2,");
  writeText(f.manifest, text);
  expectLoadError(f.manifest, { f.manifest, "version 2", "reads version 1" });
}

TEST_F(Map1Run, AFileThatIsNotAStateIsAClearError)
{
  const std::string path = dir_.file("state.json");
  writeText(path, "[{\"map\": \"maps/map1.yaml\"}]\n");
  expectLoadError(path, { path, "not a run state" });
  expectLoadError(dir_.file("nothing_here.json"), { "nothing_here.json", "no such run state file" });
}

TEST_F(Map1Run, AMissingTruncatedOrCorruptedOctomapIsAClearError)
{
  const oc::RunStateFiles f = oc::saveRunState(dir_.path().string(), capture(), &octomap_);
  writeText(f.octomap, octomap_.substr(0, 20));
  expectLoadError(f.manifest, { f.octomap, "20 bytes", "truncated" });
  std::string flipped = octomap_;
  flipped[3] ^= 0x20;
  writeText(f.octomap, flipped);
  expectLoadError(f.manifest, { f.octomap, "corrupted" });
  fs::remove(f.octomap);
  expectLoadError(f.manifest, { f.manifest, "missing" });
}

TEST_F(Map1Run, AStateOfAnotherGridOrFrameDoesNotFit)
{
  const RunState s = capture();
  oc::RunStateGrid g{ s.cols, s.rows, s.origin, s.tile_size, "map" };
  EXPECT_NO_THROW(oc::checkRunStateFits(s, g, "f"));
  auto expectMismatch = [&](oc::RunStateGrid bad, const std::vector<std::string>& parts) {
    try
    {
      oc::checkRunStateFits(s, bad, "/tmp/x/state.json");
      ADD_FAILURE() << "no mismatch found";
    }
    catch (const RunStateError& e)
    {
      for (const auto& p : parts)
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
    }
  };
  oc::RunStateGrid other = g;
  other.cols = s.cols + 13;
  expectMismatch(other, { "/tmp/x/state.json", std::to_string(s.cols) + " x " + std::to_string(s.rows),
                          std::to_string(s.cols + 13) + " x", "~grid_size" });
  other = g;
  other.tile_size = 0.3;
  expectMismatch(other, { "tile side is 0.2 m", "0.3 m" });
  other = g;
  other.origin.x() += 1.0;
  expectMismatch(other, { "origin", "~grid_origin" });
  other = g;
  other.frame = "odom";
  expectMismatch(other, { "frame 'map'", "'odom'", "~map_frame" });
  other.frame.clear();
  EXPECT_NO_THROW(oc::checkRunStateFits(s, other, "f"));
}

// The executor's memory (give-ups, counts, blocked marks) travels with the state; a state without it (every state
// written before it was kept, and every run without an executor) has no "execution" field and reads as empty.
TEST_F(Map1Run, TheExecutionMemoryRoundTripsAndIsChecked)
{
  RunState s = capture();
  EXPECT_TRUE(s.execution.empty());
  EXPECT_EQ(oc::runStateToJson(s).find("\"execution\""), std::string::npos);
  oc::ExecutionMemory& m = s.execution;
  m.reoffers = { { { 3, 4 }, 2 } };
  m.redirected = { { { 1, 1 }, 9 }, { { 5, 2 }, 3 } };
  m.gave_up = { { { 5, 2 }, 1 } };
  m.vanished = { { { 0, 7 }, 2 } };
  m.given_up = { { 6, 2 }, { 7, 2 } };
  m.borrowed = { { { 8, 8 }, TileState::kCovered }, { { 9, 8 }, TileState::kFree } };
  m.final_releases = 1;
  const std::string text = oc::runStateToJson(s);
  const RunState back = oc::runStateFromJson(text, "state.json");
  EXPECT_TRUE(back.execution == s.execution);
  EXPECT_EQ(oc::runStateToJson(back), text);

  const std::string path = dir_.file("state.json");
  RunState outside = s;
  outside.execution.vanished = { { { s.cols + 2, 1 }, 2 } };
  writeText(path, oc::runStateToJson(outside));
  expectLoadError(path, { path, "execution", "vanished", "outside the" });
  RunState negative = s;
  negative.execution.gave_up = { { { 2, 2 }, -1 } };
  writeText(path, oc::runStateToJson(negative));
  expectLoadError(path, { path, "execution", "gave_up", "-1", ">= 0" });
  RunState wall = s;
  wall.execution.borrowed = { { { 2, 2 }, TileState::kObstacle } };
  writeText(path, oc::runStateToJson(wall));
  expectLoadError(path, { path, "borrowed", "(2, 2)", "not covered" });
}

TEST(RunStateFixture, TheCommittedVersion1StateStillLoads)
{
  // test/data/run_state_v1 was written by the first version of the format: it must keep loading, unchanged.
  const std::string folder = std::string(TEST_DATA_DIR) + "/run_state_v1";
  const oc::LoadedRunState loaded = oc::loadRunState(folder);
  EXPECT_EQ(oc::runStateToJson(loaded.state), readText(folder + "/state.json"));
  EXPECT_EQ(loaded.state.cols, 12);
  EXPECT_EQ(loaded.state.rows, 8);
  EXPECT_GE(loaded.state.progress.regions.size(), 2u);
  EXPECT_TRUE(loaded.state.progress.complete);
  EXPECT_TRUE(loaded.octomap.empty());
}

TEST(AtomicWrite, ReplacesTheFileAndNamesItOnError)
{
  TempDir dir("oc_atomic");
  const std::string path = dir.file("f.txt");
  oc::writeFileAtomic(path, "one");
  oc::writeFileAtomic(path, "two");
  EXPECT_EQ(readText(path), "two");
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
  {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 1u);
  try
  {
    oc::writeFileAtomic(dir.file("no/such/folder/f.txt"), "x");
    ADD_FAILURE() << "no error";
  }
  catch (const RunStateError& e)
  {
    EXPECT_NE(std::string(e.what()).find("no/such/folder/f.txt"), std::string::npos) << e.what();
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
