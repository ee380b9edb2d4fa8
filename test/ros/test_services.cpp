// rostest node: the coverage nodelet's interface, service by service. It feeds a prior OccupancyGrid and a
// PointCloud2 (no simulated robot: the robot stands still on a static tf), then calls every service the
// nodelet offers (~snapshot, ~configure, ~pause, ~resume, ~save, ~stop, ~reset) and checks each answer and
// what it changed on ~status, ~tiles and in ~output_dir.
#include <online_coverage/Configure.h>
#include <online_coverage/CoverageStatus.h>
#include <online_coverage/ros/conversions.h>

#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace oc = online_coverage;
namespace fs = std::filesystem;

namespace
{
constexpr double kRobotX = 1.0, kRobotY = 1.0;  //!< the robot's place in map [m], on the prior's free area

class ServicesTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    ros::NodeHandle nh;
    // The robot stands at (1, 1); the cloud's sensor 0.2 m above it.
    tf_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    const ros::Time now = ros::Time::now();
    tf_->sendTransform({ oc::makeTransform("map", "base_link", now, kRobotX, kRobotY, 0.0, 0.0),
                         oc::makeTransform("map", "sensor", now, kRobotX, kRobotY, 0.2, 0.0) });
    status_sub_ = nh.subscribe("/coverage/status", 10, &ServicesTest::onStatus);
    tiles_sub_ = nh.subscribe("/coverage/tiles", 1, &ServicesTest::onTiles);
    prior_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("/prior", 1, true);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("/cloud", 1, true);
    for (const char* s : { "reset", "save", "snapshot", "configure", "pause", "resume", "stop" })
      ASSERT_TRUE(ros::service::waitForService(std::string("/coverage/") + s, ros::Duration(60.0))) << s;
    ASSERT_TRUE(ros::param::get("/coverage/output_dir", output_dir_));
  }
  static void TearDownTestSuite()
  {
    status_sub_.shutdown();
    tiles_sub_.shutdown();
    prior_pub_.shutdown();
    cloud_pub_.shutdown();
    tf_.reset();
    clients_.clear();
  }

  static void onStatus(const oc::CoverageStatus::ConstPtr& s)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_ = s;
  }
  static void onTiles(const nav_msgs::OccupancyGrid::ConstPtr& g)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tiles_ = g;
  }

  static bool waitFor(const std::function<bool()>& done, double seconds)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end)
    {
      if (done())
        return true;
      ros::WallDuration(0.05).sleep();
    }
    return done();
  }
  static oc::CoverageStatus::ConstPtr status()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  static bool stateIs(const std::string& state, double seconds = 10.0)
  {
    return waitFor([&] { return status() && status()->state == state; }, seconds);
  }
  /// The ~tiles cell of the tile holding map point (x, y) (-2: no grid yet or outside it).
  static int tileAt(double x, double y)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!tiles_)
      return -2;
    const auto& i = tiles_->info;
    const int c = static_cast<int>(std::floor((x - i.origin.position.x) / i.resolution));
    const int r = static_cast<int>(std::floor((y - i.origin.position.y) / i.resolution));
    if (c < 0 || r < 0 || c >= static_cast<int>(i.width) || r >= static_cast<int>(i.height))
      return -2;
    return tiles_->data[static_cast<std::size_t>(r) * i.width + c];
  }
  /// A persistent client of ~name, made on first use: one connection for all the calls of a service, as a user
  /// interface would hold it. (With ros::service::call, a new connection per call, one run in eleven on a loaded
  /// machine saw two calls fail on the client although the node had logged handling them.)
  template <class Srv>
  static ros::ServiceClient& client(const std::string& name)
  {
    ros::ServiceClient& c = clients_[name];
    if (!c.isValid())
      c = ros::NodeHandle().serviceClient<Srv>("/coverage/" + name, true);
    return c;
  }
  static std_srvs::Trigger::Response trigger(const std::string& name)
  {
    std_srvs::Trigger srv;
    EXPECT_TRUE(client<std_srvs::Trigger>(name).call(srv)) << name;
    return srv.response;
  }

  /// ~name succeeds, ~status then shows `reached`, and the same call once more is refused with a reason.
  static void succeedsOnce(const std::string& name, const std::function<bool()>& reached)
  {
    auto res = trigger(name);
    EXPECT_TRUE(res.success) << "~" << name << ": " << res.message;
    EXPECT_TRUE(waitFor([&] { return status() && reached(); }, 10.0)) << "~" << name << ": state " << status()->state;
    res = trigger(name);
    EXPECT_FALSE(res.success) << "~" << name << " a second time: " << res.message;
    EXPECT_FALSE(res.message.empty()) << "~" << name << " refused without a reason";
  }

  static std::unique_ptr<tf2_ros::StaticTransformBroadcaster> tf_;
  static ros::Subscriber status_sub_, tiles_sub_;
  static ros::Publisher prior_pub_, cloud_pub_;
  static std::mutex mutex_;
  static oc::CoverageStatus::ConstPtr status_;
  static nav_msgs::OccupancyGrid::ConstPtr tiles_;
  static std::string output_dir_;
  static std::map<std::string, ros::ServiceClient> clients_;
};

std::unique_ptr<tf2_ros::StaticTransformBroadcaster> ServicesTest::tf_;
ros::Subscriber ServicesTest::status_sub_, ServicesTest::tiles_sub_;
ros::Publisher ServicesTest::prior_pub_, ServicesTest::cloud_pub_;
std::mutex ServicesTest::mutex_;
oc::CoverageStatus::ConstPtr ServicesTest::status_;
nav_msgs::OccupancyGrid::ConstPtr ServicesTest::tiles_;
std::string ServicesTest::output_dir_;
std::map<std::string, ros::ServiceClient> ServicesTest::clients_;
}  // namespace

// The tests run in this order, each on what the one before left.

TEST_F(ServicesTest, BeforeAnyDataTheCoverageWaitsAndHasNothingToDraw)
{
  ASSERT_TRUE(stateIs(oc::CoverageStatus::WAITING, 30.0));
  const auto res = trigger("snapshot");
  EXPECT_FALSE(res.success);
  EXPECT_NE(res.message.find("not started"), std::string::npos) << res.message;
}

TEST_F(ServicesTest, ThePriorMakesTilesFreeAndObstaclesAndTheCoverageStarts)
{
  // 3 x 3 m of 0.05 m cells from (0, 0): free, with an occupied column of cells at x = 2.5 m.
  nav_msgs::OccupancyGrid prior;
  prior.header.frame_id = "map";
  prior.header.stamp = ros::Time::now();
  prior.info.resolution = 0.05f;
  prior.info.width = prior.info.height = 60;
  prior.info.origin.orientation.w = 1.0;
  prior.data.assign(60 * 60, 0);
  for (int r = 0; r < 60; ++r)
    prior.data[static_cast<std::size_t>(r) * 60 + 50] = 100;
  prior_pub_.publish(prior);
  ASSERT_TRUE(waitFor([] { return tileAt(2.51, 1.0) == 100 && tileAt(kRobotX, kRobotY) >= 0; }, 30.0))
      << "the prior did not reach ~tiles: " << tileAt(2.51, 1.0) << ", " << tileAt(kRobotX, kRobotY);
  // The robot's tile is free (0) or already covered (30); so is one on the far side of the wall.
  EXPECT_TRUE(tileAt(2.8, 2.8) == 0 || tileAt(2.8, 2.8) == 30) << tileAt(2.8, 2.8);
  ASSERT_TRUE(waitFor([] { return status() && status()->state != oc::CoverageStatus::WAITING; }, 30.0))
      << "the coverage did not start on the prior";
  EXPECT_GT(status()->free_tiles + status()->covered_tiles, 100u);
  EXPECT_GT(status()->obstacle_tiles, 0u);
}

TEST_F(ServicesTest, ACloudMarksWhatItHitsAndIsCounted)
{
  // A wall of points 4.1 m ahead of the sensor (map x = 5.1 m, outside the prior), 0.1 m above it; one NaN point.
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "sensor";
  cloud.header.stamp = ros::Time::now();
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(41);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (int k = 0; k < 41; ++k, ++x, ++y, ++z)
  {
    *x = k == 40 ? std::numeric_limits<float>::quiet_NaN() : 4.1f;
    *y = -0.4f + 0.02f * static_cast<float>(k);
    *z = 0.1f;
  }
  const std::uint32_t before = status()->scans_inserted;
  cloud_pub_.publish(cloud);
  ASSERT_TRUE(waitFor([&] { return status()->scans_inserted > before; }, 30.0)) << "the cloud was not inserted";
  EXPECT_GE(status()->readings_skipped, 1u);  // the NaN point
  EXPECT_TRUE(waitFor([] { return tileAt(5.1, kRobotY) == 100; }, 10.0))
      << "tile at (5.1, 1): " << tileAt(5.1, kRobotY);
}

TEST_F(ServicesTest, ConfigureRefusesUnknownNamesAndSwitchesThePlanner)
{
  oc::Configure srv;
  srv.request.backtracking_planner = "online_coverage/NoSuchPlanner";
  ASSERT_TRUE(client<oc::Configure>("configure").call(srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("NoSuchPlanner"), std::string::npos) << srv.response.message;
  const auto& planners = srv.response.available_planners;
  for (const char* p : { "online_coverage/AStar", "online_coverage/DStarLite", "online_coverage/TWPS" })
    EXPECT_NE(std::find(planners.begin(), planners.end(), p), planners.end()) << p;

  srv.request.backtracking_planner = "";
  srv.request.criterion = "eq7";
  ASSERT_TRUE(client<oc::Configure>("configure").call(srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("eq7"), std::string::npos) << srv.response.message;

  srv.request.backtracking_planner = "online_coverage/AStar";
  srv.request.criterion = "eq2";
  ASSERT_TRUE(client<oc::Configure>("configure").call(srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  EXPECT_TRUE(
      waitFor([] { return status()->planner == "online_coverage/AStar" && status()->criterion == "eq2"; }, 10.0))
      << status()->planner << " " << status()->criterion;
  EXPECT_GT(status()->obstacle_tiles, 0u) << "~configure keeps the map";
}

TEST_F(ServicesTest, PauseAndResumeAnswerOncePerChange)
{
  succeedsOnce("pause", [] { return status()->state == oc::CoverageStatus::PAUSED; });
  succeedsOnce("resume", [] { return status()->state != oc::CoverageStatus::PAUSED; });
}

TEST_F(ServicesTest, SnapshotAndSaveWriteTheirFiles)
{
  auto res = trigger("snapshot");
  EXPECT_TRUE(res.success) << res.message;
  const fs::path dir(output_dir_);
  EXPECT_TRUE(fs::exists(dir / "snapshot.png")) << res.message;
  EXPECT_GT(fs::exists(dir / "snapshot.png") ? fs::file_size(dir / "snapshot.png") : 0, 1000u);
  res = trigger("save");
  EXPECT_TRUE(res.success) << res.message;
  for (const char* f : { "run.json", "octomap.bt", "state.json" })
    EXPECT_TRUE(fs::exists(dir / f)) << f << " not in " << dir << ": " << res.message;
}

TEST_F(ServicesTest, StopEndsTheRunOnce)
{
  succeedsOnce("stop", [] { return status()->state == oc::CoverageStatus::STOPPED; });
  const auto res = trigger("pause");
  EXPECT_FALSE(res.success) << "~pause after ~stop: " << res.message;
}

TEST_F(ServicesTest, ResetEmptiesTheMap)
{
  const auto res = trigger("reset");
  EXPECT_TRUE(res.success) << res.message;
  // The prior and the cloud came once: after the reset nothing is known and the coverage waits again.
  EXPECT_TRUE(stateIs(oc::CoverageStatus::WAITING));
  EXPECT_TRUE(waitFor([] { return status()->covered_tiles == 0 && status()->obstacle_tiles == 0; }, 10.0))
      << status()->covered_tiles << " covered, " << status()->obstacle_tiles << " obstacle tiles after ~reset";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_services");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  return rc;
}
