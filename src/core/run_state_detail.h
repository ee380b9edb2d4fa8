// What the run-state sources share (private to the core library): the error of a state that does not read, the
// number format of its messages, and the limits of what a state may describe.
#pragma once

#include <online_coverage/core/run_state.h>

#include <nlohmann/json.hpp>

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

/// The manifest's "execution": counts as flat [i, j, count, ...], tiles as [i, j, ...], borrowed as [i, j, state, ...].
nlohmann::json executionJson(const ExecutionMemory& m);
/// Reads "execution" back: every tile inside the cols x rows grid, counts >= 0, borrowed tiles covered or free
/// before. @throws RunStateError naming `where`, the list and the tile
ExecutionMemory executionFrom(const nlohmann::json& v, int cols, int rows, const std::string& where);

}  // namespace run_state_detail
}  // namespace online_coverage
