// The sensing interface: the only way the coverage loop learns the world.
#pragma once

#include <online_coverage/core/coverage_model.h>
#include <online_coverage/core/map_io.h>

#include <cstddef>

namespace online_coverage
{
/// What one reading did to M.
struct SenseResult
{
  std::size_t changed_tiles = 0;     //!< tiles whose state changed
  std::size_t skipped_readings = 0;  //!< readings rejected as invalid (NaN, out of range, ...)
};

/**
 * A sensor updates the coverage model from the robot's pose. Implementations only ever reveal what a
 * real sensor at that pose could see; planners then use nothing but the model. A later range sensor
 * (OctoMap projection) implements the same interface.
 */
class Sensor
{
public:
  virtual ~Sensor() = default;
  Sensor(const Sensor&) = delete;
  Sensor& operator=(const Sensor&) = delete;

  /// Takes one reading at the given map-frame pose and applies it to the model.
  virtual SenseResult sense(const Pose2D& pose, CoverageModel& model) = 0;

  /// A short name for logs and tables ("neighbours", "laser").
  virtual const char* name() const = 0;

protected:
  Sensor() = default;
};

/// The neighbour sensor: reveals the robot's tile and its 8 neighbours from the ground truth.
class NeighbourSensor final : public Sensor
{
public:
  /// The ground truth must outlive the sensor and have the model's grid, or (a model with growth enabled)
  /// a grid on the same tile boundaries: then the model grows to hold the 3 x 3 tiles around the robot.
  explicit NeighbourSensor(const GroundTruth& truth) : truth_(truth) {}

  SenseResult sense(const Pose2D& pose, CoverageModel& model) override;
  const char* name() const override { return "neighbours"; }

private:
  const GroundTruth& truth_;
};

/// A coverage model with the ground truth's grid, every tile unknown.
CoverageModel makeModel(const GroundTruth& truth);

}  // namespace online_coverage
