// coverage_bench --json: the runs' JSON array, written run by run as each run ends.
#pragma once

#include <online_coverage/core/run.h>

#include <cstdint>
#include <string>

namespace online_coverage
{
namespace bench
{
/**
 * A JSON array of runs that is a valid, complete file after every append: a batch that is interrupted keeps
 * every run it finished. Each append overwrites the array's closing bracket with the new run (streamed region
 * by region: one region's JSON in memory at a time) and a new bracket, so it writes only the new run. While it
 * writes, SIGINT, SIGTERM, SIGHUP and SIGQUIT wait (Ctrl-C, kill, timeout end the batch between runs, with a
 * valid file); only SIGKILL or a crash in those milliseconds can leave the last run cut off, after the intact
 * earlier ones. (Copying the file and renaming the copy over it was atomic even then, but cost O(runs^2):
 * 1.9 GB written for a 39 MB file of 180 runs.)
 */
class RunJsonStream
{
public:
  /// Creates `path` holding an empty array. @throws std::runtime_error naming the file
  explicit RunJsonStream(std::string path);

  /// Adds a run to the array on disk. @throws std::runtime_error naming the file
  void append(const RunRecord& run);

  std::size_t runs() const { return runs_; }
  /// The file's size in bytes after the last append.
  std::uintmax_t bytes() const { return body_ + kTail.size(); }

private:
  static const std::string kTail;  //!< what closes the array: "\n]\n"
  std::string path_;
  std::uintmax_t body_ = 0;  //!< bytes before the tail: "[" and the runs so far
  std::size_t runs_ = 0;
};

}  // namespace bench
}  // namespace online_coverage
