// The area to cover: a polygon in the map frame; tiles whose centre lies outside it are never planned.
#pragma once

#include <online_coverage/core/coverage_model.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace online_coverage
{
/**
 * A simple polygon (Boost.Geometry), given by its vertices in either order, not closed (the last vertex
 * joins the first). A point on the boundary is inside. Like a mower's lawn boundary or a cleaning zone:
 * the coverage treats every tile whose centre lies outside as an obstacle, so the robot neither covers nor
 * crosses it.
 */
class CoverageArea
{
public:
  /// @param name  what the vertices came from (a parameter, a topic), for the error messages
  /// @throws std::invalid_argument naming `name` when there are fewer than 3 vertices, a vertex is not
  ///         finite, the area is zero, or the edges cross
  CoverageArea(const std::vector<Eigen::Vector2d>& vertices, const std::string& name);
  ~CoverageArea();
  CoverageArea(const CoverageArea&);
  CoverageArea& operator=(const CoverageArea&);

  /// Whether a map-frame point lies inside or on the boundary.
  bool contains(const Eigen::Vector2d& p) const;
  /// Area [m^2].
  double area() const;
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }

  /**
   * Makes every tile of the model whose centre lies outside an obstacle, unless it is covered already
   * (covered stays covered). @return the tiles that changed.
   */
  std::size_t apply(CoverageModel& model) const;

private:
  struct Impl;
  std::vector<Eigen::Vector2d> vertices_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace online_coverage
