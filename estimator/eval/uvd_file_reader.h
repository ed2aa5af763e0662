#pragma once
// Reads a public-format result or label file (estimator/eval/public_format.h) one line at a time:
// each line holds an optional leading file name, then exactly 3 J numbers (u v d per joint).
// Errors name file and line: "pred.txt:17: 47 values, expected 48 (16 joints x u v d)",
// "pred.txt:3: value 5 'nan' is not a finite number". Blank lines are allowed only at the end.
#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace handforge::estimator {

struct UvdLine {
  std::optional<std::string> name;   // the leading file name, when the line has one
  std::vector<Eigen::Vector3d> uvd;  // J triples: u, v px; d mm
};

class UvdFileReader {
 public:
  // joints: J, the number of u v d triples every line must hold. Throws Error when the file cannot
  // be opened.
  UvdFileReader(std::string path, int joints);
  // Next line; false at the end of the file. Throws Error naming path:line on a malformed line.
  bool next(UvdLine& line);
  // 1-based number of the last line next() returned (0 before the first).
  uint64_t line() const { return line_; }
  uint64_t frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int joints_;
  std::ifstream in_;
  uint64_t line_ = 0, frames_ = 0;
  uint64_t first_blank_ = 0;  // line number of a blank line seen and not yet followed by data
};

}  // namespace handforge::estimator
