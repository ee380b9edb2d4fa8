#include <online_coverage/mapping/scan_mapper.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace online_coverage
{
namespace mapping
{
namespace
{
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

void ScanMapperConfig::validate() const
{
  map.validate();
  projection.validate();
  if (!(reopen_probability > 0.0 && reopen_probability < map.occupancy_thres))
    throw std::invalid_argument("mapper: re-open probability " + std::to_string(reopen_probability) +
                                " must lie in (0, the occupancy threshold " + std::to_string(map.occupancy_thres) +
                                ")");
}

ScanMapper::ScanMapper(int cols, int rows, const Eigen::Vector2d& origin, double tile_size,
                       const ScanMapperConfig& config)
  : config_((config.validate(), config))
  , map_(config.map)
  , projection_(cols, rows, origin, tile_size, config.map.resolution, config.projection)
  , pending_(static_cast<std::size_t>(cols) * rows, 0)
{
}

ScanMapper::ScanMapper(const CoverageModel& grid, const ScanMapperConfig& config)
  : ScanMapper(grid.cols(), grid.rows(), grid.origin(), grid.tileSize(), config)
{
}

void ScanMapper::checkGrid(const CoverageModel& model) const
{
  if (model.cols() != projection_.cols() || model.rows() != projection_.rows())
    throw std::invalid_argument("mapper: the model's grid " + std::to_string(model.cols()) + " x " +
                                std::to_string(model.rows()) + " is not the projection's " +
                                std::to_string(projection_.cols()) + " x " + std::to_string(projection_.rows()));
}

SenseResult ScanMapper::insertScan(const LaserScan& scan, CoverageModel& model)
{
  checkGrid(model);
  const auto t0 = Clock::now();
  const InsertStats ins = map_.insertScan(scan);
  return apply(ins, since(t0), model);
}

SenseResult ScanMapper::insertCloud(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
                                    double max_range, CoverageModel& model)
{
  checkGrid(model);
  const auto t0 = Clock::now();
  const InsertStats ins = map_.insertPoints(origin, points, max_range);
  return apply(ins, since(t0), model);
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
  const auto t0 = Clock::now();
  const auto changes = projection_.update(map_.tree(), map_.takeChangedKeys());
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
  stats_.projection_seconds += since(t0);
  return result;
}

bool ScanMapper::reopen(int index, CoverageModel& model)
{
  const int cols = projection_.cols();
  const float max_logodds = octomap::logodds(config_.reopen_probability);
  if (config_.clear_obstacles && projection_.clearlyFree(map_.tree(), index % cols, index / cols, max_logodds) &&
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
  if (config_.clear_obstacles && !pending_[index])
  {
    pending_[index] = 1;
    ++pending_count_;
  }
  return false;
}

std::size_t ScanMapper::recheckPending(CoverageModel& model)
{
  touched_.clear();
  const int cols = projection_.cols();
  for (const octomap::OcTreeKey& key : map_.lastRayKeys())
  {
    int i0, i1, j0, j1;
    if (!projection_.tilesOf(key, i0, i1, j0, j1))
      continue;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (pending_[j * cols + i] == 1)
        {
          pending_[j * cols + i] = 2;  // seen in this scan
          touched_.push_back(j * cols + i);
        }
  }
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
