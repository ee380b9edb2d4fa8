// The backtracking planners by name, without ROS: the factory that tools, tests and the nodes use. It includes
// the header of every planner (astar.h, dstar_lite.h, twps.h), since its users pick one by name and some then
// reach the concrete class (TWPSPlanner::lastOutcome(), DStarLitePlanner::lastQueryReused()).
#pragma once

#include <online_coverage/core/astar.h>
#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/dstar_lite.h>
#include <online_coverage/core/twps.h>

#include <memory>
#include <string>
#include <vector>

namespace online_coverage
{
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
