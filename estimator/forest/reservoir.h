#pragma once
// Reservoir sampling (Vitter 1985, "Algorithm R"; thesis §5.4.2.1, after Girshick et al. 2011):
// a uniform random subset of k items from a stream of unknown length, without replacement, in
// O(k) memory. The forest uses it to bound the samples each tree is grown from, the samples a
// node's split search evaluates, and the votes a leaf clusters.
#include <cstdint>
#include <vector>

#include "generator/sampling/random.h"

namespace handforge::estimator {

template <class T>
class Reservoir {
 public:
  // capacity: k >= 0; the rng must outlive the reservoir.
  Reservoir(size_t capacity, generator::Rng& rng) : capacity_(capacity), rng_(&rng) { items_.reserve(capacity); }

  // Item i (0-based) of the stream replaces a random kept item with probability k / (i + 1).
  void add(const T& item) {
    ++seen_;
    if (items_.size() < capacity_) {
      items_.push_back(item);
      return;
    }
    const uint64_t j = rng_->below(seen_);
    if (j < capacity_) items_[j] = item;
  }
  uint64_t seen() const { return seen_; }
  const std::vector<T>& items() const { return items_; }
  std::vector<T>& items() { return items_; }

 private:
  size_t capacity_;
  generator::Rng* rng_;
  uint64_t seen_ = 0;
  std::vector<T> items_;
};

// k of the items (all of them when k == 0 or k >= items.size()), order of the reservoir.
template <class T>
std::vector<T> reservoir_sample(const std::vector<T>& items, size_t k, generator::Rng& rng) {
  if (k == 0 || k >= items.size()) return items;
  Reservoir<T> r(k, rng);
  for (const T& x : items) r.add(x);
  return std::move(r.items());
}

}  // namespace handforge::estimator
