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
 * every run it finished. Each append writes the file anew beside it (the runs so far are copied by the
 * kernel, the new run is streamed region by region) and renames it over the old one, so a reader, or a kill
 * at any moment, sees either the old or the new array, never half a run. Memory: one region's JSON at a time.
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
  /// Writes tmp_ (the old body, then `run` if given, then the tail), syncs it and renames it to path_.
  void commit(const RunRecord* run);

  static const std::string kTail;  //!< what closes the array: "\n]\n"
  std::string path_;
  std::string tmp_;
  std::uintmax_t body_ = 0;  //!< bytes before the tail: "[" and the runs so far
  std::size_t runs_ = 0;
};

}  // namespace bench
}  // namespace online_coverage
