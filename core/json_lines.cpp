#include "core/json_lines.h"

#include "core/checked_file.h"
#include "core/error.h"
#include "core/json_numbers.h"

namespace handforge {

namespace {

bool is_blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

}  // namespace

nlohmann::json parse_json_line(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
    fail(where, std::string("not a JSON line (") + e.what() + ")");
  }
  require_float_range(j, where);
  return j;
}

JsonLinesReader::JsonLinesReader(std::string path, const std::string& what, BlankLines blank)
    : path_(std::move(path)), blank_(blank) {
  open_checked_stream(in_, path_, "cannot read " + what);
}

bool JsonLinesReader::next() {
  while (std::getline(in_, text_)) {
    ++line_;
    if (blank_ == BlankLines::kSkip && is_blank(text_)) continue;
    value_ = parse_json_line(text_, where());
    return true;
  }
  if (in_.bad()) fail(path_, "read error");
  return false;
}

}  // namespace handforge
