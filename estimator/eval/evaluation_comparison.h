#pragma once
// Several evaluations side by side (`handforge compare`): the JSON of `handforge eval --json` or a
// report's metrics.json per run, read back and shown as one table (mean error, mean max error,
// fraction of frames within 20 / 40 / 60 / 80 mm), the fraction-within curves of every run in one
// plot (thesis eq. 4.5, the "worst case accuracy" of Figs. 6.10b, 6.12, 6.17) and the per-joint
// mean errors as grouped bars (Figs. 6.10a, 6.11).
//   OUT/compare.md, OUT/compare.json, OUT/fraction_within.{png,svg}, OUT/joint_errors.{png,svg}
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace handforge::estimator {

struct ComparedRun {
  std::string name;   // legend entry
  std::string path;   // where the JSON came from
  nlohmann::json metrics;
};

// Reads "NAME=FILE"; throws Error naming the file or the missing key (mean_error_mm,
// max_error_mm, fraction_within, joints) when it is not an evaluation.
ComparedRun read_compared_run(const std::string& spec);

// Runs must score the same joints (same names, same order). Returns the Markdown table.
std::string write_comparison(const std::vector<ComparedRun>& runs, const std::string& title, const std::string& out_dir);

}  // namespace handforge::estimator
