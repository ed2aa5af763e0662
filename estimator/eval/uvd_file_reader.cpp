#include "estimator/eval/uvd_file_reader.h"

#include <charconv>
#include <cmath>

#include "core/checked_file.h"
#include "core/error.h"
#include "core/json_numbers.h"

namespace handforge::estimator {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > start) tokens.push_back(s.substr(start, i - start));
  }
  return tokens;
}

// A whole token as a number (from_chars also accepts "nan" and "inf"; the caller rejects them).
bool parse_number(std::string_view t, double& value) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);  // from_chars refuses a leading '+'
  const auto r = std::from_chars(t.data(), t.data() + t.size(), value);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

}  // namespace

UvdFileReader::UvdFileReader(std::string path, int joints) : path_(std::move(path)), joints_(joints) {
  if (joints_ < 1) throw Error(path_ + ": " + std::to_string(joints) + " joints per line, expected >= 1");
  open_checked_stream(in_, path_, "cannot open for reading");
}

bool UvdFileReader::next(UvdLine& out) {
  std::string text;
  while (std::getline(in_, text)) {
    ++line_;
    const std::vector<std::string_view> tokens = split(text);
    if (tokens.empty()) {
      if (!first_blank_) first_blank_ = line_;
      continue;
    }
    if (first_blank_)
      throw Error(path_ + ":" + std::to_string(first_blank_) +
                  ": blank line inside the file, expected one line per frame");
    const std::string where = path_ + ":" + std::to_string(line_) + ": ";
    double value = 0.0;
    const size_t expected = 3 * static_cast<size_t>(joints_);
    // A leading file name ("test/000/image_0000.png") is a first token that is not a number on a
    // line of one token more than the values; on a line of exactly the values every token is one.
    const size_t first = tokens.size() != expected && !parse_number(tokens[0], value) ? 1 : 0;
    out.name.reset();
    if (first == 1) out.name = std::string(tokens[0]);
    const size_t values = tokens.size() - first;
    out.uvd.assign(joints_, Eigen::Vector3d::Zero());
    for (size_t k = 0; k < values; ++k) {
      const std::string_view t = tokens[first + k];
      if (!parse_number(t, value))
        throw Error(where + "value " + std::to_string(k + 1) + " '" + std::string(t) + "' is not a number" +
                    (k == 0 && first == 0 ? " (or a file name followed by " + std::to_string(expected - 1) +
                                                " values, expected " + std::to_string(expected) + ")"
                                          : ""));
      if (!std::isfinite(value))
        throw Error(where + "value " + std::to_string(k + 1) + " '" + std::string(t) + "' is not a finite number");
      if (!within_float_range(value))
        throw Error(where + "value " + std::to_string(k + 1) + " '" + std::string(t) +
                    "' is outside the float range, expected pixels and millimetres");
      if (k < expected) out.uvd[k / 3][k % 3] = value;
    }
    if (values != expected)
      throw Error(where + std::to_string(values) + " values, expected " + std::to_string(expected) + " (" +
                  std::to_string(joints_) + " joints x u v d" + (out.name ? ", after the file name" : "") + ")");
    ++frames_;
    return true;
  }
  if (in_.bad()) throw Error(path_ + ":" + std::to_string(line_ + 1) + ": read error");
  return false;
}

}  // namespace handforge::estimator
