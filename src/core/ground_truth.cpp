// The ground truth's own operations (map_io.h): a point's tile, and a ground truth built from a tile pattern.
#include <online_coverage/core/limits.h>
#include <online_coverage/core/map_io.h>

#include <cmath>

namespace online_coverage
{
std::optional<Tile> GroundTruth::tileAt(const Eigen::Vector2d& p) const
{
  if (!(tile_size > 0.0))
    return std::nullopt;
  const auto i = floorToInt((p.x() - origin.x()) / tile_size, 0, cols - 1);
  const auto j = floorToInt((p.y() - origin.y()) / tile_size, 0, rows - 1);
  if (!i || !j)
    return std::nullopt;
  return Tile{ *i, *j };
}

GroundTruth groundTruthFromTiles(int cols, int rows, std::vector<std::uint8_t> free, double tile_size,
                                 const Eigen::Vector2d& origin)
{
  if (cols <= 0 || rows <= 0 || free.size() != static_cast<std::size_t>(cols) * rows)
    throw MapLoadError("tile pattern: size does not match " + std::to_string(cols) + " x " + std::to_string(rows));
  if (!(tile_size > 0.0) || !std::isfinite(tile_size) || !origin.allFinite())
    throw MapLoadError("tile pattern: tile size " + std::to_string(tile_size) +
                       " m and origin must be finite, the size positive");
  GroundTruth gt;
  gt.cols = cols;
  gt.rows = rows;
  gt.tile_size = tile_size;
  gt.origin = origin;
  gt.free = std::move(free);
  gt.metadata.yaml_path = "<generated>";
  gt.metadata.resolution = tile_size;
  gt.metadata.origin = Eigen::Vector3d(origin.x(), origin.y(), 0.0);
  // One pixel per tile, so that pixel-level consumers see the same world.
  gt.image.width = cols;
  gt.image.height = rows;
  gt.image.cells.resize(gt.free.size());
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      gt.image.cells[static_cast<std::size_t>(rows - 1 - j) * cols + i] =
          gt.free[static_cast<std::size_t>(j) * cols + i] ? 0 : 100;
  return gt;
}

}  // namespace online_coverage
