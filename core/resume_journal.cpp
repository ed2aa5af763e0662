#include "core/resume_journal.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_lines.h"

namespace handforge {

namespace fs = std::filesystem;

ResumeJournal::ResumeJournal(std::string path, nlohmann::json identity)
    : path_(std::move(path)), identity_(std::move(identity)) {}

std::vector<std::string> ResumeJournal::read_kept(const RecordReader& read) const {
  std::vector<std::string> kept;
  if (!fs::exists(path_)) return kept;
  JsonLinesReader in(path_, "the resume journal", BlankLines::kInvalid);
  try {
    if (!in.next() || in.value().value("identity", nlohmann::json()) != identity_) return kept;
    while (in.next()) {
      read(in.value(), in.text(), in.where());
      kept.push_back(in.text());
    }
  } catch (const std::exception&) {
    // The torn line of the interruption (or a torn identity line: nothing is kept).
  }
  return kept;
}

void ResumeJournal::resume(const RecordReader& read) {
  const std::vector<std::string> kept = read_kept(read);
  std::string text = nlohmann::json{{"identity", identity_}}.dump() + "\n";
  for (const std::string& line : kept) text += line + "\n";
  write_file_atomic(path_, text);
  append_.open(path_, std::ios::binary | std::ios::app);
  if (!append_) fail(path_, "cannot write");
}

void ResumeJournal::append(const std::string& line) {
  append_ << line << "\n";
  append_.flush();
  if (!append_) fail(path_, "write error");
}

void ResumeJournal::remove() {
  append_.close();
  fs::remove(path_);
}

}  // namespace handforge
