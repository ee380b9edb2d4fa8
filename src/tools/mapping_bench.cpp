// mapping_bench: micro-measurements of the online OctoMap mapping (Google Benchmark; not tests).
//   ray casting (rays/s), scan insertion (360 beams, 8 m, 0.05 m voxels), the incremental tile projection
//   per scan against a full re-projection on a 60 x 60-tile map, a whole online laser coverage of map1,
//   and the OcTree's memory; a Hokuyo UTM-30LX (1081 beams, 10 m clearing) on a real log's geometry
//   (OC_REAL_LOG). Run: mapping_bench [--benchmark_format=json ...]
#include <online_coverage/core/cpu_time.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_sensor.h>
#include <online_coverage/mapping/range_noise.h>
#include <online_coverage/mapping/scan_mapper.h>

#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifndef ONLINE_COVERAGE_MAPS_DIR
#define ONLINE_COVERAGE_MAPS_DIR "maps"
#endif

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;

namespace
{
const oc::GroundTruth& map1()
{
  static const oc::GroundTruth gt = oc::loadGroundTruth(std::string(ONLINE_COVERAGE_MAPS_DIR) + "/map1.yaml", 0.1);
  return gt;
}

const oc::GroundTruth& rooms60()
{
  static const oc::GroundTruth gt = oc::generateRooms(60, 60, 1, 24, 0.2);
  return gt;
}

/// Poses at the free tiles of a map in a shuffled order (seeded), headings varied.
std::vector<oc::Pose2D> poses(const oc::GroundTruth& gt, std::size_t n, unsigned seed)
{
  std::vector<oc::Tile> free;
  for (int j = 0; j < gt.rows; ++j)
    for (int i = 0; i < gt.cols; ++i)
      if (gt.isFree({ i, j }))
        free.push_back({ i, j });
  std::mt19937 rng(seed);
  std::vector<oc::Pose2D> out;
  for (std::size_t k = 0; k < n; ++k)
  {
    const Eigen::Vector2d c = gt.tileCenter(free[rng() % free.size()]);
    out.push_back({ c.x(), c.y(), (rng() % 628) / 100.0 - 3.14 });
  }
  return out;
}

ocm::LaserSensorConfig issueConfig()
{
  ocm::LaserSensorConfig c;  // 360 beams, 360 deg, 8 m, 0.05 m voxels: the issue's figures
  c.laser.beams = 360;
  c.laser.max_range = 8.0;
  c.map.resolution = 0.05;
  return c;
}

long peakRssKiB()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

void BM_RayCast(benchmark::State& state)
{
  ocm::SimulatedLaser laser(map1(), issueConfig().laser);
  const auto ps = poses(map1(), 256, 1);
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(laser.scan(ps[k++ % ps.size()]));
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(laser.raysCast()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RayCast)->Unit(benchmark::kMicrosecond);

void BM_InsertScan(benchmark::State& state)
{
  ocm::SimulatedLaser laser(map1(), issueConfig().laser);
  const auto ps = poses(map1(), 512, 2);
  std::vector<ocm::LaserScan> scans;
  for (const auto& p : ps)
    scans.push_back(laser.scan(p));
  ocm::OnlineMap map(issueConfig().map);
  std::size_t k = 0;
  for (auto _ : state)
  {
    map.insertScan(scans[k++ % scans.size()]);
    map.takeChangedKeys();
  }
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["octree_KiB"] = static_cast<double>(map.tree().memoryUsage()) / 1024.0;
}
BENCHMARK(BM_InsertScan)->Unit(benchmark::kMillisecond);

/// The free tiles of a map in a snake order (rows south to north, alternating direction): the poses of
/// a boustrophedon-like sweep, so that each scan sees a little new space as in a coverage run.
std::vector<oc::Pose2D> sweep(const oc::GroundTruth& gt)
{
  std::vector<oc::Pose2D> out;
  for (int j = 0; j < gt.rows; ++j)
    for (int n = 0; n < gt.cols; ++n)
    {
      const int i = (j % 2 == 0) ? n : gt.cols - 1 - n;
      if (gt.isFree({ i, j }))
      {
        const Eigen::Vector2d c = gt.tileCenter({ i, j });
        out.push_back({ c.x(), c.y(), j % 2 == 0 ? 0.0 : 3.14159 });
      }
    }
  return out;
}

/// A 60 x 60-tile map mapped from scratch along the sweep, one scan per iteration (untimed);
/// `incremental` times TileProjection::update on that scan's changed voxels, `full` a full re-projection
/// of the same tree. Both see the same sequence of trees.
/// Fixed iteration counts: the untimed insertion dominates, so an adaptive count would run for minutes.
void projectionBench(benchmark::State& state, bool incremental)
{
  const oc::GroundTruth& gt = rooms60();
  ocm::SimulatedLaser laser(gt, issueConfig().laser);
  ocm::OnlineMap map(issueConfig().map);
  ocm::TileProjection proj(gt.cols, gt.rows, gt.origin, gt.tile_size, issueConfig().map.resolution);
  const auto ps = sweep(gt);
  std::size_t k = 0, changed = 0, dirty_before = proj.tilesEvaluated();
  for (auto _ : state)
  {
    state.PauseTiming();
    map.insertScan(laser.scan(ps[k++ % ps.size()]));
    const auto keys = map.takeChangedKeys();
    changed += keys.size();
    state.ResumeTiming();
    if (incremental)
      benchmark::DoNotOptimize(proj.update(map.tree(), keys));
    else
      benchmark::DoNotOptimize(proj.fullProjection(map.tree()));
  }
  state.counters["changed_voxels_per_scan"] = static_cast<double>(changed) / state.iterations();
  state.counters["tiles_evaluated_per_scan"] =
      static_cast<double>(proj.tilesEvaluated() - dirty_before) / state.iterations();
  state.counters["tiles"] = static_cast<double>(gt.cols * gt.rows);
}
void BM_ProjectionIncremental(benchmark::State& state) { projectionBench(state, true); }
void BM_ProjectionFull(benchmark::State& state) { projectionBench(state, false); }
BENCHMARK(BM_ProjectionIncremental)->Unit(benchmark::kMicrosecond)->Iterations(1500);
BENCHMARK(BM_ProjectionFull)->Unit(benchmark::kMicrosecond)->Iterations(1500);

/// The whole online laser coverage of map1 (TWPS): the robot starts knowing nothing.
void BM_OnlineCoverageMap1(benchmark::State& state)
{
  double rate = 0, octree = 0, scans = 0, insert = 0, raycast = 0, projection = 0;
  for (auto _ : state)
  {
    ocm::LaserSensor sensor(map1(), issueConfig());
    auto planner = oc::makePlanner("TWPS");
    const oc::RunRecord r = oc::simulateCoverage(map1(), "map1", sensor, *planner, oc::defaultStart(map1()));
    rate = r.metrics.coverage_rate;
    octree = static_cast<double>(sensor.map().tree().memoryUsage()) / 1024.0;
    scans = static_cast<double>(sensor.stats().scans);
    insert = sensor.stats().insert_seconds;
    raycast = sensor.stats().raycast_seconds;
    projection = sensor.stats().projection_seconds;
  }
  state.counters["coverage_rate"] = rate;
  state.counters["octree_KiB"] = octree;
  state.counters["scans"] = scans;
  state.counters["insert_s"] = insert;
  state.counters["raycast_s"] = raycast;
  state.counters["projection_s"] = projection;
  state.counters["peak_rss_KiB"] = static_cast<double>(peakRssKiB());
}
BENCHMARK(BM_OnlineCoverageMap1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

// ---- A Hokuyo UTM-30LX on a real log's geometry ----
// The scans of a CARMEN log (OC_REAL_LOG, e.g. ../shared/data-real/intel-corrected.log.gz, plain or
// gzip'ed through zcat) re-sampled to 1081 beams over 270 degrees: a beam inside the logged 180 degrees
// reads the logged range linearly interpolated between its two neighbours (no return when either is
// one), a beam outside them no return. Inserted with a 10 m clearing range, 0.05 m voxels and 0.2 m
// tiles over the log's poses; one iteration is one scan, timed with the thread's CPU clock (manual time),
// and the counters give the median, p99 and maximum CPU per scan. The target: p99 under 25 ms (40 Hz).
struct LogScan
{
  oc::Pose2D pose;
  std::vector<double> ranges;
};

std::vector<LogScan> readCarmen(const std::string& path)
{
  std::vector<LogScan> out;
  FILE* f = popen(("zcat -f '" + path + "'").c_str(), "r");
  if (!f)
    return out;
  std::vector<char> line(1 << 16);
  while (fgets(line.data(), static_cast<int>(line.size()), f))
  {
    std::istringstream in(line.data());
    std::string kind;
    int n = 0;
    if (!(in >> kind) || kind != "FLASER" || !(in >> n) || n < 2)
      continue;
    LogScan s;
    s.ranges.resize(n);
    bool ok = true;
    for (double& r : s.ranges)
      ok = ok && static_cast<bool>(in >> r);
    ok = ok && static_cast<bool>(in >> s.pose.x >> s.pose.y >> s.pose.yaw);
    if (ok)
      out.push_back(std::move(s));
  }
  pclose(f);
  return out;
}

/// The scans of OC_REAL_LOG and their no-return range (the largest logged); none, with the benchmark skipped and
/// told why, when it is unset or holds no FLASER line.
std::vector<LogScan> realLog(benchmark::State& state, double& no_return)
{
  const char* path = std::getenv("OC_REAL_LOG");
  std::vector<LogScan> log = path ? readCarmen(path) : std::vector<LogScan>{};
  if (log.empty())
    state.SkipWithError("set OC_REAL_LOG to a CARMEN log (FLASER lines), e.g. intel-corrected.log.gz");
  no_return = 0.0;
  for (const LogScan& s : log)
    for (double r : s.ranges)
      no_return = std::max(no_return, r);
  return log;
}

void BM_HokuyoOnRealLog(benchmark::State& state)
{
  double no_return = 0.0;
  const std::vector<LogScan> log = realLog(state, no_return);
  if (log.empty())
    return;
  constexpr int kBeams = 1081;
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kFov = 1.5 * kPi;
  const double clear_range = static_cast<double>(state.range(0));
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const LogScan& s : log)
  {
    lo = lo.cwiseMin(Eigen::Vector2d(s.pose.x, s.pose.y));
    hi = hi.cwiseMax(Eigen::Vector2d(s.pose.x, s.pose.y));
  }
  const double margin = clear_range + 1.0, tile = 0.2;
  const Eigen::Vector2d origin = lo - Eigen::Vector2d::Constant(margin);
  const int cols = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / tile));
  const int rows = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / tile));
  oc::CoverageModel model(cols, rows, origin, tile);
  ocm::ScanMapperConfig config;
  config.map.max_range = clear_range;
  config.map.extent = Eigen::AlignedBox2d(origin, origin + Eigen::Vector2d(cols, rows) * tile);
  config.clear_obstacles = true;
  ocm::ScanMapper mapper(model, config);
  std::vector<double> cpu;
  std::size_t k = 0;
  for (auto _ : state)
  {
    const LogScan& src = log[k++ % log.size()];
    const int n = static_cast<int>(src.ranges.size());
    ocm::LaserScan scan;
    scan.pose = src.pose;
    scan.mount_height = 0.2;
    scan.min_range = 0.02;
    scan.max_range = no_return;
    for (int b = 0; b < kBeams; ++b)
    {
      const double a = -kFov / 2 + kFov * b / (kBeams - 1);
      const double u = (a + kPi / 2) / (kPi / n);  // position among the logged beams
      double r = no_return;
      if (u >= 0.0 && u <= n - 1)
      {
        const int i = std::min(n - 2, static_cast<int>(u));
        const double t = u - i;
        if (src.ranges[i] < no_return && src.ranges[i + 1] < no_return)
          r = (1 - t) * src.ranges[i] + t * src.ranges[i + 1];
      }
      scan.angles.push_back(a);
      scan.ranges.push_back(r);
    }
    const double c0 = oc::threadCpuSeconds();
    mapper.insertScan(scan, model);
    const double dt = oc::threadCpuSeconds() - c0;
    cpu.push_back(dt);
    state.SetIterationTime(dt);
  }
  std::sort(cpu.begin(), cpu.end());
  auto q = [&](double p) { return 1e3 * cpu[std::min(cpu.size() - 1, static_cast<std::size_t>(p * cpu.size()))]; };
  state.counters["cpu_ms_p50"] = q(0.5);
  state.counters["cpu_ms_p99"] = q(0.99);
  state.counters["cpu_ms_max"] = 1e3 * cpu.back();
  state.counters["octree_mib"] = static_cast<double>(mapper.map().tree().memoryUsage()) / (1024.0 * 1024.0);
  state.counters["scans"] = static_cast<double>(cpu.size());
  state.counters["noise_mm"] = 1e3 * mapper.map().rangeNoiseSigma();             // as estimated from the scans
  state.counters["voted_free"] = static_cast<double>(mapper.map().votedFree());  // hits the noise vote cleared
}
// Two passes over the Intel log (910 scans); the argument is the clearing range [m].
BENCHMARK(BM_HokuyoOnRealLog)->Arg(10)->Iterations(1820)->UseManualTime()->Unit(benchmark::kMillisecond);

// ---- The range noise of a real laser ----
// RangeNoiseEstimator over the scans of OC_REAL_LOG as logged (beam i at -90 + i x 180 / n degrees): the noise
// the automatic hit offset (OnlineMapConfig::noise_offset) would follow on that laser, and the estimator's cost.
void BM_RangeNoiseOfRealLog(benchmark::State& state)
{
  double no_return = 0.0;
  const std::vector<LogScan> log = realLog(state, no_return);
  if (log.empty())
    return;
  std::vector<ocm::LaserScan> scans;
  for (const LogScan& src : log)
  {
    ocm::LaserScan scan;
    scan.pose = src.pose;
    scan.min_range = 0.02;
    scan.max_range = no_return;
    const int n = static_cast<int>(src.ranges.size());
    for (int i = 0; i < n; ++i)
      scan.angles.push_back(-M_PI / 2 + M_PI * i / n);
    scan.ranges = src.ranges;
    scans.push_back(std::move(scan));
  }
  ocm::RangeNoiseEstimator noise;
  std::size_t k = 0;
  for (auto _ : state)
    noise.add(scans[k++ % scans.size()]);
  state.counters["sigma_mm"] = 1e3 * noise.sigma();
  state.counters["scans_counted"] = static_cast<double>(noise.scans());
}
BENCHMARK(BM_RangeNoiseOfRealLog)->Iterations(910)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
