#include "estimator/lrf/latent_tree.h"

#include <algorithm>
#include <deque>
#include <limits>

#include "core/error.h"

namespace handforge::estimator {

std::vector<int> LatentTree::parts_below(int v) const {
  std::vector<int> out, stack{v};
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    if (is_leaf(x)) {
      out.push_back(x);
    } else {
      stack.push_back(children[x][0]);
      stack.push_back(children[x][1]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

int LatentTree::stage(int v) const {
  int s = 0;
  for (int p = parent[v]; p >= 0; p = parent[p]) ++s;
  return s;
}

int LatentTree::stages() const {
  int most = 0;
  for (int v = 1; v < observable; ++v) most = std::max(most, stage(v));
  return most;
}

void LatentTree::validate(const std::string& what) const {
  const int n = vertex_count();
  auto bad = [&](const std::string& why) { throw Error(what + ": latent tree " + why); };
  if (observable < 3) bad("has " + std::to_string(observable) + " observable vertices, expected the centroid and >= 2 parts");
  // P leaves below a binary root: P - 1 internal vertices, the root (the centroid) among them.
  if (n != 2 * observable - 3) bad("has " + std::to_string(n) + " vertices, a binary tree over " +
                                   std::to_string(observable - 1) + " parts has " + std::to_string(2 * observable - 3));
  if (static_cast<int>(children.size()) != n) bad("children table size differs from the parent table");
  if (static_cast<int>(names.size()) != n) bad("names table size differs from the vertex count");
  if (parent[0] != -1) bad("root is not vertex 0 (the centroid)");
  for (int v = 0; v < n; ++v) {
    const bool part = v >= 1 && v < observable;
    if (part != is_leaf(v)) bad("vertex " + std::to_string(v) + (part ? " is a part but not a leaf" : " is internal but has no children"));
    if (v > 0 && (parent[v] < 0 || parent[v] >= n)) bad("vertex " + std::to_string(v) + " has no parent");
    for (int c : children[v]) {
      if (part) break;
      if (c <= 0 || c >= n || parent[c] != v) bad("vertex " + std::to_string(v) + " child " + std::to_string(c) + " does not point back");
    }
  }
  // Connected and acyclic: every vertex reaches the root within n steps.
  for (int v = 0; v < n; ++v) {
    int steps = 0;
    for (int p = v; p != 0; p = parent[p])
      if (++steps > n) bad("has a cycle through vertex " + std::to_string(v));
  }
}

namespace {

// Children lists while a topology is being reshaped; ids beyond the input's are new latent vertices.
using Kids = std::vector<std::vector<int>>;

double average_part_distance(const std::vector<int>& a, const std::vector<int>& b, const Eigen::MatrixXd& d) {
  double sum = 0;
  for (int x : a)
    for (int y : b) sum += d(x, y);
  return sum / static_cast<double>(a.size() * b.size());
}

std::vector<int> leaves_of(const Kids& kids, int v, int observable) {
  std::vector<int> out, stack{v};
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    if (x > 0 && x < observable) out.push_back(x);
    for (int c : kids[x]) stack.push_back(c);
  }
  return out;
}

// Breadth-first renumbering: observable ids stay, latent ones follow in visiting order.
LatentTree renumber(const Kids& kids, int observable, std::vector<std::string> names) {
  std::vector<int> id(kids.size(), -1);
  for (int v = 0; v < observable; ++v) id[v] = v;
  int next = observable;
  std::deque<int> queue{0};
  std::vector<int> order;
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    order.push_back(v);
    if (id[v] < 0) id[v] = next++;
    for (int c : kids[v]) queue.push_back(c);
  }
  LatentTree t;
  t.observable = observable;
  t.parent.assign(next, -1);
  t.children.assign(next, {-1, -1});
  names.resize(observable);
  t.names = std::move(names);
  for (int v = observable; v < next; ++v) t.names.push_back(std::string("L").append(std::to_string(v - observable + 1)));
  for (int v : order) {
    if (kids[v].empty()) continue;
    if (kids[v].size() != 2) throw Error("latent tree: vertex with " + std::to_string(kids[v].size()) + " children after binarisation");
    for (int s = 0; s < 2; ++s) {
      t.children[id[v]][s] = id[kids[v][s]];
      t.parent[id[kids[v][s]]] = id[v];
    }
  }
  t.validate("latent tree");
  return t;
}

}  // namespace

LatentTree from_unrooted(const UnrootedTree& tree, const Eigen::MatrixXd& distance, std::vector<std::string> names) {
  const int obs = tree.observable, n = tree.vertex_count;
  if (obs < 3 || n < obs) throw Error("latent tree: " + std::to_string(obs) + " observable of " + std::to_string(n) + " vertices");
  if (static_cast<int>(tree.edges.size()) != n - 1)
    throw Error("latent tree: " + std::to_string(tree.edges.size()) + " edges for " + std::to_string(n) + " vertices, expected a tree");
  if (distance.rows() != obs || distance.cols() != obs) throw Error("latent tree: distance matrix is not observable x observable");
  std::vector<std::vector<int>> adjacent(n);
  for (const auto& [a, b] : tree.edges) {
    if (a < 0 || b < 0 || a >= n || b >= n || a == b) throw Error("latent tree: edge out of range");
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  // Root at the centroid.
  Kids kids(n);
  std::vector<int> parent(n, -2);
  parent[0] = -1;
  std::deque<int> queue{0};
  int seen = 0;
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    ++seen;
    for (int w : adjacent[v])
      if (parent[w] == -2) {
        parent[w] = v;
        kids[v].push_back(w);
        queue.push_back(w);
      }
  }
  if (seen != n) throw Error("latent tree: the edges do not connect all " + std::to_string(n) + " vertices");
  auto replace_child = [&](int p, int from, int to) { std::replace(kids[p].begin(), kids[p].end(), from, to); };
  // Internal parts become leaves under a new latent vertex in their place.
  for (int o = 1; o < obs; ++o) {
    if (kids[o].empty()) continue;
    const int h = static_cast<int>(kids.size());
    kids.push_back(kids[o]);
    kids[h].push_back(o);
    kids[o].clear();
    replace_child(parent[o], o, h);
    parent.push_back(parent[o]);
    for (int c : kids[h]) parent[c] = h;
  }
  // Splice out latent vertices with one child, drop latent leaves.
  for (bool changed = true; changed;) {
    changed = false;
    for (int v = 0; v < static_cast<int>(kids.size()); ++v)
      for (size_t i = 0; i < kids[v].size(); ++i) {
        const int c = kids[v][i];
        if (c < obs) continue;
        if (kids[c].empty()) {
          kids[v].erase(kids[v].begin() + static_cast<long>(i));
          changed = true;
          break;
        }
        if (kids[c].size() == 1) {
          kids[v][i] = kids[c][0];
          kids[c].clear();
          changed = true;
        }
      }
  }
  // The centroid's single latent child is contracted into it.
  while (kids[0].size() == 1 && kids[0][0] >= obs) {
    const int c = kids[0][0];
    kids[0] = kids[c];
    kids[c].clear();
  }
  // Binarise: join the closest pair of children until two remain.
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    while (kids[v].size() > 2) {
      double best = std::numeric_limits<double>::infinity();
      size_t bi = 0, bj = 1;
      for (size_t i = 0; i < kids[v].size(); ++i)
        for (size_t j = i + 1; j < kids[v].size(); ++j) {
          const double d = average_part_distance(leaves_of(kids, kids[v][i], obs), leaves_of(kids, kids[v][j], obs), distance);
          if (d < best) best = d, bi = i, bj = j;
        }
      const int h = static_cast<int>(kids.size());
      kids.push_back({kids[v][bi], kids[v][bj]});
      kids[v].erase(kids[v].begin() + static_cast<long>(bj));
      kids[v][bi] = h;
    }
    for (int c : kids[v]) stack.push_back(c);
  }
  return renumber(kids, obs, std::move(names));
}

LatentTree random_latent_tree(std::vector<std::string> names, generator::Rng& rng) {
  const int obs = static_cast<int>(names.size());
  if (obs < 3) throw Error("random latent tree: " + std::to_string(obs) + " observable vertices, expected >= 3");
  Kids kids(obs);
  std::vector<int> clusters;
  for (int p = 1; p < obs; ++p) clusters.push_back(p);
  while (clusters.size() > 2) {
    const size_t i = rng.below(clusters.size());
    size_t j = rng.below(clusters.size() - 1);
    if (j >= i) ++j;
    const int h = static_cast<int>(kids.size());
    kids.push_back({clusters[i], clusters[j]});
    clusters[std::min(i, j)] = h;
    clusters.erase(clusters.begin() + static_cast<long>(std::max(i, j)));
  }
  kids[0] = clusters;
  return renumber(kids, obs, std::move(names));
}

std::vector<Eigen::Vector3d> vertex_positions(const LatentTree& tree, const std::vector<Eigen::Vector3d>& observable) {
  std::vector<Eigen::Vector3d> xyz(tree.vertex_count(), Eigen::Vector3d::Zero());
  for (int v = 0; v < tree.observable; ++v) xyz[v] = observable[v];
  for (int v = tree.observable; v < tree.vertex_count(); ++v) {
    const std::vector<int> parts = tree.parts_below(v);
    for (int p : parts) xyz[v] += observable[p];
    xyz[v] /= static_cast<double>(parts.size());
  }
  return xyz;
}

std::vector<std::pair<int, int>> dependency_order(const Eigen::MatrixXd& distance) {
  const int obs = static_cast<int>(distance.rows());
  std::vector<bool> done(obs, false);
  done[0] = true;
  std::vector<std::pair<int, int>> order;
  for (int step = 1; step < obs; ++step) {
    double best = std::numeric_limits<double>::infinity();
    int part = -1, dep = 0;
    for (int p = 1; p < obs; ++p) {
      if (done[p]) continue;
      for (int q = 0; q < obs; ++q)
        if (done[q] && distance(p, q) < best) best = distance(p, q), part = p, dep = q;
    }
    done[part] = true;
    order.emplace_back(part, dep);
  }
  return order;
}

}  // namespace handforge::estimator
