#include "render/hand/bone_mapping.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <functional>
#include <set>
#include <unordered_map>

#include "core/error.h"

namespace handforge::render {
namespace {

// ---- names -----------------------------------------------------------------------------------

// Splits a node name into lower-case tokens at separators, camelCase humps and letter/digit
// boundaries: "mixamorig:RightHandIndex1" -> right hand index 1, "f_index.01.R" -> f index 01 r.
std::vector<std::string> tokens_of(const std::string& full) {
  const auto colon = full.rfind(':');
  const std::string s = colon == std::string::npos ? full : full.substr(colon + 1);
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = s[i];
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const unsigned char p = s[i - 1];
      const bool digit_edge = std::isdigit(p) != std::isdigit(c);
      const bool hump = std::islower(p) && std::isupper(c);
      // "XRHand": split before the last capital of a capital run followed by a lower-case letter.
      const bool run_end = std::isupper(p) && std::isupper(c) && i + 1 < s.size() &&
                           std::islower(static_cast<unsigned char>(s[i + 1]));
      if (digit_edge || hump || run_end) flush();
    }
    cur.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return out;
}

bool is_number(const std::string& t) { return !t.empty() && std::isdigit((unsigned char)t[0]); }

int finger_of_token(const std::string& t) {
  static const std::unordered_map<std::string, int> k = {
      {"thumb", kThumb},   {"pollex", kThumb},  {"index", kIndex},   {"pointer", kIndex},
      {"forefinger", kIndex}, {"middle", kMiddle}, {"ring", kRing},  {"pinky", kLittle},
      {"pinkie", kLittle}, {"little", kLittle}, {"small", kLittle}, {"baby", kLittle}};
  const auto it = k.find(t);
  return it == k.end() ? -1 : it->second;
}

std::optional<Side> side_of_token(const std::string& t) {
  if (t == "l" || t == "left" || t == "lt") return Side::kLeft;
  if (t == "r" || t == "right" || t == "rt") return Side::kRight;
  return std::nullopt;
}

bool contains(const std::vector<std::string>& v, const char* t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

struct Parsed {
  std::optional<Side> side;
  int finger = -1;        // canonical finger, or -1
  int k = -1;             // joint index in the finger (0 root .. 3 tip), or -1
  bool metacarpal = false;  // a long finger's metacarpal (palm) bone
  int wrist_rank = 0;     // 2 "wrist", 1 a bare "hand" node, 0 not a wrist name
  int libhand_finger = 0, libhand_joint = 0;  // finger{N}joint{K}, resolved after the wrist
  std::string convention;
};

// Joint index from a slot word, or -1 (-2 for a long finger's metacarpal).
int slot_of_word(const std::string& t, bool thumb) {
  if (t == "tip" || t == "end" || t == "nub" || t == "null" || t == "top" || t == "effector")
    return 3;
  if (t == "metacarpal" || t == "meta" || t == "cmc") return thumb ? 0 : -2;
  if (t == "mcp" || t == "proximal" || t == "prox") return thumb ? 1 : 0;
  if (t == "pip" || t == "intermediate" || t == "inter" || t == "medial") return 1;
  if (t == "dip" || t == "distal" || t == "dist") return 2;
  if (t == "ip") return thumb ? 2 : -1;
  return -1;
}

std::string convention_of(const std::string& name, const std::vector<std::string>& tok) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
  if (contains(tok, "phalanx") || (contains(tok, "xr") && contains(tok, "joint")) ||
      lower.find("-finger-") != std::string::npos || lower.rfind("thumb-", 0) == 0)
    return "OpenXR";
  if (lower.find("mixamorig") != std::string::npos) return "Mixamo";
  if (tok.size() >= 3 && side_of_token(tok[0]) && tok[1] == "hand" && finger_of_token(tok[2]) >= 0)
    return "Mixamo";
  if (contains(tok, "f") || contains(tok, "def") || contains(tok, "org") ||
      (lower.find(".0") != std::string::npos &&
       (lower.ends_with(".l") || lower.ends_with(".r"))))
    return "rigify";
  if (tok.size() == 2 && finger_of_token(tok[0]) >= 0 && is_number(tok[1]) &&
      lower == tok[0] + tok[1])
    return "MANO";
  return "generic";
}

// Words that may accompany "hand" in the name of a wrist node.
bool is_decoration(const std::string& t) {
  static const std::set<std::string> k = {"def", "org", "b", "bn", "bone", "jnt", "joint", "j",
                                          "mixamorig", "bip", "rig", "sk", "ctrl", "deform"};
  return k.count(t) > 0 || side_of_token(t).has_value() || is_number(t);
}

Parsed parse_name(const std::string& name) {
  Parsed p;
  const auto tok = tokens_of(name);
  for (const auto& t : tok)
    if (auto s = side_of_token(t)) p.side = s;
  // LibHand: finger N joint K.
  for (size_t i = 0; i + 3 < tok.size(); ++i)
    // At most two digits each: a longer number is no LibHand index (and would overflow std::stoi).
    if (tok[i] == "finger" && is_number(tok[i + 1]) && tok[i + 1].size() <= 2 && tok[i + 2] == "joint" &&
        is_number(tok[i + 3]) && tok[i + 3].size() <= 2) {
      const int n = std::stoi(tok[i + 1]), k = std::stoi(tok[i + 3]);
      if (n >= 1 && n <= 5 && k >= 1 && k <= 4) {
        p.libhand_finger = n;
        p.libhand_joint = k;
        p.convention = "LibHand";
      }
      return p;
    }
  int finger = -1;
  size_t finger_at = 0;
  for (size_t i = 0; i < tok.size() && finger < 0; ++i)
    if ((finger = finger_of_token(tok[i])) >= 0) finger_at = i;
  if (finger < 0) {
    // 3ds Max Biped: "Finger0" thumb .. "Finger4", second digit = joint, "Nub" = tip.
    for (size_t i = 0; i + 1 < tok.size(); ++i)
      if (tok[i] == "finger" && is_number(tok[i + 1]) && tok[i + 1].size() <= 2 &&
          tok[i + 1][0] <= '4') {
        p.finger = tok[i + 1][0] - '0';
        p.k = tok[i + 1].size() == 2 ? tok[i + 1][1] - '0' : 0;
        if (i + 2 < tok.size() && tok[i + 2] == "nub") p.k = 3;
        if (p.k > 3) p.finger = p.k = -1;
        p.convention = "Biped";
        return p;
      }
    if (contains(tok, "wrist")) {
      p.wrist_rank = 2;
    } else if (contains(tok, "hand") &&
               std::all_of(tok.begin(), tok.end(),
                           [](const std::string& t) { return t == "hand" || is_decoration(t); })) {
      p.wrist_rank = 1;
    }
    if (p.wrist_rank) p.convention = convention_of(name, tok);
    return p;
  }
  const bool thumb = finger == kThumb;
  int k = -1;
  bool word = false;
  for (size_t i = finger_at + 1; i < tok.size(); ++i) {
    const int s = slot_of_word(tok[i], thumb);
    if (s == -1) continue;
    word = true;
    if (s == -2) p.metacarpal = true;
    else k = std::max(k, s);  // "distal ... end" -> the end
    if (s == 3) break;
  }
  if (!word) {
    for (size_t i = finger_at + 1; i < tok.size(); ++i)
      if (is_number(tok[i]) && tok[i].size() <= 2) {
        const int n = std::stoi(tok[i]);
        if (n == 0) p.metacarpal = !thumb;
        else if (n <= 4) k = n - 1;
      }
  }
  if (p.metacarpal) k = -1;
  if (k >= 0) {
    p.finger = finger;
    p.k = k;
  }
  p.convention = convention_of(name, tok);
  return p;
}

// ---- hierarchy -------------------------------------------------------------------------------

struct Tree {
  std::vector<int> parent, depth;
  std::vector<std::vector<int>> children;
  bool is_ancestor(int a, int n) const {  // a is n or above it
    for (; n >= 0; n = parent[n])
      if (n == a) return true;
    return false;
  }
};

Tree tree_of(const std::vector<RigNode>& nodes) {
  std::unordered_map<std::string, int> index;
  for (int i = 0; i < (int)nodes.size(); ++i)
    if (!index.emplace(nodes[i].name, i).second)
      throw Error("rig: duplicate node name '" + nodes[i].name + "'");
  Tree t;
  t.parent.assign(nodes.size(), -1);
  t.children.resize(nodes.size());
  for (int i = 0; i < (int)nodes.size(); ++i) {
    if (nodes[i].parent.empty()) continue;
    const auto it = index.find(nodes[i].parent);
    if (it == index.end())
      throw Error("rig: node '" + nodes[i].name + "' has unknown parent '" + nodes[i].parent + "'");
    t.parent[i] = it->second;
    t.children[it->second].push_back(i);
  }
  t.depth.assign(nodes.size(), -1);
  std::function<int(int, int)> depth_of = [&](int n, int guard) -> int {
    if (guard > (int)nodes.size()) throw Error("rig: cycle in the node hierarchy at '" +
                                               nodes[n].name + "'");
    if (t.depth[n] >= 0) return t.depth[n];
    return t.depth[n] = t.parent[n] < 0 ? 0 : depth_of(t.parent[n], guard + 1) + 1;
  };
  for (int i = 0; i < (int)nodes.size(); ++i) depth_of(i, 0);
  return t;
}

int common_ancestor(const Tree& t, const std::vector<int>& ns) {
  if (ns.empty()) return -1;
  int a = ns[0];
  for (int n : ns)
    while (a >= 0 && !t.is_ancestor(a, n)) a = t.parent[a];
  return a;
}

// The state map_bones() builds up, one step per method in the order of bone_mapping.h: the bone
// map, names, the wrist, LibHand numbering, gaps from the hierarchy, whole fingers from chains.
class BoneMapper {
 public:
  BoneMapper(const std::vector<RigNode>& nodes, std::optional<Side> side)
      : nodes_(nodes), tree_(tree_of(nodes)), n_nodes_(static_cast<int>(nodes.size())),
        used_(n_nodes_, false), requested_side_(side) {}

  // 1. The explicit bone map.
  void take_bone_map(const std::map<std::string, std::string>& bone_map) {
    for (const auto& [joint_key, node_name] : bone_map) {
      const int j = joint_from_name(joint_key);
      if (j < 0) {
        std::string names;
        for (int k = 0; k < kJointCount; ++k) names += (k ? ", " : "") + std::string(joint_name(k));
        throw Error("bone map: unknown canonical joint '" + joint_key + "' (expected one of " +
                    names + ")");
      }
      const auto it = std::find_if(nodes_.begin(), nodes_.end(),
                                   [&, &name = node_name](const RigNode& n) { return n.name == name; });
      if (it == nodes_.end())
        throw Error("bone map: '" + joint_key + "' names bone '" + node_name +
                    "', which is not in the rig");
      assign(j, static_cast<int>(it - nodes_.begin()), MappingSource::kBoneMap);
    }
  }

  // 2. Names. The side of a two-handed rig: the requested one, else the right hand.
  void parse_names() {
    parsed_.resize(n_nodes_);
    for (int i = 0; i < n_nodes_; ++i) {
      parsed_[i] = parse_name(nodes_[i].name);
      const Parsed& p = parsed_[i];
      const bool hand_node = p.finger >= 0 || p.wrist_rank > 0 || p.libhand_finger > 0;
      if (hand_node && p.side) (*p.side == Side::kLeft ? any_left_ : any_right_) = true;
    }
    want_ = requested_side_ ? *requested_side_ : (any_right_ || !any_left_ ? Side::kRight : Side::kLeft);
  }

  void take_finger_names() {
    for (int j = 1; j < kJointCount; ++j)
      pick(j, [&](int i) {
        return parsed_[i].finger == joint_finger(j) && parsed_[i].k == joint_index_in_finger(j);
      });
  }

  // 3. The wrist: a "wrist" name, else a bare "hand" node above the fingers, else the common
  // ancestor of everything named as a finger. A named wrist may also be a sibling of the fingers
  // (a child of their common ancestor): OpenXR / WebXR hand-tracking exports parent every joint to
  // the armature, so the common ancestor is the armature, not the wrist.
  void find_wrist() {
    std::vector<int> finger_nodes;
    for (int i = 0; i < n_nodes_; ++i)
      if (side_ok(i) && (parsed_[i].finger >= 0 || parsed_[i].libhand_finger > 0 ||
                         parsed_[i].metacarpal))
        finger_nodes.push_back(i);
    for (int j = 1; j < kJointCount; ++j)
      if (m_.node[j] >= 0) finger_nodes.push_back(m_.node[j]);
    const int finger_ancestor = common_ancestor(tree_, finger_nodes);
    for (int rank = 2; rank >= 1; --rank)
      pick(kWrist, [&](int i) {
        return parsed_[i].wrist_rank == rank &&
               (finger_ancestor < 0 || tree_.is_ancestor(i, finger_ancestor) ||
                tree_.parent[i] == finger_ancestor);
      });
    if (m_.node[kWrist] < 0 && finger_ancestor >= 0 && !used_[finger_ancestor] &&
        finger_nodes.size() >= 2)
      assign(kWrist, finger_ancestor, MappingSource::kHierarchy);
    if (m_.node[kWrist] < 0) take_wrist_above_five_chains();
  }

  // 4. LibHand numbering: the end (finger1 or finger5) whose joint1 lies nearer the wrist is the
  // thumb; without positions, finger5 (the LibHand model's own numbering).
  void take_libhand_numbering() {
    std::array<int, 6> joint1{-1, -1, -1, -1, -1, -1};
    bool any = false;
    for (int i = 0; i < n_nodes_; ++i)
      if (side_ok(i) && parsed_[i].libhand_finger > 0) {
        any = true;
        if (parsed_[i].libhand_joint == 1) joint1[parsed_[i].libhand_finger] = i;
      }
    if (!any) return;
    bool five_is_thumb = true;
    if (m_.node[kWrist] >= 0 && joint1[1] >= 0 && joint1[5] >= 0) {
      const Eigen::Vector3d w = nodes_[m_.node[kWrist]].position;
      five_is_thumb = (nodes_[joint1[5]].position - w).norm() <=
                      (nodes_[joint1[1]].position - w).norm();
    }
    for (int j = 1; j < kJointCount; ++j)
      pick(j, [&](int i) {
        const Parsed& p = parsed_[i];
        if (p.libhand_finger == 0) return false;
        const int f = five_is_thumb ? 5 - p.libhand_finger : p.libhand_finger - 1;
        return f == joint_finger(j) && p.libhand_joint - 1 == joint_index_in_finger(j);
      });
  }

  // 5. Gaps inside a finger from the hierarchy.
  void fill_finger_gaps() {
    for (int f = 0; f < kFingerCount; ++f) {
      const int root = finger_root_joint(f);
      fill_between_mapped(root);
      fill_missing_root(root);
      fill_missing_tip(root);
    }
  }

  // 6. Whole fingers from the chains below the wrist.
  void take_whole_chains() {
    const std::vector<int> missing = missing_fingers();
    if (missing.empty() || m_.node[kWrist] < 0) return;
    const int wrist = m_.node[kWrist];
    const std::vector<std::vector<int>> chains = free_chains_below(wrist);
    if (chains.size() != missing.size()) return;
    std::vector<std::vector<int>> j(chains.size());
    for (size_t c = 0; c < chains.size(); ++c) j[c] = joints_of_chain(chains[c]);
    std::vector<int> order(chains.size());
    for (size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
    if (missing.size() == kFingerCount) order = hand_order(j, wrist);
    if (missing.size() == 1 || missing.size() == kFingerCount)
      for (size_t c = 0; c < missing.size(); ++c) {
        const auto& js = j[order[c]];
        for (size_t k = 0; k < js.size(); ++k)
          assign(finger_root_joint(missing[c]) + static_cast<int>(k), js[k],
                 MappingSource::kHierarchy);
      }
  }

  // Report: the most common naming convention, and the side the mapped names state.
  BoneMapping result() {
    m_.convention = "none";
    int votes = 0;
    for (const auto& [c, v] : convention_votes_)
      if (v > votes) m_.convention = c, votes = v;
    for (int jn = 0; jn < kJointCount; ++jn)
      if (m_.node[jn] >= 0 && parsed_[m_.node[jn]].side) m_.side_from_names = parsed_[m_.node[jn]].side;
    if (!m_.side_from_names && (any_left_ || any_right_)) m_.side_from_names = want_;
    return m_;
  }

 private:
  void assign(int joint, int node, MappingSource source) {
    m_.node[joint] = node;
    m_.source[joint] = source;
    used_[node] = true;
  }

  bool side_ok(int i) const { return !parsed_[i].side || *parsed_[i].side == want_; }

  // Preference among nodes claiming the same joint: skin bones, then shallower, then shorter names.
  bool better(int a, int b) const {
    if (nodes_[a].skin_bone != nodes_[b].skin_bone) return nodes_[a].skin_bone;
    if (tree_.depth[a] != tree_.depth[b]) return tree_.depth[a] < tree_.depth[b];
    if (nodes_[a].name.size() != nodes_[b].name.size())
      return nodes_[a].name.size() < nodes_[b].name.size();
    return nodes_[a].name < nodes_[b].name;
  }

  // Maps an unmapped `joint` by name to the best free node of the wanted side that `claims` it.
  void pick(int joint, const std::function<bool(int)>& claims) {
    if (m_.node[joint] >= 0) return;
    int best = -1;
    for (int i = 0; i < n_nodes_; ++i)
      if (!used_[i] && side_ok(i) && claims(i) && (best < 0 || better(i, best))) best = i;
    if (best >= 0) {
      assign(joint, best, MappingSource::kName);
      ++convention_votes_[parsed_[best].convention];
    }
  }

  // No finger names either: the deepest node with exactly five chains of >= 3 nodes below it.
  void take_wrist_above_five_chains() {
    std::vector<int> chains_below(n_nodes_, 0);
    for (int leaf = 0; leaf < n_nodes_; ++leaf) {
      if (!tree_.children[leaf].empty() || !side_ok(leaf)) continue;
      for (int a = tree_.parent[leaf]; a >= 0; a = tree_.parent[a])
        if (tree_.depth[leaf] - tree_.depth[a] >= 3) ++chains_below[a];
    }
    int best = -1;
    for (int i = 0; i < n_nodes_; ++i)
      if (chains_below[i] == kFingerCount && !used_[i] &&
          (best < 0 || tree_.depth[i] > tree_.depth[best]))
        best = i;
    if (best >= 0) assign(kWrist, best, MappingSource::kHierarchy);
  }

  bool named_elsewhere(int i) const {
    return used_[i] || parsed_[i].finger >= 0 || parsed_[i].metacarpal ||
           parsed_[i].wrist_rank > 0 || parsed_[i].libhand_finger > 0;
  }

  // Between two mapped joints: the nodes on the path between them, when their count fits.
  void fill_between_mapped(int root) {
    for (int a = 0; a < 4; ++a) {
      if (m_.node[root + a] < 0) continue;
      for (int b = a + 2; b < 4; ++b) {
        if (m_.node[root + b] < 0) continue;
        bool gap = true;
        for (int k = a + 1; k < b; ++k) gap = gap && m_.node[root + k] < 0;
        if (!gap) break;
        std::vector<int> between;
        int n = tree_.parent[m_.node[root + b]];
        for (; n >= 0 && n != m_.node[root + a]; n = tree_.parent[n]) between.push_back(n);
        if (n == m_.node[root + a] && (int)between.size() == b - a - 1)
          for (int k = 0; k < b - a - 1; ++k)
            if (!named_elsewhere(between[b - a - 2 - k]))
              assign(root + a + 1 + k, between[b - a - 2 - k], MappingSource::kHierarchy);
        break;
      }
    }
  }

  // Root missing: the nodes between the wrist and the first mapped joint, when their count fits.
  void fill_missing_root(int root) {
    int first = 0;
    while (first < 4 && m_.node[root + first] < 0) ++first;
    if (first == 0 || first == 4 || m_.node[kWrist] < 0) return;
    std::vector<int> above;
    int n = tree_.parent[m_.node[root + first]];
    for (; n >= 0 && n != m_.node[kWrist]; n = tree_.parent[n]) above.push_back(n);
    if (n == m_.node[kWrist] && (int)above.size() == first &&
        std::none_of(above.begin(), above.end(), [&](int i) { return named_elsewhere(i); }))
      for (int k = 0; k < first; ++k)
        assign(root + first - 1 - k, above[k], MappingSource::kHierarchy);
  }

  // Tip missing: the single unnamed child of the last joint.
  void fill_missing_tip(int root) {
    const int last = m_.node[root + 2];
    if (m_.node[root + 3] < 0 && last >= 0 && tree_.children[last].size() == 1 &&
        !named_elsewhere(tree_.children[last][0]))
      assign(root + 3, tree_.children[last][0], MappingSource::kHierarchy);
  }

  // Fingers none of whose joints are mapped.
  std::vector<int> missing_fingers() const {
    std::vector<int> missing;
    for (int f = 0; f < kFingerCount; ++f) {
      bool none = true;
      for (int k = 0; k < 4; ++k) none = none && m_.node[finger_root_joint(f) + k] < 0;
      if (none) missing.push_back(f);
    }
    return missing;
  }

  // Chains of >= 3 free nodes from just below the wrist down to a leaf.
  std::vector<std::vector<int>> free_chains_below(int wrist) const {
    std::vector<std::vector<int>> chains;
    for (int i = 0; i < n_nodes_; ++i) {
      if (!tree_.children[i].empty() || i == wrist || !tree_.is_ancestor(wrist, i)) continue;
      std::vector<int> chain;
      bool free = true;
      for (int n = i; n != wrist; n = tree_.parent[n]) {
        chain.insert(chain.begin(), n);
        free = free && !used_[n];
      }
      if (free && chain.size() >= 3) chains.push_back(chain);
    }
    return chains;
  }

  // Joints of a chain: its last three nodes, or four when the leaf is a bare end node.
  std::vector<int> joints_of_chain(const std::vector<int>& c) const {
    const int count = !nodes_[c.back()].skin_bone && c.size() >= 4 ? 4 : 3;
    return std::vector<int>(c.end() - count, c.end());
  }

  // Five chains (their joints `j`) in finger order: the thumb is the chain whose root lies nearest
  // the wrist, the others follow across the knuckles (the principal axis of their roots) from it.
  std::vector<int> hand_order(const std::vector<std::vector<int>>& j, int wrist) const {
    std::vector<int> order(j.size());
    for (size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
    const Eigen::Vector3d w = nodes_[wrist].position;
    auto root_distance = [&](int c) { return (nodes_[j[c][0]].position - w).norm(); };
    const int thumb = *std::min_element(order.begin(), order.end(), [&](int a, int b) {
      return root_distance(a) < root_distance(b);
    });
    std::vector<int> rest;
    for (int c : order)
      if (c != thumb) rest.push_back(c);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int c : rest) mean += nodes_[j[c][0]].position / 4.0;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int c : rest) {
      const Eigen::Vector3d d = nodes_[j[c][0]].position - mean;
      cov += d * d.transpose();
    }
    Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
    if ((nodes_[j[thumb].back()].position - mean).dot(axis) < 0) axis = -axis;
    std::stable_sort(rest.begin(), rest.end(), [&](int a, int b) {
      return nodes_[j[a][0]].position.dot(axis) > nodes_[j[b][0]].position.dot(axis);
    });
    return {thumb, rest[0], rest[1], rest[2], rest[3]};
  }

  const std::vector<RigNode>& nodes_;
  const Tree tree_;
  const int n_nodes_;
  std::vector<bool> used_;
  std::optional<Side> requested_side_;
  BoneMapping m_;
  std::vector<Parsed> parsed_;
  bool any_left_ = false, any_right_ = false;
  Side want_ = Side::kRight;
  std::map<std::string, int> convention_votes_;
};

}  // namespace

std::string_view mapping_source_name(MappingSource source) {
  switch (source) {
    case MappingSource::kBoneMap: return "bone map";
    case MappingSource::kName: return "name";
    case MappingSource::kHierarchy: return "hierarchy";
    default: return "none";
  }
}

std::vector<int> BoneMapping::unmapped_joints() const {
  std::vector<int> out;
  for (int j = 0; j < kJointCount; ++j)
    if (node[j] < 0) out.push_back(j);
  return out;
}

std::optional<Side> side_from_name(const std::string& name) { return parse_name(name).side; }

BoneMapping map_bones(const std::vector<RigNode>& nodes,
                      const std::map<std::string, std::string>& bone_map,
                      std::optional<Side> side) {
  BoneMapper mapper(nodes, side);
  mapper.take_bone_map(bone_map);
  mapper.parse_names();
  mapper.take_finger_names();
  mapper.find_wrist();
  mapper.take_libhand_numbering();
  mapper.fill_finger_gaps();
  mapper.take_whole_chains();
  return mapper.result();
}

}  // namespace handforge::render
