#pragma once
// How HSO conditioned on the rotation classifier spends its N hypotheses (thesis §7.7.2: "being
// probabilistically conditioned on the results of the global rotation classifier"): each cluster
// gets its share N p(cluster) of them, rounded by largest remainder (ties to the lower cluster),
// so the clusters the posterior favours are searched, the total cost is N hypotheses as for the
// true cluster, and N = 1 searches the most probable cluster alone.
#include <vector>

namespace handforge::estimator {

// Hypotheses per cluster, summing to n (>= 1); posterior: non-negative, not all zero.
std::vector<int> allocate_hypotheses(const std::vector<double>& posterior, int n);

}  // namespace handforge::estimator
