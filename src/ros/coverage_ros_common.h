// Shared by the files of CoverageRos (src/ros/coverage_ros*.cpp): the logger name, the clock and the small
// helpers they all use. Private to the library: not installed.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace online_coverage
{
namespace coverage_ros_detail
{
constexpr const char* kLogger = "coverage";
/// How long a move_base success waits for a robot pose as new as itself [s of ROS time] (deliverOutcomes).
constexpr double kSuccessPoseWait = 2.0;
using SteadyClock = std::chrono::steady_clock;

/// "a, b, c"
inline std::string joined(const std::vector<std::string>& v)
{
  std::string out;
  for (const auto& s : v)
    out += (out.empty() ? "" : ", ") + s;
  return out;
}
}  // namespace coverage_ros_detail
}  // namespace online_coverage
