#include "core/memory.h"

#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge {

uint64_t peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports kilobytes
}

std::optional<uint64_t> available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    uint64_t kb = 0;
    if (fields >> key >> kb && key == "MemAvailable:") return kb * 1024;
  }
  return std::nullopt;
}

std::string memory_text(uint64_t bytes) {
  const double mb = static_cast<double>(bytes) / 1e6;
  return mb < 1000 ? fixed_text(mb, 0) + " MB" : fixed_text(mb / 1000, 2) + " GB";
}

uint64_t parse_memory_size(const std::string& text, const std::string& what) {
  const auto fail = [&] {
    return Error(what + " '" + text + "': expected a positive size such as 8G, 1.5G, 512M or 4096K");
  };
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw fail();
  }
  const std::string unit = text.substr(used);
  double scale = 1;
  if (unit == "K") scale = 1e3;
  else if (unit == "M") scale = 1e6;
  else if (unit == "G") scale = 1e9;
  else if (!unit.empty()) throw fail();
  if (!(value > 0) || !std::isfinite(value)) throw fail();
  return static_cast<uint64_t>(std::llround(value * scale));
}

}  // namespace handforge
