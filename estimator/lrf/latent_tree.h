#pragma once
// The latent tree model (LTM) of the hand, thesis §6.4.1: a rooted binary tree G = (O u U, E) whose
// observable vertices O are the hand centroid (vertex 0, the root: the search starts from the
// segmented point cloud's centre of mass, §6.4.1.1) and the P skeletal parts (vertices 1..P, the
// leaves), and whose latent vertices U (P + 1 ..) each stand for the parts below them — a latent
// vertex's position is the mean of those parts' positions. Each internal vertex is one stage of
// the latent regression tree (§6.5.1): the search divides there into its two children.
//
// Learnt topologies come from Chow-Liu neighbour joining (clnj.h) as an unrooted tree; from_unrooted()
// roots it at the centroid and makes it the binary coarse-to-fine shape LRF needs (see there).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "generator/sampling/random.h"

namespace handforge::estimator {

struct LatentTree {
  int observable = 0;                           // P + 1: the centroid and the parts
  std::vector<int> parent;                      // per vertex, -1 for the root (vertex 0)
  std::vector<std::array<int, 2>> children;     // {-1, -1} for a part (leaf)
  std::vector<std::string> names;               // observable vertices' names; latent ones "L<i>"

  int vertex_count() const { return static_cast<int>(parent.size()); }
  int parts() const { return observable - 1; }
  bool is_leaf(int v) const { return children[v][0] < 0; }
  // Parts (1..P) in the subtree of v, ascending.
  std::vector<int> parts_below(int v) const;
  // Division stages on the longest root-to-part path (= internal vertices on it): the number of
  // disjoint training subsets of Algorithm 6.
  int stages() const;
  // Stage of vertex v: 0 for the root, parent's + 1 below.
  int stage(int v) const;
  // Throws Error naming `what` unless: vertex 0 is the root, every vertex but the root has its
  // parent, every internal vertex has two children, the leaves are exactly the parts 1..P, and
  // the parent / children tables agree.
  void validate(const std::string& what) const;
  bool operator==(const LatentTree&) const = default;
};

// An unrooted tree over observable nodes 0..observable-1 and latent nodes observable.. (CLNJ output).
struct UnrootedTree {
  int observable = 0;
  int vertex_count = 0;
  std::vector<std::pair<int, int>> edges;  // vertex_count - 1 edges
};

// Roots `tree` at the centroid (observable 0) and makes it binary with the parts as leaves:
//   - a part that CLNJ left internal (an observable node with neighbours below it) is replaced by a
//     latent vertex with the part as one leaf child;
//   - the root's single latent child (the centroid is usually a leaf of CLNJ's tree) and any latent
//     vertex with one child are contracted;
//   - a vertex with more than two children gets them joined pairwise, closest pair first by the
//     average distance between their parts (`distance`, observable x observable), which is what
//     neighbour joining would do with a tie.
// Latent vertices are numbered breadth-first from the root.
LatentTree from_unrooted(const UnrootedTree& tree, const Eigen::MatrixXd& distance, std::vector<std::string> names);

// A random binary LTM over the P parts (thesis §6.6.1's random topologies): clusters of parts are
// merged two at a time, uniformly at random, until the root's two children remain.
LatentTree random_latent_tree(std::vector<std::string> names, generator::Rng& rng);

// Vertex positions of one frame (vertex_count of them) from the observable ones (centroid, parts):
// a latent vertex sits at the mean of its parts.
std::vector<Eigen::Vector3d> vertex_positions(const LatentTree& tree, const std::vector<Eigen::Vector3d>& observable);

// Order in which the parts are resolved at test time (§6.5.2): each part with its "dependent
// vertex", the observable vertex nearest to it in `distance` among the centroid and the parts
// resolved before it, taken greedily from the centroid outwards (Prim's order), so a part's
// dependent position is always known when the part is resolved.
std::vector<std::pair<int, int>> dependency_order(const Eigen::MatrixXd& distance);

}  // namespace handforge::estimator
