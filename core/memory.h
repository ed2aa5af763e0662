#pragma once
// The process's memory as the trainers report and budget it (docs/reproduction/scaling.md): the
// peak resident set so far, the memory the machine can still give, and sizes as text.
#include <cstdint>
#include <optional>
#include <string>

namespace handforge {

// Peak resident set size of this process so far (getrusage ru_maxrss), bytes.
uint64_t peak_rss_bytes();

// The kernel's estimate of the memory available to a new allocation without swapping
// (MemAvailable of /proc/meminfo), bytes; empty where /proc/meminfo has no such line.
std::optional<uint64_t> available_memory_bytes();

// "0.70 GB", "512 MB" (decimal units, as /usr/bin/time's KB are read in the docs).
std::string memory_text(uint64_t bytes);

// "8G", "1.5G", "512M", "4096K" or plain bytes; throws Error naming `what` and the text otherwise.
uint64_t parse_memory_size(const std::string& text, const std::string& what);

}  // namespace handforge
