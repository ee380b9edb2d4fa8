#include <online_coverage/core/coverage_area.h>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;

struct CoverageArea::Impl
{
  BgPolygon polygon;
};

CoverageArea::CoverageArea(const std::vector<Eigen::Vector2d>& vertices, const std::string& name)
  : vertices_(vertices), impl_(std::make_unique<Impl>())
{
  if (vertices.size() < 3)
    throw std::invalid_argument(name + ": a coverage polygon needs at least 3 vertices, not " +
                                std::to_string(vertices.size()));
  for (std::size_t k = 0; k < vertices.size(); ++k)
    if (!vertices[k].allFinite())
      throw std::invalid_argument(name + ": vertex " + std::to_string(k) + " is not finite");
  for (const Eigen::Vector2d& v : vertices)
    bg::append(impl_->polygon.outer(), BgPoint(v.x(), v.y()));
  bg::correct(impl_->polygon);  // closes the ring and orients it
  // Collinear vertices: every vertex on the line through the first and the farthest from it.
  std::size_t far = 0;
  for (std::size_t k = 1; k < vertices.size(); ++k)
    if ((vertices[k] - vertices[0]).norm() > (vertices[far] - vertices[0]).norm())
      far = k;
  const Eigen::Vector2d d = vertices[far] - vertices[0];
  bool collinear = true;
  for (const Eigen::Vector2d& v : vertices)
  {
    const Eigen::Vector2d e = v - vertices[0];
    collinear = collinear && std::abs(d.x() * e.y() - d.y() * e.x()) <= 1e-12 * std::max(1.0, d.squaredNorm());
  }
  if (collinear)
    throw std::invalid_argument(name + ": the coverage polygon has no area (its vertices lie on a line)");
  std::string why;
  if (bg::intersects(impl_->polygon) || !bg::is_valid(impl_->polygon, why))
    throw std::invalid_argument(name + ": the coverage polygon is not simple (its edges cross or touch" +
                                (why.empty() || why == "Geometry is valid" ? std::string() : ": " + why) + ")");
}

CoverageArea::~CoverageArea() = default;

CoverageArea::CoverageArea(const CoverageArea& other)
  : vertices_(other.vertices_), impl_(std::make_unique<Impl>(*other.impl_))
{}

CoverageArea& CoverageArea::operator=(const CoverageArea& other)
{
  if (this != &other)
  {
    vertices_ = other.vertices_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}

bool CoverageArea::contains(const Eigen::Vector2d& p) const
{
  return p.allFinite() && bg::covered_by(BgPoint(p.x(), p.y()), impl_->polygon);
}

double CoverageArea::area() const { return std::abs(bg::area(impl_->polygon)); }

std::size_t CoverageArea::apply(CoverageModel& model) const
{
  std::size_t changed = 0;
  for (std::size_t k = 0; k < model.size(); ++k)
  {
    const Tile t = model.tileAt(static_cast<int>(k));
    if (model.state(t) == TileState::kObstacle || model.state(t) == TileState::kCovered)
      continue;
    if (!contains(model.tileCenter(t)))
      changed += model.observe(t, Observation::kObstacle) ? 1 : 0;
  }
  return changed;
}

}  // namespace online_coverage
