#pragma once
// Chow-Liu neighbour joining (CLNJ, Choi et al. 2011, "Learning latent tree graphical models";
// thesis §6.4.1.1): learns an unrooted latent tree over observed variables from a distance matrix
// that is (close to) additive along the unknown tree's paths.
//   1. The Chow-Liu tree: the minimum spanning tree of the observed nodes under `distance`.
//   2. For each internal node i of that tree, its closed neighbourhood in the current tree is
//      replaced by the latent tree neighbour joining (Saitou & Nei 1987) learns over it; a new
//      latent node h joining a and b gets d(h, x) = (d(a, x) + d(b, x) - d(a, b)) / 2 to every node
//      x, so later neighbourhoods that contain it have their distances.
//   3. A latent node whose branch to a neighbour is shorter than `merge_tolerance` is that
//      neighbour (an observed node) or the same latent node: it is contracted, which is how
//      observed nodes end up internal (Choi's "no redundant latent nodes").
// Information distances (eq. 6.1, d = -log |rho|) are exactly additive on Gaussian latent trees;
// the thesis' Euclidean and geodesic distances (eq. 6.2) only roughly, which is why its trees are
// binary with every part a leaf (latent_tree.h makes that shape exact).
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimator/lrf/latent_tree.h"

namespace handforge::estimator {

// Edges of the minimum spanning tree (Prim from node 0; ties to the lower index).
std::vector<std::pair<int, int>> chow_liu_tree(const Eigen::MatrixXd& distance);

// distance: n x n, symmetric, finite, >= 0. Throws Error otherwise.
UnrootedTree chow_liu_neighbour_joining(const Eigen::MatrixXd& distance, double merge_tolerance);

// Information distance matrix (eq. 6.1) of samples (rows = samples, columns = variables).
Eigen::MatrixXd information_distances(const Eigen::MatrixXd& samples);

}  // namespace handforge::estimator
