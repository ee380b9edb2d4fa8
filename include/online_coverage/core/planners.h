// The four backtracking planners and a ROS-free factory for them.
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/grid_search.h>

#include <memory>
#include <queue>
#include <string>
#include <vector>

namespace online_coverage
{
/**
 * A* on the tiles, 8-connected (costs 1 and sqrt 2, no corner cutting), octile heuristic. Ties in f go
 * to the larger g (deeper node), then the smaller tile index, so results are deterministic. The path is
 * the raw grid path (no smoothing), as in the paper's "A*" column.
 */
class AStarPlanner : public BacktrackingPlanner
{
public:
  AStarPlanner() : AStarPlanner(false) {}
  std::string name() const override { return smooth_ ? "AStarSPT" : "AStar"; }
  PlanResult plan(const CoverageModel& model, const Tile& start, const Tile& goal) override;

protected:
  explicit AStarPlanner(bool smooth) : smooth_(smooth) {}

private:
  bool smooth_;
  StampedArray<double> g_{ std::numeric_limits<double>::infinity() };
  StampedArray<int> parent_{ -1 };
  StampedArray<std::uint8_t> closed_{ 0 };
};

/// A*SPT (Viet et al.'s BA*): A* followed by line-of-sight smoothing with the robot's disc.
class AStarSPTPlanner final : public AStarPlanner
{
public:
  AStarSPTPlanner() : AStarPlanner(true) {}
};

/**
 * D* Lite (Koenig and Likhachev 2002, the optimised version) on the same graph. It searches from the
 * goal towards the start and keeps its search between queries with the same goal: tiles whose
 * traversability changed since the last query (read from the model's journal) are updated and only the
 * affected part is re-planned. A query with another goal, grid or model, or after the grid grew, starts a
 * fresh search.
 * The path is the raw grid path, as in the paper's "D*" column.
 */
class DStarLitePlanner final : public BacktrackingPlanner
{
public:
  DStarLitePlanner() = default;
  std::string name() const override { return "DStarLite"; }
  PlanResult plan(const CoverageModel& model, const Tile& start, const Tile& goal) override;
  void reset() override;

  /// Whether the last query reused the previous search (same goal).
  bool lastQueryReused() const { return last_reused_; }

private:
  struct Key
  {
    double k1, k2;
    bool operator<(const Key& o) const { return k1 < o.k1 || (k1 == o.k1 && k2 < o.k2); }
  };
  struct Entry
  {
    Key key;
    int index;
    bool operator>(const Entry& o) const { return o.key < key || (!(key < o.key) && index > o.index); }
  };

  Key calculateKey(int s) const;
  void updateVertex(int u);
  void computeShortestPath(PlannerStats& stats);
  double g(int s) const { return g_.get(s); }
  double rhs(int s) const { return rhs_.get(s); }
  void startSearch(const CoverageModel& model, const Tile& goal);

  const CoverageModel* model_ = nullptr;
  std::uint64_t model_id_ = 0;  //!< CoverageModel::instanceId() of the model searched
  std::uint64_t model_epoch_ = 0;  //!< CoverageModel::layoutEpoch() of the grid searched
  int goal_ = -1;
  int start_ = -1;
  int last_start_ = -1;
  double km_ = 0.0;
  std::size_t journal_cursor_ = 0;
  bool last_reused_ = false;
  StampedArray<double> g_{ std::numeric_limits<double>::infinity() };
  StampedArray<double> rhs_{ std::numeric_limits<double>::infinity() };
  StampedArray<Key> queued_key_{ Key{ -1.0, -1.0 } };  //!< key of a tile's live queue entry; k1 < 0 when none
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open_;
  std::size_t open_count_ = 0;
  std::size_t touched_ = 0;
};

/**
 * Two-Way Proximity Search (the paper's Algorithm 2). A greedy forward pass from the start steps to
 * the legal 8-neighbour nearest (Euclidean, Eq. 6) to the goal while that brings it strictly closer;
 * on a local minimum a reverse greedy pass runs from the goal towards the start until it reaches the
 * start or meets a tile of the forward pass, and the two are joined. If both passes fail, a
 * breadth-first search (8-connected, neighbours in the v1..v8 order) finds the path. The result is
 * then smoothed as in A*SPT. Neighbour ties go to the first in the v1..v8 order.
 */
class TWPSPlanner : public BacktrackingPlanner
{
public:
  /// Which part of the algorithm produced the last path.
  enum class Outcome
  {
    kNone,
    kForward,       //!< the forward greedy pass reached the goal
    kReverse,       //!< the reverse pass reached the start
    kJoined,        //!< the reverse pass met the forward pass
    kBreadthFirst,  //!< both greedy passes were trapped: breadth-first search
  };

  TWPSPlanner() = default;
  std::string name() const override { return astar_fallback_ ? "TWPSAStar" : "TWPS"; }
  PlanResult plan(const CoverageModel& model, const Tile& start, const Tile& goal) override;
  Outcome lastOutcome() const { return outcome_; }

protected:
  /// @param astar_fallback replace the breadth-first fallback by A* (TWPSAStarPlanner)
  explicit TWPSPlanner(bool astar_fallback) : astar_fallback_(astar_fallback) {}

private:
  /// One greedy pass from `from` towards `to`; stops at `to`, at a tile marked in `stop`, or on a local minimum.
  bool greedyPass(const CoverageModel& m, const Tile& from, const Tile& to, std::vector<Tile>& pass,
                  const StampedArray<int>* stop, int* met, PlannerStats& stats);
  bool breadthFirst(const CoverageModel& m, const Tile& start, const Tile& goal, std::vector<Tile>& path,
                    PlannerStats& stats, std::size_t already_held);

  bool astar_fallback_ = false;
  Outcome outcome_ = Outcome::kNone;
  StampedArray<int> forward_index_{ -1 };  //!< position of a tile in the forward pass
  StampedArray<int> parent_{ -1 };
  AStarPlanner astar_;
};

/**
 * TWPS with A* in place of the breadth-first fallback: this package's improvement on the paper. The
 * greedy passes stay as they are (cheap and direct in open space); when both are trapped, an A* search
 * (octile heuristic) replaces the uninformed breadth-first search, which expands a disc around the start
 * as large as the distance to the goal and returns a fewest-steps rather than a shortest path. Reports
 * kBreadthFirst as its outcome for that case too.
 */
class TWPSAStarPlanner final : public TWPSPlanner
{
public:
  TWPSAStarPlanner() : TWPSPlanner(true) {}
};

/// Short names of the paper's planners: AStar, AStarSPT, DStarLite, TWPS.
const std::vector<std::string>& plannerNames();
/// The paper's four and this package's additions (TWPSAStar).
const std::vector<std::string>& allPlannerNames();

/// The pluginlib name of a planner: "online_coverage/" + short name.
std::string pluginName(const std::string& short_name);

/**
 * Creates a planner without ROS, by short name ("TWPS") or plugin name ("online_coverage/TWPS").
 * @throws std::invalid_argument naming the unknown planner and listing the available ones.
 */
std::unique_ptr<BacktrackingPlanner> makePlanner(const std::string& name);

}  // namespace online_coverage
