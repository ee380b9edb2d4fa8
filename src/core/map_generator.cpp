#include <online_coverage/core/map_generator.h>

#include <online_coverage/core/limits.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

namespace online_coverage
{
GroundTruth generateRooms(int cols, int rows, std::uint32_t seed, int room_side, double tile_size)
{
  if (cols < 8 || rows < 8 || room_side < 6)
    throw MapLoadError("generated rooms: " + std::to_string(cols) + " x " + std::to_string(rows) +
                       " tiles with rooms of " + std::to_string(room_side) + " is too small");
  const std::uint64_t tiles = static_cast<std::uint64_t>(cols) * static_cast<std::uint64_t>(rows);
  if (tiles > loadLimits().max_tiles)
    throw MapLoadError("generated rooms: " + std::to_string(cols) + " x " + std::to_string(rows) +
                       " tiles is more than the limit of " + std::to_string(loadLimits().max_tiles));
  if (!(tile_size > 0.0) || !std::isfinite(tile_size))
    throw MapLoadError("generated rooms: tile size " + std::to_string(tile_size) + " m must be positive");
  std::mt19937 rng(seed);
  auto uniform = [&](int lo, int hi) {  // inclusive, from raw draws so that it is the same everywhere
    return lo + static_cast<int>(rng() % static_cast<std::uint32_t>(hi - lo + 1));
  };
  std::vector<std::uint8_t> free(static_cast<std::size_t>(cols) * rows, 1);
  auto set = [&](int i, int j, std::uint8_t v) {
    if (i >= 0 && j >= 0 && i < cols && j < rows)
      free[static_cast<std::size_t>(j) * cols + i] = v;
  };
  // Outer walls and the inner wall lines.
  for (int i = 0; i < cols; ++i)
    for (int j = 0; j < rows; ++j)
      if (i == 0 || j == 0 || i == cols - 1 || j == rows - 1 || i % room_side == 0 || j % room_side == 0)
        set(i, j, 0);
  // Doorways: one in every wall segment between two rooms.
  for (int x0 = 0; x0 + 1 < cols - 1; x0 += room_side)
    for (int y0 = 0; y0 + 1 < rows - 1; y0 += room_side)
    {
      const int x1 = std::min(x0 + room_side, cols - 1), y1 = std::min(y0 + room_side, rows - 1);
      // A doorway of 2-4 tiles, narrower where the wall is short (the last row and column of rooms).
      auto doorway = [&](int from, int to, auto open) {  // the wall's inner tiles from..to, inclusive
        const int len = to - from + 1;
        if (len < 1)
          return;
        const int w = std::min(uniform(2, 4), std::max(1, len - 2));
        const int margin = len >= w + 2 ? 1 : 0;
        const int d = uniform(from + margin, to - margin - w + 1);
        for (int k = 0; k < w; ++k)
          open(d + k);
      };
      if (x1 < cols - 1)  // east wall of this room
        doorway(y0 + 1, y1 - 1, [&](int y) { set(x1, y, 1); });
      if (y1 < rows - 1)  // north wall
        doorway(x0 + 1, x1 - 1, [&](int x) { set(x, y1, 1); });
      // Furniture: a few rectangles, one tile away from the walls.
      const int pieces = uniform(0, 4);
      for (int p = 0; p < pieces; ++p)
      {
        const int fw = uniform(1, 4), fh = uniform(1, 4);
        if (x1 - x0 - 4 - fw < 1 || y1 - y0 - 4 - fh < 1)
          continue;
        const int fx = uniform(x0 + 3, x1 - 2 - fw), fy = uniform(y0 + 3, y1 - 2 - fh);
        for (int a = 0; a < fw; ++a)
          for (int b = 0; b < fh; ++b)
            set(fx + a, fy + b, 0);
      }
    }
  GroundTruth gt = groundTruthFromTiles(cols, rows, std::move(free), tile_size);
  gt.metadata.yaml_path =
      "generated:rooms:" + std::to_string(cols) + "x" + std::to_string(rows) + ":" + std::to_string(seed);
  return gt;
}

GroundTruth generateFromSpec(const std::string& spec, double tile_size)
{
  int cols = 0, rows = 0;
  unsigned seed = 1;
  char sep = 0;
  const std::string bad = "'" + spec + "' is not rooms:COLSxROWS[:SEED]";
  if (spec.rfind("rooms:", 0) != 0)
    throw MapLoadError(bad);
  std::istringstream in(spec.substr(6));
  in >> cols >> sep >> rows;
  if (!in || sep != 'x' || cols <= 0 || rows <= 0)
    throw MapLoadError(bad);
  if (in.peek() == ':')
  {
    in.get();
    in >> seed;
    if (!in)
      throw MapLoadError(bad);
  }
  if (in.peek() != std::char_traits<char>::eof())
    throw MapLoadError(bad);
  try
  {
    return generateRooms(cols, rows, seed, 24, tile_size);
  }
  catch (const MapLoadError& e)
  {
    throw MapLoadError("'" + spec + "': " + e.what());
  }
}

}  // namespace online_coverage
