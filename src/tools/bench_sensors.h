// How coverage_bench loads its worlds and builds its sensors (one place, so that sensors can be added).
#pragma once

#include <online_coverage/core/map_io.h>
#include <online_coverage/core/sensor.h>

#include <memory>
#include <string>
#include <vector>

namespace online_coverage
{
namespace bench
{
/// Sensor selection and its parameters, from the command line.
struct SensorOptions
{
  std::string name = "neighbours";  //!< neighbours
};

/// If argv[k] is a sensor flag, consumes it (and its value, advancing k) and returns true.
/// Calls `fail` with a message on a bad value.
bool parseSensorFlag(int argc, char** argv, int& k, SensorOptions& options, void (*fail)(const std::string&));

/// Checks the options once all flags are read. @return an error message, empty when fine.
std::string validateSensorOptions(const SensorOptions& options);

/// Lines of --help for the sensor flags.
const char* sensorUsage();

/// Loads a ground-truth world for the benchmark (map_server YAML). @throws MapLoadError
GroundTruth loadWorld(const std::string& path, double robot_radius);

/// The sensor of one run; it may keep state (an online map), so each run gets a new one.
std::unique_ptr<Sensor> makeSensor(const SensorOptions& options, const GroundTruth& truth);

}  // namespace bench
}  // namespace online_coverage
