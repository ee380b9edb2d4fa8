// Label placement for snapshots (private to the render library): S_i / E_i texts next to their markers.
#pragma once

#include "mesh.h"
#include "text.h"

#include <string>
#include <vector>

namespace online_coverage
{
namespace render
{
/// A text next to a marker; placeLabels() sets where it goes.
struct Label
{
  std::string text;
  Vec anchor;  //!< the marker centre [px]
  double gap;  //!< distance from the anchor to the text box corner [px]
  bool prefer_below;
  double x = 0.0, baseline = 0.0;
};

/// Places labels next to their markers: the first of four corners that overlaps nothing placed so far
/// (labels and markers), else the corner with the least overlap.
void placeLabels(std::vector<Label>& labels, std::vector<Box> occupied, TextRenderer& text, double px,
                 const Box& bounds);

}  // namespace render
}  // namespace online_coverage
