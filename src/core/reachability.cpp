#include <online_coverage/core/reachability.h>

#include <limits>

namespace online_coverage
{
std::vector<std::uint8_t> reachableFrom(const GroundTruth& gt, const Tile& start)
{
  std::vector<std::uint8_t> seen(gt.free.size(), 0);
  if (!gt.isFree(start))
    return seen;
  std::vector<Tile> stack{ start };
  seen[static_cast<std::size_t>(start.j) * gt.cols + start.i] = 1;
  while (!stack.empty())
  {
    const Tile t = stack.back();
    stack.pop_back();
    for (const Tile& d : kBoustrophedonOrder)
    {
      const Tile n = t + d;
      if (!gt.isFree(n))
        continue;
      auto& s = seen[static_cast<std::size_t>(n.j) * gt.cols + n.i];
      if (!s)
      {
        s = 1;
        stack.push_back(n);
      }
    }
  }
  return seen;
}

Tile defaultStart(const GroundTruth& gt)
{
  std::vector<int> label(gt.free.size(), -1);
  int best_label = -1;
  std::size_t best_size = 0;
  int next = 0;
  for (int j = 0; j < gt.rows; ++j)
    for (int i = 0; i < gt.cols; ++i)
    {
      const std::size_t k = static_cast<std::size_t>(j) * gt.cols + i;
      if (!gt.free[k] || label[k] >= 0)
        continue;
      // Label the component by a flood fill from (i, j).
      std::vector<Tile> stack{ { i, j } };
      label[k] = next;
      std::size_t size = 0;
      while (!stack.empty())
      {
        const Tile t = stack.back();
        stack.pop_back();
        ++size;
        for (const Tile& d : kBoustrophedonOrder)
        {
          const Tile n = t + d;
          if (!gt.isFree(n))
            continue;
          int& l = label[static_cast<std::size_t>(n.j) * gt.cols + n.i];
          if (l < 0)
          {
            l = next;
            stack.push_back(n);
          }
        }
      }
      if (size > best_size)
      {
        best_size = size;
        best_label = next;
      }
      ++next;
    }
  if (best_label < 0)
    throw MapLoadError(gt.metadata.yaml_path + ": the map has no free tile");
  // Nearest to the grid centre, in doubled units so that everything stays integral.
  Tile best{ -1, -1 };
  long long best_d = std::numeric_limits<long long>::max();
  for (int j = 0; j < gt.rows; ++j)
    for (int i = 0; i < gt.cols; ++i)
    {
      if (label[static_cast<std::size_t>(j) * gt.cols + i] != best_label)
        continue;
      const long long dx = 2LL * i + 1 - gt.cols;
      const long long dy = 2LL * j + 1 - gt.rows;
      const long long d = dx * dx + dy * dy;
      if (d < best_d)
      {
        best_d = d;
        best = { i, j };
      }
    }
  return best;
}

}  // namespace online_coverage
