#include "bench_table.h"

#include <dlfcn.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <tuple>

namespace online_coverage
{
namespace bench
{
namespace
{
// The paper's Tables 1-3 (paper-notes.md): total coverage length [tiles], total time [s] and cells,
// for A* (= D*), A*SPT and TWPS on its maps 1-8 (Matlab, Core i3).
struct PaperRow
{
  double length_astar, length_aspt, length_twps;
  double time_astar, time_aspt, time_twps;
  double cells_astar, cells_aspt, cells_twps;
};
constexpr std::array<PaperRow, 8> kPaper = { {
    { 3865.56, 3824.55, 3819.83, 61.81, 67.89, 4.10, 435, 473, 382 },
    { 3497.27, 3421.83, 3417.06, 68.35, 76.03, 5.78, 427, 469, 348 },
    { 3458.99, 3449.65, 3426.34, 164.68, 209.41, 20.78, 350, 394, 343 },
    { 3833.13, 3740.30, 3692.23, 159.09, 223.93, 6.87, 947, 1028, 387 },
    { 3750.71, 3491.48, 3462.49, 175.62, 190.68, 6.23, 883, 953, 345 },
    { 3412.42, 3406.56, 3375.08, 69.76, 73.29, 42.11, 745, 791, 386 },
    { 3450.00, 3450.00, 3424.14, 63.32, 77.82, 5.36, 398, 418, 345 },
    { 3460.41, 3373.99, 3342.55, 350.00, 389.80, 9.78, 1260, 1375, 327 },
} };

std::string fmt(const char* f, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

}  // namespace

std::string mapStem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

void printRunTable(std::ostream& out, const std::vector<RunRecord>& runs)
{
  out << "| map | sensor | criterion | selection | strategy | planner | length [tiles] | / lower bound | turns | "
         "est. time [s] | planner [s] | total [s] | expanded | peak held | regions | backtracks | coverage | "
         "fallback |\n"
         "|---|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const RunRecord& r : runs)
  {
    const CoverageMetrics& m = r.metrics;
    out << "| " << mapStem(r.map) << " | " << r.sensor << " | " << toString(r.criterion) << " | "
        << (r.strategy == Strategy::kPaper ? toString(r.selection) : "-") << " | " << toString(r.strategy) << " | "
        << r.planner << " | " << fmt("%.2f", m.coverage_length) << " | " << fmt("%.4f", m.lowerBoundRatio()) << " | "
        << m.turns << " | " << fmt("%.1f", m.estimatedSeconds(r.tile_size)) << " | " << fmt("%.4f", m.planner_seconds)
        << " | " << fmt("%.4f", m.total_seconds) << " | " << m.expanded << " | " << m.peak_held << " | " << m.regions
        << " | " << m.backtracks << " | " << fmt("%.2f %%", 100.0 * m.coverage_rate) << " | " << m.fallback_points
        << " |\n";
  }
  out << "\nest. time = length x tile / " << fmt("%.1f", CoverageMetrics::kEstimateSpeed) << " m/s + turns x (pi/2) / "
      << fmt("%.1f", CoverageMetrics::kEstimateTurnRate)
      << " rad/s (the simulated robot's default max_speed and max_turn_rate); lower bound = reachable tiles - 1.\n";
}

std::vector<StrategyPair> strategyPairs(const std::vector<RunRecord>& runs,
                                        const std::function<bool(const RunRecord&)>& keep)
{
  // (map, sensor, criterion, planner) -> paper run (Eq. 4) and adaptive run, in the order of the runs.
  using Key = std::tuple<std::string, std::string, Criterion, std::string>;
  std::map<Key, std::size_t> place;
  std::vector<StrategyPair> pairs;
  for (const RunRecord& r : runs)
  {
    if ((r.strategy == Strategy::kPaper && r.selection != Selection::kEuclidean) || (keep && !keep(r)))
      continue;
    const auto [it, added] = place.try_emplace(Key{ r.map, r.sensor, r.criterion, r.planner }, pairs.size());
    if (added)
      pairs.emplace_back();
    (r.strategy == Strategy::kPaper ? pairs[it->second].paper : pairs[it->second].adaptive) = &r;
  }
  return pairs;
}

void printStrategyComparison(std::ostream& out, const std::vector<RunRecord>& runs)
{
  const std::vector<StrategyPair> pairs = strategyPairs(runs);
  bool header = false;
  double lb_p = 0, lb_a = 0, turns_p = 0, turns_a = 0, time_p = 0, time_a = 0;
  double worst_lb = 0;
  std::size_t n = 0, incomplete = 0;
  for (const StrategyPair& pair : pairs)
  {
    const RunRecord* p = pair.paper;
    const RunRecord* a = pair.adaptive;
    if (!p || !a)
      continue;
    if (!header)
    {
      out << "| map | sensor | criterion | planner | length/LB paper | adaptive | ratio | turns paper | adaptive | "
             "ratio | est. time paper [s] | adaptive [s] | ratio | coverage adaptive |\n"
             "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
      header = true;
    }
    const CoverageMetrics& mp = p->metrics;
    const CoverageMetrics& ma = a->metrics;
    const double tp = mp.estimatedSeconds(p->tile_size), ta = ma.estimatedSeconds(a->tile_size);
    auto ratio = [](double x, double y) { return y > 0 ? x / y : std::nan(""); };
    out << "| " << mapStem(p->map) << " | " << p->sensor << " | " << toString(p->criterion) << " | " << p->planner
        << " | " << fmt("%.4f", mp.lowerBoundRatio()) << " | " << fmt("%.4f", ma.lowerBoundRatio()) << " | "
        << fmt("%.3f", ratio(ma.coverage_length, mp.coverage_length)) << " | " << mp.turns << " | " << ma.turns << " | "
        << fmt("%.3f", ratio(static_cast<double>(ma.turns), static_cast<double>(mp.turns))) << " | " << fmt("%.1f", tp)
        << " | " << fmt("%.1f", ta) << " | " << fmt("%.3f", ratio(ta, tp)) << " | "
        << fmt("%.2f %%", 100.0 * ma.coverage_rate) << " |\n";
    lb_p += mp.lowerBoundRatio();
    lb_a += ma.lowerBoundRatio();
    worst_lb = std::max(worst_lb, ma.lowerBoundRatio());
    turns_p += static_cast<double>(mp.turns);
    turns_a += static_cast<double>(ma.turns);
    time_p += tp;
    time_a += ta;
    incomplete += ma.coverage_rate < 1.0;
    ++n;
  }
  if (header)
    out << "\nOver these " << n << " pairs: mean length/LB paper " << fmt("%.4f", lb_p / n) << ", adaptive "
        << fmt("%.4f", lb_a / n) << " (worst " << fmt("%.4f", worst_lb) << "); turns adaptive/paper "
        << fmt("%.3f", turns_a / turns_p) << "x; est. time adaptive/paper " << fmt("%.3f", time_a / time_p)
        << "x; adaptive runs below 100 % coverage: " << incomplete << ".\n";
}

void printPerBacktrackTable(std::ostream& out, const std::vector<RunRecord>& runs)
{
  std::map<std::string, std::vector<double>> times;
  std::map<std::string, std::vector<double>> expanded;
  for (const RunRecord& r : runs)
    for (const Backtrack& b : r.backtracks)
    {
      times[r.planner].push_back(b.stats.seconds * 1e6);
      expanded[r.planner].push_back(static_cast<double>(b.stats.expanded));
    }
  out << "| planner | backtracks | median [us] | p99 [us] | max [us] | median expanded | p99 expanded |\n"
         "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [name, t] : times)
    out << "| " << name << " | " << t.size() << " | " << fmt("%.1f", percentile(t, 0.5)) << " | "
        << fmt("%.1f", percentile(t, 0.99)) << " | " << fmt("%.1f", percentile(t, 1.0)) << " | "
        << fmt("%.0f", percentile(expanded[name], 0.5)) << " | " << fmt("%.0f", percentile(expanded[name], 0.99))
        << " |\n";
}

void RunTimes::add(double planner, double total, double cpu)
{
  planner_seconds.push_back(planner);
  total_seconds.push_back(total);
  cpu_seconds.push_back(cpu);
}

namespace
{
/// "median [min-max]" of v with format f; just the value for one element.
std::string spread(const char* f, const std::vector<double>& v)
{
  if (v.empty())
    return "-";
  if (v.size() == 1)
    return fmt(f, v[0]);
  return fmt(f, percentile(v, 0.5)) + " [" + fmt(f, percentile(v, 0.0)) + "-" + fmt(f, percentile(v, 1.0)) + "]";
}

/// Per-repetition ratios a[k] / b[k], where b[k] is positive.
std::vector<double> ratios(const std::vector<double>& a, const std::vector<double>& b)
{
  std::vector<double> r;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k)
    if (b[k] > 0 && std::isfinite(a[k] / b[k]))
      r.push_back(a[k] / b[k]);
  return r;
}

std::vector<RunTimes> ownTimes(const std::vector<RunRecord>& runs)
{
  std::vector<RunTimes> times(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k)
    times[k].add(runs[k].metrics.planner_seconds, runs[k].metrics.total_seconds, 0.0);  // no CPU time: "-"
  return times;
}
}  // namespace

void printTimingTable(std::ostream& out, const std::vector<RunRecord>& runs, const std::vector<RunTimes>& times)
{
  std::size_t reps = 0;
  for (const RunTimes& t : times)
    reps = std::max(reps, t.repetitions());
  out << "| map | criterion | selection | planner | repetitions | wall [s] | CPU [s] | CPU / wall | planner [ms] |\n"
         "|---|---|---|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < runs.size() && k < times.size(); ++k)
  {
    const RunRecord& r = runs[k];
    const RunTimes& t = times[k];
    std::vector<double> planner_ms;
    for (double s : t.planner_seconds)
      planner_ms.push_back(1e3 * s);
    out << "| " << mapStem(r.map) << " | " << toString(r.criterion) << " | " << toString(r.selection) << " | "
        << r.planner << " | " << t.repetitions() << " | " << spread("%.4f", t.total_seconds) << " | "
        << spread("%.4f", t.cpu_seconds) << " | " << spread("%.2f", ratios(t.cpu_seconds, t.total_seconds)) << " | "
        << spread("%.3f", planner_ms) << " |\n";
  }
  if (reps > 1)
    out << "\nmedian [min-max] over the repetitions; CPU is the process's CPU time during the run (all threads), "
           "wall the elapsed time: CPU / wall well below 1 means the run waited for a core.\n";
  else
    out << "\nOne repetition per run: no spread (--repeat N measures each run N times). CPU is the process's CPU "
           "time during the run (all threads); CPU / wall well below 1 means the run waited for a core.\n";
}

const char* mallocName()
{
  // jemalloc exports its control interface, mallctl; glibc has no such symbol.
  return ::dlsym(RTLD_DEFAULT, "mallctl") ? "jemalloc" : "glibc";
}

void printPeakMemory(std::ostream& out)
{
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);  // ru_maxrss: KiB on Linux
  char line[160];
  std::snprintf(line, sizeof line, "Peak memory of the process so far: %.1f MiB resident (malloc: %s).\n",
                static_cast<double>(u.ru_maxrss) / 1024.0, mallocName());
  out << line;
}

void printPaperComparison(std::ostream& out, const std::vector<RunRecord>& runs)
{
  printPaperComparison(out, runs, ownTimes(runs));
}

void printPaperComparison(std::ostream& out, const std::vector<RunRecord>& runs, const std::vector<RunTimes>& times)
{
  // (map stem, criterion) -> planner -> run
  std::map<std::pair<std::string, std::string>, std::map<std::string, const RunRecord*>> by_map;
  std::map<const RunRecord*, const RunTimes*> times_of;
  for (std::size_t k = 0; k < runs.size(); ++k)
  {
    const RunRecord& r = runs[k];
    if (r.strategy != Strategy::kPaper)  // Tables 1-3 are the paper's strategy
      continue;
    by_map[{ mapStem(r.map), std::string(toString(r.criterion)) +
                                 (r.selection == Selection::kGeodesic ? "+geodesic" : "") }][r.planner] = &r;
    if (k < times.size())
      times_of[&r] = &times[k];
  }
  const RunTimes none;
  auto timesOf = [&](const RunRecord* r) -> const RunTimes& {
    const auto it = times_of.find(r);
    return it == times_of.end() ? none : *it->second;
  };
  std::size_t min_reps = 0, max_reps = 0;

  out << "| map | criterion | length A* | A*SPT | TWPS | paper A* | A*SPT | TWPS | planner time A*SPT/TWPS | "
         "total time A*SPT/TWPS | CPU time A*SPT/TWPS | paper time A*SPT/TWPS | expanded A*SPT/TWPS | "
         "peak held A*SPT/TWPS | paper cells A*SPT/TWPS |\n"
         "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  int maps = 0, claim1 = 0, claim1b = 0, claim2 = 0, claim3 = 0;
  for (const auto& [key, planners] : by_map)
  {
    const auto a = planners.find("AStar"), s = planners.find("AStarSPT"), t = planners.find("TWPS");
    if (s == planners.end() || t == planners.end())
      continue;
    std::optional<PaperRow> paper;
    if (key.first.size() == 4 && key.first.rfind("map", 0) == 0 && key.first[3] >= '1' && key.first[3] <= '8')
      paper = kPaper[key.first[3] - '1'];
    const CoverageMetrics& ms = s->second->metrics;
    const CoverageMetrics& mt = t->second->metrics;
    auto div = [](double x, double y) { return y > 0 ? x / y : std::nan(""); };
    const RunTimes& ts = timesOf(s->second);
    const RunTimes& tt = timesOf(t->second);
    const std::vector<double> planner_ratio = ratios(ts.planner_seconds, tt.planner_seconds);
    const std::vector<double> total_ratio = ratios(ts.total_seconds, tt.total_seconds);
    const std::size_t reps = planner_ratio.size();
    min_reps = maps == 0 ? reps : std::min(min_reps, reps);
    max_reps = std::max(max_reps, reps);
    out << "| " << key.first << " | " << key.second << " | "
        << (a != planners.end() ? fmt("%.2f", a->second->metrics.coverage_length) : "-") << " | "
        << fmt("%.2f", ms.coverage_length) << " | " << fmt("%.2f", mt.coverage_length) << " | "
        << (paper ? fmt("%.2f", paper->length_astar) : "-") << " | " << (paper ? fmt("%.2f", paper->length_aspt) : "-")
        << " | " << (paper ? fmt("%.2f", paper->length_twps) : "-") << " | " << spread("%.2f", planner_ratio) << " | "
        << spread("%.2f", total_ratio) << " | " << spread("%.2f", ratios(ts.cpu_seconds, tt.cpu_seconds)) << " | "
        << (paper ? fmt("%.2f", paper->time_aspt / paper->time_twps) : "-") << " | "
        << fmt("%.2f", div(static_cast<double>(ms.expanded), static_cast<double>(mt.expanded))) << " | "
        << fmt("%.2f", div(static_cast<double>(ms.peak_held), static_cast<double>(mt.peak_held))) << " | "
        << (paper ? fmt("%.2f", paper->cells_aspt / paper->cells_twps) : "-") << " |\n";
    ++maps;
    claim1 += mt.coverage_length < ms.coverage_length - 1e-9;
    if (a != planners.end())
      claim1b += ms.coverage_length < a->second->metrics.coverage_length - 1e-9;
    claim2 += !total_ratio.empty() && percentile(total_ratio, 0.5) >= 10.0;
    claim3 += ms.peak_held > mt.peak_held;
  }
  if (maps == 0)
    return;
  if (max_reps > 1)
    out << "\nTime ratios: A*SPT / TWPS per repetition, median [min-max] over " << min_reps
        << (min_reps == max_reps ? "" : "-" + std::to_string(max_reps)) << " repetitions of each run.\n";
  else
    out << "\nTime ratios from one run each: no spread, and on small maps a single slow backtrack decides them "
           "(--repeat N gives the median and range over N repetitions).\n";
  out << "\nThe paper's claims on these " << maps << " map/criterion pairs:\n"
      << "1. TWPS shorter than A*SPT: held on " << claim1 << " of " << maps << "; A*SPT shorter than A*: held on "
      << claim1b << " of " << maps << ".\n"
      << "2. TWPS an order of magnitude (10x) faster than A*SPT in total time (median ratio): held on " << claim2
      << " of " << maps << ".\n"
      << "3. TWPS holds fewer tiles (peak) than A*SPT: held on " << claim3 << " of " << maps << ".\n";
}

void printImprovements(std::ostream& out, const std::vector<RunRecord>& runs)
{
  // (map, criterion, selection, planner) -> run
  std::map<std::tuple<std::string, Criterion, Selection, std::string>, const RunRecord*> index;
  for (const RunRecord& r : runs)
    if (r.strategy == Strategy::kPaper)  // the paper's variants only
      index[{ r.map, r.criterion, r.selection, r.planner }] = &r;
  auto find = [&](const RunRecord& r, Selection sel, const std::string& planner) -> const RunRecord* {
    const auto it = index.find({ r.map, r.criterion, sel, planner });
    return it == index.end() ? nullptr : it->second;
  };

  bool header = false;
  double len_a = 0, len_b = 0, exp_a = 0, exp_b = 0;
  for (const RunRecord& r : runs)
  {
    if (r.planner != "TWPS" || r.strategy != Strategy::kPaper)
      continue;
    const RunRecord* plus = find(r, r.selection, "TWPSAStar");
    if (!plus)
      continue;
    if (!header)
    {
      out << "| map | criterion | selection | length TWPS | TWPSAStar | expanded TWPS | TWPSAStar | peak held TWPS | "
             "TWPSAStar |\n|---|---|---|---:|---:|---:|---:|---:|---:|\n";
      header = true;
    }
    out << "| " << mapStem(r.map) << " | " << toString(r.criterion) << " | " << toString(r.selection) << " | "
        << fmt("%.2f", r.metrics.coverage_length) << " | " << fmt("%.2f", plus->metrics.coverage_length) << " | "
        << r.metrics.expanded << " | " << plus->metrics.expanded << " | " << r.metrics.peak_held << " | "
        << plus->metrics.peak_held << " |\n";
    len_a += r.metrics.coverage_length;
    len_b += plus->metrics.coverage_length;
    exp_a += r.metrics.expanded;
    exp_b += plus->metrics.expanded;
  }
  if (header)
    out << "\nTWPSAStar against TWPS, all rows: length " << fmt("%.4f", len_b / len_a) << "x, tiles expanded "
        << fmt("%.3f", exp_b / exp_a) << "x.\n\n";

  header = false;
  std::map<std::string, std::pair<double, double>> by_planner;
  for (const RunRecord& r : runs)
  {
    if (r.selection != Selection::kEuclidean || r.strategy != Strategy::kPaper)
      continue;
    const RunRecord* geo = find(r, Selection::kGeodesic, r.planner);
    if (!geo)
      continue;
    if (!header)
    {
      out << "| map | criterion | planner | length Eq. 4 | geodesic | backtracking Eq. 4 | geodesic | regions Eq. 4 | "
             "geodesic |\n|---|---|---|---:|---:|---:|---:|---:|---:|\n";
      header = true;
    }
    out << "| " << mapStem(r.map) << " | " << toString(r.criterion) << " | " << r.planner << " | "
        << fmt("%.2f", r.metrics.coverage_length) << " | " << fmt("%.2f", geo->metrics.coverage_length) << " | "
        << fmt("%.2f", r.metrics.backtracking_length) << " | " << fmt("%.2f", geo->metrics.backtracking_length) << " | "
        << r.metrics.regions << " | " << geo->metrics.regions << " |\n";
    by_planner[r.planner].first += r.metrics.coverage_length;
    by_planner[r.planner].second += geo->metrics.coverage_length;
  }
  if (header)
  {
    out << "\nGeodesic selection against Eq. 4, total coverage length over these maps:";
    for (const auto& [name, sums] : by_planner)
      out << " " << name << " " << fmt("%.4f", sums.second / sums.first) << "x;";
    out << "\n";
  }
}

void printSelectionComparison(std::ostream& out, const std::vector<RunRecord>& runs, const std::vector<RunTimes>& times)
{
  // (map, criterion, planner) -> the Eq. 4 and the geodesic run (with their times)
  struct Pair
  {
    const RunRecord* eq4 = nullptr;
    const RunRecord* geo = nullptr;
    const RunTimes* eq4_times = nullptr;
    const RunTimes* geo_times = nullptr;
  };
  std::vector<std::tuple<std::string, Criterion, std::string>> order;
  std::map<std::tuple<std::string, Criterion, std::string>, Pair> pairs;
  for (std::size_t k = 0; k < runs.size() && k < times.size(); ++k)
  {
    const RunRecord& r = runs[k];
    const auto key = std::make_tuple(r.map, r.criterion, r.planner);
    if (!pairs.count(key))
      order.push_back(key);
    Pair& p = pairs[key];
    (r.selection == Selection::kGeodesic ? p.geo : p.eq4) = &r;
    (r.selection == Selection::kGeodesic ? p.geo_times : p.eq4_times) = &times[k];
  }
  bool header = false;
  std::size_t compared = 0, longer = 0;
  double worst_longer = 0.0, best_shorter = 0.0, worst_cpu = 0.0;
  std::string worst_longer_at, best_shorter_at, worst_cpu_at;
  std::map<std::string, std::pair<double, double>> lengths;  // planner -> (Eq. 4, geodesic) summed
  for (const auto& key : order)
  {
    const Pair& p = pairs[key];
    if (!p.eq4 || !p.geo)
      continue;
    if (!header)
    {
      out << "| map | criterion | planner | length Eq. 4 | geodesic | change | CPU time geodesic / Eq. 4 | "
             "wall time geodesic / Eq. 4 | selection expanded |\n|---|---|---|---:|---:|---:|---:|---:|---:|\n";
      header = true;
    }
    const double a = p.eq4->metrics.coverage_length, b = p.geo->metrics.coverage_length;
    const double change = a > 0 ? b / a - 1.0 : 0.0;
    const std::vector<double> cpu = ratios(p.geo_times->cpu_seconds, p.eq4_times->cpu_seconds);
    const std::vector<double> wall = ratios(p.geo_times->total_seconds, p.eq4_times->total_seconds);
    const std::string where = mapStem(p.eq4->map) + " " + p.eq4->planner;
    out << "| " << mapStem(p.eq4->map) << " | " << toString(std::get<1>(key)) << " | " << p.eq4->planner << " | "
        << fmt("%.2f", a) << " | " << fmt("%.2f", b) << " | " << fmt("%+.2f %%", 100.0 * change) << " | "
        << spread("%.2f", cpu) << " | " << spread("%.2f", wall) << " | " << p.geo->metrics.selection_expanded << " |\n";
    ++compared;
    if (change > 1e-12)
    {
      ++longer;
      if (change > worst_longer)
        std::tie(worst_longer, worst_longer_at) = std::make_pair(change, where);
    }
    if (change < best_shorter)
      std::tie(best_shorter, best_shorter_at) = std::make_pair(change, where);
    if (!cpu.empty() && percentile(cpu, 0.5) > worst_cpu)
      std::tie(worst_cpu, worst_cpu_at) = std::make_pair(percentile(cpu, 0.5), where);
    lengths[p.eq4->planner].first += a;
    lengths[p.eq4->planner].second += b;
  }
  if (!header)
    return;
  out << "\nThe geodesic path is longer in " << longer << " of " << compared << " map/planner pairs";
  if (longer)
    out << " (at most " << fmt("%+.2f %%", 100.0 * worst_longer) << ", " << worst_longer_at << ")";
  if (best_shorter < 0)
    out << "; the largest saving is " << fmt("%+.2f %%", 100.0 * best_shorter) << " (" << best_shorter_at << ")";
  out << ". Its CPU time is at most " << fmt("%.2f", worst_cpu) << "x Eq. 4's (median, " << worst_cpu_at
      << "). Total length geodesic / Eq. 4 over these maps:";
  for (const auto& [name, sums] : lengths)
    out << " " << name << " " << fmt("%.4f", sums.first > 0 ? sums.second / sums.first : 0.0) << "x;";
  out << "\n";
}

}  // namespace bench
}  // namespace online_coverage
