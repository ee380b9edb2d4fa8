#include <online_coverage/core/limits.h>

#include <cmath>
#include <filesystem>
#include <system_error>

namespace online_coverage
{
namespace
{
LoadLimits& limitsStore()
{
  static LoadLimits limits;
  return limits;
}
}  // namespace

const LoadLimits& loadLimits() { return limitsStore(); }

void setLoadLimits(const LoadLimits& limits) { limitsStore() = limits; }

std::optional<int> floorToInt(double x, int lo, int hi)
{
  const double f = std::floor(x);
  // Compared as doubles first: NaN fails both comparisons, and no cast happens out of range.
  if (!(f >= static_cast<double>(lo) && f <= static_cast<double>(hi)))
    return std::nullopt;
  return static_cast<int>(f);
}

std::optional<std::uintmax_t> regularFileSize(const std::string& path, std::string& error)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st))
  {
    error = ec && ec != std::errc::no_such_file_or_directory ? ec.message() : "no such file";
    return std::nullopt;
  }
  if (!fs::is_regular_file(st))
  {
    error = "not a regular file";
    return std::nullopt;
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec)
  {
    error = ec.message();
    return std::nullopt;
  }
  return size;
}

}  // namespace online_coverage
