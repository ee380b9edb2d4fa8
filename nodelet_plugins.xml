<library path="lib/libonline_coverage_nodelets">
  <class name="online_coverage/CoverageNodelet" type="online_coverage::CoverageNodelet" base_class_type="nodelet::Nodelet">
    <description>Online complete coverage: maps range data into an OctoMap, projects it onto robot-size tiles, drives boustrophedon coverage with a pluginlib backtracking planner, publishes tiles, paths, markers and status.</description>
  </class>
  <class name="online_coverage/SimulatedRobotNodelet" type="online_coverage::SimulatedRobotNodelet" base_class_type="nodelet::Nodelet">
    <description>A kinematic robot with a simulated planar laser on a map_server map: tf, LaserScan, goal topic and move_base action, optional /clock.</description>
  </class>
</library>
