// A 5x7 bitmap font for the legend of classes.png and the PNG figures:
// letters, digits and the ASCII punctuation the labels use
// (_ % . ' ( ) , = : ; - / + < > | ^). Characters it lacks are left blank.
#pragma once

#include <string_view>

#include "png.hpp"

namespace glint::tools {

// `upper` draws every letter in upper case (the render legend's look);
// `as_written` keeps lower-case letters, which the figures' notation needs
// (line a vs corner N'a). Lower-case descenders are squeezed into the 7 rows.
enum class FontCase { upper, as_written };

// Draws text with its top-left corner at (x, y), each font pixel scale x scale.
void draw_text(Image&, int x, int y, std::string_view text, const unsigned char rgb[3], int scale = 2,
               FontCase letter_case = FontCase::upper);

}  // namespace glint::tools
