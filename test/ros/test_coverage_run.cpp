// rostest node: follows a simulated coverage (demo.launch) to completion and checks its topics.
// Parameters: ~map (the simulated world), ~expected_planner, ~robot_radius (0.1), ~min_rate (0.97),
// ~timeout (wall seconds, 240), ~max_unreachable (tiles reported unreachable allowed at the end; -1: any),
// ~max_goal_failures (failed tries allowed, the status's goal_failures: aborted, stopped short, ...; -1: any),
// ~path_poses_per_tile (poses of ~coverage_path per covered tile at least, 1; less when the simulation is so fast
// that the robot moves more than a tile between two poses),
// ~scenario: "area" (with ~coverage_polygon: no covered tile outside it), "" (none), "push" (someone else publishes
// goals to /coverage/goal for ~push_seconds of ROS time, from ~push_at of the ground truth's reachable tiles covered),
// "pause" (~pause for ~pause_seconds of ROS time at ~push_at, then ~resume, checking the services' answers).
#include "ros_test_support.h"

#include <online_coverage/CoverageStatus.h>
#include <online_coverage/core/coverage_area.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/ros/tile_colours.h>
#include <online_coverage/ros/visualization.h>

#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

namespace oc = online_coverage;
using testing_ros::waitFor;

class CoverageRunTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ros::NodeHandle pnh("~");
    ASSERT_TRUE(pnh.getParam("map", map_)) << "~map is required";
    pnh.param<std::string>("expected_planner", expected_planner_, "online_coverage/TWPS");
    pnh.param("robot_radius", robot_radius_, 0.1);
    pnh.param("min_rate", min_rate_, 0.97);
    pnh.param("range_noise", range_noise_, 0.0);
    pnh.param("timeout", timeout_, 240.0);
    pnh.param("max_unreachable", max_unreachable_, 0);
    pnh.param("max_goal_failures", max_goal_failures_, -1);
    pnh.param("path_poses_per_tile", path_poses_per_tile_, 1.0);
    XmlRpc::XmlRpcValue polygon;
    if (pnh.getParam("coverage_polygon", polygon) && polygon.getType() == XmlRpc::XmlRpcValue::TypeArray &&
        polygon.size() > 0)
    {
      const auto number = [](XmlRpc::XmlRpcValue& x) {
        return x.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(x))
                                                           : static_cast<double>(x);
      };
      std::vector<Eigen::Vector2d> v;
      for (int k = 0; k < polygon.size(); ++k)
        v.emplace_back(number(polygon[k][0]), number(polygon[k][1]));
      area_.emplace(v, "~coverage_polygon");
    }
    pnh.param<std::string>("scenario", scenario_, "");
    pnh.param("push_at", push_at_, 0.3);
    pnh.param("push_seconds", push_seconds_, 20.0);
    pnh.param("pause_seconds", pause_seconds_, 10.0);
    status_sub_ = nh_.subscribe<oc::CoverageStatus>("/coverage/status", 10,
                                                    [this](const oc::CoverageStatus::ConstPtr& s) { status_ = s; });
    markers_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>(
        "/coverage/markers", 1, [this](const visualization_msgs::MarkerArray::ConstPtr& m) { markers_ = m; });
    tiles_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
        "/coverage/tiles", 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& g) { tiles_ = g; });
    path_sub_ = nh_.subscribe<nav_msgs::Path>("/coverage/coverage_path", 1,
                                              [this](const nav_msgs::Path::ConstPtr& p) { coverage_path_ = p; });
    bt_sub_ = nh_.subscribe<nav_msgs::Path>("/coverage/backtracking_path", 1,
                                            [this](const nav_msgs::Path::ConstPtr& p) { backtracking_path_ = p; });
    collisions_sub_ = nh_.subscribe<std_msgs::UInt32>(
        "/simulated_robot/collisions", 1, [this](const std_msgs::UInt32::ConstPtr& c) { collisions_ = c->data; });
  }

  /// Spins for `seconds` of ROS time (simulated), calling each() every cycle.
  template <typename Each>
  void spinRos(double seconds, Each each)
  {
    const ros::Time end = ros::Time::now() + ros::Duration(seconds);
    const ros::WallTime wall_end = ros::WallTime::now() + ros::WallDuration(timeout_);
    while (ros::ok() && ros::Time::now() < end && ros::WallTime::now() < wall_end)
    {
      ros::spinOnce();
      each();
      ros::WallDuration(0.01).sleep();
    }
  }

  bool call(const std::string& service, std::string& message)
  {
    std_srvs::Trigger t;
    EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(10.0))) << service;
    EXPECT_TRUE(ros::service::call(service, t)) << service;
    message = t.response.message;
    return t.response.success;
  }

  std::size_t groundTruthReachable() const
  {
    const oc::GroundTruth truth = oc::loadGroundTruth(map_, robot_radius_);
    std::size_t n = 0;
    for (auto r : oc::reachableFrom(truth, oc::defaultStart(truth)))
      n += r;
    return n;
  }

  /// Someone else drives the robot: goals on /coverage/goal, two tiles back along its own path.
  void push(std::size_t reachable)
  {
    ASSERT_TRUE(waitFor([&] { return status_ && status_->covered_tiles >= push_at_ * reachable; }, timeout_));
    ASSERT_TRUE(waitFor([&] { return coverage_path_ && coverage_path_->poses.size() > 10; }, 30.0));
    ros::Publisher pub = nh_.advertise<geometry_msgs::PoseStamped>("/coverage/goal", 10);
    geometry_msgs::PoseStamped goal = coverage_path_->poses[coverage_path_->poses.size() - 9];
    goal.header.frame_id = "map";
    const std::uint32_t covered_before = status_->covered_tiles;
    ros::Time last = ros::Time(0);
    spinRos(push_seconds_, [&] {
      if ((ros::Time::now() - last).toSec() > 0.2)
      {
        goal.header.stamp = ros::Time::now();
        pub.publish(goal);
        last = ros::Time::now();
      }
    });
    ROS_INFO_STREAM("pushed for " << push_seconds_ << " s: covered " << covered_before << " -> "
                                  << status_->covered_tiles << ", state " << status_->state);
  }

  void pauseAndResume(std::size_t reachable)
  {
    ASSERT_TRUE(waitFor([&] { return status_ && status_->covered_tiles >= push_at_ * reachable; }, timeout_));
    std::string message;
    EXPECT_FALSE(call("/coverage/resume", message)) << "resume while not paused: " << message;
    EXPECT_NE(message.find("not paused"), std::string::npos) << message;
    ASSERT_TRUE(call("/coverage/pause", message)) << message;
    EXPECT_FALSE(call("/coverage/pause", message)) << "pause while paused: " << message;
    ASSERT_TRUE(waitFor([&] { return status_->state == online_coverage::CoverageStatus::PAUSED; }, 10.0));
    spinRos(1.0, [] {});  // the robot brakes
    const std::uint32_t covered = status_->covered_tiles;
    const double travelled = status_->travelled_distance;
    spinRos(pause_seconds_, [] {});
    EXPECT_EQ(status_->state, online_coverage::CoverageStatus::PAUSED);
    EXPECT_EQ(status_->covered_tiles, covered) << "covered tiles while paused";
    EXPECT_NEAR(status_->travelled_distance, travelled, 0.05) << "moved while paused";
    ASSERT_TRUE(call("/coverage/resume", message)) << message;
    ASSERT_TRUE(waitFor([&] { return status_->state != online_coverage::CoverageStatus::PAUSED; }, 10.0));
  }

  ros::NodeHandle nh_;
  /// The ground truth's reachable tiles the nodelet's last tile grid does not show covered or unreachable, each
  /// with its centre and the grid's value there (-1 unknown, 0 free, 100 obstacle; "none": outside the grid).
  std::string missedTiles(const oc::GroundTruth& truth, const std::vector<std::uint8_t>& reach) const
  {
    std::ostringstream out;
    for (int j = 0; j < truth.rows; ++j)
      for (int i = 0; i < truth.cols; ++i)
      {
        if (!reach[static_cast<std::size_t>(j) * truth.cols + i])
          continue;
        const Eigen::Vector2d c = truth.tileCenter({ i, j });
        std::string value = "none";
        if (tiles_)
        {
          const double res = tiles_->info.resolution;
          const long col = std::lround(std::floor((c.x() - tiles_->info.origin.position.x) / res));
          const long row = std::lround(std::floor((c.y() - tiles_->info.origin.position.y) / res));
          if (col >= 0 && row >= 0 && col < static_cast<long>(tiles_->info.width) &&
              row < static_cast<long>(tiles_->info.height))
          {
            const int v = tiles_->data[static_cast<std::size_t>(row) * tiles_->info.width + col];
            if (v == oc::kGridCovered || v == oc::kGridUnreachable)
              continue;
            value = std::to_string(v);
          }
        }
        out << "(" << c.x() << ", " << c.y() << "): " << value << "; ";
      }
    return out.str();
  }

  std::string map_, expected_planner_, scenario_;
  int max_unreachable_ = 0, max_goal_failures_ = -1;
  double push_at_ = 0.3, push_seconds_ = 20.0, pause_seconds_ = 10.0;
  double robot_radius_ = 0.1, min_rate_ = 0.97, timeout_ = 240.0, path_poses_per_tile_ = 1.0;
  double range_noise_ = 0.0;  //!< the simulated laser's range noise, which the nodelet estimates
  ros::Subscriber status_sub_, markers_sub_, tiles_sub_, path_sub_, bt_sub_, collisions_sub_;
  oc::CoverageStatus::ConstPtr status_;
  visualization_msgs::MarkerArray::ConstPtr markers_;
  nav_msgs::OccupancyGrid::ConstPtr tiles_;
  nav_msgs::Path::ConstPtr coverage_path_, backtracking_path_;
  std::uint32_t collisions_ = 0;
  std::optional<oc::CoverageArea> area_;  //!< the coverage area given to the nodelet, if any
};

TEST_F(CoverageRunTest, CompletesWithTheNamedPlannerAndReportsItsTopics)
{
  if (scenario_ == "push")
    push(groundTruthReachable());
  else if (scenario_ == "pause")
    pauseAndResume(groundTruthReachable());
  else if (scenario_ == "area")
    ASSERT_TRUE(area_) << "scenario area needs ~coverage_polygon";
  else
    ASSERT_TRUE(scenario_.empty()) << "unknown ~scenario '" << scenario_ << "'";
  ASSERT_TRUE(waitFor([&] { return status_ && status_->state == online_coverage::CoverageStatus::COMPLETE; }, timeout_))
      << "coverage not complete within " << timeout_ << " s; last state "
      << (status_ ? status_->state + ", covered " + std::to_string(status_->covered_tiles) : std::string("none"));
  EXPECT_EQ(status_->planner, expected_planner_);

  // At least min_rate of the ground truth's reachable tiles, from the simulated robot's default start.
  oc::GroundTruth truth = oc::loadGroundTruth(map_, robot_radius_);
  const oc::Tile start = oc::defaultStart(truth);
  if (area_)  // what the robot may reach: the tiles whose centre lies in the area
    for (int j = 0; j < truth.rows; ++j)
      for (int i = 0; i < truth.cols; ++i)
        if (!area_->contains(truth.tileCenter({ i, j })))
          truth.free[static_cast<std::size_t>(j) * truth.cols + i] = 0;
  const auto reach = oc::reachableFrom(truth, start);
  std::size_t reachable = 0;
  for (auto r : reach)
    reachable += r;
  ASSERT_GT(reachable, 0u);
  // Every known reachable tile is covered or reported unreachable, and together they are (almost) the
  // ground truth's reachable tiles.
  EXPECT_EQ(status_->covered_tiles + status_->unreachable_tiles, status_->known_reachable_tiles);
  EXPECT_GE(status_->covered_tiles + status_->unreachable_tiles, min_rate_ * reachable)
      << status_->covered_tiles << " covered and " << status_->unreachable_tiles << " unreachable of " << reachable
      << " reachable in the ground truth; not covered: " << missedTiles(truth, reach);
  if (max_unreachable_ >= 0)
  {
    EXPECT_LE(status_->unreachable_tiles, static_cast<std::uint32_t>(max_unreachable_));
  }
  if (max_goal_failures_ >= 0)
  {
    EXPECT_LE(status_->goal_failures, static_cast<std::uint32_t>(max_goal_failures_))
        << "failed tries (the log names them: aborted, stopped short of a tile, ...); " << status_->goal_retries
        << " retries";
  }
  std::string message;
  EXPECT_FALSE(call("/coverage/pause", message)) << "pause when complete: " << message;
  EXPECT_NE(message.find("complete"), std::string::npos) << message;
  ROS_INFO_STREAM("complete: " << status_->covered_tiles << " covered, " << status_->unreachable_tiles
                               << " unreachable, " << status_->goals_sent << " goals, " << status_->goal_retries
                               << " retries, " << status_->progress_timeouts << " timeouts, "
                               << status_->execution_seconds << " s, range noise " << status_->range_noise
                               << " m, hit offset " << status_->hit_offset << " m, " << status_->obstacle_tiles
                               << " obstacle tiles");
  EXPECT_LE(status_->covered_tiles, reachable) << "covered more tiles than the ground truth has";
  if (area_)
  {
    ASSERT_TRUE(waitFor([&] { return static_cast<bool>(tiles_); }, 10.0));
    std::size_t covered = 0, outside = 0;
    for (unsigned r = 0; r < tiles_->info.height; ++r)
      for (unsigned c = 0; c < tiles_->info.width; ++c)
        if (tiles_->data[static_cast<std::size_t>(r) * tiles_->info.width + c] == oc::kGridCovered)
        {
          ++covered;
          const Eigen::Vector2d centre(tiles_->info.origin.position.x + (c + 0.5) * tiles_->info.resolution,
                                       tiles_->info.origin.position.y + (r + 0.5) * tiles_->info.resolution);
          outside += area_->contains(centre) ? 0 : 1;
        }
    EXPECT_GT(covered, 0u);
    EXPECT_EQ(outside, 0u) << outside << " of " << covered << " covered tiles lie outside ~coverage_polygon";
  }
  // The nodelet's estimate of the laser's range noise (~noise_offset): none for a noise-free laser (float ranges
  // and angles round to far under a millimetre), so no offset; with noise, about that noise, and hits moved on by
  // twice it, at most half a voxel.
  if (range_noise_ > 0.0)
  {
    EXPECT_NEAR(status_->range_noise, range_noise_, 0.3 * range_noise_);
    EXPECT_NEAR(status_->hit_offset, std::min(2.0 * status_->range_noise, 0.025), 1e-9);
  }
  else
  {
    EXPECT_LT(status_->range_noise, 1e-3);
    EXPECT_EQ(status_->hit_offset, 0.0);
  }
  EXPECT_GE(status_->regions, 1u);
  EXPECT_EQ(status_->backtracks + 1, status_->regions);
  EXPECT_GT(status_->scans_inserted, 0u);
  EXPECT_GT(status_->coverage_length, 0.0);

  // Markers: one S/E sphere pair per region (one sphere list each), labelled S1, E1, ...; the robot's
  // footprint in its own frame.
  ASSERT_TRUE(waitFor([&] { return markers_ && tiles_ && coverage_path_ && backtracking_path_; }, 10.0));
  std::set<std::string> labels;
  std::size_t starts = 0, ends = 0, footprint = 0;
  auto count = [&] {
    labels.clear();
    starts = ends = footprint = 0;
    for (const auto& m : markers_->markers)
    {
      if (m.ns == "labels")
        labels.insert(m.text);
      if (m.ns == "starts")
        starts += m.points.size();
      if (m.ns == "ends")
        ends += m.points.size();
      footprint += m.ns == "footprint";
    }
    return ends == status_->regions;
  };
  // ~markers follows at ~visualization_rate: wait for the one that shows the final state (E_i of the last
  // region appears once the coverage is complete).
  waitFor(count, 10.0);
  for (const auto& m : markers_->markers)
  {
    if (m.ns == "footprint")
    {
      EXPECT_EQ(m.header.frame_id, "base_link");
    }
    else if (m.action == visualization_msgs::Marker::ADD)
    {
      EXPECT_EQ(m.header.frame_id, "map");
    }
  }
  EXPECT_FALSE(status_->preview) << "a driving run is no preview";
  // Labels for the newest kMaxLabelledRegions regions only (a budget for huge runs).
  const std::size_t labelled = std::min<std::size_t>(status_->regions, oc::kMaxLabelledRegions);
  const std::string first = std::to_string(status_->regions - labelled + 1), last = std::to_string(status_->regions);
  EXPECT_TRUE(labels.count("S" + first)) << "no S" << first << " label";
  EXPECT_TRUE(labels.count("E" + first)) << "no E" << first << " label";
  EXPECT_TRUE(labels.count("S" + last)) << "no S" << last << " label";
  EXPECT_TRUE(labels.count("E" + last)) << "no E" << last << " label";
  EXPECT_EQ(starts, status_->regions);
  EXPECT_EQ(ends, status_->regions);
  EXPECT_EQ(labels.size(), 2 * labelled);
  EXPECT_EQ(footprint, 2u);
  EXPECT_LE(markers_->markers.size(), 1 + 6 + 2 + 2 * labelled) << "a handful of list markers and the labels";

  // Tiles: one cell per tile of the robot's size, in the map frame, covered cells present.
  EXPECT_EQ(tiles_->header.frame_id, "map");
  EXPECT_NEAR(tiles_->info.resolution, 2.0 * robot_radius_, 1e-6);
  // ~tiles follows at ~visualization_rate: wait for the one that shows the final state.
  std::size_t covered_cells = 0;
  waitFor(
      [&] {
        covered_cells = 0;
        for (auto v : tiles_->data)
          covered_cells += v == 30;
        return covered_cells == status_->covered_tiles;
      },
      10.0);
  EXPECT_EQ(covered_cells, status_->covered_tiles);
  EXPECT_EQ(coverage_path_->header.frame_id, "map");
  // The driven path keeps a pose per 5 cm moved, so at least one per tile covered; but the simulated robot moves
  // ~max_speed x speed / update_rate per update (0.25 m at 100x, more than a 0.2 m tile): ~path_poses_per_tile.
  EXPECT_GE(static_cast<double>(coverage_path_->poses.size()), path_poses_per_tile_ * status_->covered_tiles);
  EXPECT_EQ(backtracking_path_->header.frame_id, "map");
  EXPECT_EQ(collisions_, 0u) << "the simulated robot collided";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_coverage_run");
  return RUN_ALL_TESTS();
}
