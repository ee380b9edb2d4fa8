// coverage_bench --offline: the offline reference of each map (the map known in advance) and its tables.
#pragma once

#include <online_coverage/core/offline_reference.h>
#include <online_coverage/core/run.h>

#include <ostream>
#include <string>
#include <vector>

namespace online_coverage
{
namespace bench
{
/// The offline reference of one map of the batch, without its path (the tables need its metrics only).
struct OfflineResult
{
  std::string map;         //!< the map as the runs name it
  double tile_size = 0.2;  //!< [m]
  OfflineCoverage offline;
};

/// Per map: reachable tiles, the kept lane axis, cells and lanes, length, length / lower bound, turns, the
/// estimated time (as printRunTable's) and the planning time.
void printOfflineTable(std::ostream& out, const std::vector<OfflineResult>& offline);

/**
 * Per map, sensor, criterion and planner of the runs (the paper strategy with Eq. 4, and adaptive): length /
 * lower bound, turns and estimated time of the offline reference next to `paper` and `adaptive` ("-" for a
 * strategy not run), the online lengths over the offline one, and the means over the rows.
 */
void printOfflineComparison(std::ostream& out, const std::vector<RunRecord>& runs,
                            const std::vector<OfflineResult>& offline);

}  // namespace bench
}  // namespace online_coverage
