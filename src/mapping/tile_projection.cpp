#include <online_coverage/mapping/tile_projection.h>

#include <online_coverage/mapping/online_map.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace mapping
{
namespace
{
constexpr int kTreeMaxVal = 32768;  //!< octomap::OcTree's key of coordinate 0 (16 levels)
constexpr unsigned kMaxKey = 65535;
constexpr unsigned kNone = std::numeric_limits<unsigned>::max();

double keyCentre(unsigned k, double res) { return (static_cast<int>(k) - kTreeMaxVal + 0.5) * res; }

unsigned clampKey(double v) { return static_cast<unsigned>(std::clamp(v, 0.0, static_cast<double>(kMaxKey))); }

/// Key ranges [lo, hi] of the cells of each of n intervals of side s from o, by the cell centres.
void keyRanges(double o, double s, int n, double res, std::vector<unsigned>& lo, std::vector<unsigned>& hi)
{
  lo.assign(n, kNone);
  hi.assign(n, 0);
  const unsigned k0 = clampKey(std::floor(o / res) + kTreeMaxVal - 2);
  const unsigned k1 = clampKey(std::floor((o + n * s) / res) + kTreeMaxVal + 2);
  for (unsigned k = k0; k <= k1; ++k)
  {
    const int t = static_cast<int>(std::floor((keyCentre(k, res) - o) / s));
    if (t < 0 || t >= n)
      continue;
    if (lo[t] == kNone)
      lo[t] = k;
    hi[t] = k;
  }
}
/// Key ranges [lo, hi] of the cells overlapping each of n intervals of side s from o (a tolerance of
/// 1e-6 voxel keeps cells that only touch a boundary out).
void overlapRanges(double o, double s, int n, double res, std::vector<unsigned>& lo, std::vector<unsigned>& hi)
{
  lo.assign(n, kNone);
  hi.assign(n, 0);
  const double eps = 1e-6 * res;
  const unsigned k0 = clampKey(std::floor(o / res) + kTreeMaxVal - 2);
  const unsigned k1 = clampKey(std::floor((o + n * s) / res) + kTreeMaxVal + 2);
  for (unsigned k = k0; k <= k1; ++k)
  {
    const double a = (static_cast<int>(k) - kTreeMaxVal) * res;
    const int first = std::max(0, static_cast<int>(std::floor((a + eps - o) / s)));
    const int last = std::min(n - 1, static_cast<int>(std::floor((a + res - eps - o) / s)));
    for (int t = first; t <= last; ++t)
    {
      if (lo[t] == kNone)
        lo[t] = k;
      hi[t] = k;
    }
  }
}

/// The first and last tile whose overlap range holds each key from the smallest to the largest key of the ranges.
void invertRanges(const std::vector<unsigned>& lo, const std::vector<unsigned>& hi, unsigned& base,
                  std::vector<int>& first, std::vector<int>& last)
{
  const int n = static_cast<int>(lo.size());
  unsigned k0 = kNone, k1 = 0;
  for (int t = 0; t < n; ++t)
    if (lo[t] != kNone)
    {
      k0 = std::min(k0, lo[t]);
      k1 = std::max(k1, hi[t]);
    }
  first.clear();
  last.clear();
  base = 0;
  if (k0 > k1)
    return;
  base = k0;
  first.assign(k1 - k0 + 1, n);
  last.assign(k1 - k0 + 1, -1);
  for (int t = 0; t < n; ++t)
    if (lo[t] != kNone)
      for (unsigned k = lo[t]; k <= hi[t]; ++k)
      {
        first[k - k0] = std::min(first[k - k0], t);
        last[k - k0] = std::max(last[k - k0], t);
      }
}
}  // namespace

const char* toString(TileClass c)
{
  switch (c)
  {
    case TileClass::kFree:
      return "free";
    case TileClass::kObstacle:
      return "obstacle";
    default:
      return "unknown";
  }
}

double defaultMaxVoxel(double tile_size) { return tile_size >= kFineVoxelTile - 1e-9 ? 0.025 : 0.05; }

VoxelChoice alignedVoxelSize(double tile_size, const Eigen::Vector2d& origin, double max_voxel)
{
  if (max_voxel == 0.0 && std::isfinite(tile_size))
    max_voxel = defaultMaxVoxel(tile_size);
  if (!(tile_size > 0.0) || !std::isfinite(tile_size) || !(max_voxel > 0.0) || !std::isfinite(max_voxel) ||
      !origin.allFinite())
    throw std::invalid_argument("voxel size: tile " + std::to_string(tile_size) + " m, largest voxel " +
                                std::to_string(max_voxel) + " m and the grid origin must be finite and positive");
  const double ratio = tile_size / max_voxel;
  if (ratio > 1e6)
    throw std::invalid_argument("voxel size: tile " + std::to_string(tile_size) + " m is more than 10^6 voxels of " +
                                std::to_string(max_voxel) + " m");
  // n voxels per tile, n >= tile / max_voxel (a tolerance keeps 0.2 / 0.05 at 4, not 5).
  const int n0 = std::max(1, static_cast<int>(std::ceil(ratio - 1e-9)));
  const auto onBoundary = [](double v, double res) {
    const double k = v / res;
    return std::abs(k - std::round(k)) < 1e-6 && std::abs(k) < 32768.0;  // and inside OctoMap's key range
  };
  // Not finer than half of max_voxel: a 1-degree laser leaves unobserved voxels between its beams at a few
  // metres, and a tile needs all its voxel columns seen free.
  for (int n = n0; n < 2 * n0; ++n)
  {
    const double res = tile_size / n;
    if (onBoundary(origin.x(), res) && onBoundary(origin.y(), res))
      return { res, n, true };
  }
  // Else max_voxel itself when the origin lies on its edge: the voxels then meet the grid at its origin, and
  // the centre rule keeps a wall on a tile edge in one tile (the tiles do not hold whole voxels).
  if (onBoundary(origin.x(), max_voxel) && onBoundary(origin.y(), max_voxel))
    return { max_voxel, n0, true };
  return { tile_size / n0, n0, false };
}

Eigen::Vector2d voxelFrameShift(const Eigen::Vector2d& origin, double tile_size, double resolution)
{
  if (!(tile_size > 0.0) || !std::isfinite(tile_size) || !(resolution > 0.0) || !std::isfinite(resolution) ||
      !origin.allFinite())
    throw std::invalid_argument("voxel frame shift: tile " + std::to_string(tile_size) + " m, voxel " +
                                std::to_string(resolution) + " m and the grid origin must be finite and positive");
  const double per_tile = tile_size / resolution;
  if (std::abs(per_tile - std::round(per_tile)) > 1e-6 * per_tile)
    return Eigen::Vector2d::Zero();
  Eigen::Vector2d shift;
  for (int a = 0; a < 2; ++a)
  {
    const double k = origin[a] / resolution;
    shift[a] = std::abs(k - std::round(k)) < 1e-6 ? 0.0 : origin[a] - std::round(k) * resolution;
  }
  return shift;
}

const char* toString(ObstacleRule r) { return r == ObstacleRule::kOverlap ? "overlap" : "centre"; }

ObstacleRule parseObstacleRule(const std::string& name)
{
  if (name == "centre" || name == "center")
    return ObstacleRule::kCentre;
  if (name == "overlap")
    return ObstacleRule::kOverlap;
  throw std::invalid_argument("projection: obstacle rule '" + name + "' is not 'centre' or 'overlap'");
}

void ProjectionConfig::validate() const
{
  if (!std::isfinite(z_min) || !std::isfinite(z_max) || z_max < z_min)
    throw std::invalid_argument("projection: height band [" + std::to_string(z_min) + ", " + std::to_string(z_max) +
                                "] m is empty or not finite");
  if (!(free_fraction > 0.0 && free_fraction <= 1.0))
    throw std::invalid_argument("projection: free fraction " + std::to_string(free_fraction) + " must be in (0, 1]");
  if (obstacle_rule != ObstacleRule::kCentre && obstacle_rule != ObstacleRule::kOverlap)
    throw std::invalid_argument("projection: obstacle rule " + std::to_string(static_cast<int>(obstacle_rule)) +
                                " is not a rule");
}

void TileProjection::layOut()
{
  keyRanges(origin_.x(), tile_size_, cols_, resolution_, kx_lo_, kx_hi_);
  keyRanges(origin_.y(), tile_size_, rows_, resolution_, ky_lo_, ky_hi_);
  overlapRanges(origin_.x(), tile_size_, cols_, resolution_, ox_lo_, ox_hi_);
  overlapRanges(origin_.y(), tile_size_, rows_, resolution_, oy_lo_, oy_hi_);
  invertRanges(ox_lo_, ox_hi_, x_tiles_.base, x_tiles_.first, x_tiles_.last);
  invertRanges(oy_lo_, oy_hi_, y_tiles_.base, y_tiles_.first, y_tiles_.last);
}

TileProjection::TileProjection(int cols, int rows, const Eigen::Vector2d& origin, double tile_size, double resolution,
                               const ProjectionConfig& config)
  : cols_(cols), rows_(rows), origin_(origin), tile_size_(tile_size), resolution_(resolution), config_(config)
{
  if (cols <= 0 || rows <= 0 || !(tile_size > 0.0) || !(resolution > 0.0) || !origin.allFinite())
    throw std::invalid_argument("projection: grid " + std::to_string(cols) + " x " + std::to_string(rows) + ", tile " +
                                std::to_string(tile_size) + " m, voxel " + std::to_string(resolution) +
                                " m is invalid");
  config_.validate();
  layOut();
  // Band: keys whose voxel centre z lies in [z_min, z_max].
  const unsigned z0 = clampKey(std::floor(config_.z_min / resolution) + kTreeMaxVal - 2);
  const unsigned z1 = clampKey(std::floor(config_.z_max / resolution) + kTreeMaxVal + 2);
  for (unsigned k = z0; k <= z1; ++k)
  {
    const double z = keyCentre(k, resolution);
    if (z < config_.z_min || z > config_.z_max)
      continue;
    if (kz_lo_ > kz_hi_)
      kz_lo_ = kz_hi_ = k;
    else
      kz_hi_ = k;
  }
  classes_.assign(static_cast<std::size_t>(cols) * rows, TileClass::kUnknown);
  stamp_.assign(classes_.size(), 0);
}

TileClass TileProjection::decide(int occupied, int free_cells, int cells) const
{
  if (occupied > 0)
    return TileClass::kObstacle;
  if (cells <= 0)
    return TileClass::kUnknown;
  const int needed = std::max(1, static_cast<int>(std::ceil(config_.free_fraction * cells - 1e-9)));
  return free_cells >= needed ? TileClass::kFree : TileClass::kUnknown;
}

TileClass TileProjection::classify(const octomap::OcTree& tree, int i, int j, const TreeHints& hints) const
{
  if (kz_lo_ > kz_hi_ || ox_lo_[i] == kNone || oy_lo_[j] == kNone)
    return TileClass::kUnknown;
  int free_cells = 0, cells = 0;
  for (unsigned kx = ox_lo_[i]; kx <= ox_hi_[i]; ++kx)
    for (unsigned ky = oy_lo_[j]; ky <= oy_hi_[j]; ++ky)
    {
      const bool centred = kx_lo_[i] != kNone && ky_lo_[j] != kNone && kx >= kx_lo_[i] && kx <= kx_hi_[i] &&
                           ky >= ky_lo_[j] && ky <= ky_hi_[j];
      if (!centred && config_.obstacle_rule == ObstacleRule::kCentre)
        continue;
      bool known_free = false;
      for (unsigned kz = std::max(kz_lo_, hints.z_lo), kz_end = std::min(kz_hi_, hints.z_hi); kz <= kz_end; ++kz)
      {
        const octomap::OcTreeKey key(kx, ky, kz);
        const ClampIndex::State bound = hints.clamp ? hints.clamp->get(key) : ClampIndex::kUnknown;
        if (bound == ClampIndex::kAtMax)
          return TileClass::kObstacle;
        if (bound == ClampIndex::kAtMin)
        {
          known_free = true;
          continue;
        }
        const octomap::OcTreeNode* node = tree.search(key);
        if (!node)
          continue;
        if (tree.isNodeOccupied(node))
          return TileClass::kObstacle;
        known_free = true;
      }
      cells += centred ? 1 : 0;
      free_cells += (centred && known_free) ? 1 : 0;
    }
  return decide(0, free_cells, cells);
}

bool TileProjection::keyBox(int i, int j, octomap::OcTreeKey& lo, octomap::OcTreeKey& hi) const
{
  if (i < 0 || j < 0 || i >= cols_ || j >= rows_ || kz_lo_ > kz_hi_ || ox_lo_[i] == kNone || oy_lo_[j] == kNone)
    return false;
  lo = octomap::OcTreeKey(static_cast<octomap::key_type>(ox_lo_[i]), static_cast<octomap::key_type>(oy_lo_[j]),
                          static_cast<octomap::key_type>(kz_lo_));
  hi = octomap::OcTreeKey(static_cast<octomap::key_type>(ox_hi_[i]), static_cast<octomap::key_type>(oy_hi_[j]),
                          static_cast<octomap::key_type>(kz_hi_));
  return true;
}

bool TileProjection::tilesMeeting(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi, int& i0, int& i1, int& j0,
                                  int& j1) const
{
  if (kz_lo_ > kz_hi_ || hi[2] < kz_lo_ || lo[2] > kz_hi_)
    return false;
  // The first and last column (row) whose overlap range meets [lo, hi]; a pass over the columns and rows, once per
  // scan.
  const auto range = [](const std::vector<unsigned>& los, const std::vector<unsigned>& his, unsigned a, unsigned b,
                        int& first, int& last) {
    first = -1;
    last = -2;
    for (int t = 0; t < static_cast<int>(los.size()); ++t)
      if (los[t] != kNone && los[t] <= b && his[t] >= a)
      {
        if (first < 0)
          first = t;
        last = t;
      }
    return first >= 0;
  };
  return range(ox_lo_, ox_hi_, lo[0], hi[0], i0, i1) && range(oy_lo_, oy_hi_, lo[1], hi[1], j0, j1);
}

bool TileProjection::clearlyFree(const octomap::OcTree& tree, int i, int j, float max_logodds) const
{
  if (i < 0 || j < 0 || i >= cols_ || j >= rows_ || classify(tree, i, j) != TileClass::kFree)
    return false;
  for (unsigned kx = ox_lo_[i]; kx <= ox_hi_[i]; ++kx)
    for (unsigned ky = oy_lo_[j]; ky <= oy_hi_[j]; ++ky)
      for (unsigned kz = kz_lo_; kz <= kz_hi_; ++kz)
      {
        const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(kx, ky, kz));
        if (node && node->getLogOdds() > max_logodds)
          return false;
      }
  return true;
}

std::vector<TileProjection::Change> TileProjection::update(const octomap::OcTree& tree,
                                                           const std::vector<octomap::OcTreeKey>& changed,
                                                           const TreeHints& hints)
{
  std::vector<Change> out;
  if (++generation_ == 0)
  {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  dirty_.clear();
  for (const octomap::OcTreeKey& key : changed)
  {
    if (key[2] < kz_lo_ || key[2] > kz_hi_)
      continue;
    int i0, i1, j0, j1;
    if (!overlappedX(key[0], i0, i1) || !overlappedY(key[1], j0, j1))
      continue;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
      {
        const int index = j * cols_ + i;
        if (stamp_[index] == generation_)
          continue;
        stamp_[index] = generation_;
        dirty_.push_back(index);
      }
  }
  std::sort(dirty_.begin(), dirty_.end());  // deterministic order of the changes
  for (const int index : dirty_)
  {
    const TileClass c = classify(tree, index % cols_, index / cols_, hints);
    if (c != classes_[index])
    {
      out.push_back({ index, classes_[index], c });
      classes_[index] = c;
    }
  }
  evaluated_ += dirty_.size();
  return out;
}

std::vector<TileProjection::Change> TileProjection::reset(const octomap::OcTree& tree)
{
  std::vector<Change> out;
  const std::vector<TileClass> full = fullProjection(tree);
  for (std::size_t k = 0; k < full.size(); ++k)
    if (full[k] != classes_[k])
    {
      out.push_back({ static_cast<int>(k), classes_[k], full[k] });
      classes_[k] = full[k];
    }
  return out;
}

std::vector<TileClass> TileProjection::fullProjection(const octomap::OcTree& tree) const
{
  std::vector<TileClass> out(classes_.size(), TileClass::kUnknown);
  if (kz_lo_ > kz_hi_ || tree.getResolution() != resolution_)
    return out;
  // The cell range of the whole grid (tile columns without cells are skipped below).
  unsigned x0 = kNone, x1 = 0, y0 = kNone, y1 = 0;
  for (int i = 0; i < cols_; ++i)
    if (ox_lo_[i] != kNone)
    {
      x0 = std::min(x0, ox_lo_[i]);
      x1 = std::max(x1, ox_hi_[i]);
    }
  for (int j = 0; j < rows_; ++j)
    if (oy_lo_[j] != kNone)
    {
      y0 = std::min(y0, oy_lo_[j]);
      y1 = std::max(y1, oy_hi_[j]);
    }
  if (x0 > x1 || y0 > y1 || !tree.getRoot())
    return out;
  const std::size_t w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<std::uint8_t> cell(w * h, 0);  // 0 unknown, 1 known free, 2 occupied
  const octomap::OcTreeKey lo(x0, y0, kz_lo_), hi(x1, y1, kz_hi_);
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it)
  {
    const unsigned size = 1u << (max_depth - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    const unsigned bx = k[0] & ~(size - 1), by = k[1] & ~(size - 1), bz = k[2] & ~(size - 1);
    if (bz + size - 1 < kz_lo_ || bz > kz_hi_)
      continue;
    const std::uint8_t v = tree.isNodeOccupied(*it) ? 2 : 1;
    const unsigned cx0 = std::max(bx, x0), cx1 = std::min(bx + size - 1, x1);
    const unsigned cy0 = std::max(by, y0), cy1 = std::min(by + size - 1, y1);
    for (unsigned ky = cy0; ky <= cy1 && cy0 <= cy1; ++ky)
      for (unsigned kx = cx0; kx <= cx1 && cx0 <= cx1; ++kx)
      {
        std::uint8_t& c = cell[(ky - y0) * w + (kx - x0)];
        c = std::max(c, v);
      }
  }
  for (int j = 0; j < rows_; ++j)
  {
    if (oy_lo_[j] == kNone)
      continue;
    for (int i = 0; i < cols_; ++i)
    {
      if (ox_lo_[i] == kNone)
        continue;
      int occupied = 0, free_cells = 0, cells = 0;
      if (config_.obstacle_rule == ObstacleRule::kOverlap)
        for (unsigned ky = oy_lo_[j]; ky <= oy_hi_[j]; ++ky)
          for (unsigned kx = ox_lo_[i]; kx <= ox_hi_[i]; ++kx)
            occupied += cell[(ky - y0) * w + (kx - x0)] == 2;
      if (kx_lo_[i] != kNone && ky_lo_[j] != kNone)
        for (unsigned ky = ky_lo_[j]; ky <= ky_hi_[j]; ++ky)
          for (unsigned kx = kx_lo_[i]; kx <= kx_hi_[i]; ++kx)
          {
            ++cells;
            const std::uint8_t c = cell[(ky - y0) * w + (kx - x0)];
            free_cells += c == 1;
            occupied += c == 2;
          }
      out[static_cast<std::size_t>(j) * cols_ + i] = decide(occupied, free_cells, cells);
    }
  }
  return out;
}

// ---- A growing grid ----

void TileProjection::gridShifted(int di, int dj, int cols, int rows, const Eigen::Vector2d& origin)
{
  if (cols <= 0 || rows <= 0 || !origin.allFinite())
    throw std::invalid_argument("projection: grown grid " + std::to_string(cols) + " x " + std::to_string(rows) +
                                " is invalid");
  std::vector<TileClass> classes(static_cast<std::size_t>(cols) * rows, TileClass::kUnknown);
  for (int j = 0; j < rows_; ++j)
    for (int i = 0; i < cols_; ++i)
    {
      const int ni = i + di, nj = j + dj;
      if (ni >= 0 && nj >= 0 && ni < cols && nj < rows)
        classes[static_cast<std::size_t>(nj) * cols + ni] = classes_[static_cast<std::size_t>(j) * cols_ + i];
    }
  cols_ = cols;
  rows_ = rows;
  origin_ = origin;
  layOut();
  classes_.swap(classes);
  stamp_.assign(classes_.size(), 0);
  generation_ = 0;
  dirty_.clear();
}

bool TileProjection::bandBounds(const std::vector<octomap::OcTreeKey>& keys, Eigen::Vector2d& lo,
                                Eigen::Vector2d& hi) const
{
  unsigned x0 = kNone, x1 = 0, y0 = kNone, y1 = 0;
  for (const octomap::OcTreeKey& key : keys)
  {
    if (key[2] < kz_lo_ || key[2] > kz_hi_)
      continue;
    x0 = std::min<unsigned>(x0, key[0]);
    x1 = std::max<unsigned>(x1, key[0]);
    y0 = std::min<unsigned>(y0, key[1]);
    y1 = std::max<unsigned>(y1, key[1]);
  }
  if (x0 == kNone)
    return false;
  auto edge = [&](unsigned k) { return (static_cast<int>(k) - kTreeMaxVal) * resolution_; };
  // Corners pulled in by a hair, so that a cell ending on a tile boundary does not claim the next tile.
  const double eps = 1e-6 * resolution_;
  lo = Eigen::Vector2d(edge(x0) + eps, edge(y0) + eps);
  hi = Eigen::Vector2d(edge(x1) + resolution_ - eps, edge(y1) + resolution_ - eps);
  return true;
}

}  // namespace mapping
}  // namespace online_coverage
