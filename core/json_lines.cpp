#include "core/json_lines.h"

#include "core/error.h"

namespace handforge {

namespace {

bool is_blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

}  // namespace

nlohmann::json parse_json_line(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    fail(where, std::string("not a JSON line (") + e.what() + ")");
  }
}

JsonLinesReader::JsonLinesReader(std::string path, const std::string& what, BlankLines blank)
    : path_(std::move(path)), blank_(blank), in_(path_, std::ios::binary) {
  if (!in_) fail(path_, "cannot read " + what);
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
