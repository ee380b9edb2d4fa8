// The cell values of ~tiles and the colours rviz gives them: one table for the publisher (visualization.cpp)
// and the legend of the rviz panel, so that the legend shows what the Map display draws. ROS-free.
#pragma once

#include <online_coverage/core/types.h>

#include <array>
#include <cstdint>

namespace online_coverage
{
/// Cell values of ~tiles (nav_msgs/OccupancyGrid, one cell per tile), all in the standard range [-1, 100]
/// so that any OccupancyGrid consumer reads them as unknown / free-ish / occupied.
constexpr std::int8_t kGridUnknown = -1;
constexpr std::int8_t kGridFree = 0;
constexpr std::int8_t kGridCovered = 30;
constexpr std::int8_t kGridObstacle = 100;
constexpr std::int8_t kGridUnreachable = 70;  //!< free, but the robot failed to reach it

/// Every tile state, in the order of the legend.
constexpr std::array<TileState, kTileStateCount> kAllTileStates = { TileState::kUnknown, TileState::kFree,
                                                                    TileState::kCovered, TileState::kObstacle,
                                                                    TileState::kUnreachable };

/// The ~tiles cell value of a tile state.
constexpr std::int8_t tileGridValue(TileState s)
{
  switch (s)
  {
    case TileState::kUnknown:
      return kGridUnknown;
    case TileState::kFree:
      return kGridFree;
    case TileState::kCovered:
      return kGridCovered;
    case TileState::kObstacle:
      return kGridObstacle;
    case TileState::kUnreachable:
      return kGridUnreachable;
  }
  return kGridUnknown;
}

/// An 8-bit colour.
struct Rgba8
{
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

constexpr bool operator==(const Rgba8& x, const Rgba8& y)
{
  return x.r == y.r && x.g == y.g && x.b == y.b && x.a == y.a;
}

/**
 * The colour that rviz 1's Map display, colour scheme "map" (the one rviz/coverage.rviz uses), draws for
 * an occupancy value: 0..100 grey from white to black, -1 a grey green, other values green (101..127) or
 * red to yellow (-128..-2); recomputed from the palette rviz builds for that scheme (map_display.cpp), so
 * that the panel's legend shows the same colours.
 */
constexpr Rgba8 rvizMapSchemeColour(std::int8_t value)
{
  const int v = static_cast<std::uint8_t>(value);  // rviz indexes its palette with the unsigned byte
  if (v <= 100)
  {
    const auto grey = static_cast<std::uint8_t>(255 - (255 * v) / 100);
    return { grey, grey, grey, 255 };
  }
  if (v <= 127)
    return { 0, 255, 0, 255 };
  if (v <= 254)
    return { 255, static_cast<std::uint8_t>((255 * (v - 128)) / (254 - 128)), 0, 255 };
  return { 0x70, 0x89, 0x86, 255 };
}

/// The colour of a tile state in rviz (scheme "map").
constexpr Rgba8 tileColour(TileState s) { return rvizMapSchemeColour(tileGridValue(s)); }

/// What a tile state means, for legends.
constexpr const char* tileMeaning(TileState s)
{
  switch (s)
  {
    case TileState::kUnknown:
      return "never sensed";
    case TileState::kFree:
      return "sensed free, not covered yet";
    case TileState::kCovered:
      return "covered (tinted by its region)";
    case TileState::kObstacle:
      return "sensed occupied";
    case TileState::kUnreachable:
      return "free, but the robot failed to reach it";
  }
  return "";
}

/// Colours of the coverage markers (~markers), shared by the markers and the panel's legend.
constexpr Rgba8 kStartColour{ 26, 191, 26, 255 };              //!< S_i spheres
constexpr Rgba8 kEndColour{ 217, 26, 26, 255 };                //!< E_i spheres
constexpr Rgba8 kBacktrackColour{ 230, 13, 13, 255 };          //!< backtracks
constexpr Rgba8 kBacktrackingPointColour{ 255, 140, 0, 255 };  //!< the backtracking list BL
constexpr Rgba8 kCriticalPointColour{ 153, 0, 204, 230 };      //!< the last critical point
constexpr Rgba8 kFootprintColour{ 38, 140, 242, 153 };         //!< the robot's disc

}  // namespace online_coverage
