#pragma once
// The journal of a resumable run (docs/design.md §3: output bytes do not depend on interruption and
// resume): a JSON-lines file whose first line is the run's identity, {"identity": ...}, and each
// further line the record of one finished unit of work, appended and flushed as the unit
// completes, so the record is the unit's completion marker. A run with the same identity
// continues after the last complete record (the torn line an interruption leaves, and anything
// after it, is dropped); a journal of another identity, or one whose identity line is torn, is
// discarded, so a run on changed inputs starts over.
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace handforge {

class ResumeJournal {
 public:
  // Reads a record of the interrupted run: `record` as parsed, `line` its text, `where` its
  // "PATH:LINE". Throwing rejects the record and ends the resumed ones there.
  using RecordReader =
      std::function<void(const nlohmann::json& record, const std::string& line, const std::string& where)>;

  ResumeJournal(std::string path, nlohmann::json identity);

  // Hands the interrupted run's complete records, in the order they were appended, to `read`,
  // then starts this run's journal: the identity and the records kept, written atomically (no torn
  // line stays), opened for appending. The journal's folder must exist.
  void resume(const RecordReader& read);
  // Appends one finished unit's record (one line of JSON) and flushes it. Throws Error naming the
  // journal when it cannot be written.
  void append(const std::string& line);
  // Closes and deletes the journal, once the run's output is in place.
  void remove();

 private:
  std::vector<std::string> read_kept(const RecordReader& read) const;

  std::string path_;
  nlohmann::json identity_;
  std::ofstream append_;
};

}  // namespace handforge
