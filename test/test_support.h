// Shared helpers of the package's gtests: a temporary directory, reading a file, running a command, printing tiles.
#pragma once

#include <online_coverage/core/types.h>

#include <sys/wait.h>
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

/// Quotes s for /bin/sh (single quotes; a quote inside becomes '\'').
inline std::string shellQuote(const std::string& s)
{
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// How a command ended and what it printed.
struct CommandResult
{
  int exit_code = -1;  //!< its exit status; -1 when it did not exit normally (a signal) or could not start
  int signal = 0;      //!< the signal that ended it, 0 when none
  std::string out;     //!< its stdout (with stderr in it, for Stderr::kMerge)
  std::string err;     //!< its stderr (empty with Stderr::kMerge)
};

enum class Stderr
{
  kApart,  //!< stderr in CommandResult::err
  kMerge,  //!< stderr into CommandResult::out, interleaved as written
};

/**
 * Runs a simple shell command (/bin/sh: environment assignments, the program, its quoted arguments) with stdin
 * from /dev/null, and captures its output through files, so any amount is read back whole. The output
 * redirections are appended to the command, so they apply to its program (not to a pipeline's first part).
 */
inline CommandResult runCommand(const std::string& command, Stderr stderr_mode = Stderr::kApart)
{
  const TempDir dir("oc_command");
  const std::string out = dir.file("stdout"), err = dir.file("stderr");
  const std::string redirect = stderr_mode == Stderr::kMerge ? " >" + shellQuote(out) + " 2>&1"
                                                             : " >" + shellQuote(out) + " 2>" + shellQuote(err);
  const int status = std::system((command + redirect + " </dev/null").c_str());
  CommandResult r;
  if (status != -1 && WIFEXITED(status))
    r.exit_code = WEXITSTATUS(status);
  else if (status != -1 && WIFSIGNALED(status))
    r.signal = WTERMSIG(status);
  r.out = readText(out);
  r.err = readText(err);
  return r;
}

}  // namespace testing_support
}  // namespace online_coverage
