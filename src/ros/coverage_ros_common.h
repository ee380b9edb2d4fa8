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
