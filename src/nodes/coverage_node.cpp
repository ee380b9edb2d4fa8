// coverage_node: the coverage nodelet's work as a plain node, for those who do not use a manager.
#include <online_coverage/ros/coverage_ros.h>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "coverage");
  // Handles that outlive the object: when the last NodeHandle goes, roscpp shuts down and with it the
  // logging that reports why construction failed.
  ros::NodeHandle nh, pnh("~");
  try
  {
    online_coverage::CoverageRos coverage(nh, pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL_STREAM("coverage_node cannot start: " << e.what());
    return 1;
  }
  return 0;
}
