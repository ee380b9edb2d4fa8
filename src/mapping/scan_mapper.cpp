#include <online_coverage/mapping/scan_mapper.h>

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
}

ScanMapper::ScanMapper(int cols, int rows, const Eigen::Vector2d& origin, double tile_size,
                       const ScanMapperConfig& config)
  : config_((config.validate(), config))
  , map_(config.map)
  , projection_(cols, rows, origin, tile_size, config.map.resolution, config.projection)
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
    if (c.after == TileClass::kObstacle)
    {
      if (model.state(t) == TileState::kCovered)
        ++stats_.suppressed_obstacles;
      else
        changed = model.observe(t, Observation::kObstacle);
    }
    else if (c.after == TileClass::kFree)
    {
      if (model.state(t) == TileState::kObstacle && !config_.clear_obstacles)
        ++stats_.kept_obstacles;
      else
        changed = model.observe(t, Observation::kFree);
    }
    result.changed_tiles += changed ? 1 : 0;
  }
  stats_.projection_seconds += since(t0);
  return result;
}

}  // namespace mapping
}  // namespace online_coverage
