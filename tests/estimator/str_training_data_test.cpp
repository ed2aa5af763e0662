// The STR forest's training data (str_training_data.h) on the fixture: every patch's domain sets
// its weight in the terms and leaves (S 1, R_l the real weight, R_u 0), and the weight changes
// nothing else that is read from the frames.
#include <gtest/gtest.h>

#include "core/error.h"
#include "estimator/str/str_training_data.h"
#include "tests/estimator/str_fixture.h"

namespace handforge::estimator {
namespace {

StrData read_fixture(double real_weight) {
  const auto f = testing::str_fixture();
  StrDataOptions o;
  o.pixels_per_frame = 20;
  o.synthetic_frames = 40;
  o.real_weight = real_weight;
  o.seed = 3;
  return read_str_data(f.corpus, f.real, f.pairs, o);
}

TEST(StrTrainingData, EachDomainWeighsAsConfigured) {
  const StrData d = read_fixture(7.5);
  const StrTrainingSet& s = d.data;
  size_t seen[3] = {};
  for (uint32_t i = 0; i < s.set.samples.size(); ++i) {
    const int domain = static_cast<int>(s.domain[i]);
    ++seen[domain];
    const float want = s.domain[i] == StrDomain::kSynthetic ? 1.0f : s.domain[i] == StrDomain::kRealLabelled ? 7.5f : 0.0f;
    ASSERT_EQ(s.set.weight(i), want) << "sample " << i << " of domain " << domain;
  }
  for (int k = 0; k < 3; ++k) EXPECT_GT(seen[k], 0u) << "domain " << k;
  EXPECT_EQ(seen[1], d.summary.labelled_patches);
}

TEST(StrTrainingData, TheRealWeightChangesOnlyTheWeights) {
  const StrData a = read_fixture(1.0), b = read_fixture(20.0);
  ASSERT_EQ(a.data.set.samples.size(), b.data.set.samples.size());
  EXPECT_EQ(a.data.domain, b.data.domain);
  EXPECT_EQ(a.data.partner, b.data.partner);
  EXPECT_EQ(a.data.appearance, b.data.appearance);
  EXPECT_EQ(a.data.set.labels, b.data.set.labels);
  EXPECT_EQ(a.data.set.sample_xyz, b.data.set.sample_xyz);
  EXPECT_NE(a.data.set.weights, b.data.set.weights);
}

TEST(StrTrainingData, AbsurdRealWeightsAreRefused) {
  for (const double w : {0.0, -1.0, 1e9, std::nan("")}) {
    StrDataOptions o;
    o.real_weight = w;
    try {
      o.validate();
      ADD_FAILURE() << "real weight " << w << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("real weight"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace handforge::estimator
