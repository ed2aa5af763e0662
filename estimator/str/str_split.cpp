#include "estimator/str/str_split.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "estimator/str/viewpoint.h"

namespace handforge::estimator {

namespace {

constexpr int kStrParts = 16;
constexpr int kStrTargetDims = 3 * render::kJointCount;

using PairList = std::vector<std::pair<uint32_t, uint32_t>>;

std::vector<double> sum_rows(const StrTrainingSet& data, StrTask task, std::span<const uint32_t> samples) {
  const int w = str_row_size(task);
  std::vector<double> sum(w, 0.0), row(w);
  for (uint32_t s : samples) {
    str_row(data, task, s, row.data());
    for (int k = 0; k < w; ++k) sum[k] += row[k];
  }
  return sum;
}

struct StrFeatureResult {
  double gain = 0;
  float threshold = 0;
  bool valid = false;
};

StrFeatureResult best_str_threshold(const StrTrainingSet& data, StrTask task, const StrQualityOptions& quality,
                                    std::span<const uint32_t> samples, const std::vector<double>& rows,
                                    const std::vector<double>& parent, const PairList& pairs, const DepthFeature& f,
                                    std::span<const uint32_t> threshold_samples, int min_child) {
  const size_t n = samples.size();
  const int w = str_row_size(task);
  std::vector<float> response(n);
  for (size_t i = 0; i < n; ++i) response[i] = data.set.response(samples[i], f);
  std::vector<float> thresholds;
  for (uint32_t i : threshold_samples) thresholds.push_back(response[i]);
  std::sort(thresholds.begin(), thresholds.end());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  const size_t t_count = thresholds.size();
  const auto bin_of = [&](float r) {
    return static_cast<size_t>(std::lower_bound(thresholds.begin(), thresholds.end(), r) - thresholds.begin());
  };
  // Bin b: thresholds[b - 1] < response <= thresholds[b]; threshold k's left side is bins 0..k.
  std::vector<double> bins((t_count + 1) * w, 0.0);
  std::vector<int> counts(t_count + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    const size_t b = bin_of(response[i]);
    for (int k = 0; k < w; ++k) bins[b * w + k] += rows[i * w + k];
    ++counts[b];
  }
  // A pair is cut by threshold k when exactly one end is left: min bin <= k < max bin.
  std::vector<int64_t> cut(t_count + 1, 0);
  for (const auto& [a, b] : pairs) {
    const size_t ba = bin_of(response[a]), bb = bin_of(response[b]);
    ++cut[std::min(ba, bb)];
    --cut[std::max(ba, bb)];
  }
  StrFeatureResult best;
  std::vector<double> left(w, 0.0), right(w);
  int left_count = 0;
  int64_t cuts = 0;
  for (size_t k = 0; k < t_count; ++k) {
    for (int j = 0; j < w; ++j) left[j] += bins[k * w + j];
    left_count += counts[k];
    cuts += cut[k];
    if (left_count < min_child || static_cast<int>(n) - left_count < min_child) continue;
    for (int j = 0; j < w; ++j) right[j] = parent[j] - left[j];
    const double g = str_gain(task, quality, parent.data(), left.data(), right.data(), pairs.size(), static_cast<uint64_t>(cuts));
    if (std::isfinite(g) && (!best.valid || g > best.gain)) best = {g, thresholds[k], true};
  }
  return best;
}

}  // namespace

int str_row_size(StrTask task) {
  switch (task) {
    case StrTask::kViewpoint: return kViewpoints;
    case StrTask::kPart: return kStrParts;
    case StrTask::kRegression: return kStrTargetDims + 2;
    case StrTask::kTransductive: return kAppearanceDims + 2;
  }
  return 0;
}

void str_row(const StrTrainingSet& data, StrTask task, uint32_t s, double* row) {
  std::fill(row, row + str_row_size(task), 0.0);
  const double w = data.set.weight(s);  // 0 on R_u: L's terms do not see it
  switch (task) {
    case StrTask::kViewpoint: row[data.viewpoint[s]] = w; return;
    case StrTask::kPart: row[data.set.labels[s]] = w; return;
    case StrTask::kRegression: {
      float t[kStrTargetDims];
      data.set.target(s, t);
      row[0] = w;
      for (int d = 0; d < kStrTargetDims; ++d) {
        row[1 + d] = w * t[d];
        row[1 + kStrTargetDims] += w * t[d] * t[d];
      }
      return;
    }
    case StrTask::kTransductive: {
      if (!data.real(s)) return;  // eq. 5.4 clusters the real patches R = R_l + R_u
      const float* a = data.appearance.data() + static_cast<size_t>(s) * kAppearanceDims;
      row[0] = 1;
      for (int d = 0; d < kAppearanceDims; ++d) {
        row[1 + d] = a[d];
        row[1 + kAppearanceDims] += static_cast<double>(a[d]) * a[d];
      }
      return;
    }
  }
}

double str_gain(StrTask task, const StrQualityOptions& o, const double* parent, const double* left, const double* right,
                uint64_t pairs, uint64_t split_pairs) {
  switch (task) {
    case StrTask::kViewpoint: return information_gain(parent, left, right, kViewpoints);
    case StrTask::kPart: return information_gain(parent, left, right, kStrParts);
    case StrTask::kRegression: return variance_reduction(parent, left, right, kStrTargetDims);
    case StrTask::kTransductive: {
      const double q_u = o.unsupervised ? variance_reduction(parent, left, right, kAppearanceDims) : 1.0;
      return tss_quality(transductive_term(pairs, split_pairs), q_u, o.omega);
    }
  }
  return 0;
}

PairList whole_pairs(const StrTrainingSet& data, std::span<const uint32_t> samples) {
  std::vector<std::pair<uint32_t, uint32_t>> by_sample;  // (sample, position), sorted by sample
  for (uint32_t i = 0; i < samples.size(); ++i)
    if (data.partner[samples[i]] != kNoPartner) by_sample.push_back({samples[i], i});
  std::sort(by_sample.begin(), by_sample.end());
  PairList out;
  for (const auto& [s, i] : by_sample) {
    const uint32_t p = static_cast<uint32_t>(data.partner[s]);
    const auto it = std::lower_bound(by_sample.begin(), by_sample.end(), std::make_pair(p, 0u));
    if (it != by_sample.end() && it->first == p && i < it->second) out.push_back({i, it->second});
  }
  std::sort(out.begin(), out.end());
  return out;
}

double str_partition_gain(const StrTrainingSet& data, StrTask task, const StrQualityOptions& o,
                          std::span<const uint32_t> left, std::span<const uint32_t> right) {
  std::vector<uint32_t> all(left.begin(), left.end());
  all.insert(all.end(), right.begin(), right.end());
  const std::vector<double> l = sum_rows(data, task, left), r = sum_rows(data, task, right), p = sum_rows(data, task, all);
  const PairList pairs = whole_pairs(data, all);
  uint64_t cut = 0;
  for (const auto& [a, b] : pairs) cut += (a < left.size()) != (b < left.size());
  return str_gain(task, o, p.data(), l.data(), r.data(), pairs.size(), cut);
}

SplitCandidate str_best_split(const StrTrainingSet& data, StrTask task, const StrQualityOptions& quality,
                              std::span<const uint32_t> samples, const SplitSearchOptions& options, generator::Rng& rng) {
  SplitCandidate out;
  const size_t n = samples.size();
  if (n < 2) return out;
  const int w = str_row_size(task);
  std::vector<double> rows(n * w);
  for (size_t i = 0; i < n; ++i) str_row(data, task, samples[i], rows.data() + i * w);
  std::vector<double> parent(w, 0.0);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < w; ++k) parent[k] += rows[i * w + k];
  const PairList pairs = task == StrTask::kTransductive ? whole_pairs(data, samples) : PairList{};

  // Every draw up front, serially (split_search.h's order), then the features in parallel.
  const int f_count = options.candidate_features, t_count = options.candidate_thresholds;
  std::vector<DepthFeature> features(f_count);
  std::vector<uint32_t> threshold_samples(static_cast<size_t>(f_count) * t_count);
  for (int f = 0; f < f_count; ++f) {
    features[f] = random_feature(rng, options.offset_radius_m);
    for (int t = 0; t < t_count; ++t) threshold_samples[static_cast<size_t>(f) * t_count + t] = static_cast<uint32_t>(rng.below(n));
  }
  std::vector<StrFeatureResult> results(f_count);
  tbb::parallel_for(tbb::blocked_range<int>(0, f_count, 1), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f != r.end(); ++f)
      results[f] = best_str_threshold(data, task, quality, samples, rows, parent, pairs, features[f],
                                      {threshold_samples.data() + static_cast<size_t>(f) * t_count, static_cast<size_t>(t_count)},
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

}  // namespace handforge::estimator
