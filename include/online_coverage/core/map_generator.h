// Generated ground truths for scaling benchmarks and tests.
#pragma once

#include <online_coverage/core/map_io.h>

#include <cstdint>
#include <string>

namespace online_coverage
{
/**
 * A building of rooms: a grid of square rooms (side `room_side` tiles, walls one tile thick) joined by
 * doorways 2-4 tiles wide in every inner wall, with rectangular furniture inside the rooms, kept one tile
 * away from the walls so doorways stay open. Deterministic for a seed (std::mt19937 raw draws only).
 * @throws MapLoadError for sizes below 8 tiles or a room side below 6, more than LoadLimits::max_tiles tiles
 * (checked before allocating) or a tile size that is not positive and finite
 */
GroundTruth generateRooms(int cols, int rows, std::uint32_t seed, int room_side = 24, double tile_size = 0.2);

/**
 * A generated world from its spec, "rooms:COLSxROWS[:SEED]" (seed 1 by default, rooms of 24 tiles), as
 * coverage_bench --generate and coverage_snapshot name it. @throws MapLoadError naming the spec
 */
GroundTruth generateFromSpec(const std::string& spec, double tile_size = 0.2);

}  // namespace online_coverage
