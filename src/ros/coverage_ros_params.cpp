// CoverageRosParams: reading and checking the nodelet's private parameters.
#include <online_coverage/ros/coverage_ros.h>

#include "coverage_ros_common.h"

#include <online_coverage/mapping/tile_projection.h>
#include <online_coverage/ros/param_reader.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace online_coverage
{

namespace
{
/// "[[x, y], ...]" (YAML) as vertices; @throws std::invalid_argument naming the parameter
std::vector<std::vector<double>> parsePolygonString(const std::string& text, const std::string& name)
{
  std::vector<std::vector<double>> out;
  try
  {
    const YAML::Node node = YAML::Load(text);
    if (!node.IsSequence())
      throw std::invalid_argument("not a list");
    for (std::size_t k = 0; k < node.size(); ++k)
    {
      if (!node[k].IsSequence() || node[k].size() != 2)
        throw std::invalid_argument("vertex " + std::to_string(k) + " is not [x, y]");
      out.push_back({ node[k][0].as<double>(), node[k][1].as<double>() });
    }
  }
  catch (const std::exception& e)  // YAML::Exception and the above
  {
    throw std::invalid_argument("parameter " + name + " = '" + text + "': expected a list of [x, y] lists (" +
                                e.what() + ")");
  }
  return out;
}

[[noreturn]] void badParam(const std::string& name, const std::string& value, const std::string& why)
{
  throw std::invalid_argument("parameter ~" + name + " = " + value + ": " + why);
}

/// The OctoMap's sensor model, ~hit_offset and ~reopen_probability, which must lie below the threshold.
void checkSensorModel(const CoverageRosParams& p)
{
  const std::string thres = "~sensor_model/occupancy_threshold (" + std::to_string(p.occupancy_threshold) + ")";
  if (!(p.sensor_hit > 0.5 && p.sensor_hit < 1.0))
    badParam("sensor_model/hit", std::to_string(p.sensor_hit),
             "the occupancy probability of a hit must lie in (0.5, 1) (default 0.7)");
  if (!(p.sensor_miss > 0.0 && p.sensor_miss < 0.5))
    badParam("sensor_model/miss", std::to_string(p.sensor_miss),
             "the occupancy probability of a voxel a beam passes must lie in (0, 0.5) (default 0.4)");
  if (!(p.occupancy_threshold > 0.0 && p.occupancy_threshold < 1.0))
    badParam("sensor_model/occupancy_threshold", std::to_string(p.occupancy_threshold),
             "must lie in (0, 1) (default 0.5)");
  if (!(p.sensor_min > 0.0 && p.sensor_min < p.occupancy_threshold))
    badParam("sensor_model/min", std::to_string(p.sensor_min),
             "the lower clamping bound must lie in (0, " + thres + ")");
  if (!(p.sensor_max > p.occupancy_threshold && p.sensor_max < 1.0))
    badParam("sensor_model/max", std::to_string(p.sensor_max),
             "the upper clamping bound must lie in (" + thres + ", 1)");
  if (!(p.hit_offset >= 0.0 && p.hit_offset <= 1.0))
    badParam("hit_offset", std::to_string(p.hit_offset),
             "must lie in [0, 1] m (0: a hit is inserted at its measured range)");
  if (!(p.noise_offset >= 0.0 && p.noise_offset <= 10.0))
    badParam("noise_offset", std::to_string(p.noise_offset),
             "must lie in [0, 10] range-noise deviations (0: no offset from the estimated noise)");
  if (!(p.noise_vote >= 0.0 && p.noise_vote <= 1000.0))
    badParam("noise_vote", std::to_string(p.noise_vote),
             "must lie in [0, 1000] crossings per hit (0: OctoMap's rule, a hit of a scan always wins)");
  if (!(p.reopen_probability > 0.0 && p.reopen_probability < p.occupancy_threshold))
    badParam("reopen_probability", std::to_string(p.reopen_probability),
             "must lie in (0, " + thres + "): obstacle tiles re-open below the occupancy threshold");
  if (p.confirm_scans < 0 || p.confirm_scans > 255)
    badParam("confirm_scans", std::to_string(p.confirm_scans),
             "must lie in [0, 255] scans (0: obstacle tiles stay obstacles unless ~clear_obstacles)");
  if (!(p.confirm_dense_scans >= 0.0 && p.confirm_dense_scans <= 1000.0))
    badParam("confirm_dense_scans", std::to_string(p.confirm_dense_scans),
             "must lie in [0, 1000] scans per tile travelled (0: every hit counts towards ~confirm_scans)");
  if ((p.clear_obstacles || p.confirm_scans > 0) && p.reopen_probability < p.sensor_min)
    badParam("reopen_probability", std::to_string(p.reopen_probability),
             "is below ~sensor_model/min (" + std::to_string(p.sensor_min) +
                 "), which no voxel falls below: with ~clear_obstacles or ~confirm_scans no obstacle tile would ever "
                 "re-open");
}
}  // namespace

std::vector<std::string> CoverageRosParams::names()
{
  std::vector<std::string> out;
  CoverageRosParams().forEach([&](const char* name, const auto&) { out.emplace_back(name); });
  return out;
}

CoverageRosParams CoverageRosParams::load(const ros::NodeHandle& pnh)
{
  CoverageRosParams p;
  p.forEach([&](const char* name, auto& value) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>)
    {
      // As move_base's footprint: a list of [x, y] lists, or the same as a string (a `_coverage_polygon:=...` on
      // the command line arrives as one).
      XmlRpc::XmlRpcValue raw;
      if (pnh.getParam(name, raw) && raw.getType() == XmlRpc::XmlRpcValue::TypeString)
        value = parsePolygonString(static_cast<std::string&>(raw), pnh.resolveName(name));
      else
        params::readParam(pnh, name, value, 2);
    }
    else
      params::readParam(pnh, name, value);  // [] or [x, y] for grid_origin and grid_size, checked in validate()
  });
  // A misspelt private parameter would silently keep its default: name it.
  params::warnUnknownParams(pnh, names());
  return p;
}

void CoverageRosParams::validate() const
{
  const auto bad = &badParam;
  auto positive = [&](const std::string& name, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      bad(name, std::to_string(v), "must be a positive number");
  };
  positive("robot_radius", robot_radius);
  if (!(octomap_resolution >= 0.0) || !std::isfinite(octomap_resolution))
    bad("octomap_resolution", std::to_string(octomap_resolution),
        "must be a voxel side > 0 in metres, or 0 for the automatic choice");
  try
  {
    mapping::parseObstacleRule(obstacle_rule);
  }
  catch (const std::invalid_argument&)
  {
    bad("obstacle_rule", "'" + obstacle_rule + "'", "must be centre or overlap");
  }
  positive("max_range", max_range);
  if (!(goal_tolerance > 0.0) || !(goal_tolerance <= 2.0 * robot_radius + 1e-12))
    bad("goal_tolerance", std::to_string(goal_tolerance),
        "must be > 0 and at most one tile (2 x ~robot_radius = " + std::to_string(2.0 * robot_radius) +
            " m); <= ~robot_radius makes an arrival sweep the tile's centre");
  positive("progress_timeout", progress_timeout);
  if (max_reoffers < 0)
    bad("max_reoffers", std::to_string(max_reoffers), "must be >= 0");
  if (!(wait_for_clear >= 0.0) || !std::isfinite(wait_for_clear))
    bad("wait_for_clear", std::to_string(wait_for_clear),
        "must be a finite number of seconds >= 0 (0: replan at once)");
  positive("lookahead", lookahead);
  if (!(clearance >= 0.0) || !std::isfinite(clearance))
    bad("clearance", std::to_string(clearance), "must be a finite number of metres >= 0");
  if (max_redirects < 0)
    bad("max_redirects", std::to_string(max_redirects), "must be >= 0");
  if (max_vanished < 1)
    bad("max_vanished", std::to_string(max_vanished), "must be at least 1");
  positive("control_rate", control_rate);
  positive("visualization_rate", visualization_rate);
  positive("plan_rate", plan_rate);
  positive("tf_timeout", tf_timeout);
  if (!parseCriterion(criterion))
    bad("criterion", "'" + criterion + "'", "must be eq2 or eq5");
  if (!parseSelection(selection))
    bad("selection", "'" + selection + "'", "must be euclidean or geodesic");
  if (!parseStrategy(strategy))
    bad("strategy", "'" + strategy + "'", "must be adaptive or paper");
  // Both may be []: no ~grid_size means a grid that grows; no ~grid_origin, tiles on the map frame's origin.
  if (!grid_origin.empty() &&
      (grid_origin.size() != 2 || !std::isfinite(grid_origin[0]) || !std::isfinite(grid_origin[1])))
    bad("grid_origin", std::to_string(grid_origin.size()) + " values", "must be [] or [x, y] in metres");
  if (!grid_size.empty() && (grid_size.size() != 2 || !(grid_size[0] > 0) || !(grid_size[1] > 0) ||
                             !std::isfinite(grid_size[0]) || !std::isfinite(grid_size[1])))
    bad("grid_size", std::to_string(grid_size.size()) + " values",
        "must be [] (a grid that grows) or [width, height] > 0 in metres");
  if (grid_size.size() == 2 && grid_size[0] * grid_size[1] / (4.0 * robot_radius * robot_radius) > 4e7)
    bad("grid_size", std::to_string(grid_size[0]) + " x " + std::to_string(grid_size[1]), "gives too many tiles");
  if (max_grid_tiles < 1)
    bad("max_grid_tiles", std::to_string(max_grid_tiles), "must be at least 1");
  if (!(z_max >= z_min) || !std::isfinite(z_min) || !std::isfinite(z_max))
    bad("z_max", std::to_string(z_max), "must be finite and >= ~z_min (" + std::to_string(z_min) + ")");
  if (!(free_fraction > 0.0 && free_fraction <= 1.0))
    bad("free_fraction", std::to_string(free_fraction), "must lie in (0, 1]");
  if (map_frame.empty())
    bad("map_frame", "''", "must not be empty");
  if (base_frame.empty())
    bad("base_frame", "''", "must not be empty");
  if (!(snapshot_period >= 0.0) || !std::isfinite(snapshot_period))
    bad("snapshot_period", std::to_string(snapshot_period), "must be >= 0 (0: snapshots only on request)");
  if (!(autosave_period >= 0.0) || !std::isfinite(autosave_period))
    bad("autosave_period", std::to_string(autosave_period), "must be >= 0 seconds (0: no autosave)");
  if (snapshot_width < 200 || snapshot_width > 16000)
    bad("snapshot_width", std::to_string(snapshot_width), "must lie in [200, 16000] pixels");
  if (scan_topic.empty() && cloud_topic.empty())
    bad("scan_topic", "''", "~scan_topic and ~cloud_topic are both empty: no range data");
  positive("max_octree_mb", max_octree_mb);
  if (!(tf_cache >= 1.0) || !std::isfinite(tf_cache))
    bad("tf_cache", std::to_string(tf_cache), "must be at least 1 s");
  checkSensorModel(*this);
  if (!(linear_update >= 0.0) || !std::isfinite(linear_update))
    bad("linear_update", std::to_string(linear_update), "must be finite and >= 0 m (0: every scan)");
  if (!(angular_update >= 0.0) || !std::isfinite(angular_update))
    bad("angular_update", std::to_string(angular_update), "must be finite and >= 0 rad (0: every scan)");
  if (scan_queue_size < 1 || scan_queue_size > 10000)
    bad("scan_queue_size", std::to_string(scan_queue_size), "must lie in [1, 10000] messages");
  coverageArea();
}

mapping::ScanMapperConfig CoverageRosParams::mapperConfig(int cols, int rows, const Eigen::Vector2d& origin,
                                                          const std::optional<CoverageArea>& area,
                                                          bool* origin_aligned) const
{
  const double tile = 2.0 * robot_radius;
  mapping::ScanMapperConfig mapper;
  mapper.map.resolution = octomap_resolution;
  if (origin_aligned)
    *origin_aligned = true;
  if (!(mapper.map.resolution > 0.0))
  {
    const mapping::VoxelChoice v = mapping::alignedVoxelSize(tile, origin);
    mapper.map.resolution = v.resolution;
    if (origin_aligned)
      *origin_aligned = v.origin_aligned;
  }
  mapper.map.prob_hit = sensor_hit;
  mapper.map.prob_miss = sensor_miss;
  mapper.map.occupancy_thres = occupancy_threshold;
  mapper.map.clamp_min = sensor_min;
  mapper.map.clamp_max = sensor_max;
  mapper.map.hit_offset = hit_offset;
  mapper.map.noise_offset = noise_offset;
  mapper.map.noise_vote = noise_vote;
  mapper.map.max_range = max_range;
  mapper.map.max_memory_mb = max_octree_mb;
  // A fixed grid: the tree holds the grid and one tile around it, nothing beyond can change a tile. A growing
  // grid: the tree is bounded by ~max_octree_mb only, and the grid by ~max_grid_tiles.
  if (!growing())
    mapper.map.extent = Eigen::AlignedBox2d(origin - Eigen::Vector2d::Constant(tile),
                                            origin + Eigen::Vector2d(cols + 1, rows + 1) * tile);
  mapper.projection.obstacle_rule = mapping::parseObstacleRule(obstacle_rule);
  mapper.projection.z_min = z_min;
  mapper.projection.z_max = z_max;
  mapper.projection.free_fraction = free_fraction;
  mapper.area = area;
  mapper.clear_obstacles = clear_obstacles;
  mapper.reopen_probability = reopen_probability;
  mapper.confirm_scans = confirm_scans;
  mapper.confirm_dense_scans = confirm_dense_scans;
  mapper.linear_update = linear_update;
  mapper.angular_update = angular_update;
  return mapper;
}

std::optional<CoverageArea> CoverageRosParams::coverageArea() const
{
  if (coverage_polygon.empty())
    return std::nullopt;
  std::vector<Eigen::Vector2d> vertices;
  for (const auto& v : coverage_polygon)
    vertices.emplace_back(v.at(0), v.at(1));
  return CoverageArea(vertices, "parameter ~coverage_polygon");
}

}  // namespace online_coverage
