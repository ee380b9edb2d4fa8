// The Two-Way Proximity Search backtracking planner (the paper's Algorithm 2) and its A*-fallback variant.
#pragma once

#include <online_coverage/core/astar.h>
#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/grid_search.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace online_coverage
{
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
  Outcome lastOutcome() const { return outcome_; }

protected:
  /// @param astar_fallback replace the breadth-first fallback by A* (TWPSAStarPlanner)
  explicit TWPSPlanner(bool astar_fallback) : astar_fallback_(astar_fallback) {}
  void search(const CoverageModel& model, const Tile& start, const Tile& goal, PlanResult& result) override;
  void rejected(PlanStatus status) override;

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

}  // namespace online_coverage
