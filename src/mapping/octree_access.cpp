// octree_access::updateAncestors: OctoMap's non-lazy way back up after many lazy voxel updates, each ancestor once.
#include "octree_access.h"

#include <algorithm>
#include <cstdint>

namespace online_coverage
{
namespace mapping
{
namespace octree_access
{
namespace
{
// A key's path from the root: at tree depth d the child index is octomap::computeChildIdx(key, 15 - d), the bits
// 15 - d of x, y and z (x lowest). Interleaving the keys' bits so gives a code whose base-8 digits, most
// significant first, are that path, so the keys of one subtree are contiguous once the codes are sorted.
std::uint64_t spread(std::uint64_t v)  // bit b of v to bit 3 b
{
  v &= 0xffff;
  v = (v | (v << 16)) & 0x0000ff0000ffULL;
  v = (v | (v << 8)) & 0x00f00f00f00fULL;
  v = (v | (v << 4)) & 0x0c30c30c30c3ULL;
  v = (v | (v << 2)) & 0x249249249249ULL;
  return v;
}

std::uint64_t pathCode(const octomap::OcTreeKey& k) { return spread(k[0]) | (spread(k[1]) << 1) | (spread(k[2]) << 2); }

unsigned childAt(std::uint64_t code, int bit) { return static_cast<unsigned>((code >> (3 * bit)) & 7u); }

// The node whose children are chosen by the keys' bit `bit`, and the codes [begin, end) below it: its children
// first, then the node itself, as updateNodeRecurs does after its recursive call.
void settle(octomap::OcTree& tree, octomap::OcTreeNode* node, int bit, const std::uint64_t* begin,
            const std::uint64_t* end)
{
  if (bit < 0)
    return;  // a voxel
  for (const std::uint64_t* p = begin; p != end;)
  {
    const unsigned child = childAt(*p, bit);
    const std::uint64_t* q = p;
    while (q != end && childAt(*q, bit) == child)
      ++q;
    if (tree.nodeChildExists(node, child))  // (it does: a lazy update creates or expands the path, never prunes)
      settle(tree, tree.getNodeChild(node, child), bit - 1, p, q);
    p = q;
  }
  if (!tree.pruneNode(node))
    node->updateOccupancyChildren();
}

}  // namespace

void updateAncestors(octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& keys)
{
  if (keys.empty() || !tree.getRoot())
    return;
  std::vector<std::uint64_t> codes;
  codes.reserve(keys.size());
  for (const octomap::OcTreeKey& k : keys)
    codes.push_back(pathCode(k));
  std::sort(codes.begin(), codes.end());
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  settle(tree, tree.getRoot(), static_cast<int>(tree.getTreeDepth()) - 1, codes.data(), codes.data() + codes.size());
}

}  // namespace octree_access
}  // namespace mapping
}  // namespace online_coverage
