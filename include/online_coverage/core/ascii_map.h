// ASCII tile maps, the fixtures of the tests: a ground truth drawn as text, and the marks placed in it.
#pragma once

#include <online_coverage/core/map_io.h>
#include <online_coverage/core/types.h>

#include <string>
#include <vector>

namespace online_coverage
{
/// Parses an ASCII tile map (tests): one string per row, the first string is the top (north) row;
/// '#' obstacle, anything else free. Marks such as 'S' and 'G' can be found with findMark().
GroundTruth groundTruthFromAscii(const std::vector<std::string>& rows, double tile_size = 0.2);
/// The tile of the first occurrence of a character in an ASCII map, in grid coordinates (row 0 = south).
Tile findMark(const std::vector<std::string>& rows, char mark);

}  // namespace online_coverage
