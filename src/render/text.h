// FreeType text for snapshots (private to the render library): measure and composite UTF-8 strings onto an Image.
#pragma once

#include <online_coverage/render/snapshot.h>

#include <memory>
#include <string>

namespace online_coverage
{
namespace render
{
/// The extent of a string at a size [px]: advance width, and ascent/descent above/below the baseline.
struct TextExtent
{
  double width = 0.0;
  double ascent = 0.0;
  double descent = 0.0;
};

/// One TrueType face. Not thread-safe (FreeType's library object is per instance).
class TextRenderer
{
public:
  /// @throws SnapshotError naming the file when FreeType cannot load it
  explicit TextRenderer(const std::string& font_path);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  TextExtent measure(const std::string& text, double px);
  /// True when the face has a glyph for every character of text.
  bool hasGlyphs(const std::string& text) const;
  /// Composites text with its baseline starting at (x, baseline) [px, image coordinates]. A halo draws a
  /// 1 px outline in halo_colour first, so text stays legible over lines and tiles.
  void draw(Image& image, const std::string& text, double x, double baseline, double px, const Rgb& colour,
            bool halo = false, const Rgb& halo_colour = kBackgroundColour);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
}  // namespace online_coverage
