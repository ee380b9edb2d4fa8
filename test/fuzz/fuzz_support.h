// Shared by the libFuzzer harnesses of the package's loaders (scripts/fuzz.sh builds and runs them).
#pragma once

#include <online_coverage/core/limits.h>

#include <unistd.h>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace online_coverage
{
namespace fuzzing
{
/// A private folder for the files a harness writes (the loaders take paths), removed at exit.
inline const std::filesystem::path& workDir()
{
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "oc_fuzz_XXXXXX").string();
    if (!mkdtemp(pattern.data()))
      std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(workDir(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline std::string writeInput(const std::string& name, const std::uint8_t* data, std::size_t size)
{
  const std::string path = (workDir() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// A budget small enough that an input within it loads in milliseconds and far below the 1 GB RSS limit;
/// the checks are the same as with the defaults, only the numbers differ.
inline void setFuzzLimits()
{
  LoadLimits l;
  l.max_pixels = 1u << 22;
  l.max_tiles = 1u << 22;
  l.max_octree_nodes = 1u << 20;
  l.max_json_bytes = 1u << 20;
  l.max_yaml_bytes = 1u << 16;
  setLoadLimits(l);
}

}  // namespace fuzzing
}  // namespace online_coverage
