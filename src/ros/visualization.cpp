#include <online_coverage/ros/visualization.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>

namespace online_coverage
{
namespace
{
geometry_msgs::Point point(const Eigen::Vector2d& p, double z = 0.0)
{
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = z;
  return q;
}

std_msgs::ColorRGBA rgba(float r, float g, float b, float a)
{
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

std_msgs::ColorRGBA rgba(const Rgba8& c) { return rgba(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, c.a / 255.0f); }

visualization_msgs::Marker marker(const std::string& ns, int id, int type, const std::string& frame,
                                  const ros::Time& stamp)
{
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

}  // namespace

nav_msgs::OccupancyGrid makeTileGrid(const CoverageModel& model, const std::string& frame, const ros::Time& stamp)
{
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = frame;
  g.header.stamp = stamp;
  g.info.map_load_time = stamp;
  g.info.resolution = static_cast<float>(model.tileSize());
  g.info.width = static_cast<unsigned>(model.cols());
  g.info.height = static_cast<unsigned>(model.rows());
  g.info.origin.position.x = model.origin().x();
  g.info.origin.position.y = model.origin().y();
  g.info.origin.orientation.w = 1.0;
  g.data.resize(model.size());
  for (std::size_t k = 0; k < model.size(); ++k)
    g.data[k] = tileGridValue(model.stateAt(static_cast<int>(k)));
  return g;
}

nav_msgs::Path makePointPath(const std::vector<Eigen::Vector2d>& points, const std::string& frame,
                             const ros::Time& stamp)
{
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  path.poses.reserve(points.size());
  for (const Eigen::Vector2d& p : points)
  {
    geometry_msgs::PoseStamped ps;
    ps.header = path.header;
    ps.pose.position.x = p.x();
    ps.pose.position.y = p.y();
    ps.pose.orientation.w = 1.0;
    path.poses.push_back(ps);
  }
  return path;
}

nav_msgs::Path makePath(const std::vector<Tile>& tiles, const CoverageModel& model, const std::string& frame,
                        const ros::Time& stamp)
{
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  for (std::size_t k = 0; k < tiles.size(); ++k)
  {
    geometry_msgs::PoseStamped p;
    p.header = path.header;
    p.pose.position = point(model.tileCenter(tiles[k]));
    const Tile& a = tiles[k == 0 ? 0 : k - 1];
    const Tile& b = tiles[k == 0 ? std::min<std::size_t>(1, tiles.size() - 1) : k];
    const double yaw = std::atan2(b.j - a.j, b.i - a.i);
    p.pose.orientation.z = std::sin(yaw / 2.0);
    p.pose.orientation.w = std::cos(yaw / 2.0);
    path.poses.push_back(p);
  }
  return path;
}

std_msgs::ColorRGBA regionColour(int region_index, float alpha)
{
  // Hues spaced by the golden angle, so consecutive regions differ strongly.
  const double h = std::fmod(0.13 + 0.618033988749895 * (region_index - 1), 1.0) * 6.0;
  const double s = 0.65, v = 0.95;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector)
  {
    case 0:
      r = v, g = t, b = p;
      break;
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    default:
      r = v, g = p, b = q;
      break;
  }
  return rgba(static_cast<float>(r), static_cast<float>(g), static_cast<float>(b), alpha);
}

bool labelsOverlap(const LabelPlacement& a, const LabelPlacement& b)
{
  return std::abs(a.centre.x() - b.centre.x()) < 0.5 * (a.width + b.width) &&
         std::abs(a.centre.y() - b.centre.y()) < 0.5 * (a.height + b.height);
}

std::vector<LabelPlacement> placeLabels(const std::vector<LabelRequest>& requests, double tile_size)
{
  const double h = kLabelHeight * tile_size;
  double cell = tile_size;
  for (const LabelRequest& r : requests)
    cell = std::max(cell, std::max(h, kLabelCharWidth * h * static_cast<double>(r.text.size())));
  // Placed boxes by hash cell; a box is entered in every cell it touches, so a query looks at its own cells.
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  auto key = [cell](double x, double y) {
    const auto cx = static_cast<std::int64_t>(std::floor(x / cell));
    const auto cy = static_cast<std::int64_t>(std::floor(y / cell));
    return (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
  };
  std::vector<LabelPlacement> out;
  out.reserve(requests.size());
  auto forCells = [&](const LabelPlacement& p, auto&& f) {
    const double x0 = p.centre.x() - 0.5 * p.width, x1 = p.centre.x() + 0.5 * p.width;
    const double y0 = p.centre.y() - 0.5 * p.height, y1 = p.centre.y() + 0.5 * p.height;
    for (double x = std::floor(x0 / cell) * cell; x < x1; x += cell)
      for (double y = std::floor(y0 / cell) * cell; y < y1; y += cell)
        if (f(key(x + 0.5 * cell, y + 0.5 * cell)))
          return true;
    return false;
  };
  auto collides = [&](const LabelPlacement& p) {
    return forCells(p, [&](std::uint64_t k) {
      const auto found = cells.find(k);
      if (found == cells.end())
        return false;
      for (std::size_t other : found->second)
        if (labelsOverlap(p, out[other]))
          return true;
      return false;
    });
  };

  for (const LabelRequest& r : requests)
  {
    const double w = kLabelCharWidth * h * static_cast<double>(std::max<std::size_t>(1, r.text.size()));
    // Preferred corner (sx, sy): S_i above-left, E_i below-right; then the sides next to it, then the rest.
    const int sx = r.is_end ? 1 : -1, sy = r.is_end ? -1 : 1;
    const int order[8][2] = { { sx, sy },  { 0, sy },  { sx, 0 },  { -sx, sy },
                              { sx, -sy }, { 0, -sy }, { -sx, 0 }, { -sx, -sy } };
    auto at = [&](int dx, int dy, double gap) {
      return LabelPlacement{ r.anchor + Eigen::Vector2d(dx * (0.5 * w + gap), dy * (0.5 * h + gap)), w, h };
    };
    const double gap = kLabelGap * tile_size;
    std::optional<LabelPlacement> chosen;
    for (int ring = 0; ring < kLabelRings && !chosen; ++ring)
      for (const auto& d : order)
      {
        const LabelPlacement p = at(d[0], d[1], gap + ring * h);
        if (!collides(p))
        {
          chosen = p;
          break;
        }
      }
    out.push_back(chosen ? *chosen : at(sx, sy, gap));
    const std::size_t index = out.size() - 1;
    forCells(out.back(), [&](std::uint64_t k) {
      cells[k].push_back(index);
      return false;
    });
  }
  return out;
}

std::int8_t regionShade(int region_index)
{
  // The costmap scheme's colours with alpha: 1..98 (blue to red), then -128..-2 (red to yellow): 225 shades
  // in one sweep. Golden-ratio steps along it, so consecutive regions get far-apart shades.
  constexpr int kBlueRed = 98, kRedYellow = 127;
  const double f = std::fmod(0.13 + 0.618033988749895 * (region_index - 1), 1.0);
  const int k = std::min(kBlueRed + kRedYellow - 1, static_cast<int>(f * (kBlueRed + kRedYellow)));
  return static_cast<std::int8_t>(k < kBlueRed ? 1 + k : -128 + (k - kBlueRed));
}

nav_msgs::OccupancyGrid makeEmptyRegionGrid(const CoverageModel& model, const std::string& frame,
                                            const ros::Time& stamp)
{
  nav_msgs::OccupancyGrid g = makeTileGrid(model, frame, stamp);
  std::fill(g.data.begin(), g.data.end(), kRegionNone);
  return g;
}

nav_msgs::OccupancyGrid makeRegionGrid(const OnlineCoverage& engine, const CoverageModel& model,
                                       const std::string& frame, const ros::Time& stamp)
{
  nav_msgs::OccupancyGrid g = makeEmptyRegionGrid(model, frame, stamp);
  for (const Region& region : engine.regions())
  {
    const std::int8_t shade = regionShade(region.index);
    for (const Tile& t : region.tiles)
      if (model.contains(t))
        g.data[static_cast<std::size_t>(model.index(t))] = shade;
  }
  return g;
}

visualization_msgs::MarkerArray makeClearMarkers(const std::string& frame, const ros::Time& stamp)
{
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  return out;
}

namespace
{
/// The polyline's vertices where it turns (and its ends): a straight lane becomes one segment.
std::vector<Tile> turningPoints(const std::vector<Tile>& tiles)
{
  std::vector<Tile> out;
  for (std::size_t k = 0; k < tiles.size(); ++k)
  {
    if (k == 0 || k + 1 == tiles.size())
    {
      out.push_back(tiles[k]);
      continue;
    }
    const Tile& a = tiles[k - 1];
    const Tile& b = tiles[k];
    const Tile& c = tiles[k + 1];
    if (b.i - a.i != c.i - b.i || b.j - a.j != c.j - b.j)
      out.push_back(b);
  }
  return out;
}
}  // namespace

visualization_msgs::MarkerArray makeCoverageMarkers(const OnlineCoverage& engine, const CoverageModel& model,
                                                    const std::string& frame, const ros::Time& stamp,
                                                    const std::optional<Tile>& critical_point)
{
  visualization_msgs::MarkerArray out = makeClearMarkers(frame, stamp);
  const double s = model.tileSize();
  const auto& regions = engine.regions();
  // Lanes: one line list, each region's polyline with its straight runs merged; the newest regions first,
  // up to kMaxLaneSegments (the whole run shows as ~regions).
  auto lanes = marker("lanes", 0, visualization_msgs::Marker::LINE_LIST, frame, stamp);
  lanes.scale.x = 0.12 * s;
  lanes.color = rgba(0.2f, 0.2f, 0.2f, 1.0f);
  for (auto region = regions.rbegin(); region != regions.rend(); ++region)
  {
    const std::vector<Tile> v = turningPoints(region->tiles);
    if (lanes.points.size() / 2 + v.size() > kMaxLaneSegments + 1)
      break;
    for (std::size_t k = 1; k < v.size(); ++k)
    {
      lanes.points.push_back(point(model.tileCenter(v[k - 1]), 0.03));
      lanes.points.push_back(point(model.tileCenter(v[k]), 0.03));
    }
  }
  if (!lanes.points.empty())
    out.markers.push_back(lanes);

  // S_i and E_i: two sphere lists and their labels. E_i of the region still growing is not known yet.
  auto starts = marker("starts", 0, visualization_msgs::Marker::SPHERE_LIST, frame, stamp);
  auto ends = marker("ends", 0, visualization_msgs::Marker::SPHERE_LIST, frame, stamp);
  starts.scale.x = starts.scale.y = starts.scale.z = kEndpointDiameter * s;
  ends.scale = starts.scale;
  starts.color = rgba(kStartColour);
  ends.color = rgba(kEndColour);
  std::vector<LabelRequest> requests;
  const std::size_t first_labelled = regions.size() > kMaxLabelledRegions ? regions.size() - kMaxLabelledRegions : 0;
  const std::size_t first_shown = regions.size() > kMaxEndpointRegions ? regions.size() - kMaxEndpointRegions : 0;
  for (std::size_t k = first_shown; k < regions.size(); ++k)
  {
    const Region& region = regions[k];
    const bool labelled = k >= first_labelled;
    starts.points.push_back(point(model.tileCenter(region.start), 0.1));
    if (labelled)
      requests.push_back({ model.tileCenter(region.start), "S" + std::to_string(region.index), false });
    const bool growing = k + 1 == regions.size() && !engine.complete();
    if (growing)
      continue;
    ends.points.push_back(point(model.tileCenter(region.end), 0.1));
    if (labelled)
      requests.push_back({ model.tileCenter(region.end), "E" + std::to_string(region.index), true });
  }
  if (!starts.points.empty())
    out.markers.push_back(starts);
  if (!ends.points.empty())
    out.markers.push_back(ends);
  const std::vector<LabelPlacement> placed = placeLabels(requests, s);
  for (std::size_t k = 0; k < requests.size(); ++k)
  {
    auto text = marker("labels", static_cast<int>(k), visualization_msgs::Marker::TEXT_VIEW_FACING, frame, stamp);
    text.text = requests[k].text;
    text.pose.position = point(placed[k].centre, 0.3);
    text.scale.z = kLabelHeight * s;
    text.color = rgba(0.02f, 0.02f, 0.02f, 1.0f);  // black reads on white tiles and on every tint
    out.markers.push_back(text);
  }

  // Backtracks: one line list of all their segments.
  auto backtracks = marker("backtracks", 0, visualization_msgs::Marker::LINE_LIST, frame, stamp);
  backtracks.scale.x = 0.2 * s;
  backtracks.color = rgba(kBacktrackColour);
  const auto& all_backtracks = engine.backtracks();
  for (auto b = all_backtracks.rbegin(); b != all_backtracks.rend(); ++b)
  {
    if (backtracks.points.size() / 2 + b->waypoints.size() > kMaxBacktrackSegments + 1)
      break;
    for (std::size_t k = 1; k < b->waypoints.size(); ++k)
    {
      backtracks.points.push_back(point(model.tileCenter(b->waypoints[k - 1]), 0.05));
      backtracks.points.push_back(point(model.tileCenter(b->waypoints[k]), 0.05));
    }
  }
  if (!backtracks.points.empty())
    out.markers.push_back(backtracks);

  auto points = marker("backtracking_points", 0, visualization_msgs::Marker::SPHERE_LIST, frame, stamp);
  points.scale.x = points.scale.y = points.scale.z = 0.45 * s;
  points.color = rgba(kBacktrackingPointColour);
  for (const Tile& t : engine.backtrackingList().corners().members())
    points.points.push_back(point(model.tileCenter(t), 0.08));
  if (!points.points.empty())
    out.markers.push_back(points);

  if (critical_point)
  {
    auto cp = marker("critical_point", 0, visualization_msgs::Marker::CYLINDER, frame, stamp);
    cp.pose.position = point(model.tileCenter(*critical_point), 0.1);
    cp.scale.x = cp.scale.y = 1.1 * s;
    cp.scale.z = 0.05;
    cp.color = rgba(kCriticalPointColour);
    out.markers.push_back(cp);
  }
  return out;
}

std::vector<visualization_msgs::Marker> makeFootprintMarkers(double robot_radius, const std::string& base_frame)
{
  auto disc = marker("footprint", 0, visualization_msgs::Marker::CYLINDER, base_frame, ros::Time());
  disc.frame_locked = true;
  disc.scale.x = disc.scale.y = 2.0 * robot_radius;
  disc.scale.z = 0.02;
  disc.pose.position.z = 0.12;
  disc.color = rgba(kFootprintColour);
  auto heading = marker("footprint", 1, visualization_msgs::Marker::ARROW, base_frame, ros::Time());
  heading.frame_locked = true;
  heading.scale.x = robot_radius;         // length
  heading.scale.y = 0.25 * robot_radius;  // shaft width
  heading.scale.z = 0.1 * robot_radius;
  heading.pose.position.z = 0.14;
  heading.color = rgba(0.05f, 0.2f, 0.55f, 1.0f);
  return { disc, heading };
}

visualization_msgs::MarkerArray makeOctomapMarkers(const octomap::OcTree& tree, const std::string& frame,
                                                   const ros::Time& stamp)
{
  std::map<int, visualization_msgs::Marker> by_depth;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
  {
    if (!tree.isNodeOccupied(*it))
      continue;
    auto found = by_depth.find(static_cast<int>(it.getDepth()));
    if (found == by_depth.end())
    {
      auto m = marker("octomap", static_cast<int>(it.getDepth()), visualization_msgs::Marker::CUBE_LIST, frame, stamp);
      m.scale.x = m.scale.y = m.scale.z = it.getSize();
      m.color = rgba(0.2f, 0.3f, 0.8f, 0.9f);
      found = by_depth.emplace(static_cast<int>(it.getDepth()), m).first;
    }
    geometry_msgs::Point p;
    p.x = it.getX();
    p.y = it.getY();
    p.z = it.getZ();
    found->second.points.push_back(p);
  }
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.ns = "octomap";
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  for (auto& [depth, m] : by_depth)
    out.markers.push_back(m);
  return out;
}

}  // namespace online_coverage
