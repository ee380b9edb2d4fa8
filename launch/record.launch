<!-- Records what bag.launch needs to replay a run: the laser scans, tf and the clock.
     roslaunch online_coverage record.launch bag:=/tmp/run.bag duration:=30  (next to demo.launch) -->
<launch>
  <arg name="bag" default="$(env HOME)/.ros/online_coverage/run.bag"/>
  <arg name="duration" default="60" doc="[s]"/>
  <arg name="topics" default="/scan /tf /tf_static"/>
  <node pkg="rosbag" type="record" name="recorder" args="-O $(arg bag) --duration=$(arg duration) $(arg topics)" output="screen"/>
</launch>
