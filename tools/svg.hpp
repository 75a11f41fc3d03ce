// SVG output of a Drawing. Deterministic: numbers are printed with at most
// two decimals and no exponent, shapes in order, no timestamps or ids, so the
// same drawing always gives the same bytes.
#pragma once

#include <string>
#include <string_view>

#include "drawing.hpp"

namespace glint::tools::draw {

std::string to_svg(const Drawing&);

// The number as SVG gets it: rounded to two decimals, trailing zeros and a
// negative zero dropped ("12.5", "-3", "0"). Non-finite values throw
// std::invalid_argument: a figure with a NaN coordinate is a bug.
std::string svg_number(double);
// Text and attribute values with &, <, >, " and ' escaped; control
// characters other than tab and newline are refused (std::invalid_argument).
std::string xml_escape(std::string_view);

}  // namespace glint::tools::draw
