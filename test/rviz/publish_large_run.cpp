// A load generator for rviz: runs the coverage (neighbour sensor, TWPS) on a generated COLS x ROWS-tile
// building, then publishes what the coverage nodelet would for it at ~visualization_rate, on the nodelet's
// topics: /coverage/tiles, /coverage/regions, /coverage/markers (and a map -> base_link tf for the
// footprint). Used to measure rviz's frame rate with rviz/coverage.rviz on a large run (README, rviz).
//   publish_large_run [COLS ROWS [RATE_HZ]]     (default 1000 1000 2)
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/ros/visualization.h>

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cstdlib>
#include <string>

namespace oc = online_coverage;

int main(int argc, char** argv)
{
  ros::init(argc, argv, "publish_large_run");
  const int cols = argc > 2 ? std::atoi(argv[1]) : 1000;
  const int rows = argc > 2 ? std::atoi(argv[2]) : 1000;
  const double rate = argc > 3 ? std::atof(argv[3]) : 2.0;
  if (cols < 10 || rows < 10 || cols > 5000 || rows > 5000 || !(rate > 0.0))
  {
    ROS_FATAL_STREAM("publish_large_run: COLS and ROWS must be 10..5000 and RATE_HZ > 0 (got " << cols << " " << rows
                                                                                               << " " << rate << ")");
    return 2;
  }
  ros::NodeHandle nh;
  const oc::GroundTruth truth = oc::generateRooms(cols, rows, 7);
  oc::CoverageModel model = oc::makeModel(truth);
  oc::NeighbourSensor sensor(truth);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  const oc::Tile start = oc::defaultStart(truth);
  auto sense = [&](const oc::Tile& t) {
    const Eigen::Vector2d c = model.tileCenter(t);
    sensor.sense(oc::Pose2D{ c.x(), c.y(), 0.0 }, model);
  };
  sense(start);
  engine.start(start);
  for (std::size_t k = 0; k < 2 * model.size() + 2; ++k)
  {
    const oc::CoverageStep s = engine.step();
    if (s.type == oc::StepType::kComplete)
      break;
    sense(s.to);
  }
  ROS_INFO_STREAM("publish_large_run: " << cols << "x" << rows << " tiles, " << engine.regions().size()
                                        << " regions; publishing at " << rate << " Hz");

  auto tiles_pub = nh.advertise<nav_msgs::OccupancyGrid>("/coverage/tiles", 1, true);
  auto regions_pub = nh.advertise<nav_msgs::OccupancyGrid>("/coverage/regions", 1, true);
  auto markers_pub = nh.advertise<visualization_msgs::MarkerArray>("/coverage/markers", 1, true);
  tf2_ros::TransformBroadcaster tf;
  const Eigen::Vector2d robot = model.tileCenter(engine.robot());
  ros::Rate r(rate);
  while (ros::ok())
  {
    const ros::Time now = ros::Time::now();
    tiles_pub.publish(oc::makeTileGrid(model, "map", now));
    regions_pub.publish(oc::makeRegionGrid(engine, model, "map", now));
    auto markers = oc::makeCoverageMarkers(engine, model, "map", now, engine.regions().back().start);
    for (auto& m : oc::makeFootprintMarkers(0.1, "base_link"))
      markers.markers.push_back(m);
    markers_pub.publish(markers);
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = "map";
    t.child_frame_id = "base_link";
    t.transform.translation.x = robot.x();
    t.transform.translation.y = robot.y();
    t.transform.rotation.w = 1.0;
    tf.sendTransform(t);
    ros::spinOnce();
    r.sleep();
  }
  return 0;
}
