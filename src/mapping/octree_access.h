// What the mapping needs of OctoMap that OctoMap keeps protected: an update without updateNode's early-abort
// search, its way back up for many updates at once, and its map of changed keys. Reached through pointers to members
// formed in a derived class, which C++ allows for any object of the base; nothing here adds state to the tree or
// changes what it holds.
#pragma once

#include <octomap/OcTree.h>

#include <vector>

namespace online_coverage
{
namespace mapping
{
namespace octree_access
{
struct Access : octomap::OcTree
{
  static constexpr auto kRecurse = &Access::updateNodeRecurs;
  static constexpr auto kChangedKeys = &Access::changed_keys;
};

/**
 * OcTree::updateNode(key, log_odds, lazy_eval = true) without its early abort. updateNode first searches the voxel
 * from the root to return at once when it already sits at the bound the update points to, then descends again to
 * update it. OnlineMap::updateTree() asks its ClampIndex that question instead, so for the voxels it still updates
 * the first descent is wasted. The rest is updateNode's own path (updateNodeRecurs): the voxel is updated,
 * expanding a pruned parent or creating nodes on the way, with the same change detection. Even for a voxel at its
 * bound the result is the same: the update is clamped back to the bound and no change is recorded.
 * With lazy evaluation the voxel's ancestors are neither pruned nor given their children's maximum: call
 * updateAncestors() with the keys so updated before the tree is read above the voxel level.
 */
inline octomap::OcTreeNode* updateLazy(octomap::OcTree& tree, const octomap::OcTreeKey& key, float log_odds)
{
  if (!tree.getRoot())
    return tree.updateNode(key, log_odds, /*lazy_eval=*/true);  // it creates the root
  return (tree.*Access::kRecurse)(tree.getRoot(), false, key, 0, log_odds, /*lazy_eval=*/true);
}

/**
 * What updateNode(..., lazy_eval = false) does on its way back up, for many updates at once: every ancestor of the
 * given keys, deepest first, is pruned when its 8 children are equal leaves, else given its children's maximum
 * (OcTreeNode::updateOccupancyChildren). Each ancestor is visited once, however many keys lie below it, instead of
 * once per key (OctoMap's updateInnerOccupancy instead visits the whole tree).
 *
 * The tree is then the one the same updates would have made one by one without lazy evaluation: an ancestor's
 * state after the last update below it depends only on its children's states, and a parent pruned by one update
 * and expanded again by a later one gets back the same children (the pruned value is theirs), so neither the
 * voxels' values, nor which nodes are pruned, nor the change detection differ.
 *
 * @param keys the keys updated lazily, in any order, repeats allowed
 */
void updateAncestors(octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& keys);

/// The tree's changed keys (change detection), to read and reset.
inline octomap::KeyBoolMap& changedKeys(octomap::OcTree& tree) { return tree.*Access::kChangedKeys; }

}  // namespace octree_access
}  // namespace mapping
}  // namespace online_coverage
