// The command-line parsing shared by the package's tools (coverage_bench, coverage_snapshot): walking argv,
// flag values, numbers, and the one error line a bad argument gets ("<tool>: <message>", exit status 2).
#pragma once

#include <string>
#include <utility>

namespace online_coverage
{
namespace cli
{
/// The tool's name, which starts every error line (set once, at the top of main()).
void setProgramName(const std::string& name);

/// Prints "<tool>: <message>" on stderr and exits with status 2 (a bad command line or input).
[[noreturn]] void fail(const std::string& message);

/// value as a finite number (all of it); else fails with "<flag>: '<value>' is not a number".
double number(const std::string& flag, const std::string& value);

/// value as two numbers "A,B" (each as number()); else fails with "<flag>: '<value>' is not <form>" (form: "X,Y").
std::pair<double, double> numberPair(const std::string& flag, const std::string& value, const std::string& form);

/// value as a whole number (all of it); else fails with "<flag>: '<value>' is not an integer".
long integer(const std::string& flag, const std::string& value);

/// value as a whole number in lo..hi; else fails with "<flag>: '<value>' is not an integer in <lo>..<hi>".
long integerIn(const std::string& flag, const std::string& value, long lo, long hi);

/**
 * The arguments of main(), walked one flag at a time:
 *
 *     for (cli::Args args(argc, argv); args.next();)
 *       if (args.flag() == "--map") o.map = args.value(); else ...
 */
class Args
{
public:
  Args(int argc, char** argv) : argc_(argc), argv_(argv) {}

  /// Moves to the next argument; false after the last.
  bool next() { return ++k_ < argc_; }
  /// The current argument.
  std::string flag() const { return argv_[k_]; }
  /// Consumes the current flag's value (the next argument); fails with "<flag> needs a value (see --help)".
  std::string value();
  /// Whether an optional value follows the current flag: a next argument that does not start with '-'.
  bool valueFollows() const { return k_ + 1 < argc_ && argv_[k_ + 1][0] != '-'; }

private:
  int argc_;
  char** argv_;
  int k_ = 0;
};

}  // namespace cli
}  // namespace online_coverage
