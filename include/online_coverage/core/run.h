// A whole coverage run: simulation against a ground truth, its metrics, and its JSON form.
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/sensor.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace online_coverage
{
/// The metrics of a run (lengths in tiles, times in seconds); the JSON `metrics` object.
struct CoverageMetrics
{
  double coverage_length = 0.0;       //!< boustrophedon + backtracking [tiles]
  double boustrophedon_length = 0.0;  //!< boustrophedon steps [tiles]
  double backtracking_length = 0.0;   //!< sum of backtrack polylines [tiles]
  std::size_t regions = 0;
  std::size_t backtracks = 0;
  std::size_t covered_tiles = 0;
  std::size_t reachable_tiles = 0;     //!< ground-truth free tiles 4-connected to the start
  double coverage_rate = 0.0;          //!< covered reachable tiles / reachable tiles
  std::size_t expanded = 0;            //!< tiles expanded by the planner, summed over backtracks
  std::size_t peak_held = 0;           //!< the planner's peak tiles held, the largest over backtracks
  double planner_seconds = 0.0;        //!< planner time, summed
  double total_seconds = 0.0;          //!< wall time of the whole run
  std::size_t turns = 0;               //!< heading changes of the whole path
  std::size_t fallback_points = 0;     //!< backtracks whose target only the completeness fallback found
  std::size_t unreachable_points = 0;  //!< candidates dropped because no path reached them
  std::size_t unreachable_tiles = 0;   //!< reachable tiles the robot failed to reach (executor), not covered
  std::size_t selection_expanded = 0;  //!< tiles the geodesic selection expanded (0 for Eq. 4)
  std::size_t skipped_readings = 0;    //!< sensor readings rejected as invalid over the run

  /// coverage_length / (reachable_tiles - 1): 1 is a path that never repeats a tile.
  double lowerBoundRatio() const { return reachable_tiles > 1 ? coverage_length / (reachable_tiles - 1.0) : 0.0; }
  /// Estimated driving time [s]: length * tile / speed + turns * (pi / 2) / turn_rate (each turn taken as a
  /// quarter turn), with the simulated robot's defaults (max_speed 0.5 m/s, max_turn_rate 2 rad/s).
  double estimatedSeconds(double tile_size, double speed = kEstimateSpeed, double turn_rate = kEstimateTurnRate) const;
  static constexpr double kEstimateSpeed = 0.5;     //!< [m/s], simulated_robot's max_speed default
  static constexpr double kEstimateTurnRate = 2.0;  //!< [rad/s], simulated_robot's max_turn_rate default
};

/// Everything the JSON holds about one run.
struct RunRecord
{
  std::string map;      //!< the map path as given
  std::string planner;  //!< short planner name
  std::string sensor = "neighbours";
  Criterion criterion = Criterion::kEq5;
  Selection selection = Selection::kEuclidean;
  /// JSON "strategy", written only when not kPaper (a paper run's JSON is unchanged), "paper" when absent.
  Strategy strategy = Strategy::kPaper;
  double robot_radius = 0.1;  //!< [m]
  double tile_size = 0.2;     //!< [m]
  Eigen::Vector2d grid_origin{ 0, 0 };
  int cols = 0;
  int rows = 0;
  Tile start;
  std::vector<Region> regions;
  std::vector<Backtrack> backtracks;
  CoverageMetrics metrics;
  /// Every tile's state, tile (i, j) at j * cols + i, when the run carries them (the nodelet's run.json, a run
  /// state); empty otherwise. A run with tile states is drawn without its map. JSON: "tile_states", RLE.
  std::vector<TileState> tile_states;
};

/// What a run has done so far, for a progress display (SimulationOptions::on_progress).
struct RunProgress
{
  std::size_t steps = 0;          //!< coverage steps taken
  std::size_t covered_tiles = 0;  //!< tiles of M covered so far
  std::size_t backtracks = 0;     //!< backtracks so far
  double wall_seconds = 0.0;      //!< since the run started [s]
  bool done = false;              //!< the last report: the coverage is complete
};

struct SimulationOptions
{
  CoverageOptions coverage;
  /// Called after every step (progress, visualisation); may be empty.
  std::function<void(const OnlineCoverage&, const CoverageStep&)> on_step;
  /// Called once when the coverage is complete, with the engine and its model (e.g. to save the run state).
  std::function<void(const OnlineCoverage&, const CoverageModel&)> on_finish;
  /// Called when at least progress_interval seconds of wall time have passed since the run started or the
  /// last report (checked after every step), and once when the coverage is complete; may be empty.
  std::function<void(const RunProgress&)> on_progress;
  double progress_interval = 5.0;  //!< [s]
};

/**
 * Runs the online coverage to completion against a ground truth: the robot starts knowing nothing,
 * senses at the start and after every step, and plans on what it sensed only.
 * @throws std::invalid_argument when the start is not a free tile of the ground truth
 */
RunRecord simulateCoverage(const GroundTruth& truth, const std::string& map_name, Sensor& sensor,
                           BacktrackingPlanner& planner, const Tile& start, const SimulationOptions& options = {});

/// Fills the metrics of a finished engine (reachable tiles from the ground truth).
CoverageMetrics computeMetrics(const OnlineCoverage& engine, const CoverageModel& model, const GroundTruth& truth,
                               const Tile& start, double total_seconds);

/// The same with a given reachable mask (one byte per tile, non-zero when reachable).
CoverageMetrics computeMetrics(const OnlineCoverage& engine, const CoverageModel& model,
                               const std::vector<std::uint8_t>& reachable, double total_seconds);

/// Sensed traversable (free or covered) tiles 4-connected to start in the model, through unreachable
/// tiles too (they are sensed free): what a robot without ground truth knows to be reachable.
std::vector<std::uint8_t> knownReachable(const CoverageModel& model, const Tile& start);

/// A run record of an engine, without the metrics (fill them with computeMetrics).
RunRecord makeRunRecord(const OnlineCoverage& engine, const CoverageModel& model, const std::string& map_name,
                        const std::string& sensor, double robot_radius, const Tile& start);

/// Writes runs as a JSON array (the run schema). @throws std::runtime_error naming the file
void writeRunsJson(const std::string& path, const std::vector<RunRecord>& runs);
/**
 * Writes one run as a JSON object (an element of writeRunsJson's array) to `out`, region by region and
 * backtrack by backtrack, so that it never holds more than one region's or backtrack's JSON in memory.
 */
void writeRunJson(std::ostream& out, const RunRecord& run);
/// The JSON text of runs, as writeRunsJson writes it.
std::string runsToJson(const std::vector<RunRecord>& runs);
/// Reads runs back (a JSON array or a single object). @throws std::runtime_error naming the file and field
std::vector<RunRecord> readRunsJson(const std::string& path);

}  // namespace online_coverage
