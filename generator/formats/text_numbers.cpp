#include "generator/formats/text_numbers.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/json_numbers.h"
#include "core/number_text.h"

namespace handforge::generator {

std::string float_text(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(v));
  return std::string(buffer, r.ptr);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

double parse_number(std::string_view token, const std::string& where) {
  double v = 0.0;
  const char* first = token.data();
  if (!token.empty() && token.front() == '+') ++first;
  const auto r = std::from_chars(first, token.data() + token.size(), v);
  const bool whole = r.ptr == token.data() + token.size();
  const bool overflow = r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && std::isfinite(v) && !within_float_range(v));
  if (whole && overflow)
    throw Error(where + ": '" + std::string(token) + "' is outside the float range (|x| <= " +
                number_text(std::numeric_limits<float>::max()) + "), expected a float32 quantity");
  if (r.ec != std::errc() || !whole || !std::isfinite(v))
    throw Error(where + ": '" + std::string(token) + "' is not a number");
  return v;
}

}  // namespace handforge::generator
