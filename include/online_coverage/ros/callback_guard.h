// Timer and subscriber callbacks must not throw: roscpp passes the exception on to the spinner thread, which
// ends the process, a nodelet manager with every nodelet in it. guardCallback runs a callback's body and turns
// anything it throws into one ROS_ERROR naming the callback, at most every 5 s per callback.
#pragma once

#include <ros/console.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <string>

namespace online_coverage
{
/// Runs body(); @return false when it threw (std::exception or anything else), after logging it under the
/// logger `name` ("ros.online_coverage.<name>"). The throttle is on the steady clock, not ros::Time: it needs
/// no node and no /clock.
template <class Body>
bool guardCallback(const char* name, const char* what, Body&& body) noexcept
{
  std::string error;
  try
  {
    body();
    return true;
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  catch (...)
  {
    error = "an unknown exception";
  }
  static std::atomic<long long> last_ms{ -1000000 };  // one per callback (each body is its own type)
  const long long now_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
  if (now_ms - last_ms.load() >= 5000)
  {
    last_ms = now_ms;
    ROS_ERROR_STREAM_NAMED(name, what << " failed, the nodelet runs on: " << error);
  }
  return false;
}
}  // namespace online_coverage
