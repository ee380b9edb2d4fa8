#include "bench_json_stream.h"

#include <signal.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace online_coverage
{
namespace bench
{
const std::string RunJsonStream::kTail = "\n]\n";

namespace
{
/// Holds back the signals that end a batch by default (Ctrl-C, kill, timeout, a closed terminal) while it
/// lives: one that arrives meanwhile takes effect when the file is whole again.
class DeferTerminationSignals
{
public:
  DeferTerminationSignals()
  {
    sigset_t set;
    sigemptyset(&set);
    for (const int s : { SIGINT, SIGTERM, SIGHUP, SIGQUIT })
      sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~DeferTerminationSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  DeferTerminationSignals(const DeferTerminationSignals&) = delete;
  DeferTerminationSignals& operator=(const DeferTerminationSignals&) = delete;

private:
  sigset_t old_;
};
}  // namespace

RunJsonStream::RunJsonStream(std::string path) : path_(std::move(path))
{
  std::error_code ec;
  const fs::file_status st = fs::status(path_, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw std::runtime_error(path_ + ": not a regular file (the runs are appended to it one by one)");
  std::ofstream f(path_, std::ios::binary | std::ios::trunc);
  f << "[" << kTail;
  f.flush();
  if (!f)
    throw std::runtime_error(path_ + ": cannot write (" + std::strerror(errno) + ")");
  body_ = 1;
}

void RunJsonStream::append(const RunRecord& run)
{
  const DeferTerminationSignals defer;
  std::fstream f(path_, std::ios::binary | std::ios::in | std::ios::out);
  if (!f)
    throw std::runtime_error(path_ + ": cannot open to append a run (" + std::strerror(errno) + ")");
  f.seekp(static_cast<std::streamoff>(body_));
  f << (runs_ ? ",\n" : "\n");
  writeRunJson(f, run);
  const auto end = f.tellp();
  f << kTail;
  f.flush();
  if (!f || end < 0)
  {
    // Give the file back its last complete array (the runs before this one), then report.
    const int err = errno;
    f.close();
    std::error_code ec;
    fs::resize_file(path_, body_, ec);
    std::ofstream(path_, std::ios::binary | std::ios::app) << kTail;
    throw std::runtime_error(path_ + ": write failed (" + std::strerror(err) + "); the file holds the " +
                             std::to_string(runs_) + " runs before");
  }
  body_ = static_cast<std::uintmax_t>(end);
  ++runs_;
}

}  // namespace bench
}  // namespace online_coverage
