<!-- Online coverage of a simulated world: a nodelet manager with the simulated robot (laser, tf, /clock)
     and the coverage nodelet named "coverage" (topics /coverage/status, /coverage/markers, ...).
     roslaunch online_coverage demo.launch map:=$(rospack find online_coverage)/maps/map4.yaml planner:=online_coverage/AStarSPT -->
<launch>
  <arg name="map" default="$(find online_coverage)/maps/map1.yaml" doc="map_server YAML of the simulated world"/>
  <arg name="planner" default="online_coverage/TWPS" doc="backtracking planner plugin"/>
  <arg name="criterion" default="eq5" doc="eq2 or eq5"/>
  <arg name="selection" default="euclidean" doc="euclidean (Eq. 4) or geodesic"/>
  <arg name="rviz" default="false" doc="open rviz with rviz/coverage.rviz"/>
  <arg name="speed" default="10.0" doc="simulated seconds per wall second"/>
  <arg name="output_dir" default="$(env HOME)/.ros/online_coverage" doc="where ~save writes octomap.bt and run.json"/>
  <arg name="grid_origin" default="[]" doc="[x, y] [m]: tiles lie on multiples of the tile size from it ([]: from the map frame's origin)"/>
  <arg name="grid_size" default="[]" doc="[width, height] [m]: a fixed tile grid from grid_origin ([]: the grid grows with the map)"/>
  <arg name="coverage_polygon" default="[]" doc="the area to cover, [[x, y], ...] in the map frame ([]: everywhere); tiles outside are never planned"/>
  <arg name="watch" default="false" doc="run coverage_watch: progress lines, save and exit when complete"/>
  <arg name="timeout" default="600" doc="coverage_watch's limit [s of wall time]"/>
  <arg name="beams" default="360" doc="beams of the simulated laser per scan"/>
  <arg name="range_max" default="8.0" doc="range of the simulated laser [m]"/>
  <arg name="scan_rate" default="10.0" doc="scans per second of simulated time [Hz]"/>
  <arg name="range_noise" default="0.0" doc="the simulated laser's range noise, standard deviation [m]"/>
  <arg name="angular_noise" default="0.0" doc="the simulated laser's direction noise, standard deviation [rad]"/>
  <arg name="mount_x" default="0.0" doc="the simulated laser's position on the robot, forward [m] (tf base_link -> laser)"/>
  <arg name="mount_y" default="0.0" doc="the simulated laser's position on the robot, to the left [m]"/>
  <arg name="use_move_base" default="false" doc="drive the robot through its move_base action server instead of the goal topic"/>
  <arg name="robot_radius" default="0.1" doc="robot radius [m]; tiles are 2 x robot_radius"/>
  <arg name="max_speed" default="0.5" doc="the simulated robot's top speed [m/s]"/>
  <arg name="goal_tolerance" default="0.1" doc="the coverage's arrival distance at a waypoint [m], at most one tile"/>
  <arg name="progress_timeout" default="20.0" doc="seconds without progress before a goal is retried, then given up"/>
  <arg name="continuous_lanes" default="true" doc="one goal per lane (false: one goal per tile)"/>
  <arg name="xy_goal_tolerance" default="0.1" doc="the simulated move_base's goal tolerance [m]"/>
  <arg name="abort_every" default="0" doc="the simulated move_base aborts every n-th goal (0: never)"/>
  <arg name="resume" default="false" doc="continue the run saved in output_dir (its state.json, by ~save or the autosave)"/>
  <arg name="autosave_period" default="30.0" doc="[s] write the run state into output_dir this often (0: off)"/>
  <arg name="start" default="[]" doc="the simulated robot's start [x, y] in metres ([]: near the map centre)"/>
  <arg name="start_yaw" default="0.0" doc="the simulated robot's start heading [rad]"/>
  <arg name="watch_required" default="true" doc="with watch: the launch ends when coverage_watch exits (complete, or timeout); false: it keeps running"/>
  <arg name="obstacles" default="" doc="a scenario file (maps/scenarios/*.yaml): moving obstacles the simulated laser sees ('': none)"/>
  <arg name="clear_obstacles" default="false" doc="the coverage's ~clear_obstacles: obstacle tiles seen free again become free (true with moving obstacles)"/>
  <arg name="wait_for_clear" default="10.0" doc="the coverage's ~wait_for_clear [s]"/>
  <arg name="rviz_required" default="false" doc="with rviz: the launch ends when rviz is closed (scripts/demo.sh --rviz)"/>

  <param name="/use_sim_time" value="true"/>

  <!-- required: a nodelet that cannot start (its FATAL makes its loader exit) or a dying manager ends the
       whole launch, so that a headless launch fails fast instead of running on without it. -->
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen" required="true"/>

  <node pkg="nodelet" type="nodelet" name="simulated_robot" output="screen" required="true"
        args="load online_coverage/SimulatedRobotNodelet manager --no-bond">
    <rosparam command="load" file="$(find online_coverage)/config/simulated_robot.yaml"/>
    <param name="map" value="$(arg map)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="publish_clock" value="true"/>
    <param name="beams" value="$(arg beams)"/>
    <param name="range_max" value="$(arg range_max)"/>
    <param name="scan_rate" value="$(arg scan_rate)"/>
    <param name="range_noise" value="$(arg range_noise)"/>
    <param name="angular_noise" value="$(arg angular_noise)"/>
    <param name="mount_x" value="$(arg mount_x)"/>
    <param name="mount_y" value="$(arg mount_y)"/>
    <param name="robot_radius" value="$(arg robot_radius)"/>
    <param name="max_speed" value="$(arg max_speed)"/>
    <param name="xy_goal_tolerance" value="$(arg xy_goal_tolerance)"/>
    <param name="abort_every" value="$(arg abort_every)"/>
    <param name="start_yaw" value="$(arg start_yaw)"/>
    <param name="obstacles" value="$(arg obstacles)"/>
    <rosparam param="start" subst_value="true">$(arg start)</rosparam>
    <remap unless="$(arg use_move_base)" from="goal" to="coverage/goal"/>
    <remap if="$(arg use_move_base)" from="goal" to="simulated_robot/unused_goal"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="coverage" output="screen" required="true"
        args="load online_coverage/CoverageNodelet manager --no-bond">
    <rosparam command="load" file="$(find online_coverage)/config/coverage.yaml"/>
    <param name="backtracking_planner" value="$(arg planner)"/>
    <param name="criterion" value="$(arg criterion)"/>
    <param name="selection" value="$(arg selection)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="use_move_base" value="$(arg use_move_base)"/>
    <param name="robot_radius" value="$(arg robot_radius)"/>
    <param name="goal_tolerance" value="$(arg goal_tolerance)"/>
    <param name="progress_timeout" value="$(arg progress_timeout)"/>
    <param name="continuous_lanes" value="$(arg continuous_lanes)"/>
    <param name="clear_obstacles" value="$(arg clear_obstacles)"/>
    <param name="wait_for_clear" value="$(arg wait_for_clear)"/>
    <rosparam param="grid_origin" subst_value="true">$(arg grid_origin)</rosparam>
    <rosparam param="grid_size" subst_value="true">$(arg grid_size)</rosparam>
    <rosparam param="coverage_polygon" subst_value="true">$(arg coverage_polygon)</rosparam>
    <param name="map_name" value="$(arg map)"/>
    <param name="autosave_period" value="$(arg autosave_period)"/>
    <param if="$(arg resume)" name="resume_from" value="$(arg output_dir)"/>
  </node>

  <node if="$(arg watch)" pkg="online_coverage" type="coverage_watch" name="coverage_watch" output="screen" required="$(arg watch_required)">
    <param name="timeout" value="$(arg timeout)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" required="$(arg rviz_required)"
        args="-d $(find online_coverage)/rviz/coverage.rviz"/>
</launch>
