// The loaders' memory budget, and casts from double that cannot overflow.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace online_coverage
{
/**
 * What a loader may allocate for one file, checked before it allocates. Every loader of the package
 * (map_server YAML + image, .bt/.ot OctoMaps, generated maps, run JSON) refuses a file that would need
 * more, with a MapLoadError (or std::runtime_error for run JSON) naming the file and the limit.
 * The defaults keep a load below about 1 GB; tools raise them with flags (coverage_bench --max-pixels,
 * --max-tiles), embedders with setLoadLimits().
 */
struct LoadLimits
{
  std::uint64_t max_pixels = 100'000'000;       //!< image pixels (width x height), also of an OctoMap slice
  std::uint64_t max_tiles = 100'000'000;        //!< tiles of a ground truth, a generated map or a run's grid
  std::uint64_t max_octree_nodes = 10'000'000;  //!< nodes of a .bt/.ot file (about 40 bytes each in OctoMap)
  std::uint64_t max_json_bytes = 64ull << 20;   //!< size of a run JSON file (nlohmann needs ~10x in memory)
  std::uint64_t max_yaml_bytes = 1ull << 20;    //!< size of a map_server YAML file
};

/// The process-wide limits (the defaults until setLoadLimits is called). Not synchronised: set them at start-up.
const LoadLimits& loadLimits();
/// Replaces the process-wide limits.
void setLoadLimits(const LoadLimits& limits);

/// floor(x) as an int when it is finite and within [lo, hi], else nothing (never a float-cast overflow).
std::optional<int> floorToInt(double x, int lo, int hi);

/// The size of a regular file [bytes], or nothing with the reason in `error` ("no such file",
/// "File name too long", "not a regular file", ...); never throws.
std::optional<std::uintmax_t> regularFileSize(const std::string& path, std::string& error);

}  // namespace online_coverage
