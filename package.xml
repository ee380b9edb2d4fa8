<?xml version="1.0"?>
<package format="2">
  <name>online_coverage</name>
  <version>0.1.0</version>
  <description>
    Online complete coverage of unknown workspaces: boustrophedon motion on robot-size tiles, backtracking-point
    detection (Eq. 2 / Eq. 5) and pluggable backtracking planners (TWPS, A*SPT, D* Lite, A*), after Khan et al.,
    "Online complete coverage path planning using two-way proximity search", Intelligent Service Robotics 2017.
    The tile model is projected from an OctoMap built online from range data; a nodelet drives the coverage,
    a simulated robot and launch files run it, rviz markers and OSMesa snapshots show it.
  </description>
  <maintainer email="online-coverage@example.org">online_coverage developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>class_loader</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>message_filters</depend>
  <depend>actionlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>octomap</depend>
  <depend>yaml-cpp</depend>
  <depend>freetype</depend>
  <depend>libpng-dev</depend>
  <depend>libjemalloc-dev</depend>
  <depend>rviz</depend>
  <depend>zlib</depend>
  <build_depend>message_generation</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>boost</build_depend>
  <build_depend>libstb-dev</build_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libosmesa6-dev</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>libosmesa6</exec_depend>
  <exec_depend>fonts-dejavu-core</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>

  <export>
    <online_coverage plugin="${prefix}/planner_plugins.xml"/>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <rviz plugin="${prefix}/rviz_plugins.xml"/>
  </export>
</package>
