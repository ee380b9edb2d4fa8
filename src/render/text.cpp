// FreeType text: UTF-8 strings rasterised glyph by glyph (anti-aliased, 8-bit coverage) and blended onto an Image.
#include "text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace online_coverage
{
namespace render
{
namespace
{
/// Decodes UTF-8 into code points; invalid bytes become U+FFFD.
std::vector<char32_t> decodeUtf8(const std::string& s)
{
  std::vector<char32_t> out;
  for (std::size_t k = 0; k < s.size();)
  {
    const auto c = static_cast<unsigned char>(s[k]);
    int extra = 0;
    char32_t cp = 0;
    if (c < 0x80)
      cp = c;
    else if ((c >> 5) == 0x6)
      extra = 1, cp = c & 0x1F;
    else if ((c >> 4) == 0xE)
      extra = 2, cp = c & 0x0F;
    else if ((c >> 3) == 0x1E)
      extra = 3, cp = c & 0x07;
    else
    {
      out.push_back(0xFFFD);
      ++k;
      continue;
    }
    bool ok = true;
    for (int e = 1; e <= extra; ++e)
    {
      if (k + e >= s.size() || (static_cast<unsigned char>(s[k + e]) >> 6) != 0x2)
      {
        ok = false;
        break;
      }
      cp = (cp << 6) | (static_cast<unsigned char>(s[k + e]) & 0x3F);
    }
    out.push_back(ok ? cp : 0xFFFD);
    k += ok ? extra + 1 : 1;
  }
  return out;
}

void blend(Image& image, int x, int y, const Rgb& colour, unsigned coverage)
{
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || coverage == 0)
    return;
  std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
  const unsigned a = coverage, na = 255 - coverage;
  p[0] = static_cast<std::uint8_t>((colour.r * a + p[0] * na + 127) / 255);
  p[1] = static_cast<std::uint8_t>((colour.g * a + p[1] * na + 127) / 255);
  p[2] = static_cast<std::uint8_t>((colour.b * a + p[2] * na + 127) / 255);
}
}  // namespace

struct TextRenderer::Impl
{
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  unsigned size = 0;

  void setSize(double px)
  {
    const unsigned s = static_cast<unsigned>(std::max(1.0, std::round(px)));
    if (s != size)
    {
      FT_Set_Pixel_Sizes(face, 0, s);
      size = s;
    }
  }
};

TextRenderer::TextRenderer(const std::string& font_path) : impl_(std::make_unique<Impl>())
{
  if (FT_Init_FreeType(&impl_->library) != 0)
    throw SnapshotError("FreeType: cannot initialise the library");
  if (FT_New_Face(impl_->library, font_path.c_str(), 0, &impl_->face) != 0)
  {
    FT_Done_FreeType(impl_->library);
    throw SnapshotError(font_path + ": FreeType cannot load this font");
  }
}

TextRenderer::~TextRenderer()
{
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->library);
}

TextExtent TextRenderer::measure(const std::string& text, double px)
{
  impl_->setSize(px);
  FT_Face face = impl_->face;
  TextExtent e;
  e.ascent = face->size->metrics.ascender / 64.0;
  e.descent = -face->size->metrics.descender / 64.0;
  FT_UInt previous = 0;
  for (const char32_t cp : decodeUtf8(text))
  {
    const FT_UInt glyph = FT_Get_Char_Index(face, cp);
    if (previous != 0 && FT_HAS_KERNING(face))
    {
      FT_Vector kern;
      FT_Get_Kerning(face, previous, glyph, FT_KERNING_DEFAULT, &kern);
      e.width += kern.x / 64.0;
    }
    if (FT_Load_Glyph(face, glyph, FT_LOAD_DEFAULT) == 0)
      e.width += face->glyph->advance.x / 64.0;
    previous = glyph;
  }
  return e;
}

bool TextRenderer::hasGlyphs(const std::string& text) const
{
  for (const char32_t cp : decodeUtf8(text))
    if (FT_Get_Char_Index(impl_->face, cp) == 0)
      return false;
  return true;
}

void TextRenderer::draw(Image& image, const std::string& text, double x, double baseline, double px, const Rgb& colour,
                        bool halo, const Rgb& halo_colour)
{
  impl_->setSize(px);
  FT_Face face = impl_->face;
  const std::vector<char32_t> cps = decodeUtf8(text);
  // Two passes when there is a halo: the outline of every glyph first, then the glyphs, so a glyph's outline
  // never covers its neighbour.
  for (int pass = halo ? 0 : 1; pass < 2; ++pass)
  {
    double pen = x;
    FT_UInt previous = 0;
    for (const char32_t cp : cps)
    {
      const FT_UInt glyph = FT_Get_Char_Index(face, cp);
      if (previous != 0 && FT_HAS_KERNING(face))
      {
        FT_Vector kern;
        FT_Get_Kerning(face, previous, glyph, FT_KERNING_DEFAULT, &kern);
        pen += kern.x / 64.0;
      }
      previous = glyph;
      if (FT_Load_Glyph(face, glyph, FT_LOAD_RENDER) != 0)
        continue;
      const FT_GlyphSlot slot = face->glyph;
      const FT_Bitmap& bm = slot->bitmap;
      const int left = static_cast<int>(std::lround(pen)) + slot->bitmap_left;
      const int top = static_cast<int>(std::lround(baseline)) - slot->bitmap_top;
      for (unsigned r = 0; r < bm.rows; ++r)
        for (unsigned c = 0; c < bm.width; ++c)
        {
          const unsigned v = bm.buffer[r * bm.pitch + c];
          if (v == 0)
            continue;
          if (pass == 0)
          {
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx)
                if (dx != 0 || dy != 0)
                  blend(image, left + static_cast<int>(c) + dx, top + static_cast<int>(r) + dy, halo_colour,
                        std::min(255u, v * 2));
          }
          else
            blend(image, left + static_cast<int>(c), top + static_cast<int>(r), colour, v);
        }
      pen += slot->advance.x / 64.0;
    }
  }
}

}  // namespace render
}  // namespace online_coverage
