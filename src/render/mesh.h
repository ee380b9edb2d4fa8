// The geometry of a snapshot's layers (private to the render library): a triangle list with a colour per vertex,
// built on the CPU and drawn by one call, and the boxes that label placement works with. Image pixels, y down.
#pragma once

#include <online_coverage/render/snapshot.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace online_coverage
{
namespace render
{
constexpr double kPi = 3.14159265358979323846;

struct Rgba
{
  std::uint8_t r, g, b, a;
};
constexpr Rgba rgba(const Rgb& c, std::uint8_t a = 255) { return { c.r, c.g, c.b, a }; }

using Vec = Eigen::Vector2d;

/// One layer: a triangle list with a colour per vertex, drawn by one call.
struct Mesh
{
  std::vector<float> xy;
  std::vector<std::uint8_t> colour;

  void vertex(const Vec& p, const Rgba& c)
  {
    xy.push_back(static_cast<float>(p.x()));
    xy.push_back(static_cast<float>(p.y()));
    colour.insert(colour.end(), { c.r, c.g, c.b, c.a });
  }
  void triangle(const Vec& a, const Vec& b, const Vec& c, const Rgba& col)
  {
    vertex(a, col);
    vertex(b, col);
    vertex(c, col);
  }
  void quad(const Vec& a, const Vec& b, const Vec& c, const Vec& d, const Rgba& col)
  {
    triangle(a, b, c, col);
    triangle(a, c, d, col);
  }
  void rect(double x0, double y0, double x1, double y1, const Rgba& col)
  {
    quad({ x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 }, col);
  }
  /// A square ring: outer half side h, thickness t.
  void squareRing(const Vec& c, double h, double t, const Rgba& col)
  {
    rect(c.x() - h, c.y() - h, c.x() + h, c.y() - h + t, col);
    rect(c.x() - h, c.y() + h - t, c.x() + h, c.y() + h, col);
    rect(c.x() - h, c.y() - h + t, c.x() - h + t, c.y() + h - t, col);
    rect(c.x() + h - t, c.y() - h + t, c.x() + h, c.y() + h - t, col);
  }
  void disc(const Vec& c, double r, const Rgba& col, int segments)
  {
    for (int k = 0; k < segments; ++k)
    {
      const double a0 = 2 * kPi * k / segments, a1 = 2 * kPi * (k + 1) / segments;
      triangle(c, c + r * Vec(std::cos(a0), std::sin(a0)), c + r * Vec(std::cos(a1), std::sin(a1)), col);
    }
  }
  /// A segment of a width; `extend` lengthens it at both ends (half the width gives square caps).
  void segment(const Vec& a, const Vec& b, double width, double extend, const Rgba& col)
  {
    Vec d = b - a;
    const double len = d.norm();
    if (len <= 0.0)
      return;
    d /= len;
    const Vec n(-d.y() * width / 2, d.x() * width / 2);
    const Vec a2 = a - d * extend, b2 = b + d * extend;
    quad(a2 + n, b2 + n, b2 - n, a2 - n, col);
  }
  bool empty() const { return xy.empty(); }
};

inline int discSegments(double r_px, int ss) { return std::clamp(static_cast<int>(std::ceil(r_px * ss * 1.2)), 8, 48); }

/// The polyline of a region or backtrack. Square caps fill the right-angle turns of lanes exactly; round joins
/// (discs at the vertices) the arbitrary angles of backtracking paths.
inline void polyline(Mesh& mesh, const std::vector<Vec>& pts, double width, bool round, const Rgba& col, int ss)
{
  for (std::size_t k = 1; k < pts.size(); ++k)
    mesh.segment(pts[k - 1], pts[k], width, round ? 0.0 : width / 2, col);
  if (round && width * ss >= 2.0)
    for (const Vec& p : pts)
      mesh.disc(p, width / 2, col, discSegments(width / 2, ss));
}

/// An axis-aligned box [px].
struct Box
{
  double x0, y0, x1, y1;
  double overlap(const Box& o) const
  {
    const double w = std::min(x1, o.x1) - std::max(x0, o.x0);
    const double h = std::min(y1, o.y1) - std::max(y0, o.y0);
    return w > 0 && h > 0 ? w * h : 0.0;
  }
};

}  // namespace render
}  // namespace online_coverage
