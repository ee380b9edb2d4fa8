// The voxels a ray of a planar scan passes, without a KeyRay: the same keys octomap::OcTree::computeRayKeys
// gives, handed to a visitor as they are found.
#pragma once

#include <octomap/OcTree.h>

#include <cmath>
#include <limits>

namespace online_coverage
{
namespace mapping
{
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
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  int step[2];
  double t_max[2], t_delta[2];
  for (int i = 0; i < 2; ++i)
  {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0)
    {
      double border = tree.keyToCoord(key[i]);  // the voxel's centre, then its border in the ray's direction
      border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    }
    else
    {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The walk in scalars (not indexed by the axis, which kept them in memory): a tie goes to y, as in OctoMap,
  // whose z is never smaller here.
  double t_x = t_max[0], t_y = t_max[1];
  const double d_x = t_delta[0], d_y = t_delta[1], limit = length;
  const int s_x = step[0], s_y = step[1];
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

}  // namespace mapping
}  // namespace online_coverage
