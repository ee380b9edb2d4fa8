#include "bench_sensors.h"

#include "cli_args.h"

#include <online_coverage/mapping/octomap_io.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <tuple>

namespace online_coverage
{
namespace bench
{
namespace
{
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::string replaceAll(std::string s, const std::string& from, const std::string& to)
{
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}
}  // namespace

bool parseSensorFlag(cli::Args& args, SensorOptions& options)
{
  const std::string a = args.flag();
  static const std::set<std::string> kFlags = {
    "--sensor",        "--beams",           "--fov",           "--range",
    "--min-range",     "--noise",           "--angular-noise", "--seed",
    "--voxel",         "--mount-height",    "--height-band",   "--free-fraction",
    "--save-octomap",  "--clear-obstacles", "--obstacle-rule", "--prob-hit",
    "--prob-miss",     "--hit-offset",      "--linear-update", "--angular-update",
    "--confirm-scans", "--noise-offset",    "--noise-vote",    "--confirm-dense-scans",
    "--mount-offset"
  };
  if (!kFlags.count(a))
    return false;
  const std::string v = args.value();
  mapping::LaserSensorConfig& c = options.laser;
  if (a == "--sensor")
    options.name = v;
  else if (a == "--beams")
  {
    const long n = cli::integer(a, v);
    if (n < 1 || n > 1000000)
      cli::fail("--beams: " + v + " must be between 1 and 1000000");
    c.laser.beams = static_cast<int>(n);
  }
  else if (a == "--fov")
    c.laser.fov = cli::number(a, v) * kDegToRad;
  else if (a == "--range")
    c.laser.max_range = cli::number(a, v);
  else if (a == "--min-range")
    c.laser.min_range = cli::number(a, v);
  else if (a == "--noise")
    c.laser.range_noise = cli::number(a, v);
  else if (a == "--angular-noise")
    c.laser.angular_noise = cli::number(a, v) * kDegToRad;
  else if (a == "--seed")
  {
    const long n = cli::integer(a, v);
    if (n < 0 || n > 4294967295L)
      cli::fail("--seed: " + v + " must be between 0 and 4294967295");
    c.laser.seed = static_cast<std::uint32_t>(n);
  }
  else if (a == "--voxel")
  {
    c.map.resolution = cli::number(a, v);
    options.voxel_given = true;
  }
  else if (a == "--mount-height")
    c.laser.mount_height = cli::number(a, v);
  else if (a == "--mount-offset")
  {
    const auto [x, y] = cli::numberPair(a, v, "X,Y");
    c.laser.mount_offset = { x, y };
  }
  else if (a == "--height-band")
    std::tie(c.projection.z_min, c.projection.z_max) = cli::numberPair(a, v, "ZMIN,ZMAX");
  else if (a == "--free-fraction")
    c.projection.free_fraction = cli::number(a, v);
  else if (a == "--save-octomap")
    options.save_octomap = v;
  else if (a == "--prob-hit")
    c.map.prob_hit = cli::number(a, v);
  else if (a == "--prob-miss")
    c.map.prob_miss = cli::number(a, v);
  else if (a == "--hit-offset")
    c.map.hit_offset = cli::number(a, v);
  else if (a == "--noise-offset")
    c.map.noise_offset = cli::number(a, v);
  else if (a == "--noise-vote")
    c.map.noise_vote = cli::number(a, v);
  else if (a == "--confirm-dense-scans")
    c.confirm_dense_scans = cli::number(a, v);
  else if (a == "--linear-update")
    c.linear_update = cli::number(a, v);
  else if (a == "--angular-update")
    c.angular_update = cli::number(a, v) * M_PI / 180.0;
  else if (a == "--obstacle-rule")
  {
    try
    {
      c.projection.obstacle_rule = mapping::parseObstacleRule(v);
    }
    catch (const std::invalid_argument&)
    {
      cli::fail("--obstacle-rule: '" + v + "' is not centre or overlap");
    }
  }
  else if (a == "--confirm-scans")
    c.confirm_scans = static_cast<int>(cli::integerIn(a, v, 0, 255));
  else if (a == "--clear-obstacles")
  {
    if (v != "0" && v != "1")
      cli::fail("--clear-obstacles: '" + v + "' is not 0 or 1");
    c.clear_obstacles = v == "1";
    options.clear_obstacles_given = true;
  }
  return true;
}

std::string validateSensorOptions(const SensorOptions& options)
{
  if (options.name != "neighbours" && options.name != "laser")
    return "--sensor: '" + options.name + "' is not available (available: neighbours, laser)";
  try
  {
    options.laser.validate();
  }
  catch (const std::invalid_argument& e)
  {
    return std::string("sensor flags: ") + e.what();
  }
  if (!options.save_octomap.empty() && options.name != "laser")
    return "--save-octomap needs --sensor laser (only the laser builds an OctoMap)";
  return {};
}

const char* sensorUsage()
{
  return "  --sensor NAME       laser (default): a simulated planar scanner feeding an online OctoMap whose\n"
         "                      tile projection is all the robot knows (docs/mapping.md); neighbours: reveals\n"
         "                      the 8 neighbours of the robot's tile (the paper's tables, milliseconds a run)\n"
         "  --beams N           laser beams per scan (default 360)\n"
         "  --fov DEG           laser field of view [deg] (default 360)\n"
         "  --range M           laser max range [m] (default 8)\n"
         "  --min-range M       laser min range [m] (default 0.05)\n"
         "  --noise M           laser range noise, standard deviation [m] (default 0)\n"
         "  --angular-noise DEG laser direction noise, standard deviation [deg] (default 0)\n"
         "  --seed N            laser noise seed (default 1)\n"
         "  --voxel M           OctoMap voxel size [m] (default: the largest voxel of at most 0.05 m, 0.025 m for\n"
         "                      tiles of 0.4 m and more, that divides the tile and puts the grid origin on a\n"
         "                      voxel edge, e.g. 0.05 m for 0.2 m tiles, 0.34 / 7 m for 0.34 m tiles)\n"
         "  --mount-height M    height of the scan plane [m] (default 0.15)\n"
         "  --mount-offset X,Y  the laser's position on the robot [m], x forward, y left (default 0,0: the\n"
         "                      robot's centre, on the tile centres and so on the pixel lattice; e.g.\n"
         "                      0.0123,0.0071 takes it off, README \"The simulated laser's mount\")\n"
         "  --height-band A,B   robot height band [m] for the projection and for slicing .bt/.ot maps\n"
         "                      (default 0,0.5)\n"
         "  --free-fraction F   share of a tile's voxel columns that must be seen free (default 1)\n"
         "  --clear-obstacles B 1: obstacle tiles whose voxels are cleared again become free (default 0; with\n"
         "                      --dynamic 1, so that obstacles that leave free their tiles: 0 is the nodelet's)\n"
         "  --confirm-scans N   an obstacle tile hit in fewer than N scans heals when seen free again (stray\n"
         "                      hits of range noise); hit in N scans it stays (default 5, the nodelet's; 0: off)\n"
         "  --prob-hit P        OctoMap's occupancy probability of a hit, in (0.5, 1) (default 0.7)\n"
         "  --prob-miss P       OctoMap's occupancy probability of a traversed voxel, in (0, 0.5) (default 0.4)\n"
         "  --hit-offset M      a fixed offset: a hit is inserted M beyond its measured range (default 0)\n"
         "  --noise-offset K    hits are moved on by K deviations of the range noise estimated from the\n"
         "                      scans, at most half a voxel (default 2; 0: off; none without noise)\n"
         "  --noise-vote K      with range noise, a voxel a scan's beams cross K times as often as they end\n"
         "                      in it is cleared, not marked occupied (default 10; 0: off, OctoMap's rule)\n"
         "  --confirm-dense-scans D  with range noise and at least D scans per tile travelled, only hits that\n"
         "                      leave their voxel at the clamping maximum count for --confirm-scans (default 3;\n"
         "                      0: every hit counts)\n"
         "  --linear-update M   motion filter (gmapping's linearUpdate): a scan is taken only after the robot\n"
         "                      moved M since the last one, or when a tile around it is not covered (default 0:\n"
         "                      every step)\n"
         "  --angular-update DEG  the same for turning (default 0: turning alone takes no scan)\n"
         "  --obstacle-rule R   centre (default): an occupied voxel column marks the tile holding its centre;\n"
         "                      overlap: every tile it overlaps (the rule before; loses free space beside\n"
         "                      walls when tiles and voxels do not align, e.g. --robot-radius 0.17)\n"
         "  --save-octomap FILE write each run's online OctoMap (.bt); {map} and {planner} are replaced\n"
         "  (--map also accepts a .bt/.ot OctoMap as the world, sliced at the height band)\n";
}

GroundTruth loadWorld(const std::string& path, double robot_radius) { return loadWorld(path, robot_radius, {}); }

GroundTruth loadWorld(const std::string& path, double robot_radius, const SensorOptions& options)
{
  if (mapping::isOctomapPath(path))
    return mapping::loadOctomapGroundTruth(path, robot_radius, options.laser.projection.z_min,
                                           options.laser.projection.z_max);
  return loadGroundTruth(path, robot_radius);
}

std::unique_ptr<Sensor> makeSensor(const SensorOptions& options, const GroundTruth& truth)
{
  if (options.name == "laser")
  {
    if (options.voxel_given)
      return std::make_unique<mapping::LaserSensor>(truth, options.laser);
    mapping::LaserSensorConfig config = options.laser;
    config.map.resolution = mapping::alignedVoxelSize(truth.tile_size, truth.origin).resolution;
    return std::make_unique<mapping::LaserSensor>(truth, config);
  }
  return std::make_unique<NeighbourSensor>(truth);
}

std::string afterRun(const SensorOptions& options, const Sensor& sensor, const std::string& map,
                     const std::string& planner, std::ostream& log)
{
  const auto* laser = dynamic_cast<const mapping::LaserSensor*>(&sensor);
  if (!laser)
    return {};
  const mapping::LaserSensorStats& s = laser->stats();
  const octomap::OcTree& tree = laser->map().tree();
  log << "  laser: " << s.scans << " scans, " << s.rays << " rays, " << s.skipped_readings << " skipped readings, "
      << s.rejected_scans << " rejected scans, " << s.suppressed_obstacles << " obstacle readings on covered tiles, "
      << s.kept_obstacles << " kept obstacles, " << s.filtered_scans << " scans left out by the motion filter; voxel "
      << tree.getResolution() << " m; OcTree " << tree.size() << " nodes, " << tree.memoryUsage() / 1024 << " KiB\n";
  if (const Eigen::Vector2d shift = laser->mapper().config().frame_shift; !shift.isZero())
    log << "  laser: the grid origin is off the voxel lattice; the OcTree's frame is the map frame moved by ("
        << -shift.x() << ", " << -shift.y() << ") m (a saved .bt is in that frame)\n";
  const mapping::RangeNoiseEstimator& noise = laser->map().rangeNoise();
  if (laser->map().config().noise_offset > 0.0)
    log << "  laser noise: estimated range noise " << noise.sigma() * 1000.0 << " mm over " << noise.scans()
        << " scans; hit offset " << laser->map().hitOffset() * 1000.0 << " mm\n";
  // Wall time moves with the machine's load; CPU time (the process's, all threads) is the cost.
  char times[512];
  std::snprintf(times, sizeof times,
                "  laser times: ray casting %.3f s CPU (%.3f s wall, %.0f rays/s of CPU); mapping %.3f s CPU "
                "(%.3f s wall: insert %.3f s, projection %.3f s), %.0f rays/s of CPU\n",
                s.raycast_cpu_seconds, s.raycast_seconds,
                s.raycast_cpu_seconds > 0 ? laser->laser().raysCast() / s.raycast_cpu_seconds : 0.0,
                s.mapping_cpu_seconds, s.mapping_seconds, s.insert_seconds, s.projection_seconds,
                s.mapping_cpu_seconds > 0 ? s.rays / s.mapping_cpu_seconds : 0.0);
  log << times;
  if (options.save_octomap.empty())
    return {};
  static std::set<std::string> written;
  std::string file = replaceAll(replaceAll(options.save_octomap, "{map}", stem(map)), "{planner}", planner);
  if (written.count(file))
  {
    const std::filesystem::path p(file);
    file = (p.parent_path() / (p.stem().string() + "_" + stem(map) + "_" + planner + p.extension().string())).string();
  }
  try
  {
    laser->map().writeBinary(file);
  }
  catch (const std::exception& e)
  {
    return std::string("--save-octomap: ") + e.what();
  }
  written.insert(file);
  log << "  laser: wrote the online OctoMap to " << file << "\n";
  return {};
}

}  // namespace bench
}  // namespace online_coverage
