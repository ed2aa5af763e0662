#pragma once
// The one exception type of handforge (DESIGN.md §3): its message names the file or field, the
// offending value and what was expected, so the CLI can print it as a single line.
#include <stdexcept>
#include <string>

namespace handforge {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace handforge
