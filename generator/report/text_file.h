#pragma once
// Writes a whole text file (report, SVG, JSON) atomically: `path.tmp`, then rename
// (core/atomic_file.h), so a crash never leaves half a report.
#include <string>

namespace handforge::generator {

// Throws Error naming `path` when it cannot be written.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace handforge::generator
