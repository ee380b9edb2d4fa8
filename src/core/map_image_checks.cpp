#include "map_image_checks.h"

#include <zlib.h>

#include <algorithm>
#include <vector>

namespace online_coverage
{
namespace map_io_detail
{
std::optional<PnmLayout> pnmLayout(std::istream& in)
{
  std::uint64_t pos = 0;
  bool eof = false;
  auto get = [&]() -> char {  // stbi__get8: 0 at the end, without moving on
    const int c = in.get();
    if (c == std::char_traits<char>::eof())
    {
      eof = true;
      return 0;
    }
    ++pos;
    return static_cast<char>(c);
  };
  auto atEof = [&]() { return eof || in.peek() == std::char_traits<char>::eof(); };
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; };
  auto skip = [&](char& c) {
    for (;;)
    {
      while (!atEof() && space(c))
        c = get();
      if (atEof() || c != '#')
        break;
      while (!atEof() && c != '\n' && c != '\r')
        c = get();
    }
  };
  auto integer = [&](char& c) {
    std::uint64_t v = 0;
    while (!atEof() && c >= '0' && c <= '9')
    {
      v = std::min<std::uint64_t>(v * 10 + static_cast<std::uint64_t>(c - '0'), 1u << 30);
      c = get();
    }
    return v;
  };
  const char p = get(), t = get();
  if (p != 'P' || (t != '5' && t != '6'))
    return std::nullopt;
  char c = get();
  skip(c);
  integer(c);
  skip(c);
  integer(c);
  skip(c);
  const std::uint64_t maxv = integer(c);
  PnmLayout layout;
  layout.data_offset = pos;
  layout.bytes_per_sample = maxv > 255 ? 2 : 1;
  return layout;
}

PngDataCheck checkPngData(std::istream& in, std::uint64_t file_bytes, std::uint64_t limit)
{
  PngDataCheck out;
  in.clear();
  in.seekg(8);  // after the signature
  z_stream z{};
  if (inflateInit(&z) != Z_OK)
  {
    out.within = false;
    return out;
  }
  std::vector<unsigned char> chunk, buf(1 << 16);
  std::uint64_t pos = 8, total = 0;
  bool inflating = true;  // until the stream ends, fails or passes the limit; the chunk lengths are checked on
  unsigned char head[8];
  while (pos + 8 <= file_bytes && in.read(reinterpret_cast<char*>(head), 8))
  {
    const std::uint64_t length =
        (std::uint64_t{ head[0] } << 24) | (std::uint64_t{ head[1] } << 16) | (std::uint64_t{ head[2] } << 8) | head[3];
    const std::string type(reinterpret_cast<const char*>(head + 4), 4);
    const std::uint64_t left = file_bytes - pos - 8;
    if (length + 4 > left)  // the data and its CRC
    {
      out.past_end = "chunk " + type + " at byte " + std::to_string(pos) + " declares " + std::to_string(length) +
                     " bytes of data, the file has " + std::to_string(left > 4 ? left - 4 : 0) + " left";
      break;
    }
    if (type == "IEND")
      break;
    for (std::uint64_t rest = type == "IDAT" ? length : 0; inflating && rest > 0;)
    {
      chunk.resize(static_cast<std::size_t>(std::min<std::uint64_t>(rest, 1 << 16)));
      if (!in.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size())))
        break;  // the file changed under us; stb reports it
      rest -= chunk.size();
      z.next_in = chunk.data();
      z.avail_in = static_cast<uInt>(chunk.size());
      while (z.avail_in > 0)
      {
        z.next_out = buf.data();
        z.avail_out = static_cast<uInt>(buf.size());
        const int rc = inflate(&z, Z_NO_FLUSH);
        total += buf.size() - z.avail_out;
        if (total > limit)
        {
          out.within = false;
          inflating = false;
          break;
        }
        if (rc == Z_STREAM_END || (rc != Z_OK && rc != Z_BUF_ERROR))
        {
          inflating = false;  // the end, or an error stb will report
          break;
        }
        if (rc == Z_BUF_ERROR && z.avail_out > 0)
          break;
      }
    }
    pos += 8 + length + 4;
    in.clear();
    in.seekg(static_cast<std::streamoff>(pos));
  }
  inflateEnd(&z);
  return out;
}

std::optional<std::pair<int, int>> pngSamples(std::istream& in)
{
  in.clear();
  in.seekg(8);
  unsigned char ihdr[8 + 13];
  if (!in.read(reinterpret_cast<char*>(ihdr), sizeof ihdr) || !std::equal(ihdr + 4, ihdr + 8, "IHDR"))
    return std::nullopt;
  const int depth = ihdr[8 + 8], colour = ihdr[8 + 9];
  const int channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 3 ? 1 : colour == 4 ? 2 : colour == 6 ? 4 : 0;
  if (channels == 0 || depth < 1 || depth > 16)
    return std::nullopt;
  return std::make_pair(channels, depth);
}
}  // namespace map_io_detail
}  // namespace online_coverage
