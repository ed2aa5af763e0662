#include "estimator/forest/split_search.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace handforge::estimator {

void SplitSearchOptions::validate() const {
  if (candidate_features < 1)
    throw Error("candidate_features " + std::to_string(candidate_features) + ", expected >= 1");
  if (candidate_thresholds < 1)
    throw Error("candidate_thresholds " + std::to_string(candidate_thresholds) + ", expected >= 1");
  if (!(offset_radius_m > 0) || !std::isfinite(offset_radius_m))
    throw Error("offset_radius_m " + std::to_string(offset_radius_m) + ", expected a finite value > 0");
  if (min_child_samples < 1)
    throw Error("min_child_samples " + std::to_string(min_child_samples) + ", expected >= 1");
}

namespace {

struct FeatureResult {
  double gain = 0;
  float threshold = 0;
  bool valid = false;
};

FeatureResult best_threshold(const TrainingSet& data, const SplitScoring& scoring, std::span<const uint32_t> samples,
                             const std::vector<double>& rows, const std::vector<double>& parent, const DepthFeature& f,
                             std::span<const uint32_t> threshold_samples, int min_child) {
  const size_t n = samples.size();
  const int w = scoring.row_size;
  std::vector<float> response(n);
  for (size_t i = 0; i < n; ++i) response[i] = data.response(samples[i], f);

  std::vector<float> thresholds;
  thresholds.reserve(threshold_samples.size());
  for (uint32_t i : threshold_samples) thresholds.push_back(response[i]);
  std::sort(thresholds.begin(), thresholds.end());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  const size_t t_count = thresholds.size();
  const auto bin_of = [&](float r) {
    return static_cast<size_t>(std::lower_bound(thresholds.begin(), thresholds.end(), r) - thresholds.begin());
  };

  // Bin b holds the samples with thresholds[b - 1] < response <= thresholds[b]; the left side of
  // threshold k (response <= t_k) is bins 0..k.
  std::vector<double> bins((t_count + 1) * w, 0.0);
  std::vector<int> counts(t_count + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const size_t b = bin_of(response[i]);
    const double* r = rows.data() + i * w;
    double* dst = bins.data() + b * w;
    for (int k = 0; k < w; ++k) dst[k] += r[k];
    ++counts[b];
  }
  // A pair is cut by threshold k when exactly one end is left: its lower bin <= k < its upper bin.
  std::vector<int64_t> cut(t_count + 1, 0);
  for (const auto& [a, b] : scoring.pairs) {
    const size_t ba = bin_of(response[a]), bb = bin_of(response[b]);
    ++cut[std::min(ba, bb)];
    --cut[std::max(ba, bb)];
  }
  FeatureResult best;
  std::vector<double> left(w, 0.0), right(w);
  int left_count = 0;
  int64_t cuts = 0;
  for (size_t k = 0; k < t_count; ++k) {
    const double* b = bins.data() + k * w;
    for (int j = 0; j < w; ++j) left[j] += b[j];
    left_count += counts[k];
    cuts += cut[k];
    const int right_count = static_cast<int>(n) - left_count;
    if (left_count < min_child || right_count < min_child) continue;
    for (int j = 0; j < w; ++j) right[j] = parent[j] - left[j];
    const double g = scoring.gain(parent.data(), left.data(), right.data(), static_cast<uint64_t>(cuts));
    if (std::isfinite(g) && (!best.valid || g > best.gain)) {
      best.valid = true;
      best.gain = g;
      best.threshold = thresholds[k];
    }
  }
  return best;
}

}  // namespace

SplitCandidate find_best_split(const TrainingSet& data, const SplitScoring& scoring, std::span<const uint32_t> samples,
                               const SplitSearchOptions& options, generator::Rng& rng) {
  SplitCandidate out;
  const size_t n = samples.size();
  if (n < 2) return out;
  const int w = scoring.row_size;

  std::vector<double> rows(n * w);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) scoring.row(samples[i], rows.data() + i * w);
  });
  std::vector<double> parent(w, 0.0);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < w; ++k) parent[k] += rows[i * w + k];

  // Every draw up front, serially: the parallel part below is then a pure function of them.
  const int f_count = options.candidate_features, t_count = options.candidate_thresholds;
  std::vector<DepthFeature> features(f_count);
  std::vector<uint32_t> threshold_samples(static_cast<size_t>(f_count) * t_count);
  for (int f = 0; f < f_count; ++f) {
    features[f] = random_feature(rng, options.offset_radius_m);
    for (int t = 0; t < t_count; ++t) threshold_samples[static_cast<size_t>(f) * t_count + t] = rng.below(n);
  }

  std::vector<FeatureResult> results(f_count);
  tbb::parallel_for(tbb::blocked_range<int>(0, f_count, 1), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f != r.end(); ++f)
      results[f] = best_threshold(data, scoring, samples, rows, parent, features[f],
                                  {threshold_samples.data() + static_cast<size_t>(f) * t_count,
                                   static_cast<size_t>(t_count)},
                                  options.min_child_samples);
  });
  for (int f = 0; f < f_count; ++f)
    if (results[f].valid && (!out.valid || results[f].gain > out.gain)) {
      out.valid = true;
      out.gain = results[f].gain;
      out.threshold = results[f].threshold;
      out.feature = features[f];
    }
  return out;
}

SplitCandidate find_best_split(const TrainingSet& data, const NodeObjective& objective,
                               std::span<const uint32_t> samples, const SplitSearchOptions& options,
                               generator::Rng& rng) {
  SplitScoring scoring;
  scoring.row_size = objective.row_size();
  scoring.row = [&](uint32_t sample, double* row) { objective.row(data, sample, row); };
  scoring.gain = [&](const double* parent, const double* left, const double* right, uint64_t) {
    return objective.gain(parent, left, right);
  };
  return find_best_split(data, scoring, samples, options, rng);
}

}  // namespace handforge::estimator
