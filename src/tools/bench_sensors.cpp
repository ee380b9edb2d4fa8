#include "bench_sensors.h"

namespace online_coverage
{
namespace bench
{
bool parseSensorFlag(int argc, char** argv, int& k, SensorOptions& options, void (*fail)(const std::string&))
{
  const std::string a = argv[k];
  if (a != "--sensor")
    return false;
  if (k + 1 >= argc)
    fail("--sensor needs a value (see --help)");
  options.name = argv[++k];
  return true;
}

std::string validateSensorOptions(const SensorOptions& options)
{
  if (options.name != "neighbours")
    return "--sensor: '" + options.name + "' is not available (available: neighbours)";
  return {};
}

const char* sensorUsage()
{
  return "  --sensor NAME       neighbours (default): reveals the 8 neighbours of the robot's tile\n";
}

GroundTruth loadWorld(const std::string& path, double robot_radius) { return loadGroundTruth(path, robot_radius); }

std::unique_ptr<Sensor> makeSensor(const SensorOptions& /*options*/, const GroundTruth& truth)
{
  return std::make_unique<NeighbourSensor>(truth);
}

}  // namespace bench
}  // namespace online_coverage
