#include "estimator/model_file/forest_codec.h"

#include <string>

namespace handforge::estimator {

void write_forest(BinaryWriter& w, const Forest& forest) {
  w.u32(static_cast<uint32_t>(forest.trees.size()));
  for (const Tree& t : forest.trees) {
    w.u64(t.nodes.size());
    for (const TreeNode& n : t.nodes) {
      w.u8(static_cast<uint8_t>(n.kind));
      w.f32(n.feature.u1_m);
      w.f32(n.feature.v1_m);
      w.f32(n.feature.u2_m);
      w.f32(n.feature.v2_m);
      w.f32(n.threshold);
      w.u32(n.left);
      w.u32(n.right);
      w.u32(n.payload);
    }
    w.u64(t.payload_count());
    for (uint64_t o : t.payload_offsets) w.u64(o);
    w.f32s(t.payload_data);
  }
}

Forest read_forest(BinaryReader& r, size_t payload_floats) {
  Forest forest;
  const uint32_t trees = static_cast<uint32_t>(r.in_range(r.u32("tree count"), 1, 1024, "tree count"));
  forest.trees.resize(trees);
  for (uint32_t t = 0; t < trees; ++t) {
    Tree& tree = forest.trees[t];
    const uint64_t nodes = r.counted(r.u64("node count"), 33, "node count");
    tree.nodes.resize(nodes);
    for (TreeNode& n : tree.nodes) {
      n.kind = static_cast<NodeKind>(r.u8("node kind"));
      n.feature.u1_m = r.f32("feature");
      n.feature.v1_m = r.f32("feature");
      n.feature.u2_m = r.f32("feature");
      n.feature.v2_m = r.f32("feature");
      n.threshold = r.f32("threshold");
      n.left = r.u32("left child");
      n.right = r.u32("right child");
      n.payload = r.u32("payload index");
    }
    const uint64_t payloads = r.counted(r.u64("payload count"), 8, "payload count");
    tree.payload_offsets.resize(payloads + 1);
    for (uint64_t& o : tree.payload_offsets) o = r.u64("payload offset");
    tree.payload_data = r.f32s("payload data");
    const std::string what = r.what() + ": tree " + std::to_string(t);
    tree.validate(what);
    if (payload_floats)
      for (size_t p = 0; p < tree.payload_count(); ++p)
        if (tree.payload(static_cast<uint32_t>(p)).size() != payload_floats)
          throw Error(what + ": payload " + std::to_string(p) + " holds " +
                      std::to_string(tree.payload(static_cast<uint32_t>(p)).size()) + " floats, expected " +
                      std::to_string(payload_floats));
  }
  return forest;
}

}  // namespace handforge::estimator
