// online_coverage/CoverageNodelet: constructs CoverageRos; all the work is there.
#include <online_coverage/ros/coverage_ros.h>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

namespace online_coverage
{
class CoverageNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      coverage_ = std::make_unique<CoverageRos>(getMTNodeHandle(), getMTPrivateNodeHandle());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL_STREAM("coverage nodelet cannot start: " << e.what());
      throw;  // the manager reports the failed load
    }
  }
  std::unique_ptr<CoverageRos> coverage_;
};
}  // namespace online_coverage

PLUGINLIB_EXPORT_CLASS(online_coverage::CoverageNodelet, nodelet::Nodelet)
