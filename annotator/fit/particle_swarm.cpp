#include "annotator/fit/particle_swarm.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "generator/sampling/random.h"

namespace handforge::annotator {
namespace {

std::string field(const char* name, double value) {
  return std::string("pso.") + name + " = " + std::to_string(value);
}

}  // namespace

void SwarmOptions::validate() const {
  if (particles < 2 || particles > 4096) throw Error(field("particles", particles) + ": expected 2..4096");
  if (generations < 0 || generations > 100000) throw Error(field("generations", generations) + ": expected 0..100000");
  if (!(phi_cognitive >= 0.0) || !(phi_social >= 0.0) || !(phi_cognitive + phi_social > 4.0))
    throw Error("pso.phi_cognitive + pso.phi_social = " + std::to_string(phi_cognitive + phi_social) +
                ": expected > 4 with both >= 0 (Clerc-Kennedy constriction)");
  if (convergence_generations < 0) throw Error(field("convergence_generations", convergence_generations) + ": expected >= 0");
  if (!(convergence_tolerance >= 0.0)) throw Error(field("convergence_tolerance", convergence_tolerance) + ": expected >= 0");
  if (!(time_budget_s >= 0.0)) throw Error(field("time_budget_s", time_budget_s) + ": expected >= 0");
}

double SwarmOptions::constriction() const {
  const double phi = phi_cognitive + phi_social;
  return 2.0 / std::abs(2.0 - phi - std::sqrt(phi * phi - 4.0 * phi));  // Clerc & Kennedy 2002
}

std::string stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::kMaxGenerations: return "max generations";
    case StopReason::kConverged: return "converged";
    case StopReason::kTimeBudget: return "time budget";
  }
  return "?";
}

SwarmResult minimise_swarm(const SwarmObjective& objective, const std::vector<Eigen::VectorXd>& initial,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const SwarmOptions& options) {
  options.validate();
  const int n = options.particles;
  const Eigen::Index d = lower.size();
  if (upper.size() != d || d == 0) throw Error("pso: the box bounds differ in dimension or are empty");
  if (static_cast<int>(initial.size()) != n)
    throw Error("pso: " + std::to_string(initial.size()) + " initial positions, expected pso.particles = " +
                std::to_string(n));
  for (Eigen::Index k = 0; k < d; ++k)
    if (!(lower(k) <= upper(k))) throw Error("pso: box dimension " + std::to_string(k) + " has lower > upper");
  const auto start = std::chrono::steady_clock::now();
  const double chi = options.constriction();
  const Eigen::VectorXd range = upper - lower;

  std::vector<Eigen::VectorXd> x(n), v(n, Eigen::VectorXd::Zero(d)), best(n);
  std::vector<double> value(n), best_value(n);
  for (int i = 0; i < n; ++i) {
    if (initial[i].size() != d) throw Error("pso: initial position " + std::to_string(i) + " has the wrong dimension");
    x[i] = initial[i].cwiseMax(lower).cwiseMin(upper);
  }
  SwarmResult result;
  auto evaluate_all = [&](bool initial) {
    tbb::parallel_for(0, n, [&](int i) {
      const double bound = initial ? std::numeric_limits<double>::infinity() : best_value[i];
      value[i] = objective(x[i], tbb::this_task_arena::current_thread_index(), bound);
    });
    result.evaluations += n;
  };
  evaluate_all(true);
  int g = 0;
  for (int i = 0; i < n; ++i) {
    best[i] = x[i], best_value[i] = value[i];
    if (value[i] < value[g]) g = i;  // the lowest index wins ties
  }
  Eigen::VectorXd global = x[g];
  double global_value = value[g];
  result.history.push_back(global_value);

  result.reason = StopReason::kMaxGenerations;
  for (int t = 1; t <= options.generations; ++t) {
    for (int i = 0; i < n; ++i) {
      generator::Rng rng(generator::frame_seed(options.seed, static_cast<uint64_t>(t), static_cast<uint64_t>(i)));
      for (Eigen::Index k = 0; k < d; ++k) {
        const double r1 = rng.uniform01(), r2 = rng.uniform01();
        double vk = chi * (v[i](k) + options.phi_cognitive * r1 * (best[i](k) - x[i](k)) +
                           options.phi_social * r2 * (global(k) - x[i](k)));
        vk = std::clamp(vk, -range(k), range(k));
        double xk = x[i](k) + vk;
        if (xk < lower(k)) xk = lower(k), vk = 0.0;
        if (xk > upper(k)) xk = upper(k), vk = 0.0;
        x[i](k) = xk, v[i](k) = vk;
      }
    }
    evaluate_all(false);
    for (int i = 0; i < n; ++i) {
      if (value[i] < best_value[i]) best[i] = x[i], best_value[i] = value[i];
      if (value[i] < global_value) global = x[i], global_value = value[i];
    }
    result.history.push_back(global_value);
    result.generations = t;
    const int w = options.convergence_generations;
    if (w > 0 && t >= w && result.history[t - w] - global_value < options.convergence_tolerance) {
      result.reason = StopReason::kConverged;
      break;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.time_budget_s > 0.0 && elapsed >= options.time_budget_s && t < options.generations) {
      result.reason = StopReason::kTimeBudget;
      break;
    }
  }
  result.best = global;
  result.best_value = global_value;
  result.particle_best = std::move(best);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace handforge::annotator
