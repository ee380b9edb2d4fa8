// The coverage_bench executable: its table, its JSON, and one clear error per bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;

namespace
{
/// A temporary directory for this suite's files.
class TempDir : public online_coverage::testing_support::TempDir
{
public:
  TempDir() : online_coverage::testing_support::TempDir("oc_bench_cli") {}
};

using online_coverage::testing_support::readText;

using online_coverage::testing_support::CommandResult;
using online_coverage::testing_support::runCommand;
using online_coverage::testing_support::shellQuote;

std::vector<std::string> lines(const std::string& text)
{
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty())
      out.push_back(line);
  return out;
}

/**
 * Fixtures written at test time: a 6 x 5 tile room (0.02 m/px, 10 px per tile) with a one-tile wall, a
 * malformed YAML and a text file posing as an image.
 */
class BenchCli : public testing::Test
{
protected:
  void SetUp() override
  {
    // 60 x 50 px; the outer 10 px are walls: free tiles (1..4, 1..3).
    const int w = 60, h = 50;
    std::ofstream pgm(dir_.file("room.pgm"), std::ios::binary);
    pgm << "P5\n" << w << " " << h << "\n255\n";
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        pgm.put(static_cast<char>((c < 10 || r < 10 || c >= w - 10 || r >= h - 10) ? 0 : 254));
    pgm.close();
    const std::string head =
        "resolution: 0.02\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
        "free_thresh: 0.196\nmode: trinary\n";
    std::ofstream(dir_.file("room.yaml")) << "image: room.pgm\n" << head;
    std::ofstream(dir_.file("malformed.yaml")) << "image: room.pgm\n"
                                               << "origin: [0.0, 0.0\n"
                                               << head;
    std::ofstream(dir_.file("text.png")) << "This is a text file, not an image.\n";
    std::ofstream(dir_.file("not_an_image.yaml")) << "image: text.png\n" << head;
  }

  CommandResult run(const std::string& args) const { return runCommand(shellQuote(COVERAGE_BENCH) + " " + args); }

  /// A bad invocation: non-zero exit, nothing on stdout, exactly one error line naming `needle`.
  void expectOneError(const std::string& args, const std::vector<std::string>& needles) const
  {
    SCOPED_TRACE(args);
    const CommandResult r = run(args);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.exit_code, -1) << "did not exit normally";
    EXPECT_EQ(r.out, "");
    const auto err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << r.err;
    for (const auto& needle : needles)
      EXPECT_NE(err[0].find(needle), std::string::npos) << "'" << err[0] << "' lacks '" << needle << "'";
  }

  /// The rows of the first table (the runs), without the columns whose header has "[s]".
  static std::vector<std::string> runRowsWithoutTimes(const std::string& out)
  {
    std::vector<std::string> rows;
    std::vector<bool> timed;
    bool in_table = false;
    for (const std::string& line : lines(out))
    {
      if (line.rfind("| ", 0) != 0 && line.rfind("|-", 0) != 0)
      {
        if (in_table)
          break;
        continue;
      }
      std::vector<std::string> cells;
      std::string cell;
      std::istringstream in(line.substr(1));
      while (std::getline(in, cell, '|'))
        cells.push_back(cell);
      if (!in_table)
      {
        in_table = true;
        for (const auto& c : cells)
          timed.push_back(c.find("[s]") != std::string::npos);
        continue;
      }
      if (line.rfind("|-", 0) == 0)
        continue;
      std::string kept;
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (k >= timed.size() || !timed[k])
          kept += cells[k] + "|";
      rows.push_back(kept);
    }
    return rows;
  }

  std::string room() const { return shellQuote(dir_.file("room.yaml")); }

  TempDir dir_;
};

std::string emptyRoom() { return std::string(MAPS_DIR) + "/test/empty_room.yaml"; }

TEST_F(BenchCli, EmptyRoomWithTwps)
{
  if (!fs::exists(emptyRoom()))
    GTEST_SKIP() << emptyRoom() << " does not exist";
  const CommandResult r = run("--map " + shellQuote(emptyRoom()) + " --planner TWPS");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  bool found = false;
  for (const std::string& line : lines(r.out))
    if (line.rfind("| empty_room |", 0) == 0 && line.find("| TWPS |") != std::string::npos &&
        line.find("100.00 %") != std::string::npos)
      found = true;
  EXPECT_TRUE(found) << r.out;
  EXPECT_EQ(runRowsWithoutTimes(r.out).size(), 1u) << r.out;
}

// The bench reports the batch's peak memory and which malloc served it: jemalloc when the build links it
// (OC_JEMALLOC), which a linker that drops the unreferenced library would silently undo.
TEST_F(BenchCli, ReportsPeakMemoryAndItsMalloc)
{
  const CommandResult r = run("--map " + room() + " --planner TWPS --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string lead = "Peak memory of the process so far: ";
  std::string line;
  for (const std::string& l : lines(r.out))
    if (l.rfind(lead, 0) == 0)
      line = l;
  ASSERT_FALSE(line.empty()) << r.out;
  EXPECT_GT(std::stod(line.substr(lead.size())), 1.0) << line;  // MiB: a process holds more than 1 MiB
  EXPECT_NE(line.find(std::string(" MiB resident (malloc: ") + OC_BENCH_MALLOC + ")."), std::string::npos) << line;
}

TEST_F(BenchCli, OwnRoomWithEveryPlanner)
{
  const CommandResult r = run("--map " + room() + " --planner all --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet: no progress lines
  const auto rows = runRowsWithoutTimes(r.out);
  ASSERT_EQ(rows.size(), 4u) << r.out;
  for (const std::string planner : { "AStar", "AStarSPT", "DStarLite", "TWPS" })
  {
    bool found = false;
    for (const auto& row : rows)
      found |= row.find(" " + planner + " |") != std::string::npos && row.find("100.00 %") != std::string::npos;
    EXPECT_TRUE(found) << planner << "\n" << r.out;
  }
}

TEST_F(BenchCli, JsonIsAnArrayOfTheRuns)
{
  const std::string json_path = dir_.file("runs.json");
  const CommandResult r = run("--map " + room() + " --planner TWPS --planner AStar --criterion both --quiet --json " +
                              shellQuote(json_path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(json_path));
  const auto j = nlohmann::json::parse(readText(json_path));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 4u);  // 2 criteria x 2 planners
  for (const auto& run : j)
  {
    EXPECT_EQ(run.at("map"), dir_.file("room.yaml"));
    EXPECT_TRUE(run.at("planner") == "TWPS" || run.at("planner") == "AStar") << run.at("planner");
    EXPECT_TRUE(run.at("criterion") == "eq2" || run.at("criterion") == "eq5");
    EXPECT_DOUBLE_EQ(run.at("robot_radius").get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(run.at("tile_size").get<double>(), 0.2);
    EXPECT_EQ(run.at("grid_size"), nlohmann::json::array({ 6, 5 }));
    EXPECT_DOUBLE_EQ(run.at("metrics").at("coverage_rate").get<double>(), 1.0);
    EXPECT_EQ(run.at("metrics").at("reachable_tiles"), 12);
  }
}

TEST_F(BenchCli, SaveStateWritesOneStatePerRunAndReportsItsCost)
{
  const std::string folder = dir_.file("states");
  const CommandResult r = run("--map " + room() + " --planner TWPS --planner AStar --save-state " + shellQuote(folder));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string planner : { "TWPS", "AStar" })
  {
    const std::string manifest = folder + "/room_eq5_" + planner + "/state.json";
    ASSERT_TRUE(fs::exists(manifest)) << manifest;
    const auto j = nlohmann::json::parse(readText(manifest));
    EXPECT_EQ(j.at("format"), "online_coverage/run_state");
    EXPECT_EQ(j.at("version"), 1);
    EXPECT_EQ(j.at("state").at("grid").at("size"), nlohmann::json::array({ 6, 5 }));
    EXPECT_EQ(j.at("state").at("planner"), planner);
    EXPECT_EQ(j.at("state").at("engine").at("complete"), true);
    EXPECT_NE(r.err.find("state " + manifest + ": " + std::to_string(fs::file_size(manifest)) + " bytes"),
              std::string::npos)
        << r.err;
  }
  EXPECT_NE(r.err.find("load + restore"), std::string::npos) << r.err;
}

TEST_F(BenchCli, SaveStateIntoAFileIsOneError)
{
  std::ofstream(dir_.file("a_file")) << "x";
  expectOneError("--map " + room() + " --planner TWPS --save-state " + shellQuote(dir_.file("a_file")),
                 { "--save-state", "a_file" });
}

TEST_F(BenchCli, StartInsideTheRoom)
{
  // Metres: (0.3, 0.3) is the centre of tile (1, 1), the south-west corner of the room: one region.
  const std::string json_path = dir_.file("start.json");
  const CommandResult r =
      run("--map " + room() + " --planner AStar --start 0.3,0.3 --quiet --json " + shellQuote(json_path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(readText(json_path));
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].at("start"), nlohmann::json::array({ 1, 1 }));
  EXPECT_EQ(j[0].at("metrics").at("regions"), 1);
  EXPECT_DOUBLE_EQ(j[0].at("metrics").at("coverage_length").get<double>(), 11.0);
}

TEST_F(BenchCli, OutputIsDeterministicApartFromTimes)
{
  const std::string args = "--map " + room() + " --planner all --criterion both --quiet";
  const CommandResult a = run(args);
  const CommandResult b = run(args);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ra = runRowsWithoutTimes(a.out), rb = runRowsWithoutTimes(b.out);
  ASSERT_EQ(ra.size(), 8u) << a.out;
  EXPECT_EQ(ra, rb);
  if (fs::exists(emptyRoom()))
  {
    const CommandResult c = run("--map " + shellQuote(emptyRoom()) + " --planner all --quiet");
    const CommandResult d = run("--map " + shellQuote(emptyRoom()) + " --planner all --quiet");
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_EQ(runRowsWithoutTimes(c.out), runRowsWithoutTimes(d.out));
    EXPECT_EQ(runRowsWithoutTimes(c.out).size(), 4u);
  }
}

TEST_F(BenchCli, HelpExitsZero)
{
  const CommandResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--planner"), std::string::npos);
}

// ---------------------------------------------------------------- bad input: one clear error each

TEST_F(BenchCli, MissingYaml)
{
  const std::string path = dir_.file("no_such_map.yaml");
  expectOneError("--map " + shellQuote(path), { path });
}

TEST_F(BenchCli, MalformedYaml)
{
  expectOneError("--map " + shellQuote(dir_.file("malformed.yaml")), { dir_.file("malformed.yaml") });
}

TEST_F(BenchCli, NotAnImage) { expectOneError("--map " + shellQuote(dir_.file("not_an_image.yaml")), { "text.png" }); }

TEST_F(BenchCli, SharedBadInputFixtures)
{
  const std::string data = TEST_DATA_DIR;
  int checked = 0;
  for (const auto& [file, needle] :
       std::vector<std::pair<std::string, std::string>>{ { "malformed.yaml", "malformed.yaml" },
                                                         { "missing_image.yaml", "does_not_exist" },
                                                         { "not_an_image.yaml", "not_an_image.png" },
                                                         { "missing_key.yaml", "resolution" } })
  {
    if (!fs::exists(data + "/" + file))
      continue;
    ++checked;
    expectOneError("--map " + shellQuote(data + "/" + file), { needle });
  }
  if (checked == 0)
    GTEST_SKIP() << "no fixtures in " << data;
}

TEST_F(BenchCli, RobotRadiusZero)
{
  expectOneError("--map " + room() + " --robot-radius 0", { "--robot-radius", "0" });
}

TEST_F(BenchCli, RobotRadiusNegative)
{
  expectOneError("--map " + room() + " --robot-radius -1", { "--robot-radius", "-1" });
}

TEST_F(BenchCli, RobotRadiusNotANumber)
{
  expectOneError("--map " + room() + " --robot-radius abc", { "--robot-radius", "abc" });
}

TEST_F(BenchCli, RobotRadiusTooSmallForThePixels)
{
  // 0.002 m tiles at 0.02 m/px: a tile holds no pixel centre.
  expectOneError("--map " + room() + " --robot-radius 0.001", { dir_.file("room.yaml"), "0.002" });
}

TEST_F(BenchCli, StartOutsideTheMap)
{
  expectOneError("--map " + room() + " --start 100,100", { "--start", "100", "outside" });
  expectOneError("--map " + room() + " --start -0.1,0.5", { "--start", "outside" });
}

TEST_F(BenchCli, StartInsideAnObstacle)
{
  // (0.1, 0.1) lies in tile (0, 0), part of the wall.
  expectOneError("--map " + room() + " --start 0.1,0.1", { "--start", "obstacle" });
}

TEST_F(BenchCli, StartMalformed) { expectOneError("--map " + room() + " --start 1.0", { "--start", "1.0" }); }

TEST_F(BenchCli, MountOffsetMalformedOrOutsideTheRobot)
{
  expectOneError("--map " + room() + " --mount-offset 0.01", { "--mount-offset", "0.01", "X,Y" });
  expectOneError("--map " + room() + " --mount-offset 0.01,y", { "--mount-offset", "'y'" });
  expectOneError("--map " + room() + " --planner TWPS --mount-offset 2,0", { "mount offset", "within 1 m" });
}

TEST_F(BenchCli, UnknownPlanner)
{
  expectOneError("--map " + room() + " --planner Dijkstra", { "Dijkstra", "TWPS", "AStar" });
}

TEST_F(BenchCli, UnknownCriterion) { expectOneError("--map " + room() + " --criterion eq7", { "--criterion", "eq7" }); }

TEST_F(BenchCli, UnknownOption) { expectOneError("--map " + room() + " --bogus", { "--bogus" }); }

TEST_F(BenchCli, MissingOptionValue) { expectOneError("--map " + room() + " --planner", { "--planner" }); }

// ---------------------------------------------------------------- progress, streamed JSON, repetitions

/// The JSON array in `path`, or a discarded value when the file is missing or not (yet) complete JSON.
nlohmann::json parsedOrDiscarded(const std::string& path)
{
  return nlohmann::json::parse(readText(path), nullptr, /*allow_exceptions=*/false);
}

TEST_F(BenchCli, StreamedJsonKeepsTheFirstRunWhenTheBatchIsKilled)
{
  const std::string map1 = std::string(MAPS_DIR) + "/map1.yaml";
  if (!fs::exists(map1))
    GTEST_SKIP() << map1 << " does not exist";
  // Two maps: the tiny room (milliseconds), then map1 with the laser (seconds): killed during the second run.
  const std::string json_path = dir_.file("killed.json");
  const std::vector<std::string> args = { COVERAGE_BENCH, "--map",    dir_.file("room.yaml"),
                                          "--map",        map1,       "--planner",
                                          "TWPS",         "--sensor", "laser",
                                          "--quiet",      "--json",   json_path };
  std::vector<char*> argv;
  for (const std::string& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, dir_.file("killed.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, dir_.file("killed.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, COVERAGE_BENCH, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  // Wait for the first run's object (a hang guard, not a time limit on the bench).
  bool running_with_one_run = false;
  int status = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < give_up)
  {
    const nlohmann::json j = parsedOrDiscarded(json_path);
    if (j.is_array() && j.size() == 1)
    {
      running_with_one_run = waitpid(pid, &status, WNOHANG) == 0;
      break;
    }
    if (waitpid(pid, &status, WNOHANG) == pid)
    {
      pid = 0;  // ended before its first run appeared
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (pid != 0)
  {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(running_with_one_run) << "the first run's JSON did not appear while the batch ran\n"
                                    << readText(dir_.file("killed.err"));
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_EQ(readText(dir_.file("killed.out")), "");  // killed before the tables

  // What the killed batch left: a complete array with the finished run, readable as before.
  const nlohmann::json j = parsedOrDiscarded(json_path);
  ASSERT_TRUE(j.is_array()) << readText(json_path).substr(0, 200);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].at("map"), dir_.file("room.yaml"));
  EXPECT_EQ(j[0].at("planner"), "TWPS");
  EXPECT_EQ(j[0].at("sensor"), "laser");
  EXPECT_DOUBLE_EQ(j[0].at("metrics").at("coverage_rate").get<double>(), 1.0);
  EXPECT_EQ(j[0].at("regions").size(), j[0].at("metrics").at("regions").get<std::size_t>());
}

TEST_F(BenchCli, StreamedJsonEqualsTheRunsOfTheBatch)
{
  // Run by run, the file holds the same runs as a batch's array: every planner and criterion, in order.
  const std::string json_path = dir_.file("all.json");
  const CommandResult r = run("--map " + room() + " --map " + room() +
                              " --planner all --criterion both --sensor neighbours "
                              "--quiet --json " +
                              shellQuote(json_path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(readText(json_path));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 16u);  // 2 maps x 2 criteria x 4 planners
  EXPECT_EQ(j[0].at("criterion"), "eq2");
  EXPECT_EQ(j[0].at("planner"), "AStar");
  EXPECT_EQ(j[15].at("criterion"), "eq5");
  EXPECT_EQ(j[15].at("planner"), "TWPS");
  for (const auto& run : j)
  {
    EXPECT_EQ(run.at("regions").size(), run.at("metrics").at("regions").get<std::size_t>());
    EXPECT_EQ(run.at("backtracks").size(), run.at("metrics").at("backtracks").get<std::size_t>());
    std::set<std::pair<int, int>> tiles;
    for (const auto& g : run.at("regions"))
      for (const auto& t : g.at("tiles"))
        tiles.insert({ t.at(0).get<int>(), t.at(1).get<int>() });
    EXPECT_EQ(tiles.size(), 12u);  // every reachable tile
  }
  EXPECT_FALSE(fs::exists(json_path + ".partial"));
}

TEST_F(BenchCli, JsonIntoAMissingFolderFailsBeforeTheFirstRun)
{
  expectOneError("--map " + room() + " --planner TWPS --sensor neighbours --json " +
                     shellQuote(dir_.file("no_such_dir/runs.json")),
                 { "--json", "no_such_dir/runs.json" });
  fs::create_directory(dir_.file("a_folder"));
  expectOneError("--map " + room() + " --planner TWPS --sensor neighbours --json " + shellQuote(dir_.file("a_folder")),
                 { "--json", "a_folder", "not a regular file" });
}

/// Progress lines of a run, "<label>: N of M reachable tiles covered (P %), R tiles/s, ..." on stderr.
std::vector<std::string> progressLines(const std::string& err)
{
  std::vector<std::string> out;
  for (const std::string& line : lines(err))
    if (line.find("reachable tiles covered") != std::string::npos)
      out.push_back(line);
  return out;
}

TEST_F(BenchCli, ProgressLinesDuringARun)
{
  // A 200 x 200-tile building takes tens of milliseconds: a line every millisecond gives several.
  const CommandResult r =
      run("--generate rooms:200x200:1 --planner TWPS --sensor neighbours --progress-interval 0.001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto progress = progressLines(r.err);
  ASSERT_GE(progress.size(), 2u) << r.err;
  std::size_t last = 0, reachable = 0;
  for (const std::string& line : progress)
  {
    SCOPED_TRACE(line);
    EXPECT_EQ(line.rfind("[1/1] generated:rooms:200x200:1 eq5 euclidean TWPS: ", 0), 0u);
    std::size_t covered = 0, of = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + line.find(": ") + 2, "%zu of %zu", &covered, &of), 2);
    EXPECT_GE(covered, last);  // the count only grows
    EXPECT_LE(covered, of);
    EXPECT_TRUE(reachable == 0 || reachable == of);
    last = covered;
    reachable = of;
    for (const char* needle : { "tiles/s", "backtracks", "s elapsed", "s CPU" })
      EXPECT_NE(line.find(needle), std::string::npos) << needle;
  }
  // The final line of the run reports the same reachable tiles, and its CPU time.
  const auto all = lines(r.err);
  const std::string final_line = all.back();
  EXPECT_NE(final_line.find("100.00% of " + std::to_string(reachable) + " tiles"), std::string::npos) << r.err;
  EXPECT_NE(final_line.find("s CPU)"), std::string::npos) << r.err;

  const CommandResult quiet =
      run("--generate rooms:200x200:1 --planner TWPS --sensor neighbours --progress-interval 0.001 "
          "--quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

TEST_F(BenchCli, RepetitionsGiveOneRunAndTheSpreadOfItsTimes)
{
  const std::string json_path = dir_.file("repeat.json");
  const CommandResult r =
      run("--map " + room() + " --planner AStarSPT --planner TWPS --sensor neighbours --repeat 3 --json " +
          shellQuote(json_path));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The JSON and the run table hold each configuration once; stderr has a line per repetition.
  EXPECT_EQ(nlohmann::json::parse(readText(json_path)).size(), 2u);
  EXPECT_EQ(runRowsWithoutTimes(r.out).size(), 2u) << r.out;
  for (int k = 1; k <= 3; ++k)
    EXPECT_NE(r.err.find("[2/2] room eq5 euclidean TWPS (repetition " + std::to_string(k) + "/3): 100.00%"),
              std::string::npos)
        << r.err;
  EXPECT_EQ(r.err.find("differs from the first repetition"), std::string::npos) << r.err;
  // The times table: 3 repetitions a row, as median [min-max].
  bool timing_row = false;
  for (const std::string& line : lines(r.out))
    if (line.rfind("| room | eq5 | euclidean | TWPS | 3 | ", 0) == 0)
      timing_row = line.find(" [") != std::string::npos && line.find("-") != std::string::npos;
  EXPECT_TRUE(timing_row) << r.out;
  EXPECT_NE(r.out.find("median [min-max] over 3 repetitions"), std::string::npos) << r.out;

  const CommandResult once = run("--map " + room() + " --planner AStarSPT --planner TWPS --sensor neighbours --quiet");
  ASSERT_EQ(once.exit_code, 0) << once.err;
  EXPECT_NE(once.out.find("Time ratios from one run each: no spread"), std::string::npos) << once.out;
}

TEST_F(BenchCli, RepeatAndProgressIntervalMustBeValid)
{
  expectOneError("--map " + room() + " --repeat 0", { "--repeat", "0" });
  expectOneError("--map " + room() + " --repeat 2.5", { "--repeat", "2.5" });
  expectOneError("--map " + room() + " --repeat many", { "--repeat", "many" });
  expectOneError("--map " + room() + " --progress-interval 0", { "--progress-interval", "0" });
  expectOneError("--map " + room() + " --progress-interval -1", { "--progress-interval", "-1" });
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
