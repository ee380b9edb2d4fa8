// A changing world: moving discs (people) and furniture that appears or disappears, as a pure
// function of simulated time. Shared by coverage_bench --dynamic and the simulated robot's ~obstacles.
#pragma once

#include <online_coverage/core/map_io.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML
{
class Node;
}

namespace online_coverage
{
/// A scenario file that cannot be used: the message names the file, the entry (obstacles[k], with its name)
/// and the field.
class ScenarioError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A disc that walks a closed polyline at constant speed (a person), map frame.
struct MovingDisc
{
  std::string name;
  double radius = 0.25;     //!< [m], > 0
  double speed = 0.5;       //!< [m/s], >= 0 (0: stands at the first waypoint)
  double start_time = 0.0;  //!< [s] stands at the first waypoint until then
  /// The polyline walked, closed: after the last vertex it walks back to the first. A random walk is stored
  /// here too (generated at load time from its seed, then walked forth and back: still closed).
  std::vector<Eigen::Vector2d> waypoints;
  bool random_walk = false;
  std::uint32_t seed = 0;  //!< the random walk's seed
  /// A person who gives way to the robot (ScenarioMotion): it does not step closer to the robot's disc than
  /// kYieldMargin, and turns back when the robot stays in its way. false: it walks blindly, a pure function
  /// of time.
  bool yields = false;

  /// Where the disc's centre is at time t [s]: a pure function of t.
  Eigen::Vector2d position(double t) const;
  /// Where it is after walking `s` metres along its closed polyline from the first waypoint (any s: modulo
  /// one round).
  Eigen::Vector2d positionAlong(double s) const;
  /// Length of one round of the closed polyline [m].
  double loopLength() const;
};

/// An axis-aligned box (furniture, a door leaf) present in [appear_at, disappear_at).
struct Furniture
{
  std::string name;
  Eigen::Vector2d min{ 0, 0 }, max{ 0, 0 };                       //!< [m], map frame
  double appear_at = 0.0;                                         //!< [s]
  double disappear_at = std::numeric_limits<double>::infinity();  //!< [s]

  bool present(double t) const { return t >= appear_at && t < disappear_at; }
};

/// The obstacles present at one instant.
struct ObstacleSnapshot
{
  struct Disc
  {
    Eigen::Vector2d center;
    double radius;
    int source;  //!< index into Scenario::discs
  };
  struct Box
  {
    Eigen::Vector2d min, max;
    int source;  //!< index into Scenario::furniture
  };
  double time = 0.0;
  std::vector<Disc> discs;
  std::vector<Box> boxes;

  bool empty() const { return discs.empty() && boxes.empty(); }
  /// Distance along the ray from (x, y) at map-frame `angle` to the first obstacle surface, +inf when none
  /// within max_range; 0 when (x, y) lies inside one.
  double castRay(double x, double y, double angle, double max_range) const;
  /// Whether a point lies inside an obstacle.
  bool contains(const Eigen::Vector2d& p) const;
  /// Whether a disc (centre, radius) overlaps an obstacle by more than `slack` [m]; `which` gets the entry:
  /// "discs[k]" or "furniture[k]" index as +k+1 for discs and -(k+1) for furniture, 0 for none.
  bool overlapsDisc(const Eigen::Vector2d& c, double radius, double slack, int* which = nullptr) const;
};

/**
 * A scenario: what moves and what appears, on a map. Load it with loadScenario(); then snapshot(t) gives the
 * obstacles at simulated time t (deterministic: the same file and seed give the same snapshots).
 *
 * YAML format (lengths in metres, times in simulated seconds, map frame):
 *
 *     map: ../map4.yaml        # optional, relative to the scenario file (coverage_bench --dynamic uses it)
 *     duration: 3600           # optional: how long random walks are generated for (then they walk back)
 *     obstacles:
 *       - name: person          # optional, for messages
 *         type: disc
 *         radius: 0.25
 *         speed: 0.5
 *         start_time: 0         # optional
 *         yields: true          # optional (default false): waits for the robot instead of walking into it
 *         waypoints: [[1.0, 2.0], [5.0, 2.0]]   # a closed polyline, or instead:
 *         # random_walk: {start: [1.0, 2.0], seed: 7, leg: [0.5, 2.0]}
 *       - name: chair
 *         type: box
 *         min: [3.0, 3.0]
 *         max: [3.4, 3.4]
 *         appear_at: 120        # optional (default 0)
 *         disappear_at: 600     # optional (default never)
 *
 * Moving discs never walk through walls: a start inside a wall, or a waypoint polyline (including its closing
 * leg) along which the disc would touch an obstacle pixel of the map, is rejected. Furniture may touch walls.
 */
struct Scenario
{
  std::string file;  //!< where it was loaded from
  std::string map;   //!< the map path (resolved against the file's folder), empty if not given
  double duration = 3600.0;
  std::vector<MovingDisc> discs;
  std::vector<Furniture> furniture;

  ObstacleSnapshot snapshot(double t) const;
  bool empty() const { return discs.empty() && furniture.empty(); }
};

/**
 * The scenario's obstacles as a run sees them. A disc that `yields` gives way to the robot: it does not take a
 * step that would bring it within kYieldMargin of the robot's disc (and closer to it); it waits instead, and
 * after kTurnBackAfter seconds of waiting it turns round and walks its polyline the other way (a person who
 * finds the robot standing in the corridor goes back). So it never walks into the robot, and robot and person
 * never wait for each other for good; the robot can still drive into it. The other discs and the furniture
 * follow the run's time, so without yielding discs snapshot() equals Scenario::snapshot(t). Deterministic: the
 * same scenario and robot trajectory give the same motion.
 */
class ScenarioMotion
{
public:
  /// [m] the gap a yielding disc keeps to the robot's disc (personal space; more than the robot's stopping
  /// distance at its corridor watch's detection, so that a robot driving towards a waiting person stops short)
  static constexpr double kYieldMargin = 0.15;
  static constexpr double kTurnBackAfter = 2.0;  //!< [s] of waiting before a yielding disc turns round

  ScenarioMotion() = default;
  explicit ScenarioMotion(Scenario scenario);

  /// Moves on to time t [s] (not before the last one) with the robot's disc at `robot`.
  void advance(double t, const Eigen::Vector2d& robot, double robot_radius);
  /// The obstacles at the last advance() (at time 0 before the first).
  ObstacleSnapshot snapshot() const;
  /// Disc k's velocity over the last advance() [m/s].
  Eigen::Vector2d velocity(std::size_t k) const;
  const Scenario& scenario() const { return scenario_; }
  double time() const { return time_; }
  /// How long disc k has waited for the robot, in all [s], and how often it turned back.
  double waited(std::size_t k) const { return people_[k].waited; }
  int turns(std::size_t k) const { return people_[k].turns; }

private:
  struct Person
  {
    double along = 0.0;      //!< [m] walked along the polyline (yielding discs)
    double direction = 1.0;  //!< +1 forwards, -1 back
    double waiting = 0.0;    //!< [s] of the current wait
    double waited = 0.0;     //!< [s] in all
    int turns = 0;
    Eigen::Vector2d position{ 0, 0 }, previous{ 0, 0 };
  };
  Scenario scenario_;
  double time_ = 0.0;
  double last_dt_ = 0.0;
  std::vector<Person> people_;
};

/// Reads only the `map` entry of a scenario file (resolved against its folder; empty when absent).
/// @throws ScenarioError naming the file
std::string scenarioMapPath(const std::string& path);

/// Loads and validates a scenario against the map it is used on. @throws ScenarioError
Scenario loadScenario(const std::string& path, const GroundTruth& truth);
/// The same from a parsed YAML node; `file` names it in messages. @throws ScenarioError
Scenario parseScenario(const YAML::Node& root, const std::string& file, const GroundTruth& truth);

/// Whether a disc of `radius` at `c` touches no obstacle (non-free) pixel of the map, nor the outside of the map.
bool discClearOfWalls(const GroundTruth& truth, const Eigen::Vector2d& c, double radius);
/// Whether the disc swept along the segment a-b touches no obstacle pixel.
bool sweepClearOfWalls(const GroundTruth& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius);

}  // namespace online_coverage
