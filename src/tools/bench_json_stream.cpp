#include "bench_json_stream.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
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
void syncFile(const std::string& path)
{
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(path + ": cannot open to sync (" + std::strerror(errno) + ")");
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0)
    throw std::runtime_error(path + ": fsync failed (" + std::strerror(err) + ")");
}
}  // namespace

RunJsonStream::RunJsonStream(std::string path) : path_(std::move(path)), tmp_(path_ + ".partial")
{
  // The file is replaced by rename after every run: a device, a pipe or a folder cannot be.
  std::error_code ec;
  const fs::file_status st = fs::status(path_, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw std::runtime_error(path_ + ": not a regular file (the runs go to a copy that replaces the file after "
                                     "every run)");
  commit(nullptr);
}

void RunJsonStream::append(const RunRecord& run) { commit(&run); }

void RunJsonStream::commit(const RunRecord* run)
{
  std::error_code ec;
  if (runs_ == 0 && !run)
  {
    std::ofstream f(tmp_, std::ios::binary | std::ios::trunc);
    f << "[";
    if (!f)
      throw std::runtime_error(path_ + ": cannot write (" + std::strerror(errno) + ")");
    body_ = 1;
  }
  else
  {
    // The runs so far: a kernel-side copy of the current file, cut before its tail.
    fs::copy_file(path_, tmp_, fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw std::runtime_error(path_ + ": cannot copy to " + tmp_ + " (" + ec.message() + ")");
    fs::resize_file(tmp_, body_, ec);
    if (ec)
      throw std::runtime_error(tmp_ + ": cannot truncate (" + ec.message() + ")");
  }
  {
    std::ofstream f(tmp_, std::ios::binary | std::ios::app);
    if (!f)
      throw std::runtime_error(tmp_ + ": cannot open for writing");
    if (run)
    {
      f << (runs_ ? ",\n" : "\n");
      writeRunJson(f, *run);
    }
    f << kTail;
    f.flush();
    if (!f)
      throw std::runtime_error(tmp_ + ": write failed");
  }
  const std::uintmax_t size = fs::file_size(tmp_, ec);
  if (ec)
    throw std::runtime_error(tmp_ + ": " + ec.message());
  syncFile(tmp_);
  fs::rename(tmp_, path_, ec);
  if (ec)
    throw std::runtime_error(tmp_ + ": cannot rename to " + path_ + " (" + ec.message() + ")");
  body_ = size - kTail.size();
  if (run)
    ++runs_;
}

}  // namespace bench
}  // namespace online_coverage
