// Loading ground-truth maps in the ROS map_server format (YAML + PGM/PNG image).
#pragma once

#include <online_coverage/core/types.h>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace online_coverage
{
/// A map that could not be loaded; what() names the file and the value at fault.
class MapLoadError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// How image values become occupancy (map_server's `mode`).
enum class MapMode
{
  kTrinary,  //!< occupied / free / unknown by the thresholds (default)
  kScale,    //!< as trinary, values between the thresholds scaled 1..99 (unknown where alpha is 0)
  kRaw,      //!< the averaged pixel value is the occupancy in percent
};

/// The map_server YAML.
struct MapMetadata
{
  std::string yaml_path;              //!< the YAML file as given
  std::string image_path;             //!< the image, resolved relative to the YAML's folder
  double resolution = 0.0;            //!< [m/pixel]
  Eigen::Vector3d origin{ 0, 0, 0 };  //!< map-frame pose of the lower-left pixel [m, m, rad]
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

/// Per-pixel occupancy as map_server computes it: 0 free, 1..100 occupied, -1 unknown. Row 0 is the top.
struct OccupancyImage
{
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> cells;  //!< row-major, cells[row * width + col]

  bool isFree(int col, int row) const { return cells[static_cast<std::size_t>(row) * width + col] == 0; }
};

/// A ground-truth tiling: which tiles are free, by the tiling rule (a tile is free when all its pixels are).
struct GroundTruth
{
  MapMetadata metadata;
  OccupancyImage image;
  int cols = 0;
  int rows = 0;
  Eigen::Vector2d origin{ 0, 0 };  //!< lower-left corner of tile (0, 0) [m]
  double tile_size = 0.0;          //!< [m]
  std::vector<std::uint8_t> free;  //!< free[j * cols + i] != 0 when tile (i, j) is free

  bool contains(const Tile& t) const { return t.i >= 0 && t.j >= 0 && t.i < cols && t.j < rows; }
  bool isFree(const Tile& t) const { return contains(t) && free[static_cast<std::size_t>(t.j) * cols + t.i] != 0; }
  Eigen::Vector2d tileCenter(const Tile& t) const
  {
    return origin + Eigen::Vector2d((t.i + 0.5) * tile_size, (t.j + 0.5) * tile_size);
  }
  /// The tile containing a map-frame point [m], if it lies in the grid (any double, also inf and NaN, is safe).
  std::optional<Tile> tileAt(const Eigen::Vector2d& p) const;
};

// Every loader below checks the budget of core/limits.h (loadLimits()) before it allocates.

/// Reads and validates a map_server YAML (at most LoadLimits::max_yaml_bytes). @throws MapLoadError naming the
/// file and the key.
MapMetadata loadMapMetadata(const std::string& yaml_path);

/// Decodes the image (PGM, PNG; grey, RGB, with or without alpha) into map_server occupancy.
/// Colour channels are averaged and an alpha channel is not counted in the average, in every mode (ROS 1
/// map_server counts it in trinary mode; this package and its validator do not). Only PNG and binary PGM/PPM
/// files are accepted; their size (at most LoadLimits::max_pixels) is read from the header before decoding,
/// and a PGM/PPM shorter than its header says is an error. @throws MapLoadError
OccupancyImage loadOccupancyImage(const MapMetadata& metadata);

/**
 * Tiles an occupancy image: tile (i, j) covers x in [ox + i*s, ox + (i+1)*s), y in [oy + j*s, oy + (j+1)*s).
 * A tile is free only if every pixel whose centre lies in it is free; tiles reaching past the image are
 * obstacles. @throws MapLoadError when the tile is so small that a tile holds no pixel centre, or the grid
 * would have more than LoadLimits::max_tiles tiles (checked before allocating).
 */
GroundTruth tileMap(const MapMetadata& metadata, OccupancyImage image, double tile_size);

/// loadMapMetadata + loadOccupancyImage + tileMap with tile side 2 x robot_radius.
/// @throws MapLoadError, also for a robot radius that is not positive and finite.
GroundTruth loadGroundTruth(const std::string& yaml_path, double robot_radius);

/// Builds a ground truth directly from a tile pattern (tests, generated maps); free[j * cols + i].
GroundTruth groundTruthFromTiles(int cols, int rows, std::vector<std::uint8_t> free, double tile_size,
                                 const Eigen::Vector2d& origin = Eigen::Vector2d::Zero());

}  // namespace online_coverage
