#include <online_coverage/core/sensor.h>

namespace online_coverage
{
SenseResult NeighbourSensor::sense(const Pose2D& pose, CoverageModel& model)
{
  SenseResult result;
  if (model.growthPolicy().enabled)
  {
    // A growing model: its grid is the truth's, moved by whole tiles; tiles are matched by their
    // centres in the map frame, and the model grows first so that the 3 x 3 tiles around the robot are in it.
    const Eigen::Vector2d p(pose.x, pose.y);
    if (!p.allFinite() || !truth_.tileAt(p))
    {
      ++result.skipped_readings;
      return result;
    }
    Tile c = model.worldToTileUnchecked(p);
    if (const auto shift = model.growToInclude(Tile{ c.i - 1, c.j - 1 }, Tile{ c.i + 1, c.j + 1 }))
      c = shift->apply(c);
    auto reveal = [&](const Tile& t) {
      const auto truth_tile = truth_.tileAt(model.tileCenter(t));
      const bool free = truth_tile && truth_.isFree(*truth_tile);
      if (model.observe(t, free ? Observation::kFree : Observation::kObstacle))
        ++result.changed_tiles;
    };
    reveal(c);
    for (const Tile& d : kNeighbourOffsets)
      reveal(c + d);
    return result;
  }
  const auto centre = model.worldToTile(Eigen::Vector2d(pose.x, pose.y));
  if (!centre)
  {
    ++result.skipped_readings;
    return result;
  }
  auto reveal = [&](const Tile& t) {
    if (model.observe(t, truth_.isFree(t) ? Observation::kFree : Observation::kObstacle))
      ++result.changed_tiles;
  };
  reveal(*centre);
  for (const Tile& d : kNeighbourOffsets)
    reveal(*centre + d);
  return result;
}

CoverageModel makeModel(const GroundTruth& truth)
{
  return CoverageModel(truth.cols, truth.rows, truth.origin, truth.tile_size);
}

}  // namespace online_coverage
