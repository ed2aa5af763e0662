#pragma once
// Writes a Drawing as a standalone SVG 1.1 document (no scripts, no external references), for
// embedding in HTML reports. Same coordinates as the PNG; text is real <text> (selectable,
// searchable) in a sans-serif font, anchored like the raster text. Deterministic: numbers are
// printed with two decimals at most.
#include <string>

#include "generator/report/drawing.h"

namespace handforge::generator {

// title: the document's <title> (accessible name); "" for none.
std::string to_svg(const Drawing& drawing, const std::string& title = "");

// XML escaping of character data and attribute values (& < > " ').
std::string xml_escape(const std::string& text);

}  // namespace handforge::generator
