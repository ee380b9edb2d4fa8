// The run state: everything a coverage run needs to continue after a restart, written atomically.
//
// A state is a folder with one manifest, state.json, and (optionally) the OctoMap it was built from,
// octomap-<checksum>.bt, next to it. The manifest is versioned and carries a checksum of its content and the
// size and checksum of the .bt, so a truncated, corrupted or foreign file is recognised on load. Both files are
// written as a temporary file in the same folder, fsync'ed and renamed; the .bt is named by its content and
// written before the manifest that refers to it, so a kill -9 at any moment leaves the previous pair intact.
//
// ROS-free: the OctoMap travels as bytes (octomap::OcTree::writeBinary into a string).
#pragma once

#include <online_coverage/core/coverage.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/executor.h>
#include <online_coverage/core/run.h>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace online_coverage
{
/// The format version this build writes and the only one it reads.
constexpr int kRunStateVersion = 1;
/// The value of the manifest's "format" field.
constexpr const char* kRunStateFormat = "online_coverage/run_state";
/// The manifest's file name inside a state folder.
constexpr const char* kRunStateManifest = "state.json";

/// A state that cannot be written or read; what() names the file and the mismatch.
class RunStateError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Everything needed to continue a run.
struct RunState
{
  std::string map;            //!< the map file or topic the run came from ("ros:/map", a YAML, "generated:...")
  std::string frame = "map";  //!< the map frame of the grid and the robot pose
  std::string planner;        //!< planner name (short or pluginlib)
  std::string sensor = "neighbours";
  Criterion criterion = Criterion::kEq5;
  Selection selection = Selection::kEuclidean;
  bool fallback = true;       //!< the completeness fallback
  double robot_radius = 0.1;  //!< [m]

  int cols = 0;                    //!< grid size [tiles]
  int rows = 0;                    //!< grid size [tiles]
  Eigen::Vector2d origin{ 0, 0 };  //!< map-frame corner of tile (0, 0) [m]
  double tile_size = 0.2;          //!< tile side [m]
  std::vector<TileState> tiles;    //!< cols * rows states, tile (i, j) at j * cols + i

  Tile start;                         //!< S_1
  OnlineCoverage::Progress progress;  //!< regions, backtracks, robot tile, counters
  CoverageMetrics metrics;            //!< at the time of the save
  std::optional<Pose2D> robot_pose;   //!< the robot's last known pose [m, m, rad], if any
  /// What the executor learnt about tiles (CoverageExecutor::memory()); empty when no executor ran. Optional in
  /// the manifest ("execution"): a state written before it was saved reads as empty.
  ExecutionMemory execution;

  std::string octomap;              //!< file name of the .bt beside the manifest; empty: none
  std::uint64_t octomap_bytes = 0;  //!< its size [bytes]
  std::string octomap_checksum;     //!< its checksum ("fnv1a64:<16 hex digits>")
};

/// The grid a state must fit when it is resumed (from the nodelet's parameters).
struct RunStateGrid
{
  int cols = 0;
  int rows = 0;
  Eigen::Vector2d origin{ 0, 0 };  //!< [m]
  double tile_size = 0.0;          //!< [m]
  std::string frame;               //!< empty: not checked
};

/// A state captured from a running engine and its model (metrics computed from `reachable`, may be empty).
RunState captureRunState(const OnlineCoverage& engine, const CoverageModel& model, const std::string& map,
                         const std::string& frame, const std::string& sensor, double robot_radius, const Tile& start,
                         const CoverageMetrics& metrics);

/// The tile model of a state: the grid, with every tile set to its saved state.
CoverageModel modelFromRunState(const RunState& state);

/// The run record of a state (for snapshots and the run JSON), with the metrics saved.
RunRecord runRecordFromState(const RunState& state);

/**
 * Checks that a state fits a grid. @throws RunStateError naming `where` and the first mismatch (size, origin,
 * tile side or frame), saved value against expected value
 */
void checkRunStateFits(const RunState& state, const RunStateGrid& grid, const std::string& where);

/// The manifest text of a state: deterministic, so equal states give equal bytes.
std::string runStateToJson(const RunState& state);

/**
 * Parses and checks a manifest: format, version, checksum, every field's type and range, the tile run lengths
 * against the grid, every tile of the path inside the grid. @throws RunStateError naming `where`
 */
RunState runStateFromJson(const std::string& text, const std::string& where);

/// What saveRunState wrote.
struct RunStateFiles
{
  std::string manifest;     //!< path of state.json
  std::string octomap;      //!< path of the .bt (empty: none)
  std::uint64_t bytes = 0;  //!< manifest + .bt [bytes]
};

/**
 * Writes a state into a folder (created when missing): the .bt first (when `octomap` is given, as
 * octomap-<checksum>.bt), then state.json, each atomically; then removes .bt files no manifest refers to any more
 * and temporary files of interrupted saves. Sets the octomap fields of the written manifest.
 * @throws RunStateError naming the file that could not be written (the previous state is then intact)
 */
RunStateFiles saveRunState(const std::string& folder, const RunState& state, const std::string* octomap = nullptr);

/// A loaded state and where its files are.
struct LoadedRunState
{
  RunState state;
  std::string manifest;  //!< path of state.json
  std::string octomap;   //!< path of the checked .bt (empty: the state has none)
};

/**
 * Loads a state from a folder or from its state.json, and checks it and its .bt (present, size, checksum).
 * Never changes or removes a file. @throws RunStateError naming the file and the mismatch
 */
LoadedRunState loadRunState(const std::string& path);

/// Writes bytes to path atomically: a temporary file in the same folder, fsync, rename, fsync of the folder.
/// @throws RunStateError naming the file
void writeFileAtomic(const std::string& path, const std::string& bytes);

/// FNV-1a 64 of bytes, as "fnv1a64:<16 hex digits>".
std::string contentChecksum(const std::string& bytes);

/// Tile states run-length encoded as [state, count, state, count, ...]; any state value 0..255.
std::vector<std::uint64_t> encodeTileRuns(const std::vector<TileState>& tiles);

/**
 * Decodes encodeTileRuns' output into exactly `expected` tiles. @throws RunStateError naming `where` when a
 * count is zero, a state is not a TileState of this build, or the counts do not add up to `expected`
 */
std::vector<TileState> decodeTileRuns(const std::vector<std::uint64_t>& runs, std::size_t expected,
                                      const std::string& where);

}  // namespace online_coverage
