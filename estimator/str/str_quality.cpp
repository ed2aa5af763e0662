#include "estimator/str/str_quality.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "estimator/forest/quality_function.h"

namespace handforge::estimator {

namespace {

double str_sse(const double* row, int dims) {
  const double w = row[0];
  if (!(w > 0)) return 0.0;
  double sum2 = 0;
  for (int d = 0; d < dims; ++d) sum2 += row[1 + d] * row[1 + d];
  return row[1 + dims] - sum2 / w;
}

double str_total(const double* h, int classes) {
  double t = 0;
  for (int c = 0; c < classes; ++c) t += h[c];
  return t;
}

}  // namespace

double information_gain(const double* parent, const double* left, const double* right, int classes) {
  const double n = str_total(parent, classes), nl = str_total(left, classes), nr = str_total(right, classes);
  if (!(n > 0)) return 0.0;
  return entropy(parent, classes, n) - nl / n * entropy(left, classes, nl) - nr / n * entropy(right, classes, nr);
}

double variance_reduction(const double* parent, const double* left, const double* right, int dims) {
  if (!(parent[0] > 0)) return 0.0;
  return (str_sse(parent, dims) - str_sse(left, dims) - str_sse(right, dims)) / parent[0];
}

double transductive_term(uint64_t pairs, uint64_t split_pairs) {
  if (pairs == 0) return 1.0;
  return static_cast<double>(pairs - split_pairs) / static_cast<double>(pairs);
}

double tss_quality(double q_t, double q_u, double omega) { return std::pow(q_t, omega) * q_u; }

double apj_quality(double alpha, double beta, double q_a, double q_p, double q_j) {
  return alpha * q_a + (1 - alpha) * beta * q_p + (1 - alpha) * (1 - beta) * q_j;
}

double class_margin(std::span<const double> h) {
  double first = 0, second = 0, sum = 0;
  for (double x : h) {
    sum += x;
    if (x > first) {
      second = first;
      first = x;
    } else if (x > second) {
      second = x;
    }
  }
  return sum > 0 ? (first - second) / sum : 0.0;
}

const char* str_task_name(StrTask task) {
  switch (task) {
    case StrTask::kViewpoint: return "viewpoint";
    case StrTask::kPart: return "part";
    case StrTask::kRegression: return "regression";
    case StrTask::kTransductive: return "transductive";
  }
  return "?";
}

void StrQualityOptions::validate() const {
  const auto unit = [](double v, const char* name) {
    if (!(v >= 0 && v <= 1)) throw Error(std::string(name) + " " + std::to_string(v) + ", expected 0..1");
  };
  unit(tss_probability, "Q_tss probability");
  unit(t_alpha, "viewpoint margin threshold t_a");
  unit(t_beta, "part margin threshold t_b");
  if (!(omega >= 0) || !std::isfinite(omega)) throw Error("omega " + std::to_string(omega) + ", expected a finite value >= 0");
}

StrPhase node_phase(const StrQualityOptions& o, StrPhase parent, std::span<const double> viewpoints,
                    std::span<const double> parts) {
  StrPhase phase = parent;
  if (phase == StrPhase::kViewpoint && switch_weight(class_margin(viewpoints), o.t_alpha) == 0) phase = StrPhase::kPart;
  if (phase == StrPhase::kPart && switch_weight(class_margin(parts), o.t_beta) == 0) phase = StrPhase::kRegression;
  return phase;
}

StrTask choose_task(const StrQualityOptions& o, StrPhase phase, bool tss_possible, generator::Rng& rng) {
  const bool tss = rng.bernoulli(o.tss_probability);
  if (tss && tss_possible) return StrTask::kTransductive;
  switch (phase) {
    case StrPhase::kViewpoint: return StrTask::kViewpoint;
    case StrPhase::kPart: return StrTask::kPart;
    case StrPhase::kRegression: return StrTask::kRegression;
  }
  return StrTask::kRegression;
}

}  // namespace handforge::estimator
