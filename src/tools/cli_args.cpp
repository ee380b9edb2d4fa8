#include "cli_args.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

namespace online_coverage
{
namespace cli
{
namespace
{
std::string& programName()
{
  static std::string name = "online_coverage";
  return name;
}

/// All of value as a long, or nothing.
bool wholeLong(const std::string& value, long& n)
{
  try
  {
    std::size_t used = 0;
    n = std::stol(value, &used);
    return used == value.size();
  }
  catch (const std::exception&)
  {
    return false;
  }
}

}  // namespace

void setProgramName(const std::string& name) { programName() = name; }

void fail(const std::string& message)
{
  std::cerr << programName() << ": " << message << "\n";
  std::exit(2);
}

double number(const std::string& flag, const std::string& value)
{
  try
  {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size() && std::isfinite(v))
      return v;
  }
  catch (const std::exception&)
  {}
  fail(flag + ": '" + value + "' is not a number");
}

std::pair<double, double> numberPair(const std::string& flag, const std::string& value, const std::string& form)
{
  const auto comma = value.find(',');
  if (comma == std::string::npos)
    fail(flag + ": '" + value + "' is not " + form);
  return { number(flag, value.substr(0, comma)), number(flag, value.substr(comma + 1)) };
}

long integer(const std::string& flag, const std::string& value)
{
  long n = 0;
  if (!wholeLong(value, n))
    fail(flag + ": '" + value + "' is not an integer");
  return n;
}

long integerIn(const std::string& flag, const std::string& value, long lo, long hi)
{
  long n = 0;
  if (!wholeLong(value, n) || n < lo || n > hi)
    fail(flag + ": '" + value + "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  return n;
}

std::string Args::value()
{
  if (k_ + 1 >= argc_)
    fail(flag() + " needs a value (see --help)");
  return argv_[++k_];
}

}  // namespace cli
}  // namespace online_coverage
