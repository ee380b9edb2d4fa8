#include <online_coverage/core/scenario.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

namespace online_coverage
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string describe(const Eigen::Vector2d& p)
{
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

/// Uniform in [0, 1) from the raw output of mt19937 (specified by the standard, unlike the distributions).
double uniform(std::mt19937& rng) { return static_cast<double>(rng()) / 4294967296.0; }

class Parser
{
public:
  Parser(const std::string& file, const GroundTruth& truth) : file_(file), truth_(truth) {}

  [[noreturn]] void fail(const std::string& entry, const std::string& field, const std::string& why) const
  {
    std::string where = file_;
    if (!entry.empty())
      where += ": " + entry;
    if (!field.empty())
      where += ": field '" + field + "'";
    throw ScenarioError(where + ": " + why);
  }

  double number(const YAML::Node& n, const std::string& entry, const std::string& field) const
  {
    try
    {
      const double v = n.as<double>();
      if (!std::isfinite(v))
        fail(entry, field, "must be a finite number");
      return v;
    }
    catch (const YAML::Exception&)
    {
      fail(entry, field, "'" + (n.IsScalar() ? n.Scalar() : std::string("(not a scalar)")) + "' is not a number");
    }
  }

  const YAML::Node required(const YAML::Node& n, const std::string& key, const std::string& entry) const
  {
    const YAML::Node v = n[key];
    if (!v || v.IsNull())
      fail(entry, key, "missing");
    return v;
  }

  Eigen::Vector2d point(const YAML::Node& n, const std::string& entry, const std::string& field) const
  {
    if (!n.IsSequence() || n.size() != 2)
      fail(entry, field, "must be a point [x, y]");
    return { number(n[0], entry, field), number(n[1], entry, field) };
  }

  void checkInMap(const Eigen::Vector2d& p, const std::string& entry, const std::string& field) const
  {
    if (!truth_.tileAt(p))
      fail(entry, field, describe(p) + " lies outside the map");
  }

  MovingDisc disc(const YAML::Node& n, const std::string& entry, double duration) const
  {
    MovingDisc d;
    d.radius = number(required(n, "radius", entry), entry, "radius");
    if (!(d.radius > 0.0))
      fail(entry, "radius", std::to_string(d.radius) + " m must be positive");
    d.speed = number(required(n, "speed", entry), entry, "speed");
    if (d.speed < 0.0)
      fail(entry, "speed", std::to_string(d.speed) + " m/s must not be negative");
    if (n["start_time"])
      d.start_time = number(n["start_time"], entry, "start_time");
    if (d.start_time < 0.0)
      fail(entry, "start_time", "must not be negative");
    if (n["yields"])
    {
      if (!n["yields"].IsScalar() || (n["yields"].Scalar() != "true" && n["yields"].Scalar() != "false"))
        fail(entry, "yields", "must be true or false");
      d.yields = n["yields"].Scalar() == "true";
    }
    const bool has_wp = static_cast<bool>(n["waypoints"]), has_rw = static_cast<bool>(n["random_walk"]);
    if (has_wp == has_rw)
      fail(entry, "waypoints",
           has_wp ? "give either waypoints or random_walk, not both" : "missing (or give random_walk instead)");
    if (has_wp)
    {
      const YAML::Node w = n["waypoints"];
      if (!w.IsSequence() || w.size() < 1)
        fail(entry, "waypoints", "must be a list of at least one point [x, y]");
      for (std::size_t k = 0; k < w.size(); ++k)
      {
        const std::string field = "waypoints[" + std::to_string(k) + "]";
        d.waypoints.push_back(point(w[k], entry, field));
        checkInMap(d.waypoints.back(), entry, field);
        if (!discClearOfWalls(truth_, d.waypoints.back(), d.radius))
          fail(entry, field,
               describe(d.waypoints.back()) + ": a disc of radius " + std::to_string(d.radius) +
                   " m there is inside (or touches) a wall");
      }
      for (std::size_t k = 0; d.waypoints.size() > 1 && k < d.waypoints.size(); ++k)
      {
        const Eigen::Vector2d& a = d.waypoints[k];
        const Eigen::Vector2d& b = d.waypoints[(k + 1) % d.waypoints.size()];
        if (!sweepClearOfWalls(truth_, a, b, d.radius))
          fail(entry, "waypoints",
               "the leg from " + describe(a) + " to " + describe(b) +
                   (k + 1 == d.waypoints.size() ? " (closing the loop)" : "") + " crosses a wall");
      }
      return d;
    }
    const YAML::Node rw = n["random_walk"];
    if (!rw.IsMap())
      fail(entry, "random_walk", "must be a map {start: [x, y], seed: N, leg: [min, max]}");
    d.random_walk = true;
    const Eigen::Vector2d start = point(required(rw, "start", entry), entry, "random_walk.start");
    checkInMap(start, entry, "random_walk.start");
    if (!discClearOfWalls(truth_, start, d.radius))
      fail(entry, "random_walk.start", describe(start) + " is inside (or touches) a wall");
    const double seed = number(required(rw, "seed", entry), entry, "random_walk.seed");
    if (seed < 0 || seed > 4294967295.0 || seed != std::floor(seed))
      fail(entry, "random_walk.seed", "must be an integer in [0, 2^32)");
    d.seed = static_cast<std::uint32_t>(seed);
    double lo = 0.5, hi = 2.0;
    if (rw["leg"])
    {
      const Eigen::Vector2d leg = point(rw["leg"], entry, "random_walk.leg");
      lo = leg.x();
      hi = leg.y();
      if (!(lo > 0.0) || !(hi >= lo))
        fail(entry, "random_walk.leg", "must be [min, max] with 0 < min <= max");
    }
    // The walk forth, leg by leg, each leg swept clear of walls; then the same way back (a closed polyline).
    std::mt19937 rng(d.seed);
    std::vector<Eigen::Vector2d> forth{ start };
    double length = 0.0;
    const double wanted = d.speed * duration;
    while (length < wanted && forth.size() < 20000)
    {
      bool found = false;
      for (int attempt = 0; attempt < 64 && !found; ++attempt)
      {
        const double heading = 2.0 * M_PI * uniform(rng);
        const double len = lo + (hi - lo) * uniform(rng);
        const Eigen::Vector2d b = forth.back() + len * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        if (truth_.tileAt(b) && discClearOfWalls(truth_, b, d.radius) &&
            sweepClearOfWalls(truth_, forth.back(), b, d.radius))
        {
          forth.push_back(b);
          length += len;
          found = true;
        }
      }
      if (!found)
        break;  // boxed in: it walks what it has
    }
    d.waypoints = forth;
    for (std::size_t k = forth.size() >= 2 ? forth.size() - 2 : 0; k >= 1 && k < forth.size(); --k)
      d.waypoints.push_back(forth[k]);
    return d;
  }

  Furniture box(const YAML::Node& n, const std::string& entry) const
  {
    Furniture f;
    f.min = point(required(n, "min", entry), entry, "min");
    f.max = point(required(n, "max", entry), entry, "max");
    if (!(f.max.x() > f.min.x()) || !(f.max.y() > f.min.y()))
      fail(entry, "max", describe(f.max) + " must lie north-east of min " + describe(f.min));
    checkInMap(f.min, entry, "min");
    checkInMap(f.max, entry, "max");
    if (n["appear_at"])
      f.appear_at = number(n["appear_at"], entry, "appear_at");
    if (n["disappear_at"])
      f.disappear_at = number(n["disappear_at"], entry, "disappear_at");
    if (f.appear_at < 0.0)
      fail(entry, "appear_at", std::to_string(f.appear_at) + " s must not be negative");
    if (!(f.disappear_at > f.appear_at))
      fail(entry, "disappear_at",
           std::to_string(f.disappear_at) + " s must be after appear_at (" + std::to_string(f.appear_at) + " s)");
    return f;
  }

  Scenario parse(const YAML::Node& root) const
  {
    Scenario s;
    s.file = file_;
    if (!root.IsMap())
      fail("", "", "must be a YAML map with an 'obstacles' list");
    if (root["map"])
    {
      if (!root["map"].IsScalar())
        fail("", "map", "must be a path");
      s.map = resolve(root["map"].Scalar());
    }
    if (root["duration"])
    {
      s.duration = number(root["duration"], "", "duration");
      if (!(s.duration > 0.0) || s.duration > 1e6)
        fail("", "duration", "must be in (0, 1e6] s");
    }
    const YAML::Node list = root["obstacles"];
    if (!list)
      fail("", "obstacles", "missing");
    if (!list.IsSequence())
      fail("", "obstacles", "must be a list");
    for (std::size_t k = 0; k < list.size(); ++k)
    {
      const YAML::Node n = list[k];
      std::string entry = "obstacles[" + std::to_string(k) + "]";
      if (!n.IsMap())
        fail(entry, "", "must be a map");
      std::string name = entry;
      if (n["name"] && n["name"].IsScalar())
      {
        name = n["name"].Scalar();
        entry += " (" + name + ")";
      }
      const std::string type = n["type"] && n["type"].IsScalar() ? n["type"].Scalar() : "";
      if (type == "disc")
      {
        s.discs.push_back(disc(n, entry, s.duration));
        s.discs.back().name = name;
      }
      else if (type == "box")
      {
        s.furniture.push_back(box(n, entry));
        s.furniture.back().name = name;
      }
      else
        fail(entry, "type", type.empty() ? "missing (disc or box)" : "'" + type + "' is not disc or box");
    }
    return s;
  }

  std::string resolve(const std::string& path) const
  {
    const std::filesystem::path p(path);
    if (p.is_absolute())
      return path;
    return (std::filesystem::path(file_).parent_path() / p).lexically_normal().string();
  }

private:
  std::string file_;
  const GroundTruth& truth_;
};

}  // namespace

double MovingDisc::loopLength() const
{
  double l = 0.0;
  for (std::size_t k = 0; waypoints.size() > 1 && k < waypoints.size(); ++k)
    l += (waypoints[(k + 1) % waypoints.size()] - waypoints[k]).norm();
  return l;
}

Eigen::Vector2d MovingDisc::position(double t) const
{
  if (waypoints.empty())
    return { 0, 0 };
  if (waypoints.size() < 2 || !(speed > 0.0) || !(t > start_time) || !(loopLength() > 0.0))
    return waypoints.front();
  return positionAlong((t - start_time) * speed);
}

Eigen::Vector2d MovingDisc::positionAlong(double along) const
{
  if (waypoints.empty())
    return { 0, 0 };
  const double loop = loopLength();
  if (waypoints.size() < 2 || !(loop > 0.0) || !std::isfinite(along))
    return waypoints.front();
  double s = std::fmod(along, loop);
  if (s < 0.0)
    s += loop;
  for (std::size_t k = 0; k < waypoints.size(); ++k)
  {
    const Eigen::Vector2d& a = waypoints[k];
    const Eigen::Vector2d& b = waypoints[(k + 1) % waypoints.size()];
    const double len = (b - a).norm();
    if (s <= len && len > 0.0)
      return a + (b - a) * (s / len);
    s -= len;
  }
  return waypoints.front();
}

ObstacleSnapshot Scenario::snapshot(double t) const
{
  ObstacleSnapshot s;
  s.time = t;
  for (std::size_t k = 0; k < discs.size(); ++k)
    s.discs.push_back({ discs[k].position(t), discs[k].radius, static_cast<int>(k) });
  for (std::size_t k = 0; k < furniture.size(); ++k)
    if (furniture[k].present(t))
      s.boxes.push_back({ furniture[k].min, furniture[k].max, static_cast<int>(k) });
  return s;
}

double ObstacleSnapshot::castRay(double x, double y, double angle, double max_range) const
{
  const Eigen::Vector2d o(x, y), d(std::cos(angle), std::sin(angle));
  double best = kInf;
  for (const Disc& c : discs)
  {
    const Eigen::Vector2d m = o - c.center;
    const double b = m.dot(d), cc = m.squaredNorm() - c.radius * c.radius;
    if (cc <= 0.0)
      return 0.0;
    const double disc = b * b - cc;
    if (b > 0.0 || disc < 0.0)
      continue;
    const double t = -b - std::sqrt(disc);
    best = std::min(best, t);
  }
  for (const Box& bx : boxes)
  {
    if (x >= bx.min.x() && x <= bx.max.x() && y >= bx.min.y() && y <= bx.max.y())
      return 0.0;
    double t0 = 0.0, t1 = kInf;
    bool hit = true;
    for (int a = 0; a < 2 && hit; ++a)
    {
      if (std::abs(d[a]) < 1e-15)
      {
        hit = o[a] >= bx.min[a] && o[a] <= bx.max[a];
        continue;
      }
      double ta = (bx.min[a] - o[a]) / d[a], tb = (bx.max[a] - o[a]) / d[a];
      if (ta > tb)
        std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (hit)
      best = std::min(best, t0);
  }
  return best <= max_range ? best : kInf;
}

bool ObstacleSnapshot::contains(const Eigen::Vector2d& p) const
{
  for (const Disc& c : discs)
    if ((p - c.center).squaredNorm() < c.radius * c.radius)
      return true;
  for (const Box& b : boxes)
    if (p.x() >= b.min.x() && p.x() <= b.max.x() && p.y() >= b.min.y() && p.y() <= b.max.y())
      return true;
  return false;
}

bool ObstacleSnapshot::overlapsDisc(const Eigen::Vector2d& c, double radius, double slack, int* which) const
{
  if (which)
    *which = 0;
  for (const Disc& d : discs)
    if ((c - d.center).norm() < d.radius + radius - slack)
    {
      if (which)
        *which = d.source + 1;
      return true;
    }
  for (const Box& b : boxes)
  {
    const Eigen::Vector2d q = c.cwiseMax(b.min).cwiseMin(b.max);
    if ((q - c).norm() < radius - slack)
    {
      if (which)
        *which = -(b.source + 1);
      return true;
    }
  }
  return false;
}

bool discClearOfWalls(const GroundTruth& truth, const Eigen::Vector2d& c, double radius)
{
  const double res = truth.metadata.resolution;
  const Eigen::Vector2d o = truth.metadata.origin.head<2>();
  const int w = truth.image.width, h = truth.image.height;
  const int c0 = static_cast<int>(std::floor((c.x() - radius - o.x()) / res));
  const int c1 = static_cast<int>(std::floor((c.x() + radius - o.x()) / res));
  const int r0 = static_cast<int>(std::floor((c.y() - radius - o.y()) / res));
  const int r1 = static_cast<int>(std::floor((c.y() + radius - o.y()) / res));
  for (int r = r0; r <= r1; ++r)
    for (int col = c0; col <= c1; ++col)
    {
      // The closest point of the pixel to the centre decides whether the disc touches it.
      const double px = std::clamp(c.x(), o.x() + col * res, o.x() + (col + 1) * res);
      const double py = std::clamp(c.y(), o.y() + r * res, o.y() + (r + 1) * res);
      if ((Eigen::Vector2d(px, py) - c).squaredNorm() >= radius * radius)
        continue;
      if (col < 0 || r < 0 || col >= w || r >= h || !truth.image.isFree(col, h - 1 - r))
        return false;
    }
  return true;
}

bool sweepClearOfWalls(const GroundTruth& truth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius)
{
  const double step = 0.5 * truth.metadata.resolution;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int k = 0; k <= n; ++k)
    if (!discClearOfWalls(truth, a + (b - a) * (static_cast<double>(k) / n), radius))
      return false;
  return true;
}

std::string scenarioMapPath(const std::string& path)
{
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    throw ScenarioError(path + ": cannot read the scenario: " + e.what());
  }
  if (!root.IsMap() || !root["map"])
    return "";
  if (!root["map"].IsScalar())
    throw ScenarioError(path + ": field 'map': must be a path");
  const std::filesystem::path p(root["map"].Scalar());
  return p.is_absolute() ? p.string() : (std::filesystem::path(path).parent_path() / p).lexically_normal().string();
}

Scenario loadScenario(const std::string& path, const GroundTruth& truth)
{
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    throw ScenarioError(path + ": cannot read the scenario: " + e.what());
  }
  return parseScenario(root, path, truth);
}

Scenario parseScenario(const YAML::Node& root, const std::string& file, const GroundTruth& truth)
{
  try
  {
    return Parser(file, truth).parse(root);
  }
  catch (const YAML::Exception& e)
  {
    throw ScenarioError(file + ": " + e.what());
  }
}

}  // namespace online_coverage
