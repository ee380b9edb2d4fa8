// The run state's "execution" (ExecutionMemory): what the executor learnt about tiles, written and read back.
#include "run_state_detail.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace online_coverage
{
namespace run_state_detail
{
using nlohmann::json;

namespace
{
std::string tileText(const Tile& t) { return "(" + std::to_string(t.i) + ", " + std::to_string(t.j) + ")"; }

/// Flat groups [i, j, v..., i, j, v..., ...] of `width` integers: the tile inside the grid, each v in [0, INT_MAX].
std::vector<std::pair<Tile, int>> groupsFrom(const json& x, const char* key, std::size_t width, int cols, int rows,
                                             const std::string& where)
{
  const auto it = x.find(key);
  if (it == x.end())
    bad(where, std::string("missing field '") + key + "'");
  const json& v = *it;
  if (!v.is_array() || v.size() % width != 0)
    bad(where, std::string(key) + " must be a flat array of " + (width == 2 ? "[i, j] pairs" : "[i, j, n] triples"));
  std::vector<std::pair<Tile, int>> out;
  out.reserve(v.size() / width);
  for (std::size_t k = 0; k < v.size(); k += width)
  {
    for (std::size_t m = 0; m < width; ++m)
      if (!v[k + m].is_number_integer() || v[k + m].get<long long>() < 0 ||
          v[k + m].get<long long>() > std::numeric_limits<int>::max())
        bad(where, std::string(key) + " entry " + std::to_string(k / width) + ": " + v[k + m].dump() +
                       " must be an integer >= 0");
    const Tile t{ v[k].get<int>(), v[k + 1].get<int>() };
    if (t.i >= cols || t.j >= rows)
      bad(where, std::string(key) + ": tile " + tileText(t) + " lies outside the " + std::to_string(cols) + " x " +
                     std::to_string(rows) + " tile grid");
    out.emplace_back(t, width == 3 ? v[k + 2].get<int>() : 0);
  }
  return out;
}
}  // namespace

json executionJson(const ExecutionMemory& m)
{
  const auto counts = [](const std::vector<ExecutionMemory::Count>& v) {
    json out = json::array();
    for (const ExecutionMemory::Count& c : v)
      out.insert(out.end(), { c.tile.i, c.tile.j, c.count });
    return out;
  };
  json given_up = json::array(), borrowed = json::array();
  for (const Tile& t : m.given_up)
    given_up.insert(given_up.end(), { t.i, t.j });
  for (const ExecutionMemory::Borrowed& b : m.borrowed)
    borrowed.insert(borrowed.end(), { b.tile.i, b.tile.j, static_cast<int>(b.before) });
  return { { "reoffers", counts(m.reoffers) },    { "redirected", counts(m.redirected) },
           { "gave_up", counts(m.gave_up) },      { "vanished", counts(m.vanished) },
           { "given_up", std::move(given_up) },   { "borrowed", std::move(borrowed) },
           { "final_releases", m.final_releases } };
}

ExecutionMemory executionFrom(const json& x, int cols, int rows, const std::string& where)
{
  if (!x.is_object())
    bad(where, "expected a JSON object");
  ExecutionMemory m;
  const auto counts = [&](const char* key, std::vector<ExecutionMemory::Count>& to) {
    for (const auto& [t, n] : groupsFrom(x, key, 3, cols, rows, where))
      to.push_back({ t, n });
  };
  counts("reoffers", m.reoffers);
  counts("redirected", m.redirected);
  counts("gave_up", m.gave_up);
  counts("vanished", m.vanished);
  for (const auto& entry : groupsFrom(x, "given_up", 2, cols, rows, where))
    m.given_up.push_back(entry.first);
  for (const auto& [t, state] : groupsFrom(x, "borrowed", 3, cols, rows, where))
  {
    if (state != static_cast<int>(TileState::kCovered) && state != static_cast<int>(TileState::kFree))
      bad(where,
          "borrowed: tile " + tileText(t) + " was " + std::to_string(state) + " before, not covered (2) or free (1)");
    m.borrowed.push_back({ t, static_cast<TileState>(state) });
  }
  const auto f = x.find("final_releases");
  if (f == x.end() || !f->is_number_integer() || f->get<long long>() < 0 ||
      f->get<long long>() > std::numeric_limits<int>::max())
    bad(where, "final_releases must be an integer >= 0");
  m.final_releases = f->get<int>();
  return m;
}

}  // namespace run_state_detail
}  // namespace online_coverage
