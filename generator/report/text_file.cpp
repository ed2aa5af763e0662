#include "generator/report/text_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "render/error.h"
#include "render/io/atomic_file.h"

namespace handforge::generator {

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = render::temporary_path(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write (" + std::strerror(errno) + ")");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error(path + ": write failed (disk full?)");
    }
  }
  render::commit_temporary(tmp, path);
}

}  // namespace handforge::generator
