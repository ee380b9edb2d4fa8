// What the mapping needs of OctoMap that OctoMap keeps protected: an update without updateNode's early-abort
// search, and its map of changed keys. Reached through pointers to members formed in a derived class, which C++
// allows for any object of the base; nothing here adds state to the tree or changes what it holds.
#pragma once

#include <octomap/OcTree.h>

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
 * OcTree::updateNode(key, log_odds) without its early abort. updateNode first searches the voxel from the root to
 * return at once when it already sits at the bound the update points to, then descends again to update it.
 * OnlineMap::updateTree() asks its ClampIndex that question instead, so for the voxels it still updates the first
 * descent is wasted. The rest is updateNode's own path (updateNodeRecurs). Even for a voxel at its bound the
 * result is the same tree: the update is clamped back to the bound, a pruned parent expanded for it is pruned
 * again, and no change is recorded.
 */
inline octomap::OcTreeNode* updateUnsearched(octomap::OcTree& tree, const octomap::OcTreeKey& key, float log_odds)
{
  if (!tree.getRoot())
    return tree.updateNode(key, log_odds, /*lazy_eval=*/false);  // it creates the root
  return (tree.*Access::kRecurse)(tree.getRoot(), false, key, 0, log_odds, /*lazy_eval=*/false);
}

/// The tree's changed keys (change detection), to read and reset.
inline octomap::KeyBoolMap& changedKeys(octomap::OcTree& tree) { return tree.*Access::kChangedKeys; }

}  // namespace octree_access
}  // namespace mapping
}  // namespace online_coverage
