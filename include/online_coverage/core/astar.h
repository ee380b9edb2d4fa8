// The A* and A*SPT backtracking planners (the paper's "A*" column and Viet et al.'s BA* smoothing).
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/grid_search.h>

#include <cstdint>
#include <limits>
#include <string>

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

protected:
  explicit AStarPlanner(bool smooth) : smooth_(smooth) {}
  void search(const CoverageModel& model, const Tile& start, const Tile& goal, PlanResult& result) override;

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

}  // namespace online_coverage
