#pragma once
// The quality terms of the STR forest (thesis §5.4.2, eq. 5.3-5.9), each a function of the sums
// a split search keeps per side, so that each can be checked on hand-computed toy splits:
//   Q_a  information gain of the viewpoint labels of the labelled data L (eq. 3.1, §5.4.2.1)
//   Q_p  information gain of the part labels of L (eq. 3.1, §5.4.2.2)
//   Q_j  variance reduction of the 63-D offset votes of L (eq. 3.3, §5.4.2.3)
//   Q_u  variance reduction of the appearance of all real patches R (eq. 5.4)
//   Q_t  the fraction of real-synthetic pairs whose two patches go to the same child (eq. 5.5)
//   Q_apj = a Q_a + (1 - a) b Q_p + (1 - a)(1 - b) Q_j,   Q_tss = Q_t^w Q_u      (eq. 5.3)
// with a, b switched by the viewpoint and part margins of the node (eq. 5.6-5.9).
//
// Variance sums are rows [weight, weighted sum (dims), weighted squared norm]; histograms are
// weighted class counts. All gains are larger-is-better and 0 for a split that separates nothing.
#include <cstdint>
#include <span>

#include "generator/sampling/random.h"

namespace handforge::estimator {

// Eq. 3.1 over `classes` weighted counts per side (left + right = parent). Q_a and Q_p.
double information_gain(const double* parent, const double* left, const double* right, int classes);
// Eq. 3.3 / 5.4 as (SSE(parent) - SSE(left) - SSE(right)) / weight(parent) on variance rows of
// `dims` dimensions. Q_j (offset votes) and Q_u (patch appearance).
double variance_reduction(const double* parent, const double* left, const double* right, int dims);
// Eq. 5.5: (pairs kept whole) / (pairs in the node); 1 when the node holds no whole pair.
double transductive_term(uint64_t pairs, uint64_t split_pairs);
// Eq. 5.3, second line: Q_t^w Q_u.
double tss_quality(double q_t, double q_u, double omega);
// Eq. 5.3, first line.
double apj_quality(double alpha, double beta, double q_a, double q_p, double q_j);
// Eq. 5.6 / 5.7: p(most probable class) - p(second most probable class) of a weighted histogram;
// 0 for an empty histogram.
double class_margin(std::span<const double> histogram);
// Eq. 5.8 / 5.9: 1 while the margin is below the threshold (the node is not yet classified), else 0.
inline double switch_weight(double margin, double threshold) { return margin < threshold ? 1.0 : 0.0; }

// What a node learns, after eq. 5.3's random choice and eq. 5.8 / 5.9's switches: a = 1 is Q_a,
// a = 0 and b = 1 is Q_p, a = b = 0 is Q_j; Q_tss is the transductive, semi-supervised choice.
enum class StrTask : uint8_t { kViewpoint = 0, kPart = 1, kRegression = 2, kTransductive = 3 };
const char* str_task_name(StrTask task);

struct StrQualityOptions {
  double tss_probability = 0.5;  // chance that a node takes Q_tss (eq. 5.3 "selected at random")
  double t_alpha = 0.5;          // eq. 5.8: viewpoint margin below which Q_a is learnt
  double t_beta = 0.5;           // eq. 5.9: part margin below which Q_p is learnt
  double omega = 1.0;            // eq. 5.3: weight of Q_t against Q_u
  bool unsupervised = true;      // false: Q_u fixed to 1 (the "transductive only" ablation, Fig. 5.5)
  void validate() const;         // throws Error naming the field
};

// Algorithm 3's learning phase (a, b) of a node: a tree starts classifying viewpoints (a = 1,
// b = 0); a node moves on once the margin of its labelled patches reaches the threshold (eq. 5.8,
// then eq. 5.9), and its children start from the phase it reached ("update a and b with the
// current partition", passed down to SPLIT), so a branch never returns to an earlier objective:
// viewpoints at the top, parts in the middle, regression at the bottom (§5.4.2.6, Fig. 5.2).
enum class StrPhase : uint8_t { kViewpoint = 0, kPart = 1, kRegression = 2 };
StrPhase node_phase(const StrQualityOptions& options, StrPhase parent, std::span<const double> viewpoints,
                    std::span<const double> parts);

// The task of a node in `phase`, and whether Q_tss can score it (real patches to cluster, or with
// Q_u fixed to 1 pairs to keep). Draws from rng exactly once.
StrTask choose_task(const StrQualityOptions& options, StrPhase phase, bool tss_possible, generator::Rng& rng);

}  // namespace handforge::estimator
