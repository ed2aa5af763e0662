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
    if (tok[i] == "finger" && is_number(tok[i + 1]) && tok[i + 2] == "joint" &&
        is_number(tok[i + 3])) {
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
  const Tree tree = tree_of(nodes);
  const int n_nodes = static_cast<int>(nodes.size());
  BoneMapping m;
  std::vector<bool> used(n_nodes, false);
  auto assign = [&](int joint, int node, MappingSource source) {
    m.node[joint] = node;
    m.source[joint] = source;
    used[node] = true;
  };

  // 1. The explicit bone map.
  for (const auto& [joint_key, node_name] : bone_map) {
    const int j = joint_from_name(joint_key);
    if (j < 0) {
      std::string names;
      for (int k = 0; k < kJointCount; ++k) names += (k ? ", " : "") + std::string(joint_name(k));
      throw Error("bone map: unknown canonical joint '" + joint_key + "' (expected one of " +
                  names + ")");
    }
    const auto it = std::find_if(nodes.begin(), nodes.end(),
                                 [&](const RigNode& n) { return n.name == node_name; });
    if (it == nodes.end())
      throw Error("bone map: '" + joint_key + "' names bone '" + node_name +
                  "', which is not in the rig");
    assign(j, static_cast<int>(it - nodes.begin()), MappingSource::kBoneMap);
  }

  // 2. Names. The side of a two-handed rig: the requested one, else the right hand.
  std::vector<Parsed> parsed(n_nodes);
  bool any_left = false, any_right = false;
  for (int i = 0; i < n_nodes; ++i) {
    parsed[i] = parse_name(nodes[i].name);
    const Parsed& p = parsed[i];
    const bool hand_node = p.finger >= 0 || p.wrist_rank > 0 || p.libhand_finger > 0;
    if (hand_node && p.side) (*p.side == Side::kLeft ? any_left : any_right) = true;
  }
  const Side want = side ? *side : (any_right || !any_left ? Side::kRight : Side::kLeft);
  auto side_ok = [&](int i) { return !parsed[i].side || *parsed[i].side == want; };
  // Preference among nodes claiming the same joint: skin bones, then shallower, then shorter names.
  auto better = [&](int a, int b) {
    if (nodes[a].skin_bone != nodes[b].skin_bone) return nodes[a].skin_bone;
    if (tree.depth[a] != tree.depth[b]) return tree.depth[a] < tree.depth[b];
    if (nodes[a].name.size() != nodes[b].name.size())
      return nodes[a].name.size() < nodes[b].name.size();
    return nodes[a].name < nodes[b].name;
  };
  std::map<std::string, int> convention_votes;
  auto pick = [&](int joint, const std::function<bool(int)>& claims) {
    if (m.node[joint] >= 0) return;
    int best = -1;
    for (int i = 0; i < n_nodes; ++i)
      if (!used[i] && side_ok(i) && claims(i) && (best < 0 || better(i, best))) best = i;
    if (best >= 0) {
      assign(joint, best, MappingSource::kName);
      ++convention_votes[parsed[best].convention];
    }
  };
  for (int j = 1; j < kJointCount; ++j)
    pick(j, [&](int i) {
      return parsed[i].finger == joint_finger(j) && parsed[i].k == joint_index_in_finger(j);
    });

  // 3. The wrist: a "wrist" name, else a bare "hand" node above the fingers, else the common
  // ancestor of everything named as a finger.
  std::vector<int> finger_nodes;
  for (int i = 0; i < n_nodes; ++i)
    if (side_ok(i) && (parsed[i].finger >= 0 || parsed[i].libhand_finger > 0 ||
                       parsed[i].metacarpal))
      finger_nodes.push_back(i);
  for (int j = 1; j < kJointCount; ++j)
    if (m.node[j] >= 0) finger_nodes.push_back(m.node[j]);
  const int finger_ancestor = common_ancestor(tree, finger_nodes);
  for (int rank = 2; rank >= 1; --rank)
    pick(kWrist, [&](int i) {
      return parsed[i].wrist_rank == rank &&
             (finger_ancestor < 0 || tree.is_ancestor(i, finger_ancestor));
    });
  if (m.node[kWrist] < 0 && finger_ancestor >= 0 && !used[finger_ancestor] &&
      finger_nodes.size() >= 2)
    assign(kWrist, finger_ancestor, MappingSource::kHierarchy);
  if (m.node[kWrist] < 0) {
    // No finger names either: the deepest node with exactly five chains of >= 3 nodes below it.
    std::vector<int> chains_below(n_nodes, 0);
    for (int leaf = 0; leaf < n_nodes; ++leaf) {
      if (!tree.children[leaf].empty() || !side_ok(leaf)) continue;
      for (int a = tree.parent[leaf]; a >= 0; a = tree.parent[a])
        if (tree.depth[leaf] - tree.depth[a] >= 3) ++chains_below[a];
    }
    int best = -1;
    for (int i = 0; i < n_nodes; ++i)
      if (chains_below[i] == kFingerCount && !used[i] &&
          (best < 0 || tree.depth[i] > tree.depth[best]))
        best = i;
    if (best >= 0) assign(kWrist, best, MappingSource::kHierarchy);
  }

  // 4. LibHand numbering: the end (finger1 or finger5) whose joint1 lies nearer the wrist is the
  // thumb; without positions, finger5 (the LibHand model's own numbering).
  {
    std::array<int, 6> joint1{-1, -1, -1, -1, -1, -1};
    bool any = false;
    for (int i = 0; i < n_nodes; ++i)
      if (side_ok(i) && parsed[i].libhand_finger > 0) {
        any = true;
        if (parsed[i].libhand_joint == 1) joint1[parsed[i].libhand_finger] = i;
      }
    if (any) {
      bool five_is_thumb = true;
      if (m.node[kWrist] >= 0 && joint1[1] >= 0 && joint1[5] >= 0) {
        const Eigen::Vector3d w = nodes[m.node[kWrist]].position;
        five_is_thumb = (nodes[joint1[5]].position - w).norm() <=
                        (nodes[joint1[1]].position - w).norm();
      }
      for (int j = 1; j < kJointCount; ++j)
        pick(j, [&](int i) {
          const Parsed& p = parsed[i];
          if (p.libhand_finger == 0) return false;
          const int f = five_is_thumb ? 5 - p.libhand_finger : p.libhand_finger - 1;
          return f == joint_finger(j) && p.libhand_joint - 1 == joint_index_in_finger(j);
        });
    }
  }

  // 5. Gaps inside a finger from the hierarchy.
  auto named_elsewhere = [&](int i) {
    return used[i] || parsed[i].finger >= 0 || parsed[i].metacarpal || parsed[i].wrist_rank > 0 ||
           parsed[i].libhand_finger > 0;
  };
  for (int f = 0; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    // Between two mapped joints: the nodes on the path between them, when their count fits.
    for (int a = 0; a < 4; ++a) {
      if (m.node[root + a] < 0) continue;
      for (int b = a + 2; b < 4; ++b) {
        if (m.node[root + b] < 0) continue;
        bool gap = true;
        for (int k = a + 1; k < b; ++k) gap = gap && m.node[root + k] < 0;
        if (!gap) break;
        std::vector<int> between;
        int n = tree.parent[m.node[root + b]];
        for (; n >= 0 && n != m.node[root + a]; n = tree.parent[n]) between.push_back(n);
        if (n == m.node[root + a] && (int)between.size() == b - a - 1)
          for (int k = 0; k < b - a - 1; ++k)
            if (!named_elsewhere(between[b - a - 2 - k]))
              assign(root + a + 1 + k, between[b - a - 2 - k], MappingSource::kHierarchy);
        break;
      }
    }
    // Root missing: the nodes between the wrist and the first mapped joint, when their count fits.
    int first = 0;
    while (first < 4 && m.node[root + first] < 0) ++first;
    if (first > 0 && first < 4 && m.node[kWrist] >= 0) {
      std::vector<int> above;
      int n = tree.parent[m.node[root + first]];
      for (; n >= 0 && n != m.node[kWrist]; n = tree.parent[n]) above.push_back(n);
      if (n == m.node[kWrist] && (int)above.size() == first &&
          std::none_of(above.begin(), above.end(), named_elsewhere))
        for (int k = 0; k < first; ++k)
          assign(root + first - 1 - k, above[k], MappingSource::kHierarchy);
    }
    // Tip missing: the single unnamed child of the last joint.
    const int last = m.node[root + 2];
    if (m.node[root + 3] < 0 && last >= 0 && tree.children[last].size() == 1 &&
        !named_elsewhere(tree.children[last][0]))
      assign(root + 3, tree.children[last][0], MappingSource::kHierarchy);
  }

  // 6. Whole fingers from the chains below the wrist.
  std::vector<int> missing;
  for (int f = 0; f < kFingerCount; ++f) {
    bool none = true;
    for (int k = 0; k < 4; ++k) none = none && m.node[finger_root_joint(f) + k] < 0;
    if (none) missing.push_back(f);
  }
  if (!missing.empty() && m.node[kWrist] >= 0) {
    const int wrist = m.node[kWrist];
    std::vector<std::vector<int>> chains;  // nodes from just below the wrist down to a leaf
    for (int i = 0; i < n_nodes; ++i) {
      if (!tree.children[i].empty() || i == wrist || !tree.is_ancestor(wrist, i)) continue;
      std::vector<int> chain;
      bool free = true;
      for (int n = i; n != wrist; n = tree.parent[n]) {
        chain.insert(chain.begin(), n);
        free = free && !used[n];
      }
      if (free && chain.size() >= 3) chains.push_back(chain);
    }
    if (chains.size() == missing.size()) {
      // Joints of a chain: its last three nodes, or four when the leaf is a bare end node.
      auto joints_of = [&](const std::vector<int>& c) {
        const int count = !nodes[c.back()].skin_bone && c.size() >= 4 ? 4 : 3;
        return std::vector<int>(c.end() - count, c.end());
      };
      std::vector<std::vector<int>> j(chains.size());
      for (size_t c = 0; c < chains.size(); ++c) j[c] = joints_of(chains[c]);
      std::vector<int> order(chains.size());
      for (size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
      if (missing.size() == kFingerCount) {
        const Eigen::Vector3d w = nodes[wrist].position;
        auto root_distance = [&](int c) { return (nodes[j[c][0]].position - w).norm(); };
        const int thumb = *std::min_element(order.begin(), order.end(), [&](int a, int b) {
          return root_distance(a) < root_distance(b);
        });
        std::vector<int> rest;
        for (int c : order)
          if (c != thumb) rest.push_back(c);
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int c : rest) mean += nodes[j[c][0]].position / 4.0;
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int c : rest) {
          const Eigen::Vector3d d = nodes[j[c][0]].position - mean;
          cov += d * d.transpose();
        }
        Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
        if ((nodes[j[thumb].back()].position - mean).dot(axis) < 0) axis = -axis;
        std::stable_sort(rest.begin(), rest.end(), [&](int a, int b) {
          return nodes[j[a][0]].position.dot(axis) > nodes[j[b][0]].position.dot(axis);
        });
        order = {thumb, rest[0], rest[1], rest[2], rest[3]};
      }
      if (missing.size() == 1 || missing.size() == kFingerCount)
        for (size_t c = 0; c < missing.size(); ++c) {
          const auto& js = j[order[c]];
          for (size_t k = 0; k < js.size(); ++k)
            assign(finger_root_joint(missing[c]) + static_cast<int>(k), js[k],
                   MappingSource::kHierarchy);
        }
    }
  }

  // Report: the most common naming convention, and the side the mapped names state.
  m.convention = "none";
  int votes = 0;
  for (const auto& [c, v] : convention_votes)
    if (v > votes) m.convention = c, votes = v;
  for (int jn = 0; jn < kJointCount; ++jn)
    if (m.node[jn] >= 0 && parsed[m.node[jn]].side) m.side_from_names = parsed[m.node[jn]].side;
  if (!m.side_from_names && (any_left || any_right)) m.side_from_names = want;
  return m;
}

}  // namespace handforge::render
