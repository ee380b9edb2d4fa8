// The online complete coverage loop (the paper's Algorithm 3 around Algorithm 1), one step at a time.
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/backtracking_points.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/strategy.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
/// One boustrophedon region: from its start S_i to its critical point E_i.
struct Region
{
  int index = 0;            //!< 1-based, as S_1, E_1 in the paper
  Tile start;               //!< S_i
  Tile end;                 //!< E_i, the critical point (equal to start while the region grows)
  std::vector<Tile> tiles;  //!< visit order from S_i to E_i; consecutive tiles are 4-neighbours
};

/// One backtrack: from E_k to S_{k+1}.
struct Backtrack
{
  Tile from;
  Tile to;
  std::vector<Tile> waypoints;  //!< polyline vertices, from `from` to `to`
  double length = 0.0;          //!< [tiles]
  PlannerStats stats;
  bool fallback = false;  //!< the target came from the completeness fallback, not from Eq. 2/5
};

enum class StepType
{
  kMove,       //!< a boustrophedon move to a 4-neighbour
  kBacktrack,  //!< a critical point was reached; the robot follows `backtrack` to the next start
  kComplete,   //!< no backtracking point is left: coverage is complete
};

/// What step() decided; the caller drives the robot to `to` and senses there before the next step.
struct CoverageStep
{
  StepType type = StepType::kComplete;
  Tile from;
  Tile to;
  double heading = 0.0;                  //!< direction of travel on arrival [rad], map frame
  const Backtrack* backtrack = nullptr;  //!< set for kBacktrack; valid until the next step()
};

/// How the next start is chosen among the backtracking points.
enum class Selection
{
  kEuclidean,  //!< the paper's Eq. 4: least straight-line distance to the critical point
  kGeodesic,   //!< least path length through sensed traversable tiles (a Dijkstra from the critical point)
};

const char* toString(Selection s);
/// "euclidean" or "geodesic"; std::nullopt for anything else.
std::optional<Selection> parseSelection(const std::string& s);

struct CoverageOptions
{
  Criterion criterion = Criterion::kEq5;        //!< backtracking-point detection (Eq. 2 or Eq. 5)
  bool fallback = true;                         //!< use the completeness fallback when Eq. 2/5 find nothing
  Selection selection = Selection::kEuclidean;  //!< Eq. 4 (the paper) or the nearest by path
  /// kPaper: Algorithm 1 with `selection` (Tables 1-3). kAdaptive: strategy.h (ignores `selection`).
  Strategy strategy = Strategy::kPaper;
  AdaptiveTuning tuning;  //!< used by Strategy::kAdaptive only
};

/**
 * Online boustrophedon coverage with backtracking (Algorithms 1 and 3).
 *
 * Each step() either moves one tile (trying north, south, east, west in that order into the first free
 * neighbour) or, at a critical point E_i (no free 4-neighbour), updates the backtracking list, picks
 * the backtracking point nearest to E_i (Eq. 4), plans the path there with the planner, and starts region
 * i+1 at that point. When Eq. 2/5 find no point but covered tiles still border free ones, those tiles
 * serve as backtracking points (the completeness fallback, counted in fallbackPoints()). With
 * Selection::kGeodesic the nearest point is measured along sensed traversable tiles instead of Eq. 4's
 * straight line, which avoids picking a point that is close but behind a wall.
 *
 * The model is only read, apart from marking tiles covered; a sensor updates it between steps.
 */
class OnlineCoverage final : public GridListener
{
public:
  /// Follows the model's growth (GridListener) while it lives: the model must outlive the engine.
  OnlineCoverage(CoverageModel& model, BacktrackingPlanner& planner, CoverageOptions options = {});
  ~OnlineCoverage() override;
  OnlineCoverage(const OnlineCoverage&) = delete;
  OnlineCoverage& operator=(const OnlineCoverage&) = delete;

  /**
   * The model grew (a sensor's scan reached its edge): shifts the regions, backtracks and the robot's tile
   * by the growth's offset, once. The backtracking list follows on its own. Between steps only.
   */
  void gridShifted(const GridShift& shift) override;

  /// Begins region 1 at s, which must be free in the model (sense before). @throws std::invalid_argument
  void start(const Tile& s);

  /// Decides and executes one step. @throws std::logic_error before start()
  CoverageStep step();

  /**
   * The robot, backtracking along the last step's path, found that path blocked by new sensing. Plans
   * again from `current` (where the robot is) to the same target; when that fails, drops the target and
   * picks the next one as at a critical point. The last backtrack keeps its start E_k and gets
   * `traveled` (its vertices so far, ending at `current`) followed by the new path.
   * @return kBacktrack with the revised path, or kComplete when no target is reachable.
   * @throws std::logic_error unless the last step was a backtrack whose region has not moved yet
   */
  CoverageStep redirect(const Tile& current, const std::vector<Tile>& traveled);

  /**
   * The tile the next step() would move to (Algorithm 1 on the model as it is now), without moving;
   * std::nullopt at a critical point or when complete. An executor uses it to credit a tile only once the
   * robot has really swept it: peek, drive, then step().
   */
  std::optional<Tile> peekMove() const;

  /**
   * The move the configured strategy would make from `p` on the model as it is now, with `behind` counted as
   * covered too: an executor's look ahead along a lane before its tiles are credited. std::nullopt when none.
   */
  std::optional<Tile> moveAt(const Tile& p, const Tile& behind) const;

  /**
   * The robot, following the last backtrack, failed to reach its target (the execution gave up on it).
   * Drops the target from the backtracking list and picks the next one as at a critical point, planned
   * from `current`; the last backtrack keeps its start E_k and gets `traveled` followed by the new path.
   * @return kBacktrack with the new path, or kComplete when no target is reachable.
   * @throws std::logic_error unless the last step was a backtrack whose region has not moved yet
   */
  CoverageStep abandonBacktrack(const Tile& current, const std::vector<Tile>& traveled);

  /**
   * Tiles were offered again after the coverage was complete (an executor re-opened tiles it had marked
   * unreachable): clears the complete flag, so that the next step() looks for backtracking points again.
   */
  void reopenCompletion();
  /**
   * Backtracking points dropped as unreachable (no plan reached them) come back where they still qualify: for an
   * executor about to declare completion with free tiles left, after a tile that blocked the way was given back.
   * @return the points that came back (0: nothing to try); O(tiles)
   */
  std::size_t reconsiderDropped();

  /// True while the last step was a backtrack whose new region has not moved yet (redirect() is valid).
  bool followingBacktrack() const;

  bool started() const { return !regions_.empty(); }
  bool complete() const { return complete_; }
  const Tile& robot() const { return robot_; }
  const std::vector<Region>& regions() const { return regions_; }
  const std::vector<Backtrack>& backtracks() const { return backtracks_; }
  const BacktrackingList& backtrackingList() const { return list_; }
  const CoverageOptions& options() const { return options_; }
  const BacktrackingPlanner& planner() const { return planner_; }

  std::size_t boustrophedonSteps() const { return bm_steps_; }
  std::size_t fallbackPoints() const { return fallback_points_; }
  /// Candidates dropped because the planner found no path to them.
  std::size_t unreachablePoints() const { return unreachable_points_; }
  /// Tiles the backtracking list evaluated at critical points, in all (its incremental work).
  std::size_t detectionWork() const { return detection_work_; }
  /// Tiles the geodesic selection expanded, in all (0 with the Euclidean selection).
  std::size_t selectionExpanded() const { return selection_expanded_; }

  /// The whole path: every region's tiles and every backtrack's waypoints, in order, without repeats.
  std::vector<Tile> fullPath() const;

  // ---- Persistence and resume: save the engine's own state, rebuild it, continue after a restart ----

  /// The engine's own state besides the model M: what a saved run needs to continue (run_state.h).
  struct Progress
  {
    std::vector<Region> regions;
    std::vector<Backtrack> backtracks;
    Tile robot;            //!< the engine's robot tile (the last step's target)
    double heading = 0.0;  //!< [rad], map frame
    bool complete = false;
    std::size_t boustrophedon_steps = 0;
    std::size_t fallback_points = 0;
    std::size_t unreachable_points = 0;
    std::size_t detection_work = 0;
    std::size_t selection_expanded = 0;
  };

  /// A copy of the engine's own state (regions, backtracks, robot, counters).
  Progress progress() const;

  /**
   * Rebuilds a fresh engine from a saved state. The model must already hold the saved tile states (covered
   * tiles stay covered); the backtracking list is brought up to date from the model's journal.
   * @throws std::logic_error when the engine has started; std::invalid_argument when the progress has no
   *         region or one of its tiles lies outside the model's grid
   */
  void restore(const Progress& progress);

  /**
   * Continues a restored run from where the robot is now (it may have moved on since the state was saved).
   * On a covered tile: a backtrack from `current` to the nearest backtracking point (with the configured
   * selection and fallback), which starts the next region, or kComplete when none is left. On a free tile
   * (covered after the last save, so lost with the restart): the next region starts at `current` itself,
   * after a backtrack of length 0 (a backtrack could fail there: the tiles sensed after the save are lost, so
   * `current` may not be connected to the saved area in M yet). Sense at `current` first.
   * @throws std::logic_error before start()/restore(); std::invalid_argument unless `current` is a free or
   *         covered tile of the model
   */
  CoverageStep resumeFrom(const Tile& current);

private:
  std::optional<Tile> nextBacktrackingPoint(bool& from_fallback);
  /// Picks and plans the next backtrack from the robot's tile; appends it and the new region.
  CoverageStep backtrackFrom(const Tile& origin, const std::vector<Tile>& prefix);
  /// Where a robot standing on the untraversable tile origin steps off to: a covered 8-neighbour it can step to,
  /// else the last traversable tile of prefix (the way it came), else any traversable 8-neighbour.
  std::optional<Tile> stepOff(const Tile& origin, const std::vector<Tile>& prefix) const;
  std::optional<Tile> nearestByPath(bool& from_fallback);
  /// The next boustrophedon move of the configured strategy; std::nullopt at a critical point.
  std::optional<Tile> nextMove() const;
  /// A region starts at robot_: the adaptive strategy chooses its lane order.
  void beginRegion();
  /// Ends a backtrack at bt.to: appends it, moves the robot there, starts the next region there (beginRegion and
  /// its record) and returns the kBacktrack step from `from`.
  CoverageStep arriveAt(Backtrack bt, const Tile& from);
  /// Takes back the last backtrack and its region (redirect, abandonBacktrack). @throws std::logic_error
  Backtrack popLastBacktrack(const char* caller);
  /// Drops target from the backtracking list and picks and plans the next one from current.
  CoverageStep dropTargetAndReselect(const Tile& target, const Tile& current, const std::vector<Tile>& traveled);

  CoverageModel& model_;
  BacktrackingPlanner& planner_;
  CoverageOptions options_;
  BacktrackingList list_;
  std::vector<Region> regions_;
  std::vector<Backtrack> backtracks_;
  Tile robot_;
  /// The way the robot went after the last region's end when a redirect or an abandoned backtrack found no target
  /// (E_i, the tiles it traveled, the tile it stands on): a completion reopened after that plans the next backtrack
  /// from where the robot is, along this lead, not from E_i.
  std::vector<Tile> pending_lead_;
  double heading_ = 0.0;
  bool complete_ = false;
  std::size_t bm_steps_ = 0;
  std::size_t fallback_points_ = 0;
  std::size_t unreachable_points_ = 0;
  std::size_t detection_work_ = 0;
  std::size_t selection_expanded_ = 0;
  StampedArray<double> selection_cost_{ std::numeric_limits<double>::infinity() };
  StampedArray<std::uint8_t> selection_closed_{ 0 };
  LaneOrder lane_order_ = kNorthSouthLanes;  //!< the current region's move order (kAdaptive)
  StartSelector selector_;                   //!< the next start (kAdaptive)
  LaneChooser lane_chooser_;                 //!< the lane order of each region (kAdaptive)
};

/// Heading changes along a polyline of tile centres (collinear repeats and zero-length steps ignored).
std::size_t countTurns(const std::vector<Tile>& path);

}  // namespace online_coverage
