// The voxels a ray of a planar scan passes, without a KeyRay: the same keys octomap::OcTree::computeRayKeys
// gives, handed to a visitor as they are found.
#pragma once

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace online_coverage
{
namespace mapping
{
namespace planar_ray_detail
{
/// The DDA's start along x and y, set up as computeRayKeys does it (with its float and double arithmetic): the
/// step of each axis (0 when the ray runs along the other), the time of its first border crossing (the largest
/// double for an axis without steps, so that it is never chosen) and the time between two crossings, and the
/// ray's length, where the walk ends.
struct Start
{
  int step[2];
  double t_first[2], t_delta[2];
  double limit;
};

inline Start start(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
                   const octomap::OcTreeKey& key)
{
  Start s{};
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  for (int i = 0; i < 2; ++i)
  {
    s.step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (s.step[i] != 0)
    {
      double border = tree.keyToCoord(key[i]);  // the voxel's centre, then its border in the ray's direction
      border += static_cast<float>(s.step[i] * resolution * 0.5);
      s.t_first[i] = (border - origin(i)) / direction(i);
      s.t_delta[i] = resolution / std::fabs(direction(i));
    }
    else
    {
      s.t_first[i] = std::numeric_limits<double>::max();
      s.t_delta[i] = 0.0;  // (never added: the axis is never chosen)
    }
  }
  s.limit = length;
  return s;
}
}  // namespace planar_ray_detail

/**
 * Calls visit(key) for every key octomap::OcTreeBaseImpl::computeRayKeys(origin, end) would put in its KeyRay,
 * in the same order, when the ray lies in one z plane (origin.z() == end.z(): every beam of a planar laser).
 *
 * It is the same traversal (Amanatides and Woo's DDA, as OctoMap does it), with the same float and double
 * arithmetic and the same tie rule, restricted to x and y: the z step of such a ray is 0, so OctoMap never
 * chooses z. Written out here because the mapping's cost is mostly this walk (perf on a laser run: 26 % in
 * computeRayKeys, and a second pass over the KeyRay to de-duplicate its keys); the visitor de-duplicates while
 * walking. test_planar_ray checks the keys against computeRayKeys on many rays, axis-parallel, diagonal, on
 * voxel borders and in all quadrants.
 *
 * @return false (nothing visited) when the ray is not planar or an end point lies outside the tree's key range:
 *         then call computeRayKeys, which handles (and warns about) those cases
 */
template <typename Visit>
bool forEachPlanarRayKey(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
                         Visit&& visit)
{
  if (origin.z() != end.z())
    return false;
  octomap::OcTreeKey key, key_end;
  if (!tree.coordToKeyChecked(origin, key) || !tree.coordToKeyChecked(end, key_end))
    return false;
  if (key == key_end)
    return true;  // one voxel: OctoMap's ray is empty
  visit(key);
  const planar_ray_detail::Start start = planar_ray_detail::start(tree, origin, end, key);
  // The walk in scalars (not indexed by the axis, which kept them in memory): a tie goes to y, as in OctoMap,
  // whose z is never smaller here.
  double t_x = start.t_first[0], t_y = start.t_first[1];
  const double d_x = start.t_delta[0], d_y = start.t_delta[1], limit = start.limit;
  const int s_x = start.step[0], s_y = start.step[1];
  int k_x = key[0], k_y = key[1];
  const int e_x = key_end[0], e_y = key_end[1];
  while (true)
  {
    if (t_x < t_y)
    {
      k_x = static_cast<octomap::key_type>(k_x + s_x);
      t_x += d_x;
    }
    else
    {
      k_y = static_cast<octomap::key_type>(k_y + s_y);
      t_y += d_y;
    }
    if ((k_x == e_x && k_y == e_y) || std::min(t_x, t_y) > limit)
      return true;
    key[0] = static_cast<octomap::key_type>(k_x);
    key[1] = static_cast<octomap::key_type>(k_y);
    visit(key);
  }
}

/// The crossing times of a ray's two axes (forEachPlanarRayKeySkipping's scratch, kept from ray to ray).
struct PlanarRayTimes
{
  std::vector<double> x, y;
};

/**
 * forEachPlanarRayKey with whole blocks of keys left out: calls visit(key) for every key of that walk (the keys
 * of computeRayKeys, in order) that lies outside the blocks skip() names, and crosses such a block in one step
 * instead of one per voxel. A block is the 2^BlockBits x 2^BlockBits keys of one z level whose x and y keys
 * agree above their low BlockBits bits; skip(key) is asked with a key of the block (any: the answer must hold
 * for all of them), once each time the walk enters a block.
 *
 * Exact, not an approximation of the walk: the DDA's x crossing times are the running sums t_x, t_x + d_x, ...
 * (and so for y), computed here by the same additions in the same order as the voxel walk, but first, as two
 * arrays (two independent chains of additions, with no branch between them). The walk is a merge of the two
 * arrays (an x step when the next x time is below the next y time, a tie to y), so the step that leaves a block
 * is found by comparing the crossing that would leave it along x with the one along y, and the steps of the
 * other axis before it by counting its times below that one.
 *
 * @return as forEachPlanarRayKey
 */
template <unsigned BlockBits, typename Skip, typename Visit>
bool forEachPlanarRayKeySkipping(const octomap::OcTree& tree, const octomap::point3d& origin,
                                 const octomap::point3d& end, PlanarRayTimes& times, Skip&& skip, Visit&& visit);

/// The same, with the end points' keys known (tree.coordToKeyChecked of origin and end, both true), and the ray
/// planar (origin.z() == end.z()).
template <unsigned BlockBits, typename Skip, typename Visit>
bool forEachPlanarRayKeySkipping(const octomap::OcTree& tree, const octomap::point3d& origin,
                                 const octomap::point3d& end, octomap::OcTreeKey key, const octomap::OcTreeKey& key_end,
                                 PlanarRayTimes& times, Skip&& skip, Visit&& visit);

template <unsigned BlockBits, typename Skip, typename Visit>
bool forEachPlanarRayKeySkipping(const octomap::OcTree& tree, const octomap::point3d& origin,
                                 const octomap::point3d& end, PlanarRayTimes& times, Skip&& skip, Visit&& visit)
{
  octomap::OcTreeKey key, key_end;
  if (origin.z() != end.z() || !tree.coordToKeyChecked(origin, key) || !tree.coordToKeyChecked(end, key_end))
    return false;
  return forEachPlanarRayKeySkipping<BlockBits>(tree, origin, end, key, key_end, times, skip, visit);
}

template <unsigned BlockBits, typename Skip, typename Visit>
bool forEachPlanarRayKeySkipping(const octomap::OcTree& tree, const octomap::point3d& origin,
                                 const octomap::point3d& end, octomap::OcTreeKey key, const octomap::OcTreeKey& key_end,
                                 PlanarRayTimes& times, Skip&& skip, Visit&& visit)
{
  if (key == key_end)
    return true;
  const planar_ray_detail::Start start = planar_ray_detail::start(tree, origin, end, key);
  const int* const step = start.step;
  const double* const t_first = start.t_first;
  const double* const t_delta = start.t_delta;
  const double limit = start.limit;
  // The crossing times of each axis, at least up to the first beyond the ray's length (the walk never takes a
  // step past it; a ray in the key range crosses at most 65536 borders of an axis), in one loop.
  std::size_t count[2];
  for (int a = 0; a < 2; ++a)
  {
    const double crossings = step[a] == 0 ? 0.0 : std::floor((limit - t_first[a]) / t_delta[a]);
    count[a] = crossings > 0.0 ? static_cast<std::size_t>(std::min(crossings, 65536.0)) + 3 : 3;  // a margin
  }
  const std::size_t longer = std::max(count[0], count[1]);
  if (times.x.size() < longer)
  {
    times.x.resize(longer);
    times.y.resize(longer);
  }
  double* const xs = times.x.data();
  double* const ys = times.y.data();
  double t_x = t_first[0], t_y = t_first[1];
  for (std::size_t n = 0; n < longer; ++n)
  {
    xs[n] = t_x;
    ys[n] = t_y;
    t_x += t_delta[0];
    t_y += t_delta[1];
  }
  if (xs[count[0] - 1] <= limit || ys[count[1] - 1] <= limit)  // not seen: the margin covers the rounding
    return forEachPlanarRayKey(tree, origin, end, [&](const octomap::OcTreeKey& k) {
      if (!skip(k))
        visit(k);
    });
  constexpr double kBeyond = std::numeric_limits<double>::infinity();
  constexpr int kBlock = 1 << BlockBits;
  const int s_x = step[0], s_y = step[1];
  int k_x = key[0], k_y = key[1];
  const int e_x = key_end[0], e_y = key_end[1];
  std::size_t i = 0, j = 0;  // the next crossing of each axis
  // The block of the current voxel: whether it is skipped, and whether the walk may end in it (the end key's).
  int b_x = k_x >> BlockBits, b_y = k_y >> BlockBits;
  bool skipped = skip(key);
  bool holds_end = (e_x >> BlockBits) == b_x && (e_y >> BlockBits) == b_y;
  if (!skipped)
    visit(key);
  while (true)
  {
    if (skipped && !holds_end)
    {
      // Across the block in one step: the crossings of each axis that leave it, the earlier one taken (a tie to
      // y), and the other axis' crossings before it.
      const std::size_t i_out =
          s_x == 0 ? count[0]
                   : i + static_cast<std::size_t>(s_x > 0 ? (b_x + 1) * kBlock - k_x : k_x - b_x * kBlock + 1) - 1;
      const std::size_t j_out =
          s_y == 0 ? count[1]
                   : j + static_cast<std::size_t>(s_y > 0 ? (b_y + 1) * kBlock - k_y : k_y - b_y * kBlock + 1) - 1;
      const double t_x = i_out < count[0] ? xs[i_out] : kBeyond, t_y = j_out < count[1] ? ys[j_out] : kBeyond;
      if (std::min(t_x, t_y) > limit)
        return true;  // the walk ends in this block, whose keys are skipped
      if (t_x < t_y)
      {
        k_x += s_x * static_cast<int>(i_out - i + 1);
        i = i_out + 1;
        for (; ys[j] <= t_x; ++j)  // (the times end above the limit, so this stops)
          k_y += s_y;
      }
      else
      {
        k_y += s_y * static_cast<int>(j_out - j + 1);
        j = j_out + 1;
        for (; xs[i] < t_y; ++i)
          k_x += s_x;
      }
    }
    else if (xs[i] < ys[j])
    {
      k_x += s_x;
      ++i;
    }
    else
    {
      k_y += s_y;
      ++j;
    }
    if ((k_x == e_x && k_y == e_y) || std::min(xs[i], ys[j]) > limit)
      return true;
    key[0] = static_cast<octomap::key_type>(k_x);
    key[1] = static_cast<octomap::key_type>(k_y);
    if ((k_x >> BlockBits) != b_x || (k_y >> BlockBits) != b_y)
    {
      b_x = k_x >> BlockBits;
      b_y = k_y >> BlockBits;
      skipped = skip(key);
      holds_end = (e_x >> BlockBits) == b_x && (e_y >> BlockBits) == b_y;
    }
    if (!skipped)
      visit(key);
  }
}

}  // namespace mapping
}  // namespace online_coverage
