#pragma once
// Checked file reads (docs/reliability.md "Resource limits"): every reader of a whole file, or of a
// stream it opens by name, first makes sure the path names a regular file (after symbolic links) of
// a bounded size, so that a symbolic link to /dev/zero, a FIFO or a device is refused with one line
// instead of blocking forever or reading gigabytes before failing.
//   "depth/00000003.png: a character device, expected a regular file"
//   "model.hfm: 6.1 GB, more than the 4 GB limit for a model file (raise it with HANDFORGE_MAX_FILE_MB)"
#include <cstdint>
#include <fstream>
#include <string>

namespace handforge {

// Size limits of whole-file reads by kind of file, in bytes. HANDFORGE_MAX_FILE_MB (a positive
// integer of mebibytes) replaces all of them, for data sets whose files are larger than these.
inline constexpr uint64_t kMiB = uint64_t{1} << 20;
inline constexpr uint64_t kMaxImageFileBytes = 256 * kMiB;     // one PNG / EXR / .bin depth frame
inline constexpr uint64_t kMaxDocumentFileBytes = 256 * kMiB;  // JSON documents, configs, records
inline constexpr uint64_t kMaxModelFileBytes = 4096 * kMiB;    // model files, pose databases, rigs

// The limit in force for a kind whose default is `default_bytes`.
uint64_t file_size_limit(uint64_t default_bytes);

// Size in bytes of `path`, which must be a regular file (symbolic links followed) of at most
// file_size_limit(max_bytes) bytes. Throws Error("PATH: ...") naming what `path` is otherwise
// (missing, a folder, a FIFO, a device, too large); `what` names the file's kind in the too-large
// message ("a model file"). Never opens the file, so it cannot block.
uint64_t checked_file_size(const std::string& path, const std::string& what, uint64_t max_bytes);

// The whole of `path` after checked_file_size() ("PATH: cannot open WHAT (no such file)" when it is
// missing). Throws Error naming the file on a read error.
std::string read_checked_file(const std::string& path, const std::string& what, uint64_t max_bytes);

// Opens `in` on `path` (binary) after checking that it is a regular file; for readers that stream a
// file of any size line by line (frames.jsonl, label files). Throws Error("PATH: CANNOT_OPEN") when
// the file is missing or cannot be opened ("cannot read the frame records").
void open_checked_stream(std::ifstream& in, const std::string& path, const std::string& cannot_open);

// "1.5 GB", "12 MB", "300 bytes": sizes in messages.
std::string byte_size_text(uint64_t bytes);

}  // namespace handforge
