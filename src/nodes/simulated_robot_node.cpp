// simulated_robot_node: the simulated robot as a plain node.
#include <online_coverage/ros/simulated_robot.h>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "simulated_robot");
  // Handles that outlive the object: when the last NodeHandle goes, roscpp shuts down and with it the
  // logging that reports why construction failed.
  ros::NodeHandle nh, pnh("~");
  try
  {
    online_coverage::SimulatedRobot robot(nh, pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL_STREAM("simulated_robot_node cannot start: " << e.what());
    return 1;
  }
  return 0;
}
