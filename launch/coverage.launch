<!-- The coverage nodelet alone, for a robot that already has a laser, tf (map -> odom -> base_link ->
     laser, e.g. from gmapping, cartographer or amcl) and move_base. It sends its goals to move_base and
     reads their outcomes; the tiles, markers and status are under /coverage/.
     roslaunch online_coverage coverage.launch robot_radius:=0.17 scan:=/scan
     Bring-up notes: README, "Running on a robot". -->
<launch>
  <arg name="robot_radius" default="0.17" doc="robot radius [m] (TurtleBot3 Burger: about 0.1, Waffle: 0.17); tiles are 2 x robot_radius"/>
  <arg name="planner" default="online_coverage/TWPS" doc="backtracking planner plugin"/>
  <arg name="criterion" default="eq5" doc="eq2 or eq5"/>
  <arg name="scan" default="scan" doc="sensor_msgs/LaserScan topic"/>
  <arg name="map_frame" default="map" doc="the fixed frame of SLAM or localisation"/>
  <arg name="base_frame" default="base_link" doc="the robot's base frame"/>
  <arg name="move_base" default="move_base" doc="move_base's action namespace"/>
  <arg name="goal_tolerance" default="0.15" doc="arrival at a waypoint [m], at most one tile; keep move_base's xy_goal_tolerance at most robot_radius"/>
  <arg name="progress_timeout" default="30.0" doc="seconds without progress before a goal is retried, then given up"/>
  <arg name="grid_origin" default="[]" doc="[x, y] [m] in map_frame: tiles lie on multiples of the tile size from it ([]: from the frame's origin)"/>
  <arg name="grid_size" default="[]" doc="[width, height] [m]: a fixed tile grid from grid_origin ([]: the grid grows with the map)"/>
  <arg name="coverage_polygon" default="[]" doc="the area to cover, [[x, y], ...] in the map frame ([]: everywhere); tiles outside are never planned"/>
  <arg name="max_range" default="8.0" doc="range limit of the laser for mapping [m]"/>
  <arg name="hit_offset" default="0.0" doc="~hit_offset [m]: a hit is inserted this far beyond its measured range, so range noise does not mark the free tile before a wall (0.025 only for a laser with 1 cm noise: without noise thin walls vanish)"/>
  <arg name="noise_offset" default="2.0" doc="~noise_offset: hits are moved on by this many deviations of the range noise estimated from the scans (at most half a voxel; a noise-free laser gets none; 0: off)"/>
  <arg name="output_dir" default="$(env HOME)/.ros/online_coverage" doc="where ~save and ~snapshot write"/>
  <arg name="manager" default="" doc="an existing nodelet manager to load into (empty: a standalone nodelet)"/>
  <arg name="rviz" default="false" doc="open rviz with rviz/coverage.rviz"/>

  <node pkg="nodelet" type="nodelet" name="coverage" output="screen" required="true"
        args="$(eval 'load online_coverage/CoverageNodelet ' + manager if manager else 'standalone online_coverage/CoverageNodelet')">
    <rosparam command="load" file="$(find online_coverage)/config/coverage.yaml"/>
    <param name="backtracking_planner" value="$(arg planner)"/>
    <param name="criterion" value="$(arg criterion)"/>
    <param name="robot_radius" value="$(arg robot_radius)"/>
    <param name="scan_topic" value="$(arg scan)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="use_move_base" value="true"/>
    <param name="move_base_action" value="$(arg move_base)"/>
    <param name="goal_tolerance" value="$(arg goal_tolerance)"/>
    <param name="progress_timeout" value="$(arg progress_timeout)"/>
    <param name="max_range" value="$(arg max_range)"/>
    <param name="hit_offset" value="$(arg hit_offset)"/>
    <param name="noise_offset" value="$(arg noise_offset)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <rosparam param="grid_origin" subst_value="true">$(arg grid_origin)</rosparam>
    <rosparam param="grid_size" subst_value="true">$(arg grid_size)</rosparam>
    <rosparam param="coverage_polygon" subst_value="true">$(arg coverage_polygon)</rosparam>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find online_coverage)/rviz/coverage.rviz"/>
</launch>
