// How coverage_bench loads its worlds and builds its sensors (one place, so that sensors can be added).
#pragma once

#include <online_coverage/core/map_io.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/mapping/laser_sensor.h>

#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace online_coverage
{
namespace cli
{
class Args;
}

namespace bench
{
/// Sensor selection and its parameters, from the command line.
/// The default laser with confirm_scans set.
inline mapping::LaserSensorConfig withConfirmScans(int n)
{
  mapping::LaserSensorConfig c;
  c.confirm_scans = n;
  return c;
}

struct SensorOptions
{
  std::string name = "laser";  //!< laser (default) or neighbours
  /// the laser, its OcTree and the projection (used by `laser`); stray hits heal as in the nodelet (~confirm_scans 5)
  mapping::LaserSensorConfig laser = withConfirmScans(5);
  std::string save_octomap;            //!< write each run's online OcTree here (.bt); empty: don't
  bool clear_obstacles_given = false;  //!< --clear-obstacles was given (--dynamic otherwise clears obstacle tiles)
  bool voxel_given = false;            //!< --voxel was given; otherwise each run's voxel is
                                       //!< mapping::alignedVoxelSize(tile, grid origin) (at most 0.05 / 0.025 m)
};

/// If the current argument is a sensor flag, consumes it and its value and returns true; a bad value is one
/// error line (cli::fail).
bool parseSensorFlag(cli::Args& args, SensorOptions& options);

/// Checks the options once all flags are read. @return an error message, empty when fine.
std::string validateSensorOptions(const SensorOptions& options);

/// Lines of --help for the sensor flags.
const char* sensorUsage();

/// Loads a ground-truth world for the benchmark: a map_server YAML, or a .bt/.ot OctoMap sliced at the
/// default height band. @throws MapLoadError
GroundTruth loadWorld(const std::string& path, double robot_radius);
/// The same, slicing an OctoMap at the options' height band (--height-band). @throws MapLoadError
GroundTruth loadWorld(const std::string& path, double robot_radius, const SensorOptions& options);

/// The sensor of one run; it may keep state (an online map), so each run gets a new one.
std::unique_ptr<Sensor> makeSensor(const SensorOptions& options, const GroundTruth& truth);

/**
 * Call after each run with the run's sensor: for the laser, prints its counters (scans, skipped readings,
 * rays per second, OcTree size and memory) to `log` and writes the online OcTree when --save-octomap was
 * given. In FILE, "{map}" and "{planner}" are replaced by the map stem and the planner; without them a
 * second run writes FILE with "_<map>_<planner>" before the extension, so no run overwrites another.
 * @return an error message (the file could not be written), empty when fine.
 */
std::string afterRun(const SensorOptions& options, const Sensor& sensor, const std::string& map,
                     const std::string& planner, std::ostream& log);

}  // namespace bench
}  // namespace online_coverage
