#include <online_coverage/mapping/scan_mapper.h>

#include <online_coverage/core/stopwatch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace mapping
{
namespace
{
/// Calls visit(tile index) for every tile the cell of each key (in the band) overlaps.
template <typename Visit>
void forEachTileOf(const TileProjection& projection, const std::vector<octomap::OcTreeKey>& keys, Visit&& visit)
{
  const int cols = projection.cols();
  for (const octomap::OcTreeKey& key : keys)
  {
    int i0, i1, j0, j1;
    if (!projection.tilesOf(key, i0, i1, j0, j1))
      continue;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        visit(j * cols + i);
  }
}

/// A per-tile array of an old_cols x old_rows grid moved into a cols x rows grid by (si, sj) tiles; what falls
/// outside is dropped, new tiles are 0.
std::vector<std::uint8_t> shiftedTiles(const std::vector<std::uint8_t>& old, int old_cols, int old_rows, int si, int sj,
                                       int cols, int rows)
{
  std::vector<std::uint8_t> out(static_cast<std::size_t>(cols) * rows, 0);
  for (int j = 0; j < old_rows; ++j)
    for (int i = 0; i < old_cols; ++i)
    {
      const int ni = i + si, nj = j + sj;
      if (ni >= 0 && nj >= 0 && ni < cols && nj < rows)
        out[static_cast<std::size_t>(nj) * cols + ni] = old[static_cast<std::size_t>(j) * old_cols + i];
    }
  return out;
}

/// The tree's config in the shifted frame (ScanMapperConfig::frame_shift): its extent moved with it.
OnlineMapConfig shiftedMap(const ScanMapperConfig& config)
{
  OnlineMapConfig map = config.map;
  if (map.extent)
    map.extent = Eigen::AlignedBox2d(map.extent->min() - config.frame_shift, map.extent->max() - config.frame_shift);
  return map;
}
}  // namespace

void ScanMapperConfig::validate() const
{
  map.validate();
  projection.validate();
  if (!(reopen_probability > 0.0 && reopen_probability < map.occupancy_thres))
    throw std::invalid_argument("mapper: re-open probability " + std::to_string(reopen_probability) +
                                " must lie in (0, the occupancy threshold " + std::to_string(map.occupancy_thres) +
                                ")");
  if (confirm_scans < 0 || confirm_scans > 255)
    throw std::invalid_argument("mapper: confirm_scans " + std::to_string(confirm_scans) +
                                " must lie in [0, 255] (0: off)");
  if (!(confirm_dense_scans >= 0.0) || !std::isfinite(confirm_dense_scans))
    throw std::invalid_argument("mapper: confirm_dense_scans " + std::to_string(confirm_dense_scans) +
                                " (scans per tile travelled) must be finite and >= 0 (0: every hit counts)");
  if (!(linear_update >= 0.0) || !std::isfinite(linear_update))
    throw std::invalid_argument("mapper: linear_update " + std::to_string(linear_update) +
                                " m must be finite and >= 0 (0: no motion filter)");
  if (!(angular_update >= 0.0) || !std::isfinite(angular_update))
    throw std::invalid_argument("mapper: angular_update " + std::to_string(angular_update) +
                                " rad must be finite and >= 0 (0: no motion filter)");
  if (!frame_shift.allFinite() || frame_shift.cwiseAbs().maxCoeff() > map.resolution)
    throw std::invalid_argument("mapper: frame_shift (" + std::to_string(frame_shift.x()) + ", " +
                                std::to_string(frame_shift.y()) + ") m must be finite and at most one voxel (" +
                                std::to_string(map.resolution) + " m) per axis");
}

ScanMapper::ScanMapper(int cols, int rows, const Eigen::Vector2d& origin, double tile_size,
                       const ScanMapperConfig& config)
  : config_((config.validate(), config)),
    map_(shiftedMap(config)),
    projection_(cols, rows, origin - config.frame_shift, tile_size, config.map.resolution, config.projection),
    pending_(static_cast<std::size_t>(cols) * rows, 0),
    hit_scans_(config.confirm_scans > 0 ? static_cast<std::size_t>(cols) * rows : 0, 0)
{}

ScanMapper::ScanMapper(const CoverageModel& grid, const ScanMapperConfig& config)
  : ScanMapper(grid.cols(), grid.rows(), grid.origin(), grid.tileSize(), config)
{
  followed_model_ = grid.instanceId();
  followed_epoch_ = grid.layoutEpoch();
}

void ScanMapper::followGrid(const CoverageModel& model)
{
  const Eigen::Vector2d offset = (projection_.origin() + config_.frame_shift - model.origin()) / model.tileSize();
  const double di = std::round(offset.x()), dj = std::round(offset.y());
  const bool same_tiles = std::abs(model.tileSize() - projection_.tileSize()) <= 1e-9 * model.tileSize() &&
                          std::abs(offset.x() - di) < 1e-6 && std::abs(offset.y() - dj) < 1e-6 && std::abs(di) < 1e9 &&
                          std::abs(dj) < 1e9;
  if (same_tiles && di == 0 && dj == 0 && model.cols() == projection_.cols() && model.rows() == projection_.rows())
  {
    followed_model_ = model.instanceId();
    followed_epoch_ = model.layoutEpoch();
    return;
  }
  // Another grid is only taken for the growth of the model followed so far (its layout epoch moved on).
  if (!same_tiles || model.instanceId() != followed_model_ || model.layoutEpoch() == followed_epoch_)
    throw std::invalid_argument("mapper: the model's grid " + std::to_string(model.cols()) + " x " +
                                std::to_string(model.rows()) + " is not the projection's " +
                                std::to_string(projection_.cols()) + " x " + std::to_string(projection_.rows()) +
                                " (nor the same tiles moved by whole tiles)");
  // The model grew (CoverageModel::growToInclude): move the projection's tiles and the pending re-opens.
  const int old_cols = projection_.cols(), old_rows = projection_.rows();
  const int si = static_cast<int>(di), sj = static_cast<int>(dj);
  projection_.gridShifted(si, sj, model.cols(), model.rows(), model.origin() - config_.frame_shift);
  pending_ = shiftedTiles(pending_, old_cols, old_rows, si, sj, model.cols(), model.rows());
  pending_count_ =
      static_cast<std::size_t>(std::count_if(pending_.begin(), pending_.end(), [](std::uint8_t p) { return p != 0; }));
  if (!hit_scans_.empty())
    hit_scans_ = shiftedTiles(hit_scans_, old_cols, old_rows, si, sj, model.cols(), model.rows());
  followed_epoch_ = model.layoutEpoch();
}

bool ScanMapper::filterScan(const Pose2D& pose, const CoverageModel& model)
{
  if ((config_.linear_update <= 0.0 && config_.angular_update <= 0.0) || !last_inserted_)
    return false;
  const double travelled = std::hypot(pose.x - last_inserted_->x, pose.y - last_inserted_->y);
  const double turned = std::abs(std::remainder(pose.yaw - last_inserted_->yaw, 2.0 * M_PI));
  // A threshold of 0 is not a trigger. A non-finite pose fails the comparisons and goes on to insertion, which
  // rejects it.
  const bool moved = config_.linear_update > 0.0 && !(travelled < config_.linear_update);
  const bool turned_enough = config_.angular_update > 0.0 && !(turned < config_.angular_update);
  if (moved || turned_enough)
    return false;
  const std::optional<Tile> at = model.worldToTile(Eigen::Vector2d(pose.x, pose.y));
  if (!at)
    return false;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di)
    {
      const Tile n{ at->i + di, at->j + dj };
      // Only where the robot has been: a free tile it has not covered yet may still show an obstacle
      // to a nearer scan (a chair leg seen past from afar), and the robot may step into it next.
      if (model.contains(n) && model.state(n) != TileState::kCovered && model.state(n) != TileState::kObstacle)
        return false;
    }
  ++stats_.scans;
  ++stats_.filtered_scans;
  return true;
}

SenseResult ScanMapper::insertScan(const LaserScan& scan, CoverageModel& model)
{
  followGrid(model);
  if (filterScan(scan.pose, model))
    return {};
  const Stopwatch timer;
  InsertStats ins;
  if (config_.frame_shift.isZero())
    ins = map_.insertScan(scan);
  else
  {
    LaserScan shifted = scan;
    shifted.pose.x -= config_.frame_shift.x();
    shifted.pose.y -= config_.frame_shift.y();
    ins = map_.insertScan(shifted);
  }
  if (!ins.scan_rejected && !ins.memory_full)
  {
    last_inserted_ = scan.pose;
    followSensor(scan.pose.x, scan.pose.y);
  }
  return apply(ins, timer.seconds(), model);
}

SenseResult ScanMapper::insertCloud(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                                    double max_range, CoverageModel& model)
{
  followGrid(model);
  const Stopwatch timer;
  InsertStats ins;
  if (config_.frame_shift.isZero())
    ins = map_.insertPoints(origin, points, max_range);
  else
  {
    const Eigen::Vector3d shift(config_.frame_shift.x(), config_.frame_shift.y(), 0.0);
    std::vector<Eigen::Vector3d> shifted(points.size());
    std::transform(points.begin(), points.end(), shifted.begin(), [&](const Eigen::Vector3d& p) { return p - shift; });
    ins = map_.insertPoints(origin - shift, shifted, max_range);
  }
  if (!ins.scan_rejected && !ins.memory_full && origin.allFinite())
    followSensor(origin.x(), origin.y());
  return apply(ins, timer.seconds(), model);
}

SenseResult ScanMapper::apply(const InsertStats& ins, double insert_seconds, CoverageModel& model)
{
  SenseResult result;
  ++stats_.scans;
  stats_.insert_seconds += insert_seconds;
  result.skipped_readings = ins.skipped;
  stats_.skipped_readings += ins.skipped;
  stats_.rays += ins.hits + ins.no_returns;
  stats_.clipped_beams += ins.clipped;
  if (ins.scan_rejected)
  {
    ++stats_.rejected_scans;
    return result;
  }
  if (ins.memory_full)
  {
    ++stats_.dropped_scans;
    return result;
  }
  const Stopwatch timer;
  const std::vector<octomap::OcTreeKey> keys = map_.takeChangedKeys();
  Eigen::Vector2d lo, hi;
  // A growing model grows to hold every tile this scan changed, before they are projected.
  if (model.growthPolicy().enabled && projection_.bandBounds(keys, lo, hi) &&
      model.growToInclude(lo + config_.frame_shift, hi + config_.frame_shift))
    followGrid(model);
  if (config_.confirm_scans > 0)
    countHits();
  const auto changes = projection_.update(map_.tree(), keys, map_.hints());
  stats_.tile_changes += changes.size();
  for (const TileProjection::Change& c : changes)
  {
    const Tile t = model.tileAt(c.index);
    bool changed = false;
    if (config_.area && c.after != TileClass::kUnknown && !config_.area->contains(model.tileCenter(t)))
    {
      if (model.state(t) != TileState::kObstacle && model.state(t) != TileState::kCovered)
      {
        changed = model.observe(t, Observation::kObstacle);
        stats_.outside_area += changed ? 1 : 0;
      }
    }
    else if (c.after == TileClass::kObstacle)
    {
      if (model.state(t) == TileState::kCovered)
        ++stats_.suppressed_obstacles;
      else
        changed = model.observe(t, Observation::kObstacle);
    }
    else if (c.after == TileClass::kFree)
    {
      if (model.state(t) == TileState::kObstacle)
        changed = reopen(c.index, model);
      else
        changed = model.observe(t, Observation::kFree);
    }
    if (c.after != TileClass::kFree && pending_[c.index])
    {
      pending_[c.index] = 0;
      --pending_count_;
    }
    result.changed_tiles += changed ? 1 : 0;
  }
  if (pending_count_ > 0)
    result.changed_tiles += recheckPending(model);
  stats_.projection_seconds += timer.seconds();
  return result;
}

void ScanMapper::followSensor(double x, double y)
{
  if (last_sensor_)
  {
    // An exponential mean over about the last 5 scans; a jump (a relocalisation) counts as one long step.
    const double step = std::hypot(x - last_sensor_->x, y - last_sensor_->y) / projection_.tileSize();
    step_tiles_ += 0.2 * (std::min(step, 20.0) - step_tiles_);
  }
  last_sensor_ = Pose2D{ x, y, 0.0 };
}

bool ScanMapper::denseLooks() const
{
  return config_.confirm_dense_scans > 0.0 && step_tiles_ * config_.confirm_dense_scans <= 1.0 &&
         map_.rangeNoiseSigma() > 0.0;
}

void ScanMapper::countHits()
{
  const std::vector<octomap::OcTreeKey>* hits = &map_.lastHitKeys();
  if (denseLooks())
  {
    // Only the hits that leave their voxel at the clamping maximum count (ScanMapperConfig::confirm_dense_scans);
    // the insertion has just recorded that in the ClampIndex, so no tree search.
    confirming_.clear();
    for (const octomap::OcTreeKey& key : *hits)
      if (map_.atClampMax(key))
        confirming_.push_back(key);
    hits = &confirming_;
  }
  hit_tiles_.clear();
  forEachTileOf(projection_, *hits, [&](int index) { hit_tiles_.push_back(index); });
  std::sort(hit_tiles_.begin(), hit_tiles_.end());
  hit_tiles_.erase(std::unique(hit_tiles_.begin(), hit_tiles_.end()), hit_tiles_.end());
  for (const int index : hit_tiles_)
    if (hit_scans_[index] < 255)
      ++hit_scans_[index];
}

bool ScanMapper::mayReopen(int index) const
{
  return config_.clear_obstacles || (config_.confirm_scans > 0 && hit_scans_[index] < config_.confirm_scans);
}

bool ScanMapper::reopen(int index, CoverageModel& model)
{
  const int cols = projection_.cols();
  const float max_logodds = octomap::logodds(config_.reopen_probability);
  if (mayReopen(index) && projection_.clearlyFree(map_.tree(), index % cols, index / cols, max_logodds) &&
      model.observe(model.tileAt(index), Observation::kFree))
  {
    ++stats_.reopened_obstacles;
    if (pending_[index])
    {
      pending_[index] = 0;
      --pending_count_;
    }
    return true;
  }
  ++stats_.kept_obstacles;
  if (mayReopen(index) && !pending_[index])
  {
    pending_[index] = 1;
    ++pending_count_;
  }
  return false;
}

std::size_t ScanMapper::recheckPending(CoverageModel& model)
{
  touched_.clear();
  const auto seen = [&](int index) {
    if (pending_[index] == 1)
    {
      pending_[index] = 2;  // seen in this scan
      touched_.push_back(index);
    }
  };
  octomap::OcTreeKey wlo, whi;
  int i0, i1, j0, j1;
  if (map_.lastWindow(wlo, whi))
  {
    // The pending tiles under the scan's window whose voxels it touched: the tiles of lastRayKeys() that are
    // pending, found without a pass over every key of the scan (tens of thousands, against the window's tiles).
    if (projection_.tilesMeeting(wlo, whi, i0, i1, j0, j1))
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
        {
          const int index = j * projection_.cols() + i;
          octomap::OcTreeKey lo, hi;
          if (pending_[index] != 1 || !projection_.keyBox(i, j, lo, hi))
            continue;
          bool touched = false;
          for (unsigned kz = std::max(lo[2], wlo[2]); kz <= std::min(hi[2], whi[2]) && !touched; ++kz)
            for (unsigned ky = std::max(lo[1], wlo[1]); ky <= std::min(hi[1], whi[1]) && !touched; ++ky)
              for (unsigned kx = std::max(lo[0], wlo[0]); kx <= std::min(hi[0], whi[0]) && !touched; ++kx)
                touched = map_.touchedLast(octomap::OcTreeKey(kx, ky, kz));
          if (touched)
            seen(index);
        }
  }
  else
    forEachTileOf(projection_, map_.lastRayKeys(), seen);
  std::sort(touched_.begin(), touched_.end());  // deterministic order
  std::size_t changed = 0;
  for (const int index : touched_)
  {
    pending_[index] = 1;
    if (model.state(model.tileAt(index)) != TileState::kObstacle || projection_.classes()[index] != TileClass::kFree)
    {
      pending_[index] = 0;  // no longer an obstacle of M, or the projection is no longer free
      --pending_count_;
      continue;
    }
    const std::size_t kept = stats_.kept_obstacles;  // counted when it was kept first
    changed += reopen(index, model) ? 1 : 0;
    stats_.kept_obstacles = kept;
  }
  return changed;
}

}  // namespace mapping
}  // namespace online_coverage
