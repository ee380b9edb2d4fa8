// OctoMap files: reading .bt/.ot safely, and slicing an OctoMap into a ground-truth tile map.
#pragma once

#include <online_coverage/core/map_io.h>

#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace online_coverage
{
namespace mapping
{
/**
 * Reads an octomap::OcTree from a binary (.bt, "# Octomap OcTree binary file") or full (.ot,
 * "# Octomap OcTree file", id OcTree) OctoMap file. The header is parsed by OctoMap's own header reader,
 * so that the data checked is the data OctoMap reads; then the whole node stream is checked before OctoMap
 * parses it (the nesting may not pass the tree depth, the data may not end early, the node count must match
 * the header and stay within LoadLimits::max_octree_nodes, the resolution within [1e-4, 1e3] m), so a
 * truncated, foreign or hostile file is an error, never a crash.
 * @throws MapLoadError naming the file and what is wrong
 */
std::unique_ptr<octomap::OcTree> readOcTree(const std::string& path);

/// Whether a path names an OctoMap file by its extension (.bt or .ot, any case).
bool isOctomapPath(const std::string& path);

/**
 * Slices an OcTree at a height band into an occupancy image at the tree's resolution: a pixel (one voxel
 * column) is occupied (100) when a voxel of the band [z_min, z_max] in it is occupied, free (0) when one is
 * free and none occupied, unknown (-1) otherwise. The image spans the tree's bounding box in x and y; its
 * origin is that box's lower-left corner, moved down (padding with unknown pixels) to a multiple of
 * `align` [m] when align > 0 and it is a whole number of voxels. `name` goes into the metadata's
 * yaml_path and image_path. @throws MapLoadError for an empty tree, an empty band, or a slice of more than
 * LoadLimits::max_pixels pixels (checked before allocating)
 */
void sliceOcTree(const octomap::OcTree& tree, double z_min, double z_max, const std::string& name,
                 MapMetadata& metadata, OccupancyImage& image, double align = 0.0);

/**
 * An OctoMap file as a ground-truth world: readOcTree, sliceOcTree at the band, then the core's tiling
 * (tileMap) with tiles of 2 x robot_radius, so unknown space counts as not free. The image origin is
 * aligned to the least common multiple of the voxel and the tile side (when it is at most 100 voxels),
 * so that tile boundaries fall on voxel boundaries of this and of the laser's finer OcTree.
 * @throws MapLoadError naming the file
 */
GroundTruth loadOctomapGroundTruth(const std::string& path, double robot_radius, double z_min, double z_max);

}  // namespace mapping
}  // namespace online_coverage
