#include "generator/report/text_file.h"

#include "core/atomic_file.h"

namespace handforge::generator {

void write_text_file(const std::string& path, const std::string& text) {
  write_file_atomic(path, text);
}

}  // namespace handforge::generator
