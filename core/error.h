#pragma once
// The one exception type of handforge (docs/design.md §3): its message names the file or field, the
// offending value and what was expected, so the CLI can print it as a single line.
#include <stdexcept>
#include <string>

namespace handforge {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Throws Error("WHERE: WHAT"); WHERE names the file (and line), WHAT the value and what was expected.
[[noreturn]] inline void fail(const std::string& where, const std::string& what) { throw Error(where + ": " + what); }
// Throws Error("SOURCE: FIELD: WHAT") for a bad field of a config or record file.
[[noreturn]] inline void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw Error(source + ": " + field + ": " + what);
}

}  // namespace handforge
