#include <online_coverage/core/backtracking_planner.h>

#include <online_coverage/core/stopwatch.h>

namespace online_coverage
{
const char* toString(PlanStatus s)
{
  switch (s)
  {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kNoPath:
      return "no path";
    case PlanStatus::kInvalidStart:
      return "invalid start";
    case PlanStatus::kInvalidGoal:
      return "invalid goal";
  }
  return "invalid";
}

PlanResult BacktrackingPlanner::plan(const CoverageModel& model, const Tile& start, const Tile& goal)
{
  const Stopwatch timer;
  PlanResult result;
  // An endpoint outside the grid, unknown or an obstacle: no search (the start is checked first).
  if (!model.traversable(start) || !model.traversable(goal))
  {
    result.status = model.traversable(start) ? PlanStatus::kInvalidGoal : PlanStatus::kInvalidStart;
    rejected(result.status);
  }
  else
    search(model, start, goal, result);
  result.stats.seconds = timer.seconds();
  return result;
}

}  // namespace online_coverage
