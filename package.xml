<?xml version="1.0"?>
<package format="2">
  <name>online_coverage</name>
  <version>0.1.0</version>
  <description>
    Online complete coverage of unknown workspaces: boustrophedon motion on robot-size tiles, backtracking-point
    detection (Eq. 2 / Eq. 5) and pluggable backtracking planners (TWPS, A*SPT, D* Lite, A*), after Khan et al.,
    "Online complete coverage path planning using two-way proximity search", Intelligent Service Robotics 2017.
  </description>
  <maintainer email="online-coverage@example.org">online_coverage developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>pluginlib</depend>
  <depend>class_loader</depend>
  <build_depend>eigen</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <build_depend>libstb-dev</build_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <exec_depend>yaml-cpp</exec_depend>
  <test_depend>gtest</test_depend>

  <export>
    <online_coverage plugin="${prefix}/planner_plugins.xml"/>
  </export>
</package>
