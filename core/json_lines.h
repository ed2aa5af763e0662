#pragma once
// JSON-lines files (frames.jsonl, docs/formats.md): one JSON value per line. Every reader of such a file goes
// through JsonLinesReader, so every one names a bad line the same way (docs/design.md §3):
// "clicks.jsonl:7: not a JSON line (<the parser's reason>)".
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace handforge {

// Parses one JSON text, a line of a JSON-lines file or a one-line record file. Throws
// Error("WHERE: not a JSON line (...)"), or require_float_range()'s error for a number beyond
// float range; `where` names the file and line ("clicks.jsonl:7").
nlohmann::json parse_json_line(const std::string& text, const std::string& where);

// Hand-written files (clicks, joints, pose lists) may hold blank lines between their records;
// machine-written ones (frame records, resume journals) do not, so there a blank line is an error.
enum class BlankLines { kSkip, kInvalid };

// Reads a JSON-lines file one line at a time (memory does not grow with the file):
//   for (JsonLinesReader in(path, "the clicks file", BlankLines::kSkip); in.next();)
//     use(in.value(), in.where());
class JsonLinesReader {
 public:
  // `what` names the file's kind for the error when it cannot be opened: "PATH: cannot read WHAT".
  JsonLinesReader(std::string path, const std::string& what, BlankLines blank);

  // Reads the next line; false at the end of the file. Throws Error naming the file and line when
  // the line is not JSON (parse_json_line), and naming the file on a read error.
  bool next();
  const nlohmann::json& value() const { return value_; }
  const std::string& text() const { return text_; }  // the line as read (without its newline)
  uint64_t line() const { return line_; }              // 1-based number of the line next() read last
  std::string where() const { return path_ + ":" + std::to_string(line_); }  // "PATH:LINE"

 private:
  std::string path_;
  BlankLines blank_;
  std::ifstream in_;
  std::string text_;
  nlohmann::json value_;
  uint64_t line_ = 0;
};

}  // namespace handforge
