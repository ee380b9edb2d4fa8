// Shared helpers of the package's gtests: a temporary directory, reading a file, printing tiles.
#pragma once

#include <online_coverage/core/types.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace online_coverage
{
/// gtest prints tiles as (i, j).
inline void PrintTo(const Tile& t, std::ostream* os) { *os << "(" << t.i << ", " << t.j << ")"; }

namespace testing_support
{
/// A fresh directory under the system temp folder, removed with its contents on destruction.
class TempDir
{
public:
  explicit TempDir(const std::string& prefix = "oc_test")
  {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data()))
      throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = buf.data();
  }
  ~TempDir()
  {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

/// The whole text of a file ("" when it cannot be read).
inline std::string readText(const std::string& path)
{
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace testing_support
}  // namespace online_coverage
