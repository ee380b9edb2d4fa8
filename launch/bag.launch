<!-- Passive coverage from a recorded bag: rosbag play -clock and the coverage nodelet with ~drive false.
     It maps from the recorded scans and tf and shows the plan the robot would follow on what it has seen. -->
<launch>
  <arg name="bag" doc="the bag to play (record it with record.launch)"/>
  <arg name="planner" default="online_coverage/TWPS"/>
  <arg name="criterion" default="eq5"/>
  <arg name="rate" default="1.0" doc="rosbag play rate"/>
  <arg name="rviz" default="false"/>
  <arg name="output_dir" default="$(env HOME)/.ros/online_coverage"/>
  <arg name="grid_origin" default="[-1.0, -1.0]"/>
  <arg name="grid_size" default="[15.0, 15.0]"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" args="--clock --rate=$(arg rate) $(arg bag)" required="false"/>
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
    <rosparam param="grid_origin" subst_value="true">$(arg grid_origin)</rosparam>
    <rosparam param="grid_size" subst_value="true">$(arg grid_size)</rosparam>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find online_coverage)/rviz/coverage.rviz"/>
</launch>
