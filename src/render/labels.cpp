#include "labels.h"

#include <array>

namespace online_coverage
{
namespace render
{
/// Places labels next to their markers: the first of four corners that overlaps nothing placed so far
/// (labels and markers), else the corner with the least overlap.
void placeLabels(std::vector<Label>& labels, std::vector<Box> occupied, TextRenderer& text, double px,
                 const Box& bounds)
{
  for (Label& l : labels)
  {
    const TextExtent e = text.measure(l.text, px);
    const double w = e.width, h = e.ascent * 0.78;  // cap height of digits and capitals
    // NE, NW, SE, SW text boxes around the anchor.
    const std::array<Box, 4> candidates = { {
        { l.anchor.x() + l.gap, l.anchor.y() - l.gap - h, l.anchor.x() + l.gap + w, l.anchor.y() - l.gap },
        { l.anchor.x() - l.gap - w, l.anchor.y() - l.gap - h, l.anchor.x() - l.gap, l.anchor.y() - l.gap },
        { l.anchor.x() + l.gap, l.anchor.y() + l.gap, l.anchor.x() + l.gap + w, l.anchor.y() + l.gap + h },
        { l.anchor.x() - l.gap - w, l.anchor.y() + l.gap, l.anchor.x() - l.gap, l.anchor.y() + l.gap + h },
    } };
    const std::array<int, 4> order_above = { 0, 1, 2, 3 }, order_below = { 2, 3, 0, 1 };
    const auto& order = l.prefer_below ? order_below : order_above;
    double best = -1.0;
    Box chosen = candidates[order[0]];
    for (const int c : order)
    {
      const Box& b = candidates[c];
      double cost = 0.0;
      if (b.x0 < bounds.x0 || b.y0 < bounds.y0 || b.x1 > bounds.x1 || b.y1 > bounds.y1)
        cost += 1e9;
      for (const Box& o : occupied)
        cost += o.overlap(b);
      if (best < 0.0 || cost < best)
      {
        best = cost;
        chosen = b;
      }
      if (cost == 0.0)
        break;
    }
    l.x = chosen.x0;
    l.baseline = chosen.y1;
    occupied.push_back({ chosen.x0 - 1, chosen.y0 - 1, chosen.x1 + 1, chosen.y1 + 1 });
  }
}

}  // namespace render
}  // namespace online_coverage
