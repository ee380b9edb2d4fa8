// The OpenGL pass of a snapshot (private to the render library): the tiles and the layers drawn into an OSMesa
// framebuffer at a supersampling factor, read back box-filtered to the picture's size.
#pragma once

#include "mesh.h"
#include "osmesa_api.h"

#include <online_coverage/render/snapshot.h>

#include <cstdint>
#include <vector>

namespace online_coverage
{
namespace render
{
constexpr int kMaxGlSize = 16384;  //!< llvmpipe's (and OSMesa's) largest framebuffer side [px]

/**
 * Draws a snapshot's picture without its text: the background, the tiles as one texture of cols x rows texels
 * (RGB, texel row 0 = tile row 0, the south row) stretched over map_box, then the layers in their order, all
 * at ss times the layout's size; box-filters ss x ss pixels into one.
 * @throws SnapshotError when the context cannot be made, the tiles exceed the GL texture limit, or GL reports
 * an error
 */
Image rasterise(const OsMesaApi& gl, const SnapshotLayout& layout, int ss, int cols, int rows,
                const std::vector<std::uint8_t>& texels, const Box& map_box, const std::vector<const Mesh*>& layers);

}  // namespace render
}  // namespace online_coverage
