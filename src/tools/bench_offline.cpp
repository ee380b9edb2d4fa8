#include "bench_offline.h"

#include "bench_table.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace online_coverage
{
namespace bench
{
namespace
{
std::string fmt(const char* f, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// "%.4f" of v, or "-" without a run.
std::string orDash(const char* f, const RunRecord* r, double v) { return r ? fmt(f, v) : "-"; }
}  // namespace

void printOfflineTable(std::ostream& out, const std::vector<OfflineResult>& offline)
{
  out << "| map | reachable tiles | lanes | cells | lanes in all | length [tiles] | / lower bound | turns | "
         "est. time [s] | planning [ms] |\n|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const OfflineResult& o : offline)
  {
    const CoverageMetrics& m = o.offline.metrics;
    out << "| " << mapStem(o.map) << " | " << m.reachable_tiles << " | " << toString(o.offline.axis) << " | "
        << o.offline.cells << " | " << o.offline.lanes << " | " << fmt("%.2f", m.coverage_length) << " | "
        << fmt("%.4f", m.lowerBoundRatio()) << " | " << m.turns << " | " << fmt("%.1f", m.estimatedSeconds(o.tile_size))
        << " | " << fmt("%.1f", 1e3 * o.offline.seconds) << " |\n";
  }
  out << "\nThe map known in advance: boustrophedon cells (lanes whose free intervals overlap one-to-one), each "
         "swept back and forth from the corner nearest by path, the next cell always the nearest; transits are "
         "shortest grid paths smoothed with the robot's disc; both lane axes planned, the shorter kept. Length and "
         "turns are counted as for the online runs.\n";
}

void printOfflineComparison(std::ostream& out, const std::vector<RunRecord>& runs,
                            const std::vector<OfflineResult>& offline)
{
  std::map<std::string, const OfflineResult*> by_map;
  for (const OfflineResult& o : offline)
    by_map[o.map] = &o;
  const std::vector<StrategyPair> pairs =
      strategyPairs(runs, [&](const RunRecord& r) { return by_map.count(r.map) > 0; });
  if (pairs.empty())
    return;
  out << "| map | sensor | criterion | planner | length/LB offline | paper | adaptive | turns offline | paper | "
         "adaptive | est. time offline [s] | paper [s] | adaptive [s] | length paper/offline | adaptive/offline |\n"
         "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  double sum_o = 0, sum_p = 0, sum_a = 0;
  std::size_t n_p = 0, n_a = 0, rows = 0;
  double sum_o_p = 0, sum_o_a = 0;  // the offline ratio over the rows that have each strategy
  for (const StrategyPair& pair : pairs)
  {
    const RunRecord* p = pair.paper;
    const RunRecord* a = pair.adaptive;
    const RunRecord& any = p ? *p : *a;  // the pair's map, sensor, criterion and planner
    const OfflineResult& o = *by_map[any.map];
    const CoverageMetrics& mo = o.offline.metrics;
    const double lo = mo.lowerBoundRatio();
    auto lb = [](const RunRecord* r) { return r ? r->metrics.lowerBoundRatio() : 0.0; };
    auto turns = [](const RunRecord* r) { return r ? static_cast<double>(r->metrics.turns) : 0.0; };
    auto time = [](const RunRecord* r) { return r ? r->metrics.estimatedSeconds(r->tile_size) : 0.0; };
    auto over = [&](const RunRecord* r) { return r ? r->metrics.coverage_length / mo.coverage_length : 0.0; };
    out << "| " << mapStem(any.map) << " | " << any.sensor << " | " << toString(any.criterion) << " | " << any.planner
        << " | " << fmt("%.4f", lo) << " | " << orDash("%.4f", p, lb(p)) << " | " << orDash("%.4f", a, lb(a)) << " | "
        << mo.turns << " | " << orDash("%.0f", p, turns(p)) << " | " << orDash("%.0f", a, turns(a)) << " | "
        << fmt("%.1f", mo.estimatedSeconds(o.tile_size)) << " | " << orDash("%.1f", p, time(p)) << " | "
        << orDash("%.1f", a, time(a)) << " | " << orDash("%.3f", p, over(p)) << " | " << orDash("%.3f", a, over(a))
        << " |\n";
    ++rows;
    sum_o += lo;
    if (p)
    {
      sum_p += lb(p);
      sum_o_p += lo;
      ++n_p;
    }
    if (a)
    {
      sum_a += lb(a);
      sum_o_a += lo;
      ++n_a;
    }
  }
  out << "\nOver these " << rows << " rows: mean length/LB offline " << fmt("%.4f", sum_o / rows);
  if (n_p)
    out << "; paper " << fmt("%.4f", sum_p / n_p) << " (offline " << fmt("%.4f", sum_o_p / n_p) << " on its " << n_p
        << " rows)";
  if (n_a)
    out << "; adaptive " << fmt("%.4f", sum_a / n_a) << " (offline " << fmt("%.4f", sum_o_a / n_a) << " on its " << n_a
        << " rows)";
  out << ".\n";
}

}  // namespace bench
}  // namespace online_coverage
