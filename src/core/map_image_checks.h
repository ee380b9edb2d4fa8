// The checks map_io.cpp makes of an image file before stb_image decodes it (stb_image allocates what a header
// says before it reads the data). Private to the core library: not installed.
#pragma once

#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <utility>

namespace online_coverage
{
namespace map_io_detail
{
/// Where the pixel data of a binary PNM (P5/P6) starts, and its bytes per sample: stb_image's own header
/// walk (stbi__pnm_info), repeated byte for byte, because stb does not report a short read of the data.
struct PnmLayout
{
  std::uint64_t data_offset = 0;
  int bytes_per_sample = 1;
};

std::optional<PnmLayout> pnmLayout(std::istream& in);

/// What checkPngData found: the first chunk that runs past the end of the file, and whether the image data
/// inflates within the limit.
struct PngDataCheck
{
  std::optional<std::string> past_end;  //!< "chunk IDAT at byte B declares N bytes of data, the file has M left"
  bool within = true;                   //!< false: the IDAT stream inflates to more than `limit` bytes
};

/**
 * One walk over a PNG's chunks (after the signature, up to IEND or the end of the file). Each chunk's declared
 * length must fit the file: stb_image allocates that length before it reads the chunk, and a 9 KB file whose
 * IDAT declared 1970039808 bytes took 1.97 GB (a fuzzing finding). The IDAT stream is inflated into a small
 * scratch buffer, only counting: stb_image inflates the whole stream into memory, growing the buffer as long as
 * the stream goes on, so a few kilobytes of deflate could otherwise take gigabytes.
 */
PngDataCheck checkPngData(std::istream& in, std::uint64_t file_bytes, std::uint64_t limit);

/// Channels and bit depth of a PNG from its IHDR; nothing when the header is not there.
std::optional<std::pair<int, int>> pngSamples(std::istream& in);
}  // namespace map_io_detail
}  // namespace online_coverage
