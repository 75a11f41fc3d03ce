// PNG output of a Drawing: a small anti-aliased rasteriser (filled polygons
// by coverage on four sub-scanlines, strokes as segment quads with round
// joins, circles as polygons) and the tool's bitmap font for text. It draws
// the same shapes as svg.hpp; text is the 5x7 font, so it runs wider.
#pragma once

#include "drawing.hpp"
#include "png.hpp"

namespace glint::tools::draw {

Image rasterize(const Drawing&);

// The width in pixels the rasteriser gives `text` at `size` (for layout).
double raster_text_width(const Text&);

}  // namespace glint::tools::draw
