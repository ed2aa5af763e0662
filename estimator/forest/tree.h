#pragma once
// A decision tree stored as one flat node array (docs/design.md §8): node 0 is the root, children are
// indices into the same array, so a tree is two contiguous vectors that are written to and read
// from a model file as they are, and traversal touches no pointers.
//
// Node kinds:
//   kSplit — routes a sample to `right` when feature_response > threshold (eq. 3.6 h(x) = 1), else
//            to `left`;
//   kLeaf  — holds a payload (a block of floats whose layout the leaf model defines: a class
//            histogram, offset modes, a GMM, ...);
//   kFork  — both `left` and `right` are followed (the division node of the latent regression
//            tree, thesis Fig. 6.8 / Algorithm 7); its payload holds the offsets of the two
//            sub-region centres, from which LatentRegressionForest continues each branch.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "estimator/forest/depth_feature.h"

namespace handforge::estimator {

enum class NodeKind : uint8_t { kSplit = 0, kLeaf = 1, kFork = 2 };

inline constexpr uint32_t kNoPayload = 0xffffffffu;

struct TreeNode {
  DepthFeature feature;           // kSplit only
  float threshold = 0;            // kSplit only, m
  uint32_t left = 0, right = 0;   // kSplit / kFork: child node indices (> this node's index)
  uint32_t payload = kNoPayload;  // kLeaf (always) / kFork (optional): index into the payload table
  NodeKind kind = NodeKind::kLeaf;
  bool operator==(const TreeNode&) const = default;
};

class Tree {
 public:
  std::vector<TreeNode> nodes;
  // Payload p is payload_data[payload_offsets[p] .. payload_offsets[p + 1]); offsets has
  // payload count + 1 entries, starting at 0.
  std::vector<uint64_t> payload_offsets{0};
  std::vector<float> payload_data;

  size_t payload_count() const { return payload_offsets.size() - 1; }
  std::span<const float> payload(uint32_t p) const {
    return {payload_data.data() + payload_offsets[p], payload_data.data() + payload_offsets[p + 1]};
  }
  uint32_t add_payload(std::span<const float> values);

  // Leaf reached by a sample in a tree without forks (the common, hot path). Image: DepthMatView
  // or DepthCrop.
  template <class Image>
  const TreeNode& leaf(const Image& image, const FeaturePoint& p) const {
    const TreeNode* n = nodes.data();
    while (n->kind == NodeKind::kSplit)
      n = &nodes[feature_response(image, n->feature, p) > n->threshold ? n->right : n->left];
    return *n;
  }

  struct Shape {
    uint32_t nodes = 0, leaves = 0, forks = 0, max_depth = 0;
  };
  Shape shape() const;
  // The same tree with its nodes renumbered depth-first (pre-order, left branch first): a path that
  // goes left reads consecutive nodes, so a traversal of a large tree misses the cache about half
  // as often as in the breadth-first order trees are grown in. Payloads are kept as they are.
  Tree depth_first() const;
  // Throws Error naming `what` when a child index does not point forward inside the array, a
  // payload index is out of range, a leaf has no payload, or offsets are not increasing: a model
  // file is checked with this before any traversal can run off the array.
  void validate(const std::string& what) const;
};

}  // namespace handforge::estimator
