#pragma once
// Particle swarm optimisation as in the FORTH hand tracker (Oikonomidis, Kyriazis & Argyros 2011,
// "Efficient model-based 3D tracking of hand articulations using Kinect"; thesis §2.4.2, §7.5):
// a global-best swarm with the constriction factor of Clerc & Kennedy 2002,
//   v <- chi (v + phi1 r1 (p_i - x) + phi2 r2 (g - x)),   x <- x + v,
//   chi = 2 / |2 - phi - sqrt(phi^2 - 4 phi)|, phi = phi1 + phi2 > 4,
// with r1, r2 ~ U[0, 1] per dimension, p_i the particle's best and g the swarm's best position.
// FORTH's defaults: 64 particles x 30 generations, phi1 = 2.8 (cognitive), phi2 = 1.3 (social).
//
// Positions live in a box: a coordinate leaving it is put back on the bound and its velocity is
// zeroed. Every random draw of particle i in generation t comes from frame_seed(seed, t, i), the
// particles of a generation are evaluated in parallel and the bests are updated in particle order,
// so the result is the same at any thread count.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace handforge::annotator {

struct SwarmOptions {
  int particles = 64;               // swarm size, 2..4096
  int generations = 30;             // generations after the initial one, 0..100000
  double phi_cognitive = 2.8;       // phi1, >= 0
  double phi_social = 1.3;          // phi2, >= 0; phi1 + phi2 > 4 (constriction requires it)
  uint64_t seed = 1;                // random draws of the velocity updates
  // Stop early when the best value improved by less than `convergence_tolerance` (absolute, in the
  // objective's units) over the last `convergence_generations` generations; 0 disables.
  int convergence_generations = 0;
  double convergence_tolerance = 1e-3;
  // Stop after the generation during which this much wall time had passed; 0 = no budget. A budget
  // makes the result depend on the machine's speed (not on the thread count alone).
  double time_budget_s = 0.0;

  // Throws Error naming the field ("pso.<field> = value: expected ...").
  void validate() const;
  double constriction() const;  // chi
};

enum class StopReason { kMaxGenerations, kConverged, kTimeBudget };
std::string stop_reason_name(StopReason reason);  // "max generations" | "converged" | "time budget"

struct SwarmResult {
  Eigen::VectorXd best;             // best position found
  double best_value = 0.0;
  int generations = 0;              // generations run after the initial evaluation
  int64_t evaluations = 0;
  double seconds = 0.0;
  StopReason reason = StopReason::kMaxGenerations;
  std::vector<double> history;      // best value after the initial evaluation and each generation
  std::vector<Eigen::VectorXd> particle_best;  // each particle's best position (p_i), in order
};

// Minimises `objective` over the box [lower, upper] (each of dimension D) from `initial`: exactly
// options.particles starting positions (clamped into the box; velocities start at 0), e.g. seeds and
// perturbations of them (pose_fitter.h). The objective is called concurrently for different
// particles and must be thread-safe; `worker` is the calling thread's slot in the TBB arena
// (0 <= worker < tbb::this_task_arena::max_concurrency()), for per-thread scratch such as a renderer.
// `bound` is the particle's best value so far (+infinity in the initial evaluation). The swarm only
// compares a value with that bound and with the swarm's best, which is no higher, so an objective
// that finds its value >= bound before finishing may return any value >= bound instead: the swarm
// takes the same path (pose_fitter.cpp skips the ray casting of such hypotheses).
using SwarmObjective = std::function<double(const Eigen::VectorXd& x, int worker, double bound)>;

SwarmResult minimise_swarm(const SwarmObjective& objective, const std::vector<Eigen::VectorXd>& initial,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const SwarmOptions& options);

}  // namespace handforge::annotator
