#include "estimator/lrf/clnj.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.h"

namespace handforge::estimator {

std::vector<std::pair<int, int>> chow_liu_tree(const Eigen::MatrixXd& d) {
  const int n = static_cast<int>(d.rows());
  std::vector<bool> in(n, false);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<int> from(n, -1);
  std::vector<std::pair<int, int>> edges;
  best[0] = 0;
  for (int step = 0; step < n; ++step) {
    int v = -1;
    for (int i = 0; i < n; ++i)
      if (!in[i] && (v < 0 || best[i] < best[v])) v = i;
    in[v] = true;
    if (from[v] >= 0) edges.emplace_back(from[v], v);
    for (int i = 0; i < n; ++i)
      if (!in[i] && d(v, i) < best[i]) best[i] = d(v, i), from[i] = v;
  }
  return edges;
}

namespace {

// The growing tree and the distances between all of its nodes (observed and latent).
struct Workspace {
  std::vector<std::vector<double>> d;
  std::vector<std::set<int>> adjacent;

  int add_node() {
    const int id = static_cast<int>(d.size());
    for (auto& row : d) row.push_back(0);
    d.emplace_back(id + 1, 0.0);
    adjacent.emplace_back();
    return id;
  }
  void link(int a, int b) {
    adjacent[a].insert(b);
    adjacent[b].insert(a);
  }
  void unlink(int a, int b) {
    adjacent[a].erase(b);
    adjacent[b].erase(a);
  }
};

// Neighbour joining over `nodes`: returns the edges of the tree it builds (new latent nodes are
// added to the workspace, with their distances to every node).
std::vector<std::pair<int, int>> neighbour_join(Workspace& w, std::vector<int> nodes) {
  std::vector<std::pair<int, int>> edges;
  while (nodes.size() > 2) {
    const size_t m = nodes.size();
    std::vector<double> r(m, 0.0);
    for (size_t i = 0; i < m; ++i)
      for (size_t j = 0; j < m; ++j) r[i] += w.d[nodes[i]][nodes[j]];
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0, bj = 1;
    for (size_t i = 0; i < m; ++i)
      for (size_t j = i + 1; j < m; ++j) {
        const double q = (static_cast<double>(m) - 2) * w.d[nodes[i]][nodes[j]] - r[i] - r[j];
        if (q < best - 1e-12) best = q, bi = i, bj = j;
      }
    const int a = nodes[bi], b = nodes[bj];
    const int h = w.add_node();
    const double dab = w.d[a][b];
    for (int x = 0; x < h; ++x) {
      const double v = std::max(0.0, 0.5 * (w.d[a][x] + w.d[b][x] - dab));
      w.d[h][x] = w.d[x][h] = v;
    }
    // Branch lengths from the NJ formula (the generic one above is the same for x = a, b only when
    // the neighbourhood has two nodes; this uses all of them).
    const double la = 0.5 * dab + (r[bi] - r[bj]) / (2.0 * (static_cast<double>(m) - 2));
    w.d[h][a] = w.d[a][h] = std::max(0.0, la);
    w.d[h][b] = w.d[b][h] = std::max(0.0, dab - la);
    edges.emplace_back(a, h);
    edges.emplace_back(b, h);
    nodes.erase(nodes.begin() + static_cast<long>(bj));
    nodes[bi] = h;
  }
  edges.emplace_back(nodes[0], nodes[1]);
  return edges;
}

// Contract latent node h into its neighbour x (edges of h move to x).
void contract(Workspace& w, int h, int x) {
  const std::set<int> around = w.adjacent[h];
  for (int y : around) {
    w.unlink(h, y);
    if (y != x) w.link(x, y);
  }
}

}  // namespace

UnrootedTree chow_liu_neighbour_joining(const Eigen::MatrixXd& distance, double merge_tolerance) {
  const int n = static_cast<int>(distance.rows());
  if (n < 2 || distance.cols() != n) throw Error("CLNJ: distance matrix must be square with >= 2 nodes");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!std::isfinite(distance(i, j)) || distance(i, j) < 0 || std::abs(distance(i, j) - distance(j, i)) > 1e-9)
        throw Error("CLNJ: distance(" + std::to_string(i) + ", " + std::to_string(j) +
                    ") is not a finite, symmetric, non-negative distance");
  Workspace w;
  for (int i = 0; i < n; ++i) w.add_node();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) w.d[i][j] = distance(i, j);
  const auto mst = chow_liu_tree(distance);
  for (const auto& [a, b] : mst) w.link(a, b);
  std::vector<int> internal;
  for (int i = 0; i < n; ++i)
    if (w.adjacent[i].size() > 1) internal.push_back(i);

  for (int i : internal) {
    std::vector<int> nbd{i};
    for (int x : w.adjacent[i]) nbd.push_back(x);
    std::sort(nbd.begin(), nbd.end());
    for (int x : nbd)
      if (x != i) w.unlink(i, x);
    const int first_new = static_cast<int>(w.d.size());
    for (const auto& [a, b] : neighbour_join(w, nbd)) w.link(a, b);
    // Contract the new latent nodes that coincide with a neighbour (observed first, then latent).
    for (int h = first_new; h < static_cast<int>(w.d.size()); ++h) {
      if (w.adjacent[h].empty()) continue;
      // The nearest neighbour within the tolerance, an observed one before any latent one.
      auto better = [&](int x, int than) {
        if (than < 0) return true;
        if ((x < n) != (than < n)) return x < n;
        return w.d[h][x] < w.d[h][than];
      };
      int target = -1;
      for (int x : w.adjacent[h])
        if (w.d[h][x] < merge_tolerance && better(x, target)) target = x;
      if (target >= 0) contract(w, h, target);
    }
  }
  // Compact the ids: observed nodes keep theirs, surviving latent nodes follow.
  std::vector<int> id(w.d.size(), -1);
  int next = n;
  for (int v = 0; v < static_cast<int>(w.d.size()); ++v) id[v] = v < n ? v : (w.adjacent[v].empty() ? -1 : next++);
  UnrootedTree out;
  out.observable = n;
  out.vertex_count = next;
  for (int v = 0; v < static_cast<int>(w.d.size()); ++v)
    for (int x : w.adjacent[v])
      if (v < x) out.edges.emplace_back(id[v], id[x]);
  if (static_cast<int>(out.edges.size()) != out.vertex_count - 1) throw Error("CLNJ: the learnt graph is not a tree");
  return out;
}

Eigen::MatrixXd information_distances(const Eigen::MatrixXd& samples) {
  const Eigen::MatrixXd centred = samples.rowwise() - samples.colwise().mean();
  const Eigen::MatrixXd cov = centred.transpose() * centred / std::max<double>(1, static_cast<double>(samples.rows()) - 1);
  const int n = static_cast<int>(cov.rows());
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double rho = std::abs(cov(i, j)) / std::sqrt(cov(i, i) * cov(j, j));
      d(i, j) = i == j ? 0.0 : -std::log(std::max(rho, 1e-12));
    }
  return d;
}

}  // namespace handforge::estimator
