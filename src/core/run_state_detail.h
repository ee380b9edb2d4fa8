// What the run-state sources share (private to the core library): the error of a state that does not read, the
// number format of its messages, and the limits of what a state may describe.
#pragma once

#include <online_coverage/core/run_state.h>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

namespace online_coverage
{
namespace run_state_detail
{
/// The largest grid a state may describe: guards the allocation against a corrupted size [tiles].
constexpr std::uint64_t kMaxTiles = 100'000'000;

/// A double as people write it (0.2, 1e-300), for messages.
inline std::string num(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Whether a byte is the value of a TileState.
inline bool isValidState(unsigned value)
{
  return std::strcmp(toString(static_cast<TileState>(value)), "invalid") != 0;
}

/// Throws the RunStateError "<where>: <what>".
[[noreturn]] inline void bad(const std::string& where, const std::string& what)
{
  throw RunStateError(where + ": " + what);
}

}  // namespace run_state_detail
}  // namespace online_coverage
