#include "estimator/rotation/hypothesis_allocation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"

namespace handforge::estimator {

std::vector<int> allocate_hypotheses(const std::vector<double>& posterior, int n) {
  const double total = std::accumulate(posterior.begin(), posterior.end(), 0.0);
  if (n < 1 || posterior.empty() || !(total > 0))
    throw Error("hypothesis allocation: " + std::to_string(n) + " hypotheses over a posterior of sum " +
                std::to_string(total) + ", expected >= 1 and > 0");
  std::vector<int> share(posterior.size());
  std::vector<double> remainder(posterior.size());
  int given = 0;
  for (size_t c = 0; c < posterior.size(); ++c) {
    const double exact = n * std::max(posterior[c], 0.0) / total;
    share[c] = static_cast<int>(std::floor(exact));
    remainder[c] = exact - share[c];
    given += share[c];
  }
  std::vector<size_t> order(posterior.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return remainder[a] > remainder[b]; });
  for (size_t i = 0; given < n; ++i, ++given) ++share[order[i % order.size()]];
  return share;
}

}  // namespace handforge::estimator
