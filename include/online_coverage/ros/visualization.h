// Conversions of the core's state into ROS messages for rviz: tiles, paths, markers, OctoMap voxels.
#pragma once

#include <online_coverage/core/coverage.h>
#include <online_coverage/core/coverage_model.h>
#include <online_coverage/ros/tile_colours.h>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <octomap/OcTree.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
/// The tile model as an occupancy grid in `frame`: unknown -1, free 0, covered 30, unreachable 70, obstacle 100.
nav_msgs::OccupancyGrid makeTileGrid(const CoverageModel& model, const std::string& frame, const ros::Time& stamp);

/// A path through tile centres.
nav_msgs::Path makePath(const std::vector<Tile>& tiles, const CoverageModel& model, const std::string& frame,
                        const ros::Time& stamp);

/// A path through map-frame points (the robot's own path).
nav_msgs::Path makePointPath(const std::vector<Eigen::Vector2d>& points, const std::string& frame,
                             const ros::Time& stamp);

/// The colour of region k (1-based): well separated hues, the same in rviz and in the snapshots' spirit.
std_msgs::ColorRGBA regionColour(int region_index, float alpha = 0.6f);

/// ~regions cell value of a tile in no region: transparent in rviz's "costmap" colour scheme.
constexpr std::int8_t kRegionNone = 0;

/**
 * The ~regions cell value of region k (1-based): one of the 225 values that rviz's Map display, colour
 * scheme "costmap", draws in colour (1..98 blue to red, -128..-2 red to yellow), never 0 (transparent) nor
 * -1 / 99..127; consecutive regions get well separated shades.
 */
std::int8_t regionShade(int region_index);

/**
 * The regions as one occupancy grid over the model (same size and origin as makeTileGrid): each tile of
 * region k holds regionShade(k), every other tile kRegionNone. One message of one byte per tile, whatever
 * the number of regions; rviz draws it as one texture ("costmap" scheme, with alpha, over ~tiles).
 */
nav_msgs::OccupancyGrid makeRegionGrid(const OnlineCoverage& engine, const CoverageModel& model,
                                       const std::string& frame, const ros::Time& stamp);

/// The regions grid before the coverage started (after ~reset): the model's size, every tile kRegionNone.
nav_msgs::OccupancyGrid makeEmptyRegionGrid(const CoverageModel& model, const std::string& frame,
                                            const ros::Time& stamp);

/// Budgets of the coverage markers: rviz gets at most this much however long the run is (newest first; the
/// whole run shows as ~regions). rviz rebuilds every marker of each ~markers message on its GUI thread, so
/// these bound its frame rate on long runs: on a 1000 x 1000-tile run (13920 regions) the former budgets
/// (S_i / E_i of every region, 10000 lane and 10000 backtrack segments) held rviz at 1 fps under Xvfb (README).
constexpr std::size_t kMaxLabelledRegions = 100;     //!< S_i / E_i labels of the newest regions only
constexpr std::size_t kMaxEndpointRegions = 500;     //!< S_i / E_i spheres of the newest regions only
constexpr std::size_t kMaxLaneSegments = 2000;       //!< lane segments (straight runs merged), newest regions first
constexpr std::size_t kMaxBacktrackSegments = 1000;  //!< backtrack segments, newest backtracks first

/// Sizes of the coverage markers, in tiles (they scale with the tile, so labels fit a tile at any radius).
constexpr double kLabelHeight = 1.0;     //!< text height of S_i / E_i [tiles]
constexpr double kLabelGap = 0.25;       //!< gap between a label's box and its tile centre [tiles]
constexpr double kLabelCharWidth = 0.8;  //!< width of one character, as a fraction of the text height (estimate)
constexpr int kLabelRings = 4;           //!< rings of eight places tried around a crowded anchor, one text height apart
constexpr double kEndpointDiameter = 0.5;  //!< spheres at S_i / E_i [tiles]

/// A text label to place next to a point: S_i (preferably above-left of its tile) or E_i (below-right).
struct LabelRequest
{
  Eigen::Vector2d anchor;  //!< the tile centre [m]
  std::string text;
  bool is_end = false;  //!< E_i: prefer below-right; S_i: above-left
};

/// Where a label went: the centre of its text and the size of its box [m].
struct LabelPlacement
{
  Eigen::Vector2d centre;
  double width = 0.0;
  double height = 0.0;
};

/// True when two placed labels' boxes overlap.
bool labelsOverlap(const LabelPlacement& a, const LabelPlacement& b);

/**
 * Places labels in request order, each in the first of eight positions around its anchor (starting with
 * the preferred corner, then the sides, then the other corners; then the same up to kLabelRings - 1 more
 * times, each one text height further out) whose box overlaps no label placed before; when all collide,
 * the preferred corner. Text height
 * kLabelHeight tiles, so the result scales with the tile size. Linear in the number of labels (a hash of
 * the placed boxes by tile).
 */
std::vector<LabelPlacement> placeLabels(const std::vector<LabelRequest>& requests, double tile_size);

/**
 * Markers of a coverage, a fixed handful however large the run (one list marker per namespace; rviz draws
 * each in one batch), plus at most 2 kMaxLabelledRegions labels: `lanes` (one LINE_LIST: the regions'
 * boustrophedon polylines, straight runs merged, newest first up to kMaxLaneSegments), `starts` / `ends`
 * (one SPHERE_LIST each, the newest kMaxEndpointRegions regions; the region still growing has no E_i yet), `labels`
 * (one TEXT_VIEW_FACING per S_i / E_i of the newest kMaxLabelledRegions regions, placed by placeLabels), `backtracks`
 * (one LINE_LIST, newest first up to kMaxBacktrackSegments), `backtracking_points` (the current list BL, a
 * SPHERE_LIST), `critical_point` (a CYLINDER). A DELETEALL comes first, so that nothing stale remains. The region tints
 * are makeRegionGrid's.
 */
visualization_msgs::MarkerArray makeCoverageMarkers(const OnlineCoverage& engine, const CoverageModel& model,
                                                    const std::string& frame, const ros::Time& stamp,
                                                    const std::optional<Tile>& critical_point);

/// Only the DELETEALL that starts makeCoverageMarkers' array: what to publish before the coverage started.
visualization_msgs::MarkerArray makeClearMarkers(const std::string& frame, const ros::Time& stamp);

/**
 * The robot's footprint in its own frame: namespace `footprint`, a flat disc of `robot_radius` (id 0) and
 * an arrow along +x for its heading (id 1), both frame_locked with a zero stamp, so rviz moves them with the
 * latest tf of `base_frame` every frame.
 */
std::vector<visualization_msgs::Marker> makeFootprintMarkers(double robot_radius, const std::string& base_frame);

/// Occupied leaves of the OcTree as one cube list (leaf size per cube), in `frame`.
visualization_msgs::MarkerArray makeOctomapMarkers(const octomap::OcTree& tree, const std::string& frame,
                                                   const ros::Time& stamp);

}  // namespace online_coverage
