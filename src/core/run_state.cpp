// Run states: capturing a run, restoring a model and a record from one, the tile encoding, and the state's
// folder on disk (atomic writes, loading). The JSON form is in run_state_json.cpp.
#include <online_coverage/core/run_state.h>

#include "run_state_detail.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace online_coverage
{
namespace fs = std::filesystem;
using run_state_detail::bad;
using run_state_detail::isValidState;
using run_state_detail::num;

namespace
{
constexpr const char* kTempInfix = ".tmp.";
constexpr const char* kOctomapPrefix = "octomap-";
constexpr const char* kOctomapSuffix = ".bt";

std::string readAll(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw RunStateError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad())
    throw RunStateError(path + ": read failed");
  return text;
}

bool isTempName(const std::string& name, const std::string& base) { return name.rfind(base + kTempInfix, 0) == 0; }

}  // namespace

std::string contentChecksum(const std::string& bytes)
{
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : bytes)
  {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::uint64_t> encodeTileRuns(const std::vector<TileState>& tiles)
{
  std::vector<std::uint64_t> runs;
  for (std::size_t k = 0; k < tiles.size();)
  {
    std::size_t e = k + 1;
    while (e < tiles.size() && tiles[e] == tiles[k])
      ++e;
    runs.push_back(static_cast<std::uint8_t>(tiles[k]));
    runs.push_back(e - k);
    k = e;
  }
  return runs;
}

std::vector<TileState> decodeTileRuns(const std::vector<std::uint64_t>& runs, std::size_t expected,
                                      const std::string& where)
{
  if (runs.size() % 2 != 0)
    bad(where, "runs must hold pairs [state, count]");
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < runs.size(); k += 2)
  {
    if (runs[k] > 255 || !isValidState(static_cast<unsigned>(runs[k])))
      bad(where, "run " + std::to_string(k / 2) + " has tile state " + std::to_string(runs[k]) +
                     ", not a tile state of this build");
    if (runs[k + 1] == 0)
      bad(where, "run " + std::to_string(k / 2) + " has a count of 0");
    if (runs[k + 1] > expected || total + runs[k + 1] > expected)
      bad(where, "the runs hold more tiles than the " + std::to_string(expected) + " of the grid");
    total += runs[k + 1];
  }
  if (total != expected)
    bad(where, "the runs hold " + std::to_string(total) + " tiles, the grid " + std::to_string(expected));
  std::vector<TileState> tiles;
  tiles.reserve(expected);
  for (std::size_t k = 0; k < runs.size(); k += 2)
    tiles.insert(tiles.end(), static_cast<std::size_t>(runs[k + 1]), static_cast<TileState>(runs[k]));
  return tiles;
}

RunState captureRunState(const OnlineCoverage& engine, const CoverageModel& model, const std::string& map,
                         const std::string& frame, const std::string& sensor, double robot_radius, const Tile& start,
                         const CoverageMetrics& metrics)
{
  RunState s;
  s.map = map;
  s.frame = frame;
  s.planner = engine.planner().name();
  s.sensor = sensor;
  s.criterion = engine.options().criterion;
  s.selection = engine.options().selection;
  s.fallback = engine.options().fallback;
  s.robot_radius = robot_radius;
  s.cols = model.cols();
  s.rows = model.rows();
  s.origin = model.origin();
  s.tile_size = model.tileSize();
  s.tiles.resize(model.size());
  for (std::size_t k = 0; k < model.size(); ++k)
    s.tiles[k] = model.stateAt(static_cast<int>(k));
  s.start = start;
  s.progress = engine.progress();
  s.metrics = metrics;
  return s;
}

CoverageModel modelFromRunState(const RunState& s)
{
  CoverageModel model(s.cols, s.rows, s.origin, s.tile_size);
  if (s.tiles.size() != model.size())
    throw RunStateError("run state: " + std::to_string(s.tiles.size()) + " tile states for a grid of " +
                        std::to_string(model.size()) + " tiles");
  for (std::size_t k = 0; k < s.tiles.size(); ++k)
    if (s.tiles[k] != TileState::kUnknown)
      model.setState(model.tileAt(static_cast<int>(k)), s.tiles[k]);
  return model;
}

RunRecord runRecordFromState(const RunState& s)
{
  RunRecord r;
  r.map = s.map;
  r.planner = s.planner;
  r.sensor = s.sensor;
  r.criterion = s.criterion;
  r.selection = s.selection;
  r.robot_radius = s.robot_radius;
  r.tile_size = s.tile_size;
  r.grid_origin = s.origin;
  r.cols = s.cols;
  r.rows = s.rows;
  r.start = s.start;
  r.regions = s.progress.regions;
  r.backtracks = s.progress.backtracks;
  r.metrics = s.metrics;
  r.tile_states = s.tiles;
  return r;
}

void checkRunStateFits(const RunState& s, const RunStateGrid& g, const std::string& where)
{
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({ 1.0, std::abs(a), std::abs(b) }); };
  if (s.cols != g.cols || s.rows != g.rows)
    bad(where, "the saved grid has " + std::to_string(s.cols) + " x " + std::to_string(s.rows) +
                   " tiles, the parameters give " + std::to_string(g.cols) + " x " + std::to_string(g.rows) +
                   " (~grid_size, ~robot_radius)");
  if (!near(s.tile_size, g.tile_size))
    bad(where, "the saved tile side is " + num(s.tile_size) + " m, the parameters give " + num(g.tile_size) +
                   " m (2 x ~robot_radius)");
  if (!near(s.origin.x(), g.origin.x()) || !near(s.origin.y(), g.origin.y()))
    bad(where, "the saved grid origin is (" + num(s.origin.x()) + ", " + num(s.origin.y()) +
                   "), the parameters give (" + num(g.origin.x()) + ", " + num(g.origin.y()) + ") (~grid_origin)");
  if (!g.frame.empty() && s.frame != g.frame)
    bad(where, "the state is in frame '" + s.frame + "', the parameters use '" + g.frame + "' (~map_frame)");
}

void writeFileAtomic(const std::string& path, const std::string& bytes)
{
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string pattern = path + kTempInfix + "XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0)
    throw RunStateError(path + ": cannot create a temporary file in " + folder.string() + " (" + std::strerror(errno) +
                        ")");
  const std::string temp(name.data());
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    throw RunStateError(path + ": " + what + " (" + std::strerror(err) + "); the previous file is intact");
  };
  std::size_t done = 0;
  while (done < bytes.size())
  {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0)
    {
      if (errno == EINTR)
        continue;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0)
    fail("chmod failed");
  if (::fsync(fd) != 0)
    fail("fsync failed");
  if (::close(fd) != 0)
  {
    const int err = errno;
    ::unlink(temp.c_str());
    throw RunStateError(path + ": close failed (" + std::string(std::strerror(err)) + ")");
  }
  if (::rename(temp.c_str(), path.c_str()) != 0)
  {
    const int err = errno;
    ::unlink(temp.c_str());
    throw RunStateError(path + ": rename failed (" + std::string(std::strerror(err)) +
                        "); the previous file is intact");
  }
  // The rename itself is durable only once the folder is synced.
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0)
  {
    ::fsync(dfd);
    ::close(dfd);
  }
}

RunStateFiles saveRunState(const std::string& folder, const RunState& state, const std::string* octomap)
{
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw RunStateError(folder + ": cannot create the state folder (" + ec.message() + ")");
  // Temporary files of a save that was killed: never a state, safe to drop.
  for (const auto& e : fs::directory_iterator(folder, ec))
  {
    const std::string name = e.path().filename().string();
    if (isTempName(name, kRunStateManifest) ||
        (name.rfind(kOctomapPrefix, 0) == 0 &&
         name.find(std::string(kOctomapSuffix) + kTempInfix) != std::string::npos))
      fs::remove(e.path(), ec);
  }
  RunState s = state;
  RunStateFiles files;
  files.manifest = (fs::path(folder) / kRunStateManifest).string();
  if (octomap)
  {
    s.octomap_checksum = contentChecksum(*octomap);
    s.octomap_bytes = octomap->size();
    s.octomap = kOctomapPrefix + s.octomap_checksum.substr(s.octomap_checksum.find(':') + 1) + kOctomapSuffix;
    files.octomap = (fs::path(folder) / s.octomap).string();
    writeFileAtomic(files.octomap, *octomap);
  }
  else
  {
    s.octomap.clear();
    s.octomap_bytes = 0;
    s.octomap_checksum.clear();
  }
  const std::string text = runStateToJson(s);
  writeFileAtomic(files.manifest, text);
  files.bytes = text.size() + s.octomap_bytes;
  // Older OctoMaps: the manifest just written no longer refers to them.
  for (const auto& e : fs::directory_iterator(folder, ec))
  {
    const std::string name = e.path().filename().string();
    if (name != s.octomap && name.rfind(kOctomapPrefix, 0) == 0 && name.size() > std::strlen(kOctomapSuffix) &&
        name.compare(name.size() - std::strlen(kOctomapSuffix), std::string::npos, kOctomapSuffix) == 0)
      fs::remove(e.path(), ec);
  }
  return files;
}

LoadedRunState loadRunState(const std::string& path)
{
  LoadedRunState out;
  std::error_code ec;
  out.manifest = fs::is_directory(path, ec) ? (fs::path(path) / kRunStateManifest).string() : path;
  if (!fs::is_regular_file(out.manifest, ec))
    throw RunStateError(out.manifest + ": no such run state file");
  out.state = runStateFromJson(readAll(out.manifest), out.manifest);
  if (!out.state.octomap.empty())
  {
    out.octomap = (fs::path(out.manifest).parent_path() / out.state.octomap).string();
    if (!fs::is_regular_file(out.octomap, ec))
      throw RunStateError(out.manifest + ": its OctoMap " + out.octomap + " is missing");
    const std::string bytes = readAll(out.octomap);
    if (bytes.size() != out.state.octomap_bytes)
      throw RunStateError(out.octomap + ": " + std::to_string(bytes.size()) + " bytes, " + out.manifest + " says " +
                          std::to_string(out.state.octomap_bytes) + " (truncated?)");
    const std::string sum = contentChecksum(bytes);
    if (sum != out.state.octomap_checksum)
      throw RunStateError(out.octomap + ": corrupted: checksum " + sum + ", " + out.manifest + " says " +
                          out.state.octomap_checksum);
  }
  return out;
}

}  // namespace online_coverage
