// STR forest (thesis Ch. 5) end to end on the tiny corpus: trains from synthetic frames, pairs and
// unlabelled real frames, beats the mean pose, writes the same bytes at any thread count, loads
// into eval / bench estimate unchanged, refuses corrupt files and bad inputs with one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>

#include "estimator/baselines/mean_pose.h"
#include "estimator/eval/dataset_evaluation.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/str/str_forest.h"
#include "estimator/training/heldout_error.h"
#include "estimator/training/label_segmentation.h"
#include "generator/dataset/dataset_reader.h"
#include "render/image/image_io.h"
#include "tests/estimator/str_fixture.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;

// The suite's model, trained once, and its training summary (`train` without --quiet).
struct TrainedStr {
  std::string path, summary;
};
const TrainedStr& trained_str() {
  static TempDir dir;
  static const TrainedStr trained = [] {
    const std::string out = dir / "str.model";
    std::string args = testing::str_train_args(testing::str_fixture(), out) + " --threads 2";
    args.replace(args.find(" --quiet"), 8, "");
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return TrainedStr{out, r.out};
  }();
  return trained;
}
std::string str_model_file() { return trained_str().path; }

TEST(StrForest, LearnsFromPairsAndBeatsTheMeanPose) {
  const auto model = load_estimator(str_model_file());
  ASSERT_EQ(model->kind(), "str");
  const TrainingFrames test = testing::corpus_frames(false);
  const auto mean = train_mean_pose(testing::corpus_frames(true));
  const HeldoutError f = heldout_error(*model, test), m = heldout_error(*mean, test);
  EXPECT_LT(f.mean_mm, 0.85 * m.mean_mm) << "str " << brief(f) << " vs mean pose " << brief(m);
}

// Trees grown as independent tasks (docs/distributed.md): each reads all of D, grows its trees,
// and `model merge` gives the one run's file. The shards grow on one thread, the whole model on
// two: the same bytes also at any thread count.
TEST(StrForest, TreeShardsOnOneThreadMergeToTheTwoThreadModel) {
  TempDir tmp;
  for (int k = 0; k < 2; ++k) {
    const auto r = run_cli(testing::str_train_args(testing::str_fixture(), tmp / std::to_string(k)) + " --shard " +
                           std::to_string(k) + "/2 --threads 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto merged = run_cli("model merge " + (tmp / "merged.model") + " " + (tmp / "1") + " " + (tmp / "0"));
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_NE(merged.out.find("merged 2 str shards into"), std::string::npos) << merged.out;
  EXPECT_EQ(slurp(tmp / "merged.model"), slurp(str_model_file()));
  const auto e = run_cli("eval --model " + (tmp / "0") + " --data " + testing::tiny_corpus());
  EXPECT_NE(e.exit_code, 0);
}

TEST(StrForest, SummaryNamesTheDomainsAndTasks) {
  const std::string& out = trained_str().summary;
  EXPECT_NE(out.find("trained str forest: 2 trees"), std::string::npos) << out;
  EXPECT_NE(out.find("real-synthetic pairs"), std::string::npos) << out;
  EXPECT_NE(out.find("transductive"), std::string::npos) << out;
}

// The 0 % point of the labelled-fraction experiment: no --pairs, every real frame unlabelled.
// Without pairs Q_t is 1 everywhere, so with Q_u fixed to 1 no node can take Q_tss.
TEST(StrForest, TrainsWithoutPairs) {
  TempDir tmp;
  const auto f = testing::str_fixture();
  auto args = testing::str_train_args(f, tmp / "u.model");
  args.replace(args.find(" --pairs " + f.pairs), 9 + f.pairs.size(), "");
  args.replace(args.find(" --trees 2"), 10, " --trees 1");  // one tree shows the node kinds
  args.replace(args.find(" --quiet"), 8, "");
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(" 0 real-synthetic pairs"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(" 0 transductive"), std::string::npos) << r.out;  // Q_u clusters R_u
  const auto q = run_cli(args.replace(args.find("u.model"), 7, "q.model") + " --no-unsupervised");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_NE(q.out.find(" 0 transductive"), std::string::npos) << q.out;
  const auto e = run_cli("eval --model " + (tmp / "u.model") + " --data " + f.corpus + " --frames 40 --json");
  EXPECT_NE(e.out.find("mean_error_mm"), std::string::npos) << e.err;
}

// --labelled-share-votes changes the leaves' vote weights only: the same trees, every mode weight
// scaled by its leaf's labelled share (<= 1), and below 1 where unlabelled real patches reached the leaf.
TEST(StrForest, LabelledShareVotesOnlyScaleTheLeafVotes) {
  TempDir tmp;
  const auto r = run_cli(testing::str_train_args(testing::str_fixture(), tmp / "share.model") + " --labelled-share-votes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plain = load_estimator(str_model_file()), share = load_estimator(tmp / "share.model");
  const Forest &a = dynamic_cast<const StrForest&>(*plain).forest(), &b = dynamic_cast<const StrForest&>(*share).forest();
  ASSERT_EQ(a.trees.size(), b.trees.size());
  size_t lowered = 0;
  for (size_t t = 0; t < a.trees.size(); ++t) {
    ASSERT_EQ(a.trees[t].nodes, b.trees[t].nodes);
    const size_t votes = StrLeafLayout::votes_offset();
    for (uint32_t p = 0; p < a.trees[t].payload_count(); ++p) {
      const auto x = a.trees[t].payload(p), y = b.trees[t].payload(p);
      ASSERT_EQ(x.size(), y.size());
      for (size_t i = 0; i < votes; ++i) EXPECT_EQ(x[i], y[i]);  // the histograms are untouched
      const float share_of_leaf = [&] {  // the ratio of any voting mode's weights
        for (size_t w = votes + 3; w < x.size(); w += 4)
          if (x[w] > 0) return y[w] / x[w];
        return 1.0f;
      }();
      EXPECT_LE(share_of_leaf, 1.0f + 1e-6f);
      lowered += share_of_leaf < 0.999f;
      for (size_t w = votes + 3; w < x.size(); w += 4) EXPECT_NEAR(y[w], x[w] * share_of_leaf, 1e-6f);
    }
  }
  EXPECT_GT(lowered, 0u);  // the fixture's unlabelled real frames reach some leaves
}

TEST(StrForest, EvalAndBenchWorkOnItUnchanged) {
  const std::string data = testing::tiny_corpus();
  const auto e = run_cli("eval --model " + str_model_file() + " --data " + data + " --frames 40 --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("mean_error_mm"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("\"part_accuracy\""), std::string::npos) << e.out;  // Fig. 5.5's scores
  const auto b = run_cli("bench estimate --model " + str_model_file() + " --data " + data + " --frames 10 --seconds 0.1");
  ASSERT_EQ(b.exit_code, 0) << b.err;
}

// Fig. 5.5 compares part classification across training regimes: eval scores STR's classify() as
// it scores the patch forest's, pixel for pixel.
TEST(StrForest, EvalScoresItsPartClassification) {
  const auto model = load_estimator(str_model_file());
  const auto& str = dynamic_cast<const StrForest&>(*model);
  DatasetEvalOptions first;
  first.max_frames = 40;
  const DatasetEvaluation ev = evaluate_dataset(str, testing::tiny_corpus(), first);
  ASSERT_TRUE(ev.part_accuracy);
  generator::DatasetReader reader(testing::tiny_corpus());
  std::vector<double> right(17, 0), total(17, 0);
  generator::DatasetFrame f;
  for (uint64_t n = 0; n < first.max_frames && reader.next(f); ++n) {
    const cv::Mat1b labels = render::read_label_png(reader.path(*f.files.label));
    const cv::Mat1f hand = segment_by_labels(render::read_depth_png(reader.path(*f.files.depth_noisy)), labels);
    const cv::Mat1b parts = str.classify(hand, reader.info().camera);
    for (int v = 0; v < labels.rows; ++v)
      for (int u = 0; u < labels.cols; ++u)
        if (hand(v, u) > 0) {
          total[labels(v, u)] += 1;
          right[labels(v, u)] += parts(v, u) == labels(v, u);
        }
  }
  for (int p = 1; p <= 16; ++p)
    if (total[p] > 0) {
      EXPECT_NEAR(ev.part_accuracy->class_accuracy(p), right[p] / total[p], 1e-12) << "part " << p;
    }
  EXPECT_GT(ev.part_accuracy->overall_accuracy(), 2.0 / 16);  // well above chance: the leaves' part histograms are read
}

TEST(StrForest, CorruptAndTruncatedModelsAreRefusedWithOneLine) {
  TempDir tmp;
  const std::string bytes = slurp(str_model_file());
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  std::ofstream(tmp / "flipped.model", std::ios::binary) << flipped;
  std::ofstream(tmp / "short.model", std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  for (const char* name : {"flipped.model", "short.model"}) {
    const auto r = run_cli("eval --model " + (tmp / name) + " --data " + testing::tiny_corpus());
    EXPECT_EQ(r.exit_code, 1) << name;
    EXPECT_TRUE(r.error_is_one_line()) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
  }
}

// A copy of a dataset's records (dataset.json + frames.jsonl, edited by `edit`) in `dir`.
void copy_records(const std::string& from, const std::string& dir,
                  const std::function<void(std::string& info, std::string& frames)>& edit) {
  std::filesystem::create_directories(dir);
  std::string info = slurp(from + "/dataset.json"), frames = slurp(from + "/frames.jsonl");
  edit(info, frames);
  std::ofstream(dir + "/dataset.json") << info;
  std::ofstream(dir + "/frames.jsonl") << frames;
}

void expect_refused(const std::string& args, const std::string& out, const std::string& needle) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1) << args;
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
}

TEST(StrForest, BadInputIsOneLineAndWritesNothing) {
  const auto f = testing::str_fixture();
  TempDir tmp;
  const std::string out = tmp / "bad.model";
  // A pair naming a frame the real set does not have.
  const std::string pairs = tmp / "pairs";
  std::filesystem::copy(f.pairs, pairs, std::filesystem::copy_options::recursive);
  std::string list = slurp(pairs + "/pairs.jsonl");
  const auto at = list.find("\"frame\":\"") + 9;
  list.replace(at, 8, "99999999");
  std::ofstream(pairs + "/pairs.jsonl") << list;
  auto with = [&](const std::string& real, const std::string& p) {
    testing::StrFixture g = f;
    g.pairs = p;
    auto args = testing::str_train_args(g, out);
    return args.replace(args.find("--real " + f.real), 7 + f.real.size(), "--real " + real);
  };
  expect_refused(with(f.real, pairs), out, "frame \"99999999\" is not in the real dataset");
  // A pair missing from the pairs' halves.
  std::ofstream(pairs + "/pairs.jsonl") << slurp(f.pairs + "/pairs.jsonl")
                                        << "{\"pair\":" << std::count(list.begin(), list.end(), '\n')
                                        << ",\"frame\":\"00000003\",\"index\":3,\"flags\":[]}\n";
  expect_refused(with(f.real, pairs), out, "is missing from");
  // A real set seen by another camera.
  const std::string other = tmp / "other-camera";
  copy_records(f.real, other, [](std::string& info, std::string&) {
    const auto fx = info.find("\"fx\": ");
    info.replace(fx, 6, "\"fx\": 1");  // fx 2xx.x -> 12xx.x
  });
  expect_refused(with(other, f.pairs), out, "expected the camera of");
  // An empty real set.
  const std::string empty = tmp / "empty";
  copy_records(f.real, empty, [](std::string&, std::string& frames) { frames.clear(); });
  expect_refused(with(empty, f.pairs), out, "frames.jsonl: 0 frames");
  // --kind str without its inputs, and str's options on another kind.
  expect_refused("train --kind str --data " + f.corpus + " --out " + out, out, "--kind str needs --real");
  expect_refused("train --kind patch --data " + f.corpus + " --pairs " + f.pairs + " --out " + out, out,
                 "--pairs applies to --kind str, not patch");
  expect_refused(testing::str_train_args(f, out) + " --real-weight 0", out, "real weight 0.000000, expected > 0");
}

}  // namespace
}  // namespace handforge::estimator
