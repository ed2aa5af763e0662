#include "generator/report/svg_canvas.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace handforge::generator {

namespace {

// Fixed two decimals with trailing zeros removed: "12.5", "3", "-0.25".
std::string num(double v) {
  if (std::abs(v) < 0.005) v = 0.0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  std::string s = buffer;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string colour(Rgb8 c) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

void write(std::ostream& out, const Polyline& p) {
  out << "<polyline fill=\"none\" stroke=\"" << colour(p.colour) << "\" stroke-width=\"" << num(p.width_px)
      << "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (p.dashed) out << " stroke-dasharray=\"" << num(6 * std::max(1.0, p.width_px / 2)) << ' '
                    << num(4 * std::max(1.0, p.width_px / 2)) << '"';
  out << " points=\"";
  for (size_t i = 0; i < p.points.size(); ++i)
    out << (i ? " " : "") << num(p.points[i].x) << ',' << num(p.points[i].y);
  out << "\"/>\n";
}

void write(std::ostream& out, const FilledRect& r) {
  // The raster canvas paints pixel centres x .. x + w - 1; the SVG rectangle covering those pixels
  // starts half a pixel earlier.
  out << "<rect x=\"" << num(r.rect.x - 0.5) << "\" y=\"" << num(r.rect.y - 0.5) << "\" width=\""
      << num(r.rect.width) << "\" height=\"" << num(r.rect.height) << "\" fill=\"" << colour(r.fill) << '"';
  if (r.outline) out << " stroke=\"" << colour(r.outline_colour) << "\" stroke-width=\"1\"";
  out << "/>\n";
}

void write(std::ostream& out, const Dot& d) {
  out << "<circle cx=\"" << num(d.centre.x) << "\" cy=\"" << num(d.centre.y) << "\" r=\"" << num(d.radius_px)
      << "\" fill=\"" << colour(d.colour) << "\"/>\n";
}

void write(std::ostream& out, const Text& t) {
  if (t.text.empty()) return;
  // A sans-serif capital is about 0.72 em high: font-size from the cap height the layout used.
  const double font_size = t.size_px / 0.72;
  const char* anchor = t.halign == HAlign::kLeft ? "start" : t.halign == HAlign::kCentre ? "middle" : "end";
  // Baseline offset for the vertical alignment, in the text's own frame (y down).
  const double dy = t.valign == VAlign::kTop ? t.size_px : t.valign == VAlign::kMiddle ? t.size_px / 2 : 0.0;
  out << "<text x=\"" << num(t.anchor.x) << "\" y=\"" << num(t.anchor.y) << "\" font-size=\"" << num(font_size)
      << "\" fill=\"" << colour(t.colour) << "\" text-anchor=\"" << anchor << '"';
  if (dy != 0.0) out << " dy=\"" << num(dy) << '"';
  if (t.vertical) out << " transform=\"rotate(-90 " << num(t.anchor.x) << ' ' << num(t.anchor.y) << ")\"";
  out << '>' << xml_escape(t.text) << "</text>\n";
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters are not allowed in XML 1.0 character data.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

std::string to_svg(const Drawing& drawing, const std::string& title) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << drawing.width << "\" height=\""
      << drawing.height << "\" viewBox=\"-0.5 -0.5 " << drawing.width << ' ' << drawing.height
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  if (!title.empty()) out << "<title>" << xml_escape(title) << "</title>\n";
  out << "<rect x=\"-0.5\" y=\"-0.5\" width=\"" << drawing.width << "\" height=\"" << drawing.height
      << "\" fill=\"" << colour(drawing.background) << "\"/>\n";
  for (const Primitive& item : drawing.items) std::visit([&](const auto& p) { write(out, p); }, item);
  out << "</svg>\n";
  return out.str();
}

}  // namespace handforge::generator
