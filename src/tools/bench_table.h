// Markdown tables of coverage_bench: the paper's Tables 1-3 side by side, and the comparison with the paper.
#pragma once

#include <online_coverage/core/run.h>

#include <functional>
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
/// The runs of one (map, sensor, criterion, planner): the paper strategy's (Eq. 4, the Euclidean selection) and
/// adaptive's, either null when absent; in the order the runs first name them.
struct StrategyPair
{
  const RunRecord* paper = nullptr;
  const RunRecord* adaptive = nullptr;
};
/// `runs` grouped into StrategyPairs; only the runs `keep` accepts (all by default).
std::vector<StrategyPair> strategyPairs(const std::vector<RunRecord>& runs,
                                        const std::function<bool(const RunRecord&)>& keep = {});

void printStrategyComparison(std::ostream& out, const std::vector<RunRecord>& runs);

/// Per planner: median and 99th percentile planner time per backtrack, over all runs.
void printPerBacktrackTable(std::ostream& out, const std::vector<RunRecord>& runs);

/// The times of one configuration (map, criterion, selection, planner) over its repetitions (--repeat),
/// repetition k at index k: the same run again, so only the times differ.
struct RunTimes
{
  std::vector<double> planner_seconds;  //!< planner time, summed over the run's backtracks [s]
  std::vector<double> total_seconds;    //!< wall time of the run [s]
  std::vector<double> cpu_seconds;      //!< CPU time of the process during the run [s]

  void add(double planner, double total, double cpu);
  std::size_t repetitions() const { return total_seconds.size(); }
};

/// One row per run: wall, CPU and planner time over the repetitions, median [min-max]; times[k] is runs[k]'s.
void printTimingTable(std::ostream& out, const std::vector<RunRecord>& runs, const std::vector<RunTimes>& times);

/// The process's malloc: "jemalloc" when jemalloc serves it (CMakeLists.txt, OC_JEMALLOC), else "glibc".
const char* mallocName();
/// One line: the peak resident memory of the process so far (getrusage) and its malloc.
void printPeakMemory(std::ostream& out);

/// For maps named map1..map8: TWPS against A*SPT and A* in this run, next to the paper's figures,
/// and whether each of the paper's three claims held. The time ratios are taken per repetition
/// (times[k] belongs to runs[k]) and given as median [min-max]; a single repetition is flagged as noise.
void printPaperComparison(std::ostream& out, const std::vector<RunRecord>& runs, const std::vector<RunTimes>& times);
/// The same with one repetition, the times of the runs themselves.
void printPaperComparison(std::ostream& out, const std::vector<RunRecord>& runs);

/// This package's improvements against the paper's variants, where the runs hold both: TWPSAStar
/// against TWPS, and the geodesic selection against Eq. 4, map by map with totals.
void printImprovements(std::ostream& out, const std::vector<RunRecord>& runs);

/// Where the runs hold both selections: the geodesic selection against Eq. 4 per map, criterion and planner,
/// the length change and the time ratios (CPU and wall, per repetition, median [min-max]), then how often
/// the geodesic path is longer and by how much at most. times[k] belongs to runs[k].
void printSelectionComparison(std::ostream& out, const std::vector<RunRecord>& runs,
                              const std::vector<RunTimes>& times);

/// "map3" for ".../maps/map3.yaml".
std::string mapStem(const std::string& path);

}  // namespace bench
}  // namespace online_coverage
