#pragma once
// Atomic writes (docs/design.md §3): every file is written to `<path>.tmp` and renamed into place, so a
// crash leaves either the old file or the new one, never half of one. These helpers do the last
// step the same way everywhere.
#include <initializer_list>
#include <string>
#include <string_view>

namespace handforge {

inline std::string temporary_path(const std::string& path) { return path + ".tmp"; }

// Renames the finished `tmp` onto `path`. On failure removes `tmp` and throws Error naming `path`.
void commit_temporary(const std::string& tmp, const std::string& path);

// Writes the concatenation of `parts` as the whole file `path`, atomically (temporary, then rename).
// Throws Error naming `path` when it cannot be written; no partial file is left.
void write_file_atomic(const std::string& path, std::initializer_list<std::string_view> parts);
inline void write_file_atomic(const std::string& path, std::string_view bytes) { write_file_atomic(path, {bytes}); }

// Places a copy of `from` at `to` atomically; with `hard_link`, links instead of copying where the
// file system allows it (same bytes, no copy). Throws Error naming the file.
void copy_atomic(const std::string& from, const std::string& to, bool hard_link = false);

}  // namespace handforge
