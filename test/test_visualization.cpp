// The rviz messages built from the core's state (src/ros/visualization.cpp), without a roscore: tile colours
// for all five states, the tile grid following the model's size and origin, label placement (S_i above-left,
// E_i below-right, no two labels overlapping), and the coverage markers as a fixed handful of list markers
// on real runs, with their size measured on a 1000 x 1000-tile run; and the message conversions of the ROS layer
// (src/ros/conversions.cpp: LaserScan, PointCloud2, tf, polygons, the prior OccupancyGrid, CoverageStatus.state)
// and its callback guard.
#include <online_coverage/core/coverage.h>
#include <online_coverage/core/map_generator.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/reachability.h>
#include <online_coverage/core/run.h>
#include <online_coverage/core/sensor.h>
#include <online_coverage/ros/callback_guard.h>
#include <online_coverage/ros/conversions.h>
#include <online_coverage/ros/tile_colours.h>
#include <online_coverage/ros/visualization.h>

#include <gtest/gtest.h>
#include <ros/serialization.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace oc = online_coverage;
using oc::Tile;
using oc::TileState;

namespace
{
const ros::Time kStamp(10.0);

template <class M>
std::size_t bytes(const M& msg)
{
  return ros::serialization::serializationLength(msg);
}

/// A finished coverage: the engine and the model it ran on.
struct FinishedRun
{
  std::unique_ptr<oc::BacktrackingPlanner> planner;
  std::unique_ptr<oc::CoverageModel> engine_model;
  std::unique_ptr<oc::OnlineCoverage> engine;
};

/// Runs the coverage to completion with the neighbour sensor (as coverage_bench does) and keeps the engine.
std::unique_ptr<FinishedRun> runToCompletion(const oc::GroundTruth& truth, const Tile& start)
{
  auto run = std::make_unique<FinishedRun>();
  run->planner = oc::makePlanner("TWPS");
  run->engine_model = std::make_unique<oc::CoverageModel>(oc::makeModel(truth));
  oc::NeighbourSensor sensor(truth);
  auto sense = [&](const Tile& t) {
    const Eigen::Vector2d c = run->engine_model->tileCenter(t);
    sensor.sense(oc::Pose2D{ c.x(), c.y(), 0.0 }, *run->engine_model);
  };
  sense(start);
  run->engine = std::make_unique<oc::OnlineCoverage>(*run->engine_model, *run->planner);
  run->engine->start(start);
  const std::size_t limit = 2 * run->engine_model->size() + 2;
  for (std::size_t k = 0; k < limit; ++k)
  {
    const oc::CoverageStep s = run->engine->step();
    if (s.type == oc::StepType::kComplete)
      break;
    sense(s.to);
  }
  return run;
}

const visualization_msgs::Marker* find(const visualization_msgs::MarkerArray& a, const std::string& ns)
{
  for (const auto& m : a.markers)
    if (m.ns == ns)
      return &m;
  return nullptr;
}

std::size_t countNs(const visualization_msgs::MarkerArray& a, const std::string& ns)
{
  std::size_t n = 0;
  for (const auto& m : a.markers)
    n += m.ns == ns;
  return n;
}

/// The labels of an array, as placements (text height scale.z, width estimated as placeLabels does).
std::vector<oc::LabelPlacement> labelBoxes(const visualization_msgs::MarkerArray& a)
{
  std::vector<oc::LabelPlacement> out;
  for (const auto& m : a.markers)
    if (m.ns == "labels")
      out.push_back({ { m.pose.position.x, m.pose.position.y },
                      oc::kLabelCharWidth * m.scale.z * static_cast<double>(m.text.size()),
                      m.scale.z });
  return out;
}

std::size_t overlaps(const std::vector<oc::LabelPlacement>& boxes)
{
  std::size_t n = 0;
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      n += oc::labelsOverlap(boxes[a], boxes[b]);
  return n;
}
}  // namespace

// ---- tile colours ----

TEST(TileColours, EveryStateHasItsOwnValueAndColour)
{
  std::set<int> values;
  std::set<std::tuple<int, int, int>> colours;
  for (TileState s : oc::kAllTileStates)
  {
    const std::int8_t v = oc::tileGridValue(s);
    EXPECT_GE(v, -1) << oc::toString(s);
    EXPECT_LE(v, 100) << oc::toString(s);
    values.insert(v);
    const oc::Rgba8 c = oc::tileColour(s);
    colours.insert({ c.r, c.g, c.b });
  }
  EXPECT_EQ(values.size(), oc::kTileStateCount);
  EXPECT_EQ(colours.size(), oc::kTileStateCount);
}

TEST(TileColours, FollowRvizMapScheme)
{
  // rviz's "map" scheme: 0 white, 100 black, -1 its grey green, illegal values green / red-yellow.
  EXPECT_EQ(oc::rvizMapSchemeColour(0), (oc::Rgba8{ 255, 255, 255, 255 }));
  EXPECT_EQ(oc::rvizMapSchemeColour(100), (oc::Rgba8{ 0, 0, 0, 255 }));
  EXPECT_EQ(oc::rvizMapSchemeColour(50), (oc::Rgba8{ 128, 128, 128, 255 }));
  EXPECT_EQ(oc::rvizMapSchemeColour(-1), (oc::Rgba8{ 0x70, 0x89, 0x86, 255 }));
  EXPECT_EQ(oc::rvizMapSchemeColour(110), (oc::Rgba8{ 0, 255, 0, 255 }));
  EXPECT_EQ(oc::rvizMapSchemeColour(-128), (oc::Rgba8{ 255, 0, 0, 255 }));
  EXPECT_EQ(oc::tileColour(TileState::kFree), (oc::Rgba8{ 255, 255, 255, 255 }));
  EXPECT_EQ(oc::tileColour(TileState::kObstacle), (oc::Rgba8{ 0, 0, 0, 255 }));
}

TEST(RegionShades, DrawnInColourAndFarApart)
{
  // Only the costmap scheme's coloured values: 1..98 and -128..-2 (0 is transparent, -1 and 99..127 are
  // its unknown / cyan / purple / green).
  for (int k = 1; k <= 2000; ++k)
  {
    const int v = oc::regionShade(k);
    EXPECT_TRUE((v >= 1 && v <= 98) || (v >= -128 && v <= -2)) << "region " << k << ": " << v;
  }
  // Consecutive regions are far apart along the 225 shades.
  auto position = [](int v) { return v > 0 ? v - 1 : 98 + (v + 128); };
  for (int k = 1; k < 200; ++k)
  {
    const int d = std::abs(position(oc::regionShade(k)) - position(oc::regionShade(k + 1)));
    EXPECT_GE(std::min(d, 225 - d), 40) << "regions " << k << " and " << k + 1;
  }
}

// ---- the tile grid ----

TEST(TileGrid, HoldsEveryStateAndFollowsTheModelsSizeAndOrigin)
{
  oc::CoverageModel model(5, 3, Eigen::Vector2d(-1.5, 2.0), 0.2);
  model.setState({ 1, 0 }, TileState::kFree);
  model.setState({ 2, 0 }, TileState::kFree);
  model.markCovered({ 2, 0 });
  model.setState({ 3, 0 }, TileState::kObstacle);
  model.setState({ 4, 0 }, TileState::kFree);
  model.markUnreachable({ 4, 0 });
  const nav_msgs::OccupancyGrid g = oc::makeTileGrid(model, "map", kStamp);
  EXPECT_EQ(g.header.frame_id, "map");
  EXPECT_EQ(g.info.width, 5u);
  EXPECT_EQ(g.info.height, 3u);
  EXPECT_FLOAT_EQ(g.info.resolution, 0.2f);
  EXPECT_DOUBLE_EQ(g.info.origin.position.x, -1.5);
  EXPECT_DOUBLE_EQ(g.info.origin.position.y, 2.0);
  ASSERT_EQ(g.data.size(), 15u);
  EXPECT_EQ(g.data[0], oc::kGridUnknown);
  EXPECT_EQ(g.data[1], oc::kGridFree);
  EXPECT_EQ(g.data[2], oc::kGridCovered);
  EXPECT_EQ(g.data[3], oc::kGridObstacle);
  EXPECT_EQ(g.data[4], oc::kGridUnreachable);

  // A grown model (another size and origin): the next message describes it, nothing is kept from before.
  oc::CoverageModel grown(9, 7, Eigen::Vector2d(-2.3, 1.2), 0.2);
  grown.setState({ 8, 6 }, TileState::kObstacle);
  const nav_msgs::OccupancyGrid h = oc::makeTileGrid(grown, "map", kStamp);
  EXPECT_EQ(h.info.width, 9u);
  EXPECT_EQ(h.info.height, 7u);
  EXPECT_DOUBLE_EQ(h.info.origin.position.x, -2.3);
  EXPECT_DOUBLE_EQ(h.info.origin.position.y, 1.2);
  ASSERT_EQ(h.data.size(), 63u);
  EXPECT_EQ(h.data[62], oc::kGridObstacle);
  EXPECT_EQ(h.data[0], oc::kGridUnknown);
}

// ---- labels ----

TEST(Labels, StartAboveLeftEndBelowRightScaledWithTheTile)
{
  for (double s : { 0.2, 0.34 })
  {
    const Eigen::Vector2d a(1.0, 1.0);
    const auto p = oc::placeLabels({ { a, "S1", false }, { a + Eigen::Vector2d(5 * s, 0), "E1", true } }, s);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_LT(p[0].centre.x(), a.x());
    EXPECT_GT(p[0].centre.y(), a.y());
    EXPECT_GT(p[1].centre.x(), a.x() + 5 * s);
    EXPECT_LT(p[1].centre.y(), a.y());
    EXPECT_DOUBLE_EQ(p[0].height, oc::kLabelHeight * s);
    // The box keeps kLabelGap tiles from its tile centre on both axes.
    EXPECT_NEAR(a.x() - (p[0].centre.x() + 0.5 * p[0].width), oc::kLabelGap * s, 1e-12);
    EXPECT_NEAR((p[0].centre.y() - 0.5 * p[0].height) - a.y(), oc::kLabelGap * s, 1e-12);
  }
}

TEST(Labels, EndAndNextStartInNeighbouringTilesDoNotOverlap)
{
  // E_k in one tile, S_(k+1) in each of its 8 neighbours or the same tile (a one-tile region: S_i = E_i),
  // with one- to three-digit indices: the two labels never overlap.
  const double s = 0.2;
  for (const char* k : { "1", "12", "123" })
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
      {
        const Eigen::Vector2d e(0.1, 0.1);
        const Eigen::Vector2d st = e + s * Eigen::Vector2d(di, dj);
        const auto p =
            oc::placeLabels({ { e, std::string("E") + k, true }, { st, std::string("S") + k + "1", false } }, s);
        EXPECT_FALSE(oc::labelsOverlap(p[0], p[1])) << "E" << k << " and S" << k << "1 at offset " << di << ", " << dj;
      }
}

TEST(Labels, CrowdedLabelsMoveAside)
{
  // Four labels around one tile corner: the later ones take other places than their preferred corner.
  const double s = 0.2;
  const std::vector<oc::LabelRequest> r = { { { 0.0, 0.0 }, "E1", true },
                                            { { 0.2, 0.0 }, "S2", false },
                                            { { 0.2, 0.2 }, "E2", true },
                                            { { 0.0, 0.2 }, "S3", false },
                                            { { 0.0, 0.2 }, "E3", true } };
  const auto p = oc::placeLabels(r, s);
  ASSERT_EQ(p.size(), r.size());
  EXPECT_EQ(overlaps(p), 0u);
}

// ---- coverage markers ----

TEST(CoverageMarkers, AHandfulOfListsOnMap1)
{
  const oc::GroundTruth truth = oc::loadGroundTruth(std::string(MAPS_DIR) + "/map1.yaml", 0.1);
  const auto run = runToCompletion(truth, oc::defaultStart(truth));
  ASSERT_TRUE(run->engine->complete());
  const oc::CoverageModel& model = *run->engine_model;
  const auto& regions = run->engine->regions();
  ASSERT_GE(regions.size(), 3u);
  const auto a = oc::makeCoverageMarkers(*run->engine, model, "map", kStamp, regions.back().start);

  ASSERT_FALSE(a.markers.empty());
  EXPECT_EQ(a.markers.front().action, visualization_msgs::Marker::DELETEALL);
  // One marker per namespace, whatever the number of regions; the labels are one per S_i and E_i.
  for (const char* ns : { "lanes", "starts", "ends", "backtracks", "critical_point" })
    EXPECT_EQ(countNs(a, ns), 1u) << ns;
  EXPECT_LE(countNs(a, "backtracking_points"), 1u);
  ASSERT_LE(regions.size(), oc::kMaxLabelledRegions) << "map1 is meant to be labelled in full";
  EXPECT_EQ(countNs(a, "labels"), 2 * regions.size());
  EXPECT_LE(a.markers.size(), 1 + 6 + 2 * regions.size());

  // The region tints: one grid over the model, every region tile in its region's shade, the rest clear.
  const nav_msgs::OccupancyGrid tint = oc::makeRegionGrid(*run->engine, model, "map", kStamp);
  EXPECT_EQ(tint.info.width, static_cast<unsigned>(model.cols()));
  EXPECT_EQ(tint.info.height, static_cast<unsigned>(model.rows()));
  EXPECT_DOUBLE_EQ(tint.info.origin.position.x, model.origin().x());
  ASSERT_EQ(tint.data.size(), model.size());
  std::vector<std::int8_t> expected(model.size(), oc::kRegionNone);
  for (const oc::Region& r : regions)
    for (const Tile& t : r.tiles)
      expected[static_cast<std::size_t>(model.index(t))] = oc::regionShade(r.index);
  std::size_t tinted = 0;
  for (std::size_t k = 0; k < model.size(); ++k)
  {
    EXPECT_EQ(tint.data[k], expected[k]) << "tile " << k;
    tinted += tint.data[k] != oc::kRegionNone;
  }
  EXPECT_EQ(tinted, model.count(TileState::kCovered));
  const nav_msgs::OccupancyGrid empty = oc::makeEmptyRegionGrid(model, "map", kStamp);
  EXPECT_EQ(empty.info.width, tint.info.width);
  EXPECT_EQ(empty.data, std::vector<std::int8_t>(model.size(), oc::kRegionNone));

  // The lanes: segments whose lengths add up to each region's path (collinear steps merged, nothing lost).
  const auto* lanes = find(a, "lanes");
  ASSERT_NE(lanes, nullptr);
  EXPECT_EQ(lanes->type, visualization_msgs::Marker::LINE_LIST);
  double drawn = 0.0, walked = 0.0;
  for (std::size_t k = 0; k + 1 < lanes->points.size(); k += 2)
    drawn += std::hypot(lanes->points[k + 1].x - lanes->points[k].x, lanes->points[k + 1].y - lanes->points[k].y);
  for (const oc::Region& r : regions)
    walked += static_cast<double>(r.tiles.size() - 1) * model.tileSize();
  EXPECT_NEAR(drawn, walked, 1e-6);
  std::size_t steps = 0;
  for (const oc::Region& r : regions)
    steps += r.tiles.size() - 1;
  EXPECT_LT(lanes->points.size() / 2, steps / 2) << "collinear steps were not merged";

  // S_i / E_i: one sphere per region each, at their tiles.
  EXPECT_EQ(find(a, "starts")->points.size(), regions.size());
  EXPECT_EQ(find(a, "ends")->points.size(), regions.size());

  // The labels: text tied to the tile size, none overlapping another.
  const auto boxes = labelBoxes(a);
  ASSERT_EQ(boxes.size(), 2 * regions.size());
  for (const auto& m : a.markers)
  {
    if (m.ns != "labels")
      continue;
    EXPECT_DOUBLE_EQ(m.scale.z, oc::kLabelHeight * model.tileSize());
  }
  EXPECT_EQ(overlaps(boxes), 0u);
}

TEST(CoverageMarkers, GrowingRegionHasNoEndYet)
{
  oc::CoverageModel model(6, 1, Eigen::Vector2d::Zero(), 0.2);
  for (int i = 0; i < 6; ++i)
    model.setState({ i, 0 }, TileState::kFree);
  auto planner = oc::makePlanner("TWPS");
  oc::OnlineCoverage engine(model, *planner);
  engine.start({ 0, 0 });
  engine.step();
  engine.step();
  ASSERT_FALSE(engine.complete());
  const auto a = oc::makeCoverageMarkers(engine, model, "map", kStamp, std::nullopt);
  EXPECT_EQ(find(a, "ends"), nullptr);
  EXPECT_EQ(countNs(a, "labels"), 1u);
  ASSERT_NE(find(a, "starts"), nullptr);
  EXPECT_EQ(countNs(a, "critical_point"), 0u);
}

TEST(CoverageMarkers, ClearBeforeTheStartAndTheFootprint)
{
  const auto clear = oc::makeClearMarkers("map", kStamp);
  ASSERT_EQ(clear.markers.size(), 1u);
  EXPECT_EQ(clear.markers[0].action, visualization_msgs::Marker::DELETEALL);

  const auto fp = oc::makeFootprintMarkers(0.17, "base_link");
  ASSERT_EQ(fp.size(), 2u);
  EXPECT_EQ(fp[0].type, visualization_msgs::Marker::CYLINDER);
  EXPECT_DOUBLE_EQ(fp[0].scale.x, 0.34);
  EXPECT_DOUBLE_EQ(fp[0].scale.y, 0.34);
  EXPECT_EQ(fp[1].type, visualization_msgs::Marker::ARROW);
  EXPECT_DOUBLE_EQ(fp[1].scale.x, 0.17);
  for (const auto& m : fp)
  {
    EXPECT_EQ(m.header.frame_id, "base_link");
    EXPECT_TRUE(m.frame_locked);
    EXPECT_TRUE(m.header.stamp.isZero()) << "a zero stamp: rviz uses the latest tf";
    EXPECT_EQ(m.ns, "footprint");
  }
  EXPECT_NE(fp[0].id, fp[1].id);
}

// A 1000 x 1000-tile building: what rviz receives per visualisation tick, measured and printed; the bounds
// are the budgets (the old form, a cube list and six markers per region, grew with every tile and region).
TEST(CoverageMarkers, SizeOnA1000By1000Run)
{
  const oc::GroundTruth truth = oc::generateRooms(1000, 1000, 7);
  const auto t0 = std::chrono::steady_clock::now();
  const auto run = runToCompletion(truth, oc::defaultStart(truth));
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(run->engine->complete());
  const oc::CoverageModel& model = *run->engine_model;
  const auto& regions = run->engine->regions();
  const std::size_t covered = model.count(TileState::kCovered);

  const auto t1 = std::chrono::steady_clock::now();
  const auto a = oc::makeCoverageMarkers(*run->engine, model, "map", kStamp, regions.back().start);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  const auto grid = oc::makeTileGrid(model, "map", kStamp);

  const auto tint = oc::makeRegionGrid(*run->engine, model, "map", kStamp);

  const std::size_t non_label = a.markers.size() - countNs(a, "labels");
  const std::size_t marker_bytes = bytes(a), grid_bytes = bytes(grid), tint_bytes = bytes(tint);
  std::cout << "1000x1000 rooms:7, " << covered << " covered tiles, " << regions.size() << " regions, "
            << run->engine->backtracks().size() << " backtracks (run " << run_s << " s)\n"
            << "  ~markers: " << a.markers.size() << " markers (" << non_label << " lists + DELETEALL, "
            << countNs(a, "labels") << " labels), " << marker_bytes << " bytes, lanes "
            << find(a, "lanes")->points.size() / 2 << " segments, backtracks "
            << find(a, "backtracks")->points.size() / 2 << " segments, built in " << build_s << " s\n"
            << "  ~tiles: 1 OccupancyGrid " << grid.info.width << "x" << grid.info.height << ", " << grid_bytes
            << " bytes; ~regions: 1 OccupancyGrid, " << tint_bytes << " bytes\n";
  RecordProperty("covered_tiles", static_cast<int>(covered));
  RecordProperty("regions", static_cast<int>(regions.size()));
  RecordProperty("markers", static_cast<int>(a.markers.size()));
  RecordProperty("marker_bytes", static_cast<int>(marker_bytes));
  RecordProperty("grid_bytes", static_cast<int>(grid_bytes));

  EXPECT_GT(covered, 500000u);
  EXPECT_GT(regions.size(), oc::kMaxLabelledRegions);
  EXPECT_LE(non_label, 7u);
  EXPECT_EQ(countNs(a, "labels"), 2 * oc::kMaxLabelledRegions);
  EXPECT_LE(find(a, "lanes")->points.size() / 2, oc::kMaxLaneSegments);
  EXPECT_LE(find(a, "backtracks")->points.size() / 2, oc::kMaxBacktrackSegments);
  // S_i / E_i of the newest kMaxEndpointRegions regions only (the last one is complete: it has its E_i).
  EXPECT_EQ(find(a, "starts")->points.size(), oc::kMaxEndpointRegions);
  EXPECT_EQ(find(a, "ends")->points.size(), oc::kMaxEndpointRegions);
  // Spheres: 24 bytes per S_i / E_i; the lists: 48 bytes per segment; a label ~100 bytes.
  EXPECT_LT(marker_bytes, 48 * oc::kMaxEndpointRegions + 48 * (oc::kMaxLaneSegments + oc::kMaxBacktrackSegments) +
                              200 * 2 * oc::kMaxLabelledRegions + 10000);
  EXPECT_EQ(grid.data.size(), 1000000u);
  EXPECT_LT(grid_bytes, 1000000u + 1000u);
  EXPECT_LT(tint_bytes, 1000000u + 1000u);
  EXPECT_EQ(overlaps(labelBoxes(a)), 0u);
}

// ---------------------------------------------------------------- message conversions (src/ros/conversions.cpp)

namespace
{
geometry_msgs::TransformStamped makeTf(double x, double y, double z, double yaw)
{
  return oc::makeTransform("map", "laser", kStamp, x, y, z, yaw);
}

sensor_msgs::LaserScan makeScan(std::size_t beams)
{
  sensor_msgs::LaserScan msg;
  msg.angle_min = -M_PI / 2;
  msg.angle_increment = beams > 1 ? M_PI / static_cast<double>(beams - 1) : 0.0;
  msg.angle_max = M_PI / 2;
  msg.range_min = 0.1f;
  msg.range_max = 5.0f;
  msg.ranges.assign(beams, 2.0f);
  return msg;
}
}  // namespace

TEST(Conversions, TransformToEigen)
{
  const Eigen::Isometry3d T = oc::toEigen(makeTf(1.0, 2.0, 0.3, M_PI / 2));
  const Eigen::Vector3d p = T * Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
  EXPECT_NEAR(p.z(), 0.3, 1e-12);
  // An unnormalised quaternion is normalised: the rotation stays a rotation.
  geometry_msgs::TransformStamped tf = makeTf(0, 0, 0, 0);
  tf.transform.rotation.w = 2.0;
  EXPECT_NEAR((oc::toEigen(tf).linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST(Conversions, LaserScanTakesThePoseAnglesAndNoReturns)
{
  sensor_msgs::LaserScan msg = makeScan(5);
  msg.ranges[1] = std::numeric_limits<float>::infinity();   // REP 117: no return
  msg.ranges[2] = std::numeric_limits<float>::quiet_NaN();  // invalid: left to the mapper, which skips it
  msg.ranges[3] = 0.05f;                                    // below range_min
  std::string why;
  const auto scan = oc::toLaserScan(msg, makeTf(1.0, -2.0, 0.25, M_PI), &why);
  ASSERT_TRUE(scan) << why;
  EXPECT_DOUBLE_EQ(scan->pose.x, 1.0);
  EXPECT_DOUBLE_EQ(scan->pose.y, -2.0);
  EXPECT_NEAR(std::abs(scan->pose.yaw), M_PI, 1e-9);
  EXPECT_DOUBLE_EQ(scan->mount_height, 0.25);
  EXPECT_FLOAT_EQ(scan->min_range, 0.1f);
  EXPECT_FLOAT_EQ(scan->max_range, 5.0f);
  ASSERT_EQ(scan->size(), 5u);
  EXPECT_NEAR(scan->angles.front(), -M_PI / 2, 1e-6);
  EXPECT_NEAR(scan->angles.back(), M_PI / 2, 1e-6);
  EXPECT_FLOAT_EQ(scan->ranges[1], 5.0f);  // +inf -> range_max
  EXPECT_TRUE(std::isnan(scan->ranges[2]));
  // The end points: the valid beams only; the no-return one is no hit. Beam 0 (-90 deg) of a robot facing -x
  // ends at +y.
  const oc::ScanEnds ends = oc::scanEndPoints(*scan);
  ASSERT_EQ(ends.points.size(), 3u);  // beams 0, 1 (no return), 4
  EXPECT_EQ(ends.hits, (std::vector<std::uint8_t>{ 1, 0, 1 }));
  EXPECT_NEAR(ends.points[0].x(), 1.0, 1e-6);
  EXPECT_NEAR(ends.points[0].y(), 0.0, 1e-6);
}

TEST(Conversions, LaserScanWhoseAnglesCannotHoldItsBeamsIsRefused)
{
  sensor_msgs::LaserScan msg = makeScan(5);
  msg.ranges.resize(50, 1.0f);  // 50 beams by pi/4 end far beyond angle_max
  std::string why;
  EXPECT_FALSE(oc::toLaserScan(msg, makeTf(0, 0, 0, 0), &why));
  EXPECT_NE(why.find("50 beams"), std::string::npos) << why;
  EXPECT_NE(why.find("angle_max"), std::string::npos) << why;
  // An empty scan is no error: nothing to insert.
  msg.ranges.clear();
  EXPECT_TRUE(oc::toLaserScan(msg, makeTf(0, 0, 0, 0), &why));
}

TEST(Conversions, PointCloudMovedIntoTheMapFrameAndInvalidPointsCounted)
{
  sensor_msgs::PointCloud2 msg;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(3);
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
  const float values[3][3] = { { 1, 0, 0 }, { std::numeric_limits<float>::quiet_NaN(), 0, 0 }, { 0, 2, 0.5f } };
  for (int k = 0; k < 3; ++k, ++x, ++y, ++z)
  {
    *x = values[k][0];
    *y = values[k][1];
    *z = values[k][2];
  }
  const oc::CloudPoints cloud = oc::toCloudPoints(msg, oc::toEigen(makeTf(10.0, 0.0, 1.0, M_PI / 2)));
  EXPECT_EQ(cloud.invalid, 1u);
  ASSERT_EQ(cloud.points.size(), 2u);
  EXPECT_NEAR((cloud.points[0] - Eigen::Vector3d(10.0, 1.0, 1.0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((cloud.points[1] - Eigen::Vector3d(8.0, 0.0, 1.5)).norm(), 0.0, 1e-6);
  // A cloud without x, y, z is an error, not a crash.
  sensor_msgs::PointCloud2 bare;
  sensor_msgs::PointCloud2Modifier(bare).setPointCloud2FieldsByString(1, "rgb");
  EXPECT_THROW(oc::toCloudPoints(bare, Eigen::Isometry3d::Identity()), std::runtime_error);
}

TEST(Conversions, PolygonTransformed)
{
  geometry_msgs::Polygon polygon;
  for (const auto& [px, py] : { std::pair<float, float>{ 0, 0 }, { 2, 0 }, { 2, 1 } })
  {
    geometry_msgs::Point32 p;
    p.x = px;
    p.y = py;
    polygon.points.push_back(p);
  }
  const auto v = oc::transformPolygon(polygon, makeTf(5.0, 5.0, 0.0, M_PI));
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR((v[0] - Eigen::Vector2d(5, 5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((v[1] - Eigen::Vector2d(3, 5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((v[2] - Eigen::Vector2d(3, 4)).norm(), 0.0, 1e-6);
}

TEST(Conversions, PriorGridSetsTilesByTheirCells)
{
  // 4 x 2 tiles of 0.2 m; the prior has 0.1 m cells over the left 2 x 2 tiles: 4 cells per tile.
  oc::CoverageModel model(4, 2, Eigen::Vector2d(0.0, 0.0), 0.2);
  nav_msgs::OccupancyGrid grid;
  grid.info.resolution = 0.1f;
  grid.info.width = 4;
  grid.info.height = 4;
  grid.info.origin.orientation.w = 1.0;
  grid.data.assign(16, 0);
  grid.data[0] = 100;         // cell (0, 0): tile (0, 0) is an obstacle
  grid.data[1 * 4 + 2] = -1;  // cell (2, 1): tile (1, 0) has an unknown cell: stays unknown
  grid.data[3 * 4 + 3] = 50;  // cell (3, 3): tile (1, 1) has a cell neither free nor occupied: unknown
  EXPECT_TRUE(oc::priorConsistent(grid));
  EXPECT_EQ(oc::applyPrior(grid, model), 2u);
  EXPECT_EQ(model.state({ 0, 0 }), TileState::kObstacle);
  EXPECT_EQ(model.state({ 1, 0 }), TileState::kUnknown);
  EXPECT_EQ(model.state({ 0, 1 }), TileState::kFree);
  EXPECT_EQ(model.state({ 1, 1 }), TileState::kUnknown);
  EXPECT_EQ(model.state({ 3, 1 }), TileState::kUnknown);  // no prior cell
  // A grid whose data do not match its size is refused.
  grid.data.pop_back();
  EXPECT_FALSE(oc::priorConsistent(grid));
  EXPECT_THROW(oc::applyPrior(grid, model), std::invalid_argument);
  grid.data.push_back(0);
  grid.info.resolution = 0.0f;
  EXPECT_FALSE(oc::priorConsistent(grid));
}

TEST(Conversions, StatusStatesAreTheMessageConstantsAndTheExecutorsNames)
{
  const std::vector<std::pair<oc::ExecutionState, std::string>> expected = {
    { oc::ExecutionState::kWaiting, online_coverage::CoverageStatus::WAITING },
    { oc::ExecutionState::kExploring, online_coverage::CoverageStatus::EXPLORING },
    { oc::ExecutionState::kBacktracking, online_coverage::CoverageStatus::BACKTRACKING },
    { oc::ExecutionState::kPaused, online_coverage::CoverageStatus::PAUSED },
    { oc::ExecutionState::kStopped, online_coverage::CoverageStatus::STOPPED },
    { oc::ExecutionState::kComplete, online_coverage::CoverageStatus::COMPLETE },
  };
  std::set<std::string> all;
  for (const auto& [state, constant] : expected)
  {
    EXPECT_EQ(oc::statusState(state), constant);
    EXPECT_EQ(oc::toString(state), constant) << "the core's name and the message's constant differ";
    all.insert(constant);
  }
  all.insert(online_coverage::CoverageStatus::PASSIVE);
  EXPECT_EQ(all.size(), 7u);
}

TEST(CallbackGuard, AThrowingCallbackIsLoggedAndReturns)
{
  int calls = 0;
  EXPECT_TRUE(oc::guardCallback("test", "a callback", [&] { ++calls; }));
  EXPECT_FALSE(oc::guardCallback("test", "a callback", [&] {
    ++calls;
    throw std::runtime_error("broken message");
  }));
  EXPECT_FALSE(oc::guardCallback("test", "a callback", [&] {
    ++calls;
    throw 42;  // not a std::exception
  }));
  EXPECT_EQ(calls, 3);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
