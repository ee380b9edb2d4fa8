#include <online_coverage/core/map_io.h>

#include <online_coverage/core/limits.h>

#include "map_image_checks.h"

#include <stb/stb_image.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>

namespace online_coverage
{
namespace
{
namespace fs = std::filesystem;
using map_io_detail::checkPngData;
using map_io_detail::pngSamples;
using map_io_detail::pnmLayout;

// Slack for the floating-point tiling arithmetic [m]; the same as the independent validator's.
constexpr double kTilingEpsilon = 1e-9;

template <typename T>
T readScalar(const YAML::Node& root, const std::string& key, const std::string& file)
{
  const YAML::Node node = root[key];
  if (!node)
    throw MapLoadError(file + ": missing key '" + key + "'");
  try
  {
    return node.as<T>();
  }
  catch (const YAML::Exception&)
  {
    throw MapLoadError(file + ": key '" + key + "' has an invalid value '" + YAML::Dump(node).substr(0, 60) + "'");
  }
}

std::string count(std::uint64_t n) { return std::to_string(n); }

/// A double as people write it (0.2, 1e-300, 91650), not std::to_string's fixed six decimals.
std::string num(double v)
{
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

}  // namespace

MapMetadata loadMapMetadata(const std::string& yaml_path)
{
  std::string why;
  const auto bytes = regularFileSize(yaml_path, why);
  if (!bytes)
    throw MapLoadError(yaml_path + ": " + why);
  if (*bytes > loadLimits().max_yaml_bytes)
    throw MapLoadError(yaml_path + ": " + count(*bytes) + " bytes is more than a map YAML may have (" +
                       count(loadLimits().max_yaml_bytes) + ")");
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(yaml_path);
  }
  catch (const YAML::Exception& e)
  {
    throw MapLoadError(yaml_path + ": not valid YAML (" + e.what() + ")");
  }
  if (!root.IsMap())
    throw MapLoadError(yaml_path + ": not a map_server YAML (expected a mapping with 'image', 'resolution', ...)");

  MapMetadata m;
  m.yaml_path = yaml_path;
  const auto image = readScalar<std::string>(root, "image", yaml_path);
  if (image.empty() || image.find('\0') != std::string::npos)
    throw MapLoadError(yaml_path + ": key 'image' must name a file");
  fs::path image_path(image);
  if (image_path.is_relative())
    image_path = fs::path(yaml_path).parent_path() / image_path;
  m.image_path = image_path.string();

  m.resolution = readScalar<double>(root, "resolution", yaml_path);
  if (!(m.resolution > 0.0) || !std::isfinite(m.resolution))
    throw MapLoadError(yaml_path + ": resolution " + num(m.resolution) + " must be positive");

  const YAML::Node origin = root["origin"];
  if (!origin)
    throw MapLoadError(yaml_path + ": missing key 'origin'");
  if (!origin.IsSequence() || origin.size() != 3)
    throw MapLoadError(yaml_path + ": 'origin' must be [x, y, yaw]");
  try
  {
    for (int k = 0; k < 3; ++k)
      m.origin[k] = origin[k].as<double>();
  }
  catch (const YAML::Exception&)
  {
    throw MapLoadError(yaml_path + ": 'origin' must hold three numbers");
  }
  if (!m.origin.allFinite())
    throw MapLoadError(yaml_path + ": 'origin' must be finite");

  const YAML::Node negate = root["negate"];
  if (!negate)
    throw MapLoadError(yaml_path + ": missing key 'negate'");
  try
  {
    m.negate = negate.as<int>() != 0;
  }
  catch (const YAML::Exception&)
  {
    try
    {
      m.negate = negate.as<bool>();
    }
    catch (const YAML::Exception&)
    {
      throw MapLoadError(yaml_path + ": key 'negate' has an invalid value '" + YAML::Dump(negate) + "'");
    }
  }
  m.occupied_thresh = readScalar<double>(root, "occupied_thresh", yaml_path);
  m.free_thresh = readScalar<double>(root, "free_thresh", yaml_path);
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= m.occupied_thresh && m.occupied_thresh <= 1.0))
    throw MapLoadError(yaml_path + ": thresholds must satisfy 0 <= free_thresh (" + std::to_string(m.free_thresh) +
                       ") <= occupied_thresh (" + std::to_string(m.occupied_thresh) + ") <= 1");
  if (const YAML::Node mode = root["mode"])
  {
    const auto s = readScalar<std::string>(root, "mode", yaml_path);
    if (s == "trinary")
      m.mode = MapMode::kTrinary;
    else if (s == "scale")
      m.mode = MapMode::kScale;
    else if (s == "raw")
      m.mode = MapMode::kRaw;
    else
      throw MapLoadError(yaml_path + ": mode '" + s + "' is not one of trinary, scale, raw");
  }
  return m;
}

OccupancyImage loadOccupancyImage(const MapMetadata& m)
{
  const std::string& path = m.image_path;
  std::string why;
  const auto file_bytes = regularFileSize(path, why);
  if (!file_bytes)
    throw MapLoadError(m.yaml_path + ": image '" + path + "': " + why);
  // Only PNG and binary PGM/PPM: stb_image decodes a dozen more formats, none of which a map needs.
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  const bool png = in.gcount() == 8 && std::equal(magic, magic + 8, "\x89PNG\r\n\x1a\n");
  const bool pnm = in.gcount() >= 2 && magic[0] == 'P' && (magic[1] == '5' || magic[1] == '6');
  if (!png && !pnm)
    throw MapLoadError(path + ": not a PNG or binary PGM/PPM image");
  int w = 0, h = 0, n = 0;
  if (!stbi_info(path.c_str(), &w, &h, &n))
  {
    const char* reason = stbi_failure_reason();
    throw MapLoadError(path + ": cannot decode image (" + std::string(reason ? reason : "unknown reason") + ")");
  }
  if (w <= 0 || h <= 0 || n < 1 || n > 4)
    throw MapLoadError(path + ": unsupported image layout (" + std::to_string(w) + " x " + std::to_string(h) + " x " +
                       std::to_string(n) + ")");
  const std::uint64_t pixels = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h);
  if (pixels > loadLimits().max_pixels)
    throw MapLoadError(path + ": " + std::to_string(w) + " x " + std::to_string(h) +
                       " pixels is more than the limit of " + count(loadLimits().max_pixels));
  if (pnm)
  {
    in.clear();
    in.seekg(0);
    const auto layout = pnmLayout(in);
    const std::uint64_t need = pixels * static_cast<std::uint64_t>(n) * layout->bytes_per_sample;
    const std::uint64_t have = *file_bytes > layout->data_offset ? *file_bytes - layout->data_offset : 0;
    if (have < need)
      throw MapLoadError(path + ": truncated: " + count(have) + " bytes of pixel data, the header's " +
                         std::to_string(w) + " x " + std::to_string(h) + " needs " + count(need));
  }
  if (png)
  {
    const auto samples = pngSamples(in);
    if (!samples)
      throw MapLoadError(path + ": cannot decode image (bad PNG header)");
    // The filtered rows of every pass (Adam7 adds at most a few bytes per row and pass), with slack.
    const std::uint64_t row = (static_cast<std::uint64_t>(w) * samples->first * samples->second + 7) / 8 + 1;
    const std::uint64_t limit = row * static_cast<std::uint64_t>(h) + 16 * (static_cast<std::uint64_t>(h) + 8) + 1024;
    const auto check = checkPngData(in, *file_bytes, limit);
    if (check.past_end)
      throw MapLoadError(path + ": truncated or corrupt PNG: " + *check.past_end);
    if (!check.within)
      throw MapLoadError(path + ": the PNG's image data inflates to more than its " + std::to_string(w) + " x " +
                         std::to_string(h) + " pixels need (" + count(limit) + " bytes)");
  }
  std::unique_ptr<unsigned char, void (*)(void*)> data(stbi_load(path.c_str(), &w, &h, &n, 0), stbi_image_free);
  if (!data)
  {
    const char* reason = stbi_failure_reason();
    throw MapLoadError(path + ": cannot decode image (" + std::string(reason ? reason : "unknown reason") + ")");
  }
  if (w <= 0 || h <= 0 || n < 1 || n > 4 || static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) != pixels)
    throw MapLoadError(path + ": unsupported image layout");

  const bool has_alpha = (n == 2 || n == 4);
  const int colour_channels = has_alpha ? n - 1 : n;
  OccupancyImage img;
  img.width = w;
  img.height = h;
  img.cells.resize(static_cast<std::size_t>(w) * h);
  const unsigned char* px = data.get();
  for (std::size_t k = 0; k < img.cells.size(); ++k, px += n)
  {
    double sum = 0.0;
    for (int c = 0; c < colour_channels; ++c)
      sum += px[c];
    const double avg = sum / colour_channels;
    // map_server: negate flips the averaged value first, in every mode.
    const double shade = m.negate ? 255.0 - avg : avg;
    if (m.mode == MapMode::kRaw)
    {
      img.cells[k] = static_cast<std::int8_t>(shade >= 255.0 ? -1 : std::min(100.0, std::round(shade)));
      continue;
    }
    const double occ = (255.0 - shade) / 255.0;
    // As map_server: a fully transparent pixel (alpha 0) is unknown in scale mode, between the thresholds.
    const bool transparent = has_alpha && px[n - 1] == 0;
    std::int8_t value;
    if (occ > m.occupied_thresh)
      value = 100;
    else if (occ < m.free_thresh)
      value = 0;
    else if (m.mode == MapMode::kTrinary || transparent)
      value = -1;
    else
      value = static_cast<std::int8_t>(1 + 98 * (occ - m.free_thresh) / (m.occupied_thresh - m.free_thresh));
    img.cells[k] = value;
  }
  return img;
}

GroundTruth tileMap(const MapMetadata& m, OccupancyImage image, double tile_size)
{
  if (!(tile_size > 0.0) || !std::isfinite(tile_size))
    throw MapLoadError(m.yaml_path + ": tile size " + std::to_string(tile_size) + " must be positive");
  if (image.width <= 0 || image.height <= 0 ||
      image.cells.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))
    throw MapLoadError(m.yaml_path + ": the occupancy image is empty or inconsistent");
  const double width_m = image.width * m.resolution;
  const double height_m = image.height * m.resolution;
  const double cols_d = std::ceil(width_m / tile_size - kTilingEpsilon);
  const double rows_d = std::ceil(height_m / tile_size - kTilingEpsilon);
  // Checked before anything is allocated; NaN and inf fail the comparison.
  const double max_tiles = static_cast<double>(loadLimits().max_tiles);
  if (!(cols_d * rows_d <= max_tiles))
    throw MapLoadError(m.yaml_path + ": tile size " + num(tile_size) + " m gives " + num(cols_d) + " x " + num(rows_d) +
                       " tiles, more than the limit of " + count(loadLimits().max_tiles));
  if (!(cols_d >= 1.0 && rows_d >= 1.0))
    throw MapLoadError(m.yaml_path + ": tile size " + num(tile_size) + " m is far larger than the map");

  GroundTruth gt;
  gt.metadata = m;
  gt.cols = static_cast<int>(cols_d);
  gt.rows = static_cast<int>(rows_d);
  gt.origin = m.origin.head<2>();
  gt.tile_size = tile_size;

  const std::size_t n_tiles = static_cast<std::size_t>(gt.cols) * gt.rows;
  gt.free.assign(n_tiles, 1);

  // Tile column of every pixel column and tile row of every pixel row, by pixel centre; -1 outside the grid.
  // A tile holds a pixel centre exactly when its column holds one and its row holds one.
  std::vector<int> tile_of_col(image.width), tile_of_row(image.height);
  std::vector<std::uint8_t> col_has_centre(gt.cols, 0), row_has_centre(gt.rows, 0);
  for (int c = 0; c < image.width; ++c)
  {
    const auto i = floorToInt((c + 0.5) * m.resolution / tile_size + kTilingEpsilon, 0, gt.cols - 1);
    tile_of_col[c] = i ? *i : -1;
    if (i)
      col_has_centre[*i] = 1;
  }
  for (int r = 0; r < image.height; ++r)
  {
    const auto j = floorToInt((image.height - 1 - r + 0.5) * m.resolution / tile_size + kTilingEpsilon, 0, gt.rows - 1);
    tile_of_row[r] = j ? *j : -1;
    if (j)
      row_has_centre[*j] = 1;
  }

  for (int r = 0; r < image.height; ++r)
  {
    const int j = tile_of_row[r];
    if (j < 0)
      continue;
    for (int c = 0; c < image.width; ++c)
    {
      const int i = tile_of_col[c];
      if (i < 0)
        continue;
      if (!image.isFree(c, r))
        gt.free[static_cast<std::size_t>(j) * gt.cols + i] = 0;
    }
  }
  for (int j = 0; j < gt.rows; ++j)
  {
    const bool past_y = (j + 1) * tile_size > height_m + kTilingEpsilon;
    for (int i = 0; i < gt.cols; ++i)
    {
      const bool past_x = (i + 1) * tile_size > width_m + kTilingEpsilon;
      const std::size_t t = static_cast<std::size_t>(j) * gt.cols + i;
      if (past_x || past_y)
        gt.free[t] = 0;
      else if (!col_has_centre[i] || !row_has_centre[j])
        throw MapLoadError(m.yaml_path + ": tile size " + std::to_string(tile_size) + " m is smaller than a pixel (" +
                           std::to_string(m.resolution) + " m): tile (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") holds no pixel centre; use a larger robot radius");
    }
  }
  gt.image = std::move(image);
  return gt;
}

GroundTruth loadGroundTruth(const std::string& yaml_path, double robot_radius)
{
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius))
    throw MapLoadError("robot radius " + std::to_string(robot_radius) + " m must be positive");
  MapMetadata m = loadMapMetadata(yaml_path);
  OccupancyImage img = loadOccupancyImage(m);
  return tileMap(m, std::move(img), 2.0 * robot_radius);
}

}  // namespace online_coverage
