#include <online_coverage/core/ascii_map.h>

namespace online_coverage
{
GroundTruth groundTruthFromAscii(const std::vector<std::string>& rows, double tile_size)
{
  if (rows.empty() || rows.front().empty())
    throw MapLoadError("ASCII map is empty");
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows.front().size());
  std::vector<std::uint8_t> free(static_cast<std::size_t>(w) * h, 0);
  for (int r = 0; r < h; ++r)
  {
    if (static_cast<int>(rows[r].size()) != w)
      throw MapLoadError("ASCII map: row " + std::to_string(r) + " has a different width");
    for (int c = 0; c < w; ++c)
      free[static_cast<std::size_t>(h - 1 - r) * w + c] = rows[r][c] != '#';
  }
  return groundTruthFromTiles(w, h, std::move(free), tile_size);
}

Tile findMark(const std::vector<std::string>& rows, char mark)
{
  const int h = static_cast<int>(rows.size());
  for (int r = 0; r < h; ++r)
  {
    const auto c = rows[r].find(mark);
    if (c != std::string::npos)
      return { static_cast<int>(c), h - 1 - r };
  }
  throw MapLoadError(std::string("ASCII map has no mark '") + mark + "'");
}

}  // namespace online_coverage
