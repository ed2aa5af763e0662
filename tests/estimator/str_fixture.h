#pragma once
// The STR forest's inputs for the tests, made once with the CLI and shared by the test processes
// (an flock serialises concurrent first runs): the tiny estimator corpus as the synthetic set, a
// smaller corpus of other frames as the "real" set (48 frames: each STR training blob-segments
// every unlabelled one, the slowest part of reading under the sanitizers), 8 of them labelled the
// way a person would (simulated clicks -> annotate fit -> pair), and a small pose database for
// the refinement.
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/estimator/corpus_fixture.h"

namespace handforge::estimator::testing {

struct StrFixture {
  std::string corpus, real, pairs, posedb;
};

inline StrFixture str_fixture() {
  const auto root = std::filesystem::temp_directory_path() / "handforge_str_test_inputs_v2";
  StrFixture f{tiny_corpus(), (root / "real").string(), (root / "pairs").string(), (root / "posedb.hfdb").string()};
  std::filesystem::create_directories(root);
  const int lock = ::open((root / "lock").c_str(), O_CREAT | O_RDWR, 0644);
  ::flock(lock, LOCK_EX);
  if (!std::filesystem::exists(f.pairs + "/pairs.jsonl")) {
    const std::string clicks = (root / "clicks.jsonl").string(), ann = (root / "ann.jsonl").string();
    const std::string config = (root / "real.json").string();
    std::ofstream(config) << corpus_config(48, 12);
    for (const std::string& command :
         {"generate --config " + config + " --threads 2 --quiet --out " + f.real,
          "posedb build --count 4096 --quiet --out " + f.posedb,
          "annotate simulate-clicks --data " + f.real + " --every 6 --out " + clicks,
          "annotate fit --data " + f.real + " --clicks " + clicks + " --posedb " + f.posedb + " --out " + ann +
              " --particles 16 --generations 8 --nn-seeds 2 --threads 2 --quiet",
          "pair --data " + f.real + " --annotations " + ann + " --out " + f.pairs + " --include-flagged --preview-frames 0 --quiet"}) {
      const auto r = handforge::testing::run_cli(command);
      EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.err;
    }
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return f;
}

// `handforge train --kind str` on the fixture with a small forest.
inline std::string str_train_args(const StrFixture& f, const std::string& out) {
  return "train --kind str --synthetic " + f.corpus + " --frames 160 --real " + f.real + " --pairs " + f.pairs +
         " --trees 2 --depth-max 12 --features 40 --min-leaf 10 --pixels 60 --seed 4 --quiet --out " + out;
}

}  // namespace handforge::estimator::testing
