// Which free tiles of a ground truth are reachable, and where a run starts by default.
#pragma once

#include <online_coverage/core/map_io.h>
#include <online_coverage/core/types.h>

#include <cstdint>
#include <vector>

namespace online_coverage
{
/// Free tiles 4-connected to start (including it); empty when start is not free.
std::vector<std::uint8_t> reachableFrom(const GroundTruth& gt, const Tile& start);

/// The default start: the tile of the largest 4-connected free component nearest the grid centre
/// (Euclidean on tile centres, ties by smallest row then column). @throws MapLoadError with no free tile.
Tile defaultStart(const GroundTruth& gt);

}  // namespace online_coverage
