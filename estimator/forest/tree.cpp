#include "estimator/forest/tree.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace handforge::estimator {

uint32_t Tree::add_payload(std::span<const float> values) {
  payload_data.insert(payload_data.end(), values.begin(), values.end());
  payload_offsets.push_back(payload_data.size());
  return static_cast<uint32_t>(payload_offsets.size() - 2);
}

Tree::Shape Tree::shape() const {
  Shape s;
  s.nodes = static_cast<uint32_t>(nodes.size());
  if (nodes.empty()) return s;
  std::vector<uint32_t> depth(nodes.size(), 0);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const TreeNode& n = nodes[i];
    s.max_depth = std::max(s.max_depth, depth[i]);
    if (n.kind == NodeKind::kLeaf) {
      ++s.leaves;
      continue;
    }
    if (n.kind == NodeKind::kFork) ++s.forks;
    depth[n.left] = depth[i] + 1;
    depth[n.right] = depth[i] + 1;
  }
  return s;
}

void Tree::validate(const std::string& what) const {
  if (nodes.empty()) throw Error(what + ": tree has no nodes");
  if (payload_offsets.empty() || payload_offsets.front() != 0 || payload_offsets.back() != payload_data.size())
    throw Error(what + ": payload offsets do not cover the payload data (" + std::to_string(payload_data.size()) +
                " floats)");
  for (size_t p = 1; p < payload_offsets.size(); ++p)
    if (payload_offsets[p] < payload_offsets[p - 1])
      throw Error(what + ": payload offset " + std::to_string(p) + " decreases");
  const size_t count = nodes.size();
  for (size_t i = 0; i < count; ++i) {
    const TreeNode& n = nodes[i];
    const std::string where = what + ": node " + std::to_string(i);
    if (n.kind != NodeKind::kSplit && n.kind != NodeKind::kLeaf && n.kind != NodeKind::kFork)
      throw Error(where + ": kind " + std::to_string(static_cast<int>(n.kind)) + ", expected 0..2");
    if (n.kind != NodeKind::kLeaf) {
      // Children strictly after the parent: traversal always moves forward and terminates.
      if (n.left <= i || n.left >= count || n.right <= i || n.right >= count)
        throw Error(where + ": children " + std::to_string(n.left) + ", " + std::to_string(n.right) +
                    " outside (" + std::to_string(i) + ", " + std::to_string(count) + ")");
    }
    if (n.kind == NodeKind::kLeaf && n.payload == kNoPayload) throw Error(where + ": leaf without payload");
    if (n.payload != kNoPayload && n.payload >= payload_count())
      throw Error(where + ": payload " + std::to_string(n.payload) + " of " + std::to_string(payload_count()));
    if (n.kind == NodeKind::kSplit && !(std::isfinite(n.threshold) && std::isfinite(n.feature.u1_m) &&
                                        std::isfinite(n.feature.v1_m) && std::isfinite(n.feature.u2_m) &&
                                        std::isfinite(n.feature.v2_m)))
      throw Error(where + ": non-finite feature or threshold");
  }
}

Tree Tree::depth_first() const {
  Tree out;
  out.payload_offsets = payload_offsets;
  out.payload_data = payload_data;
  if (nodes.empty()) return out;
  out.nodes.reserve(nodes.size());
  // (old index, new index of the parent's child slot to patch: 0 = none, 1 = left, 2 = right)
  struct Item {
    uint32_t old;
    uint32_t parent;
    int side;
  };
  std::vector<Item> stack{{0, 0, 0}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const uint32_t id = static_cast<uint32_t>(out.nodes.size());
    out.nodes.push_back(nodes[it.old]);
    if (it.side == 1) out.nodes[it.parent].left = id;
    if (it.side == 2) out.nodes[it.parent].right = id;
    const TreeNode& n = nodes[it.old];
    if (n.kind != NodeKind::kLeaf) {
      stack.push_back({n.right, id, 2});
      stack.push_back({n.left, id, 1});
    }
  }
  return out;
}

}  // namespace handforge::estimator
