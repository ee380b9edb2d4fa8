#include <online_coverage/core/sensor.h>

namespace online_coverage
{
SenseResult NeighbourSensor::sense(const Pose2D& pose, CoverageModel& model)
{
  SenseResult result;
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
