// The execution layer between the coverage loop and a robot: motion goals out, poses and outcomes in.
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/types.h>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace online_coverage
{
/// How a motion goal ended, as a navigation stack reports it (move_base's terminal states).
enum class MotionOutcome
{
  kSucceeded,  //!< the base says it arrived (within its own tolerance)
  kAborted,    //!< the base gave up (no plan, stuck, oscillating)
  kRejected,   //!< the base refused the goal
  kPreempted,  //!< someone else's goal replaced it, or it was cancelled
};

const char* toString(MotionOutcome o);

/// What the execution is doing.
enum class ExecutionState
{
  kWaiting,       //!< not started: the tile under the robot has not been seen free yet
  kExploring,     //!< boustrophedon lanes
  kBacktracking,  //!< following a backtrack to the next start
  kPaused,        //!< pause(): no goal, all state kept
  kStopped,       //!< stop(): ended on request
  kComplete,      //!< nothing left: every reachable tile covered or reported unreachable
};

/// "waiting", "exploring", "backtracking", "paused", "stopped", "complete".
const char* toString(ExecutionState s);

struct ExecutorOptions
{
  double robot_radius = 0.1;            //!< [m] the disc whose sweep over a tile centre covers the tile
  double goal_tolerance = 0.1;          //!< [m] arrival at a goal by distance; in (0, tile side]
  double progress_timeout = 20.0;       //!< [s] no progress towards the goal for this long fails it
  bool continuous_lanes = true;         //!< one goal per lane; false: one goal per tile (stop and go)
  bool wait_for_scan = true;            //!< decide a backtrack only after a scan taken at the critical point
  int attempts = 2;                     //!< tries of one target: the first and one retry
  int max_reoffers = 2;                 //!< how often one unreachable tile is offered again
  std::size_t max_lane_tiles = 100000;  //!< look-ahead bound along a lane
  /// [s] how long to wait, stopped, for an obstacle that appeared in the way (a person, moved furniture) to
  /// leave before replanning around it; 0: replan at once
  double wait_for_clear = 10.0;
  /// [m] how far ahead along the goal's path the corridor swept by the robot's disc is watched for hits of the
  /// latest scan (observeScan); must exceed the base's braking distance
  double lookahead = 0.6;
  /// [m] the watched corridor is the disc's sweep widened by this on each side (people walk in from the side)
  double clearance = 0.1;
  /// How often the backtrack to one target may be replanned (new sensing blocked it, or an obstacle stayed in
  /// its way) before the target is given up: its free neighbours are marked unreachable and reported by
  /// blockedTiles(). Without it a path that the mapping blocks and frees again, each time the robot comes
  /// close, was replanned forever (the door_opens and corridor scenarios did).
  int max_redirects = 8;
  /// How often a free tile may be found an obstacle on arrival at the backtracking point beside it, before anything
  /// moved, until it is no longer selected (marked unreachable whenever it is seen free again). A laser's OctoMap sees
  /// some wall tiles free from afar (beams grazing the wall clear its voxels) and as obstacles from next to them;
  /// without the bound each one was a backtrack again as soon as the robot was away, and the coverage never ended
  /// (map6 with 360 beams: 20000 s, every free tile covered). >= 1
  int max_vanished = 2;

  /// @throws std::invalid_argument naming the option and its value (tile side for the tolerance bound)
  void validate(double tile_size) const;
};

/// A motion goal for the robot. A new id means: send it (again); the outcome reports that id.
struct MotionGoal
{
  enum class Kind
  {
    kLane,      //!< the far end of a boustrophedon lane
    kWaypoint,  //!< a vertex of a backtracking path
    kJoin,      //!< back onto the coverage (to the tile the coverage continues from)
  };
  std::uint64_t id = 0;
  Kind kind = Kind::kLane;
  Eigen::Vector2d position{ 0, 0 };   //!< map frame [m]: where to send the base
  Eigen::Vector2d aim{ 0, 0 };        //!< the tile centre the goal is for (position, or short of it; see below)
  double yaw = 0.0;                   //!< heading on arrival [rad]
  std::vector<Eigen::Vector2d> path;  //!< from the robot to `position` and on (the ~plan of a local planner)
  int attempt = 1;                    //!< 1 for the first try, 2 for the retry
};

const char* toString(MotionGoal::Kind k);

struct ExecutorStats
{
  std::size_t goals_sent = 0;
  std::size_t succeeded = 0, aborted = 0, rejected = 0, preempted = 0;
  std::size_t timeouts = 0;            //!< progress timeouts
  std::size_t stopped_short = 0;       //!< arrivals that left the next tile unswept
  std::size_t retries = 0;             //!< failed goals sent again
  std::size_t failures = 0;            //!< failed tries in all (retried or not)
  std::size_t unreachable_marked = 0;  //!< tiles marked unreachable (a tile may be counted again after a re-offer)
  std::size_t reoffered = 0;           //!< unreachable tiles offered again
  std::size_t redirects = 0;           //!< backtracks replanned because new sensing blocked them
  std::size_t abandoned = 0;           //!< backtrack targets given up
  double travelled = 0.0;              //!< [m] of robot motion
  double base_tolerance = 0.0;         //!< [m] the largest distance a base reported arrival at, beyond the radius
  double started_at = 0.0;             //!< [s] clock of the first update after the start
  double completed_at = 0.0;           //!< [s] clock of completion (0 while running)
  // A changing world.
  std::size_t obstacle_stops = 0;       //!< stops because a scan showed an obstacle in the corridor ahead
  std::size_t cleared_waits = 0;        //!< waits that ended with the way clear again (the goal went on)
  std::size_t lane_waits = 0;           //!< lanes cut by an obstacle that appeared, waited at
  std::size_t obstacle_replans = 0;     //!< waits that ran out: the lane or backtrack replanned around the obstacle
  std::size_t redirect_give_ups = 0;    //!< backtrack targets given up after max_redirects replans
  std::size_t vanished_on_arrival = 0;  //!< free tiles a backtrack was for, found obstacles on arrival (per arrival)
  std::size_t vanished_given_up = 0;    //!< tiles no longer selected after max_vanished such arrivals
  std::size_t borrowed_tiles = 0;  //!< traversable tiles marked obstacle for a replanning (given back once seen clear)
  std::vector<double> replan_seconds;  //!< [s] computing time of each replanning after a wait (wall clock)
};

/**
 * Drives an OnlineCoverage with a real (or simulated) robot. ROS-free: the caller feeds it poses,
 * clocks, scan notifications and the outcomes of the goals, and sends the goal it exposes.
 *
 * - **Lanes.** The coverage loop's next move (OnlineCoverage::peekMove) gives the lane direction; the
 *   goal is the farthest tile straight on that Algorithm 1 would reach with what is sensed now. It is
 *   extended (a new goal) when new scans show more, and shortened when they show an obstacle.
 * - **Credit.** The loop steps onto a tile (and marks it covered) only once the robot's disc has swept
 *   the tile's centre, from the poses; the executed path is the robot's own.
 * - **Backtracks** are followed waypoint by waypoint; a path that new sensing blocks is replanned
 *   (OnlineCoverage::redirect).
 * - **Failures.** An aborted or rejected goal, a preemption by someone else, no progress for
 *   progress_timeout, or an arrival that left the next tile unswept fails the try. A target is tried
 *   `attempts` times; then its tile is marked unreachable (TileState::kUnreachable): counted, not
 *   covered, skipped by the selection, offered again when sensing changes its 8-neighbourhood or once
 *   more before completion, at most max_reoffers times. So the coverage always ends.
 *
 * Not thread-safe: one owner calls everything (the ROS layer under its mutex).
 */
/**
 * What an executor has learnt about tiles it could not reach or had to mark, kept across a restart (the run state's
 * "execution"): without it a resumed run tried every given-up target and vanished tile again from the start, and the
 * covered tiles it had marked blocked to replan around something stayed obstacles for good. Tiles are grid
 * coordinates; every list is sorted by row, then column, so that equal memories give equal bytes.
 */
struct ExecutionMemory
{
  struct Count
  {
    Tile tile;
    int count = 0;
    bool operator==(const Count& o) const { return tile == o.tile && count == o.count; }
  };
  struct Borrowed
  {
    Tile tile;
    TileState before = TileState::kCovered;  //!< what the tile was before the execution marked it an obstacle
    bool operator==(const Borrowed& o) const { return tile == o.tile && before == o.before; }
  };
  std::vector<Count> reoffers;     //!< tiles offered again after being unreachable (ExecutorOptions::max_reoffers)
  std::vector<Count> redirected;   //!< backtrack targets -> replans of their backtrack (max_redirects)
  std::vector<Count> gave_up;      //!< backtrack targets -> times given up
  std::vector<Count> vanished;     //!< tiles -> arrivals that found them obstacles after being seen free (max_vanished)
  std::vector<Tile> given_up;      //!< tiles marked unreachable when a target was given up
  std::vector<Borrowed> borrowed;  //!< covered or free tiles the execution marked obstacles to replan around
  int final_releases = 0;          //!< times the blocked marks went back before completion

  bool empty() const
  {
    return reoffers.empty() && redirected.empty() && gave_up.empty() && vanished.empty() && given_up.empty() &&
           borrowed.empty() && final_releases == 0;
  }
  bool operator==(const ExecutionMemory& o) const
  {
    return reoffers == o.reoffers && redirected == o.redirected && gave_up == o.gave_up && vanished == o.vanished &&
           given_up == o.given_up && borrowed == o.borrowed && final_releases == o.final_releases;
  }
};

class CoverageExecutor final : public GridListener
{
public:
  /// The model, engine and planner must outlive the executor. @throws std::invalid_argument for bad options
  CoverageExecutor(CoverageModel& model, OnlineCoverage& engine, BacktrackingPlanner& planner,
                   ExecutorOptions options = {});
  ~CoverageExecutor() override;
  CoverageExecutor(const CoverageExecutor&) = delete;
  CoverageExecutor& operator=(const CoverageExecutor&) = delete;

  /// The model grew: shifts the tiles the execution holds (the try's target, the join, the backtrack's
  /// vertices, the re-offer counts). Goals and paths are in the map frame and stay as they are.
  void gridShifted(const GridShift& shift) override;

  /// One control cycle with the robot's pose and a monotonic clock [s].
  void update(const Pose2D& pose, double now);
  /// A scan has been inserted into the model since the last update.
  void scanInserted() { ++scans_; }
  /**
   * The latest scan in the map frame: the sensor's origin and the end point of every valid beam,
   * hit[k] != 0 for a return (0: a beam without return, read at its maximum range). The executor watches the
   * corridor its disc sweeps along the goal's path, lookahead metres ahead: a hit there stops the robot
   * (the goal is withdrawn, takeCancel()), which then waits up to wait_for_clear seconds and replans.
   * Without scans the corridor is not watched (the model alone shortens lanes).
   */
  void observeScan(const Eigen::Vector2d& origin, std::vector<Eigen::Vector2d> ends, std::vector<std::uint8_t> hit,
                   double now);
  /// The laser's range noise [m, one deviation] (the mapping's estimate): a hit within 3 deviations of the edge
  /// of a wall's tile (an obstacle tile that did not appear during the run) is that wall seen through the noise,
  /// not something that stepped in, and does not stop the robot. 0 (the default): every hit counts.
  void setRangeNoise(double sigma) { range_noise_ = std::isfinite(sigma) && sigma > 0.0 ? sigma : 0.0; }
  /// Tiles seen free during the run that an obstacle blocks now (sensed obstacles, or tiles the execution
  /// marked blocked to replan); at completion, the tiles that stayed blocked (not covered, not dropped).
  std::vector<Tile> blockedTiles() const;
  /// True while the robot stands still waiting for an obstacle to leave.
  bool waitingForClear() const { return blocked_since_.has_value() || lane_wait_since_.has_value(); }
  /// The outcome of goal `goal_id`; outcomes of older goals are ignored.
  void reportOutcome(std::uint64_t goal_id, MotionOutcome outcome, double now);

  /// Pause: the goal is withdrawn (cancelPending()), all state kept. @return false with the reason
  bool pause(std::string& why);
  /// Resume after pause(): the goal is sent again with a fresh progress timer. @return false with the reason
  bool resume(double now, std::string& why);
  /// Stop for good (until the owner resets): the goal is withdrawn. @return false with the reason
  bool stop(std::string& why);
  /// The engine was restored (a saved run, or another planner): the next update continues it from the
  /// robot's tile with OnlineCoverage::resumeFrom, a backtrack to the nearest backtracking point.
  void resumeFromRobot() { resume_pending_ = true; }
  /// What the execution has learnt about tiles (the run state's "execution").
  ExecutionMemory memory() const;
  /**
   * Takes over a saved memory (after resumeFromRobot(), on the restored model): its counts, give-ups and blocked
   * marks. Tiles outside the grid are left out; a borrowed tile counts only while the model still holds it as an
   * obstacle (the mark the save kept).
   */
  void restoreMemory(const ExecutionMemory& memory);

  ExecutionState state() const;
  /// The goal to follow now; empty while waiting, holding for a scan, paused, stopped or complete.
  const std::optional<MotionGoal>& goal() const { return goal_; }
  /// True once after the goal was withdrawn (pause, stop, completion): the owner cancels the robot's goal.
  bool takeCancel();

  const ExecutorStats& stats() const { return stats_; }
  /// The robot's poses since the start, one every quarter tile [m].
  const std::vector<Eigen::Vector2d>& robotPath() const { return robot_path_; }
  /// Tiles marked unreachable now.
  std::size_t unreachableTiles() const { return model_.count(TileState::kUnreachable); }
  const ExecutorOptions& options() const { return options_; }

  /// Receives one line per notable event (a retry, a failure, an unreachable tile, a redirect).
  std::function<void(const std::string&)> on_event;

private:
  enum class Phase
  {
    kLane,
    kBacktrack,
  };
  struct Lane
  {
    Tile next;       //!< the tile the loop moves to next
    Tile end;        //!< the farthest tile of the lane
    Tile direction;  //!< unit step
  };

  void begin(const Pose2D& pose, double now);
  void creditSweep(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double now);
  void updateLane(const Eigen::Vector2d& robot, double now);
  void updateBacktrack(const Eigen::Vector2d& robot, double now);
  /// The rest of the backtrack is blocked: plan it again from where the robot is (OnlineCoverage::redirect).
  void redirectBacktrack(const Eigen::Vector2d& robot, double now);
  void beginBacktrack(const CoverageStep& step, const Eigen::Vector2d& robot, double now);
  void finishOrReopen(double now);
  Lane computeLane(const Tile& from, const Tile& next) const;
  /// Whether the robot must first join the lane from `from` over `next` to `end`: off its line, behind `from`, past
  /// `next`, or with no straight way to `end`.
  bool needsJoin(const Eigen::Vector2d& robot, const Tile& from, const Tile& next, const Tile& end) const;
  void planJoin(const Eigen::Vector2d& robot, const Tile& to, double now);
  /// A join waypoint is reached (the base said so, or by distance); the last one joins the coverage.
  void joinWaypointReached(bool by_base);
  void issue(MotionGoal::Kind kind, const Eigen::Vector2d& position, double yaw, std::vector<Eigen::Vector2d> path,
             double now, bool retry = false);
  /// A lane goal for `end`: past it by the base's observed tolerance when the point there is traversable,
  /// so that a base stopping that far short still sweeps `end`'s centre.
  Eigen::Vector2d laneGoalPoint(const Tile& end, const Tile& direction) const;
  void learnTolerance(const Eigen::Vector2d& robot);
  void checkProgress(const Eigen::Vector2d& robot, double now);
  void fail(const std::string& why, double now);
  void giveUp(const std::string& why, double now);
  void reofferOnSensing();
  /// At a backtrack's start, before any move: counts the free tiles it was for that are obstacles now (vanished_).
  void noteVanished();
  /// Whether noteVanished gave the tile up (max_vanished arrivals): reofferOnSensing marks it unreachable again
  /// whenever sensing shows it free.
  bool suppressed(int index) const;
  Tile planningOrigin(const Eigen::Vector2d& robot) const;
  bool remainingBacktrackClear() const;
  /// Whether a backtrack waypoint within the goal tolerance may count as reached: the straight leg from the robot
  /// to the next waypoint is clear for its disc (or the robot stands on the waypoint, or it is the last one).
  bool nextLegClear(const Eigen::Vector2d& robot) const;
  void event(const std::string& line) const;
  // A changing world: the corridor watch, waits and replanning around obstacles that appear.
  /// @return true when this cycle is spent stopped (waiting, or replanned)
  bool watchAhead(const Eigen::Vector2d& robot, double now);
  /// Whether p (in tile t) lies within margin of the edge t shares with a wall's tile (see setRangeNoise()).
  bool nearWall(const Eigen::Vector2d& p, const Tile& t, double margin) const;
  /// Hits of the latest scan in the corridor the disc sweeps along the goal's path, within lookahead.
  std::vector<Eigen::Vector2d> corridorHits(const Eigen::Vector2d& robot, const MotionGoal& goal) const;
  /// Marks the traversable tiles holding `hits` as obstacles (kept in borrowed_). @return how many
  std::size_t borrow(const std::vector<Eigen::Vector2d>& hits, const Eigen::Vector2d& robot);
  /// Gives borrowed tiles back once scans passed through them, clear, several times.
  void releaseBorrowed(bool all);
  /// A lane cut by an obstacle that appeared: wait at the cut. @return true while waiting
  bool waitAtCut(const std::optional<Tile>& next, double now);
  /// Obstacle tiles that were free earlier in the run, still obstacles now (not next to a wall).
  bool anyAppearedBlocked() const;
  /// Whether a tile borders an obstacle tile that was never seen free (a wall).
  bool bordersWall(const Tile& t) const;

  CoverageModel& model_;
  OnlineCoverage& engine_;
  BacktrackingPlanner& planner_;
  ExecutorOptions options_;
  ExecutorStats stats_;

  Phase phase_ = Phase::kLane;
  bool paused_ = false, stopped_ = false, complete_ = false;
  bool cancel_pending_ = false;
  bool resume_pending_ = false;
  std::optional<MotionGoal> goal_;
  std::optional<MotionGoal> held_;                                  //!< the goal withdrawn by pause()
  std::optional<std::pair<std::uint64_t, MotionOutcome>> pending_;  //!< an outcome of goal_ not yet handled
  std::optional<double> success_since_;  //!< when a "succeeded" of a lane whose next tile is unswept came
  std::uint64_t next_id_ = 1;

  // The current try: what it is for, and the progress made.
  std::optional<Tile> try_key_;  //!< the tile the loop waits for (lanes) or the backtrack's target
  int failed_tries_ = 0;
  double best_distance_ = 0.0;
  double last_progress_ = 0.0;

  // Joining the coverage again (after a push, a failure, a pause).
  std::vector<Eigen::Vector2d> join_;  //!< waypoints still to reach
  std::optional<Tile> joined_;         //!< the loop's tile the last join reached
  bool joined_by_base_ = false;        //!< ... and the base said so (else: by distance)
  bool precise_join_ = false;          //!< the join goes to the tile's centre itself (kOnWaypoint)
  // The backtrack being followed.
  std::vector<Eigen::Vector2d> waypoints_;
  std::size_t waypoint_ = 0;
  std::vector<Tile> traveled_;  //!< backtrack vertices reached (for redirect)

  std::size_t scans_ = 0;
  std::optional<std::size_t> critical_scans_;  //!< scans_ when a critical point was reached

  std::optional<Eigen::Vector2d> last_pose_;
  std::vector<Eigen::Vector2d> robot_path_;
  std::size_t journal_cursor_ = 0;
  std::unordered_map<int, int> reoffers_;  //!< tile index -> times offered again

  // A changing world: the latest scan and the tiles it blocks.
  struct LiveScan
  {
    Eigen::Vector2d origin{ 0, 0 };
    std::vector<Eigen::Vector2d> ends;
    std::vector<std::uint8_t> hit;
    double stamp = 0.0;
  };
  struct Borrowed
  {
    TileState before = TileState::kCovered;
    int clear_scans = 0;  //!< consecutive scans that passed through the tile without a hit in it
  };
  std::optional<LiveScan> live_;
  double range_noise_ = 0.0;                                //!< setRangeNoise()
  std::optional<double> blocked_since_;                     //!< stopped for a hit in the corridor since then
  std::optional<MotionGoal> blocked_goal_;                  //!< the goal withdrawn for it
  std::pair<double, double> blocked_progress_{ 0.0, 0.0 };  //!< its last_progress_ and best_distance_ then
  std::optional<double> lane_wait_since_;   //!< waiting at a lane cut by an appeared obstacle since then
  std::optional<Tile> lane_direction_;      //!< direction of the last lane goal
  std::optional<double> final_wait_since_;  //!< waiting before completion for appeared obstacles to leave
  bool final_waited_ = false;
  int final_releases_ = 0;      //!< borrowed tiles given back before completion, the coverage going on (finishOrReopen)
  bool replan_timing_ = false;  //!< time the next lane update: it replans after a wait at a cut
  std::unordered_map<int, double> appeared_;  //!< tile index -> when it turned from free/covered to obstacle
  std::unordered_map<int, int> waited_;       //!< tile index -> lane waits spent on it while blocked
  std::unordered_map<int, Borrowed> borrowed_;
  std::unordered_map<int, int> redirected_;  //!< backtrack target tile index -> replans of its backtrack
  std::unordered_map<int, int> given_up_;    //!< tiles marked unreachable when a target was given up (-> 1)
  std::unordered_map<int, int> gave_up_;     //!< backtrack target tile index -> times given up by max_redirects
  std::vector<int> expected_;  //!< the free 4-neighbours of the backtrack's target (what it is for), until a move
  std::unordered_map<int, int> vanished_;  //!< tile index -> arrivals that found it an obstacle (noteVanished)
};

}  // namespace online_coverage
