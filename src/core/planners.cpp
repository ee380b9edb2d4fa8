#include <online_coverage/core/planners.h>

#include <stdexcept>

namespace online_coverage
{
namespace
{
constexpr const char* kPluginPrefix = "online_coverage/";
}

const std::vector<std::string>& plannerNames()
{
  static const std::vector<std::string> names{ "AStar", "AStarSPT", "DStarLite", "TWPS" };
  return names;
}

const std::vector<std::string>& allPlannerNames()
{
  static const std::vector<std::string> names{ "AStar", "AStarSPT", "DStarLite", "TWPS", "TWPSAStar" };
  return names;
}

std::string pluginName(const std::string& short_name) { return kPluginPrefix + short_name; }

std::unique_ptr<BacktrackingPlanner> makePlanner(const std::string& name)
{
  std::string short_name = name;
  if (short_name.rfind(kPluginPrefix, 0) == 0)
    short_name = short_name.substr(std::string(kPluginPrefix).size());
  if (short_name == "AStar")
    return std::make_unique<AStarPlanner>();
  if (short_name == "AStarSPT")
    return std::make_unique<AStarSPTPlanner>();
  if (short_name == "DStarLite")
    return std::make_unique<DStarLitePlanner>();
  if (short_name == "TWPS")
    return std::make_unique<TWPSPlanner>();
  if (short_name == "TWPSAStar")
    return std::make_unique<TWPSAStarPlanner>();
  std::string list;
  for (const auto& n : allPlannerNames())
    list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown backtracking planner '" + name + "'; available: " + list);
}

}  // namespace online_coverage
