// The projection OctoMap -> tiles of the coverage model, incremental and full.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace online_coverage
{
namespace mapping
{
/// A tile as the projection sees it.
enum class TileClass : std::uint8_t
{
  kUnknown = 0,
  kFree = 1,
  kObstacle = 2,
};

const char* toString(TileClass c);

/// Which occupied cells make a tile an obstacle.
enum class ObstacleRule : std::uint8_t
{
  kCentre,   //!< an occupied cell whose centre lies in the tile (the map_server tiling of the ground truth)
  kOverlap,  //!< an occupied cell that overlaps the tile at all (conservative; loses free space when the
             //!< tiles do not align with the voxels)
};

const char* toString(ObstacleRule r);
/// "centre" (also "center") or "overlap"; @throws std::invalid_argument naming the value otherwise.
ObstacleRule parseObstacleRule(const std::string& name);

/// A voxel size for a tile grid, see alignedVoxelSize().
struct VoxelChoice
{
  double resolution = 0.0;      //!< voxel side [m]
  int per_tile = 0;             //!< voxels per tile side (tile_size = per_tile x resolution when they divide it)
  bool origin_aligned = false;  //!< the grid origin lies on a voxel boundary of the OcTree (keys from 0)
};

/**
 * A voxel size for the tiles: the largest voxel no larger than max_voxel (0: defaultMaxVoxel(tile_size)), and not
 * finer than half of it, that
 * tiles the tile side exactly and puts the grid origin on a voxel boundary of the OcTree (whose voxels start
 * at 0). Then every tile edge is a voxel edge and no voxel straddles two tiles: a wall whose face lies on a
 * tile edge marks only the tile behind it. Without it (0.05 m voxels for a 0.34 m tile from 0) every tile
 * beside such a wall can be lost. When there is none, max_voxel itself if the origin lies on one of its
 * edges (origin_aligned true, per_tile the rounded-up count), else the voxel for the tile side alone
 * (origin_aligned false).
 * @throws std::invalid_argument on a non-positive or non-finite tile size or max_voxel, or a non-finite origin
 */
VoxelChoice alignedVoxelSize(double tile_size, const Eigen::Vector2d& origin, double max_voxel = 0.0);

/**
 * The shift that puts a grid origin on the lattice of `resolution` voxels (OcTree voxels start at 0): origin minus
 * the nearest multiple of the resolution, per axis, at most half a voxel. Zero when the origin lies on the lattice
 * already (within 1e-6 voxel), or when the voxels do not tile the tile side (a shift would align the grid's
 * origin but not its other tile edges). A map_server map's origin is often off it (fcpp_basement: -24.025, -6.275
 * for 0.05 m voxels): voxel centres then lie on tile edges, and tiles beside walls are lost (97.03 % covered with
 * the laser against 99.97 % for the same image with an aligned origin). @throws std::invalid_argument on a
 * non-positive or non-finite tile size or resolution, or a non-finite origin
 */
Eigen::Vector2d voxelFrameShift(const Eigen::Vector2d& origin, double tile_size, double resolution);

/// Tiles of this side [m] and larger get voxels of at most 0.025 m by default (defaultMaxVoxel()).
constexpr double kFineVoxelTile = 0.4;

/**
 * The largest voxel alignedVoxelSize() chooses by default (max_voxel 0): 0.05 m, and 0.025 m for tiles of
 * kFineVoxelTile and larger (robots of 0.2 m radius and more). On such tiles a 0.05 m voxel let single 2 cm
 * obstacle pixels in a tile's corner through (map6 at 0.2 m, map3 at 0.25 m: each voxel was seen free many
 * times before a beam hit the pixel); with 0.025 m all 18 runs of map1-8 and turtlebot3_world at 0.2 and
 * 0.25 m are accepted by the validator. The cost per square metre stays below the 0.1 m robot's: a 0.4 m tile
 * takes a quarter of the scans.
 */
double defaultMaxVoxel(double tile_size);

/// The rule of the projection.
struct ProjectionConfig
{
  double z_min = 0.0;                                  //!< bottom of the robot's height band [m]
  double z_max = 0.5;                                  //!< top of the robot's height band [m], >= z_min
  double free_fraction = 1.0;                          //!< share of a tile's cells that must be known free, in (0, 1]
  ObstacleRule obstacle_rule = ObstacleRule::kCentre;  //!< see TileProjection

  /// @throws std::invalid_argument naming the field at fault
  void validate() const;
};

class ClampIndex;  // online_map.h

/// What an OnlineMap knows of its tree that spares the projection searches (OnlineMap::hints()); the classes are
/// the same with and without (tested).
struct TreeHints
{
  const ClampIndex* clamp = nullptr;  //!< the voxels at a clamping bound, read instead of searched; null: none
  unsigned z_lo = 0, z_hi = 65535;    //!< no leaf of the tree covers a z key outside [z_lo, z_hi]
};

/**
 * Projects an OcTree onto a grid of tiles.
 *
 * The rule. A voxel (finest depth) is in the band when its centre's z lies in [z_min, z_max]; a pruned
 * leaf counts as all the finest voxels it stands for. A cell is one column of voxels; it is occupied when
 * a voxel of the band in it is occupied (OcTree::isNodeOccupied, OctoMap's occupancy threshold), known
 * free when none is occupied and at least one is free, unknown otherwise. The cells of a tile are those
 * whose centre (x, y) lies in the tile. A tile is
 *   - an obstacle when one of its cells is occupied (ObstacleRule::kCentre, the default: every occupied
 *     cell marks exactly one tile, as map_server's pixels mark the ground-truth tiles), or when an occupied
 *     cell overlaps its footprint at all (ObstacleRule::kOverlap: with voxels that do not align with the
 *     tiles, an occupied voxel then marks every tile it overlaps, and a wall costs up to a whole row of
 *     free tiles beside it),
 *   - free when it is not an obstacle and at least ceil(free_fraction x cells) of its cells are known free,
 *   - unknown otherwise.
 * Under kCentre an occupied cell can reach into a free tile by less than half a voxel (2.5 cm at 0.05 m);
 * the robot's disc is still checked against the obstacle tiles by the planners' paths.
 * When the voxel side divides the tile side and the grids are aligned (the defaults: 0.05 m voxels,
 * 0.2 m tiles, origin on a voxel boundary) the two rules are the same thing.
 *
 * update() re-classifies only the tiles that hold a changed voxel (OctoMap change detection), by
 * searching the tree over their footprint; fullProjection() classifies every tile from scratch by one
 * pass over the tree's leaves in the grid's bounding box. Both give the same classes (tested).
 */
class TileProjection
{
public:
  /**
   * @param cols, rows   tile grid [tiles], > 0
   * @param origin       map-frame corner of tile (0, 0) [m]
   * @param tile_size    [m], > 0
   * @param resolution   the OcTree's voxel side [m], > 0
   * @throws std::invalid_argument on bad sizes or config
   */
  TileProjection(int cols, int rows, const Eigen::Vector2d& origin, double tile_size, double resolution,
                 const ProjectionConfig& config = {});

  /// A tile whose class changed in update().
  struct Change
  {
    int index;  //!< linear tile index j * cols + i
    TileClass before;
    TileClass after;
  };

  /// Re-classifies the tiles holding a changed key; @return the tiles whose class changed.
  /// @param hints what the map knows of `tree` (OnlineMap::hints()): see classify()
  std::vector<Change> update(const octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& changed,
                             const TreeHints& hints = {});

  /// Classifies every tile from scratch (does not change the incremental state).
  std::vector<TileClass> fullProjection(const octomap::OcTree& tree) const;

  /// Classifies one tile by searching the tree. With the map's hints, a voxel the ClampIndex knows at a clamping
  /// bound is read from it (at the lower bound free, at the upper occupied: the bounds lie on either side of the
  /// occupancy threshold) instead of searched from the root, and z levels that hold no node are not searched (a
  /// planar laser fills one of the band's ten); the class is the same (tested).
  TileClass classify(const octomap::OcTree& tree, int i, int j, const TreeHints& hints = {}) const;

  /// The key box of tile (i, j): the cells overlapping it (tilesOf's inverse), in the band; false when it has none.
  bool keyBox(int i, int j, octomap::OcTreeKey& lo, octomap::OcTreeKey& hi) const;
  /// The tiles (columns i0..i1, rows j0..j1) whose key box meets the key box [lo, hi]; false when none does.
  bool tilesMeeting(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi, int& i0, int& i1, int& j0,
                    int& j1) const;
  /// The tiles [i0, i1] x [j0, j1] whose footprint the cell of a key (in the band) overlaps; false when none.
  bool tilesOf(const octomap::OcTreeKey& key, int& i0, int& i1, int& j0, int& j1) const
  {
    return key[2] >= kz_lo_ && key[2] <= kz_hi_ && overlappedX(key[0], i0, i1) && overlappedY(key[1], j0, j1);
  }

  /**
   * Whether tile (i, j) is free with a margin: it classifies free, and every known voxel of the band in
   * the cells overlapping it has an occupancy log-odds of at most max_logodds (below the tree's
   * occupancy threshold: the hysteresis of re-opening an obstacle tile).
   */
  bool clearlyFree(const octomap::OcTree& tree, int i, int j, float max_logodds) const;

  /// Re-classifies every tile (the incremental state after it equals fullProjection()).
  std::vector<Change> reset(const octomap::OcTree& tree);

  const std::vector<TileClass>& classes() const { return classes_; }
  TileClass at(int i, int j) const { return classes_[static_cast<std::size_t>(j) * cols_ + i]; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  const ProjectionConfig& config() const { return config_; }
  /// Tiles re-classified by update() in all (its work).
  std::size_t tilesEvaluated() const { return evaluated_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  double tileSize() const { return tile_size_; }

  // ---- A growing grid ----

  /**
   * Follows the coverage model's growth: tile (i, j) becomes (i + di, j + dj) of a cols x rows grid whose
   * tile (0, 0) has its corner at origin; new tiles are unknown (the caller grows before any of their voxels
   * is projected). O(new grid) for the classes, O(cols + rows) for the key ranges.
   * @throws std::invalid_argument on a non-positive size or a non-finite origin
   */
  void gridShifted(int di, int dj, int cols, int rows, const Eigen::Vector2d& origin);

  /// The map-frame box [m] of the cells of the keys in the height band (corners of the cells); false when
  /// none is in the band.
  bool bandBounds(const std::vector<octomap::OcTreeKey>& keys, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const;

private:
  /// Tiles [first, last] whose footprint a key's cell overlaps, along x or y; false when none (inline: the loops
  /// over a scan's keys call them).
  bool overlappedX(unsigned k, int& first, int& last) const { return x_tiles_.lookUp(k, first, last); }
  bool overlappedY(unsigned k, int& first, int& last) const { return y_tiles_.lookUp(k, first, last); }
  TileClass decide(int occupied, int free_cells, int cells) const;

  int cols_;
  int rows_;
  Eigen::Vector2d origin_;
  double tile_size_;
  double resolution_;
  ProjectionConfig config_;
  unsigned kz_lo_ = 1;  //!< band keys [kz_lo_, kz_hi_]; empty when lo > hi
  unsigned kz_hi_ = 0;
  std::vector<unsigned> kx_lo_,
      kx_hi_;  //!< keys of the cells centred in each tile column (inclusive; empty when lo > hi)
  std::vector<unsigned> ky_lo_, ky_hi_;
  std::vector<unsigned> ox_lo_, ox_hi_;  //!< keys of the cells overlapping each tile column (inclusive)
  std::vector<unsigned> oy_lo_, oy_hi_;
  /// The inverse, for overlappedX/Y in O(1): the first and last tile column (row) whose overlap range holds key
  /// base + k (first > last: none).
  struct KeyToTiles
  {
    bool lookUp(unsigned k, int& lo, int& hi) const
    {
      if (k < base || k - base >= first.size())
        return false;
      lo = first[k - base];
      hi = last[k - base];
      return lo <= hi;
    }
    unsigned base = 0;
    std::vector<int> first, last;
  };
  KeyToTiles x_tiles_, y_tiles_;
  /// The key ranges and their inverses of the grid (cols_, rows_, origin_): on construction and growth.
  void layOut();
  std::vector<TileClass> classes_;
  std::vector<std::uint32_t> stamp_;  //!< de-duplicates dirty tiles within one update
  std::uint32_t generation_ = 0;
  std::vector<int> dirty_;
  std::size_t evaluated_ = 0;
};

}  // namespace mapping
}  // namespace online_coverage
