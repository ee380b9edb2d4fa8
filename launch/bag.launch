<!-- Passive coverage from a recorded bag: rosbag play -clock and the coverage nodelet with ~drive false.
     It maps from the recorded scans and tf and shows the plan the robot would follow on what it has seen. -->
<launch>
  <arg name="bag" doc="the bag to play (record it with record.launch)"/>
  <arg name="planner" default="online_coverage/TWPS" doc="backtracking planner plugin of the preview"/>
  <arg name="criterion" default="eq5" doc="eq2 or eq5"/>
  <arg name="rate" default="1.0" doc="rosbag play rate"/>
  <arg name="rviz" default="false" doc="open rviz with rviz/coverage.rviz"/>
  <arg name="output_dir" default="$(env HOME)/.ros/online_coverage" doc="where ~save and the autosave write"/>
  <arg name="grid_origin" default="[]" doc="[x, y] [m]: tiles lie on multiples of the tile size from it ([]: from the map frame's origin)"/>
  <arg name="grid_size" default="[]" doc="[width, height] [m]: a fixed tile grid from grid_origin ([]: the grid grows with the map)"/>
  <arg name="coverage_polygon" default="[]" doc="the area to cover, [[x, y], ...] in the map frame ([]: everywhere); tiles outside are never planned"/>
  <arg name="robot_radius" default="0.1" doc="robot radius [m] of the recorded robot; tiles are 2 x robot_radius"/>
  <arg name="resume" default="false" doc="continue from the state saved in output_dir (~save or the autosave)"/>
  <arg name="autosave_period" default="30.0" doc="[s] write the state into output_dir this often (0: off)"/>
  <arg name="topics" default="/scan /tf /tf_static" doc="the bag's topics to play"/>
  <arg name="wait" default="true"
       doc="start playing only when every played topic has a subscriber (the nodelet is up): no scan is lost"/>
  <arg name="max_range" default="8.0" doc="~max_range: clearing and insertion limit of every beam [m]"/>
  <arg name="hit_offset" default="0.0" doc="~hit_offset [m]: a hit is inserted this far beyond its measured range (0.025 only for a laser with 1 cm noise: without noise thin walls vanish)"/>
  <arg name="noise_offset" default="2.0" doc="~noise_offset: hits are moved on by this many deviations of the range noise estimated from the scans (at most half a voxel; a noise-free laser gets none; 0: off)"/>

  <param name="/use_sim_time" value="true"/>
  <node if="$(arg wait)" pkg="rosbag" type="play" name="player" required="false"
        args="--clock --rate=$(arg rate) --wait-for-subscribers $(arg bag) --topics $(arg topics)"/>
  <node unless="$(arg wait)" pkg="rosbag" type="play" name="player" required="false"
        args="--clock --rate=$(arg rate) $(arg bag) --topics $(arg topics)"/>
  <!-- required: a nodelet that cannot start (its FATAL makes its loader exit) or a dying manager ends the
       whole launch, so that a headless launch fails fast instead of running on without it. -->
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen" required="true"/>
  <node pkg="nodelet" type="nodelet" name="coverage" output="screen" required="true"
        args="load online_coverage/CoverageNodelet manager --no-bond">
    <rosparam command="load" file="$(find online_coverage)/config/coverage.yaml"/>
    <param name="drive" value="false"/>
    <param name="backtracking_planner" value="$(arg planner)"/>
    <param name="criterion" value="$(arg criterion)"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="max_range" value="$(arg max_range)"/>
    <param name="hit_offset" value="$(arg hit_offset)"/>
    <param name="noise_offset" value="$(arg noise_offset)"/>
    <param name="robot_radius" value="$(arg robot_radius)"/>
    <rosparam param="grid_origin" subst_value="true">$(arg grid_origin)</rosparam>
    <rosparam param="grid_size" subst_value="true">$(arg grid_size)</rosparam>
    <rosparam param="coverage_polygon" subst_value="true">$(arg coverage_polygon)</rosparam>
    <param name="map_name" value="$(arg bag)"/>
    <param name="autosave_period" value="$(arg autosave_period)"/>
    <param if="$(arg resume)" name="resume_from" value="$(arg output_dir)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find online_coverage)/rviz/coverage.rviz"/>
</launch>
