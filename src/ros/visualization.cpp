#include <online_coverage/ros/visualization.h>

#include <cmath>
#include <map>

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
  {
    switch (model.stateAt(static_cast<int>(k)))
    {
      case TileState::kUnknown:
        g.data[k] = kGridUnknown;
        break;
      case TileState::kFree:
        g.data[k] = kGridFree;
        break;
      case TileState::kCovered:
        g.data[k] = kGridCovered;
        break;
      case TileState::kObstacle:
        g.data[k] = kGridObstacle;
        break;
      case TileState::kUnreachable:
        g.data[k] = kGridUnreachable;
        break;
    }
  }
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

visualization_msgs::MarkerArray makeCoverageMarkers(const OnlineCoverage& engine, const CoverageModel& model,
                                                    const std::string& frame, const ros::Time& stamp,
                                                    const std::optional<Tile>& critical_point)
{
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);

  const double s = model.tileSize();
  for (const Region& region : engine.regions())
  {
    auto tiles = marker("regions", region.index, visualization_msgs::Marker::CUBE_LIST, frame, stamp);
    tiles.scale.x = tiles.scale.y = 0.92 * s;
    tiles.scale.z = 0.02;
    tiles.color = regionColour(region.index, 0.55f);
    auto lane = marker("lanes", region.index, visualization_msgs::Marker::LINE_STRIP, frame, stamp);
    lane.scale.x = 0.12 * s;
    lane.color = regionColour(region.index, 1.0f);
    lane.color.r *= 0.6f, lane.color.g *= 0.6f, lane.color.b *= 0.6f;
    for (const Tile& t : region.tiles)
    {
      tiles.points.push_back(point(model.tileCenter(t), 0.0));
      lane.points.push_back(point(model.tileCenter(t), 0.03));
    }
    out.markers.push_back(tiles);
    if (lane.points.size() >= 2)
      out.markers.push_back(lane);

    auto start = marker("starts", region.index, visualization_msgs::Marker::SPHERE, frame, stamp);
    start.pose.position = point(model.tileCenter(region.start), 0.1);
    start.scale.x = start.scale.y = start.scale.z = 0.8 * s;
    start.color = rgba(0.1f, 0.75f, 0.1f, 1.0f);
    out.markers.push_back(start);
    auto end = marker("ends", region.index, visualization_msgs::Marker::SPHERE, frame, stamp);
    end.pose.position = point(model.tileCenter(region.end), 0.1);
    end.scale.x = end.scale.y = end.scale.z = 0.8 * s;
    end.color = rgba(0.85f, 0.1f, 0.1f, 1.0f);
    out.markers.push_back(end);

    for (int k = 0; k < 2; ++k)
    {
      auto label = marker("labels", 2 * region.index + k, visualization_msgs::Marker::TEXT_VIEW_FACING, frame, stamp);
      label.text = (k == 0 ? "S" : "E") + std::to_string(region.index);
      label.pose.position = point(model.tileCenter(k == 0 ? region.start : region.end) + Eigen::Vector2d(0, 0.6 * s), 0.3);
      label.scale.z = 1.2 * s;
      label.color = rgba(0.05f, 0.05f, 0.05f, 1.0f);
      out.markers.push_back(label);
    }
  }

  int id = 0;
  for (const Backtrack& b : engine.backtracks())
  {
    auto line = marker("backtracks", id++, visualization_msgs::Marker::LINE_STRIP, frame, stamp);
    line.scale.x = 0.2 * s;
    line.color = rgba(0.9f, 0.05f, 0.05f, 1.0f);
    for (const Tile& t : b.waypoints)
      line.points.push_back(point(model.tileCenter(t), 0.05));
    if (line.points.size() >= 2)
      out.markers.push_back(line);
  }

  auto points = marker("backtracking_points", 0, visualization_msgs::Marker::SPHERE_LIST, frame, stamp);
  points.scale.x = points.scale.y = points.scale.z = 0.45 * s;
  points.color = rgba(1.0f, 0.55f, 0.0f, 1.0f);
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
    cp.color = rgba(0.6f, 0.0f, 0.8f, 0.9f);
    out.markers.push_back(cp);
  }
  return out;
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
