// Markdown tables of coverage_bench: the paper's Tables 1-3 side by side, and the comparison with the paper.
#pragma once

#include <online_coverage/core/run.h>

#include <ostream>
#include <string>
#include <vector>

namespace online_coverage
{
namespace bench
{
/// One row per run: length, ratio to the lower bound, turns, estimated time (RunRecord's tile size, the
/// simulated robot's default speed and turn rate), times, tiles expanded and held, regions, backtracks,
/// coverage rate and fallback points.
void printRunTable(std::ostream& out, const std::vector<RunRecord>& runs);

/// Where the runs hold both strategies for a map, criterion, planner and sensor: length / lower bound, turns
/// and estimated time of `paper` (Eq. 4) and `adaptive`, with their ratios, and totals over all such pairs.
void printStrategyComparison(std::ostream& out, const std::vector<RunRecord>& runs);

/// Per planner: median and 99th percentile planner time per backtrack, over all runs.
void printPerBacktrackTable(std::ostream& out, const std::vector<RunRecord>& runs);

/// For maps named map1..map8: TWPS against A*SPT and A* in this run, next to the paper's figures,
/// and whether each of the paper's three claims held.
void printPaperComparison(std::ostream& out, const std::vector<RunRecord>& runs);

/// This package's improvements against the paper's variants, where the runs hold both: TWPSAStar
/// against TWPS, and the geodesic selection against Eq. 4, map by map with totals.
void printImprovements(std::ostream& out, const std::vector<RunRecord>& runs);

/// "map3" for ".../maps/map3.yaml".
std::string mapStem(const std::string& path);

}  // namespace bench
}  // namespace online_coverage
