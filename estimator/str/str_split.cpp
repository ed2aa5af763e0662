#include "estimator/str/str_split.h"

#include <algorithm>
#include <cmath>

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
  SplitScoring scoring;
  scoring.row_size = str_row_size(task);
  scoring.row = [&](uint32_t sample, double* row) { str_row(data, task, sample, row); };
  if (task == StrTask::kTransductive) scoring.pairs = whole_pairs(data, samples);
  const uint64_t pairs = scoring.pairs.size();
  scoring.gain = [&](const double* parent, const double* left, const double* right, uint64_t cut_pairs) {
    return str_gain(task, quality, parent, left, right, pairs, cut_pairs);
  };
  return find_best_split(data.set, scoring, samples, options, rng);
}

}  // namespace handforge::estimator
