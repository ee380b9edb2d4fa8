// online_coverage/SimulatedRobotNodelet: constructs SimulatedRobot; all the work is there.
#include <online_coverage/ros/simulated_robot.h>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

namespace online_coverage
{
class SimulatedRobotNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      robot_ = std::make_unique<SimulatedRobot>(getMTNodeHandle(), getMTPrivateNodeHandle());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL_STREAM("simulated robot cannot start: " << e.what());
      throw;
    }
  }
  std::unique_ptr<SimulatedRobot> robot_;
};
}  // namespace online_coverage

PLUGINLIB_EXPORT_CLASS(online_coverage::SimulatedRobotNodelet, nodelet::Nodelet)
