#include "render/hand/gltf_structure.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/checked_file.h"
#include "core/error.h"

namespace handforge::render {

namespace {

using nlohmann::json;

constexpr uint64_t kGlbHeaderBytes = 12;
constexpr uint64_t kGlbChunkHeaderBytes = 8;

struct GltfDocument {
  json root;
  std::optional<uint64_t> glb_bin_bytes;  // the BIN chunk's length, in a GLB that has one
};

uint32_t glb_u32(const std::string& bytes, size_t at) {
  const auto b = [&](size_t i) { return uint32_t(static_cast<unsigned char>(bytes[at + i])); };
  return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

std::string glb_bytes_at(const std::string& path, uint64_t at, uint64_t count) {
  std::ifstream in(path, std::ios::binary);
  std::string out(count, '\0');
  if (!in.seekg(static_cast<std::streamoff>(at)) || !in.read(out.data(), static_cast<std::streamsize>(count)))
    fail(path, "cannot read " + std::to_string(count) + " bytes at byte " + std::to_string(at));
  return out;
}

json parse_gltf_json(const std::string& text, const std::string& path) {
  json root = json::parse(text, nullptr, false);
  if (root.is_discarded()) fail(path, "the glTF JSON does not parse, expected a JSON object");
  if (!root.is_object()) fail(path, std::string("the glTF JSON is ") + root.type_name() + ", expected a JSON object");
  return root;
}

// The JSON chunk and the length of the BIN chunk, each checked to lie inside the file.
GltfDocument read_glb(const std::string& path, uint64_t size) {
  constexpr uint64_t json_at = kGlbHeaderBytes + kGlbChunkHeaderBytes;
  if (size < json_at)
    fail(path, std::to_string(size) + " bytes, expected a GLB header and chunk header of 20 bytes at least");
  const std::string header = glb_bytes_at(path, 0, json_at);
  if (glb_u32(header, 4) != 2) fail(path, "GLB version " + std::to_string(glb_u32(header, 4)) + ", expected 2");
  if (glb_u32(header, 8) != size)
    fail(path, "GLB header length " + std::to_string(glb_u32(header, 8)) + ", expected the file's " +
                   std::to_string(size) + " bytes");
  if (glb_u32(header, 16) != kGlbChunkJson) fail(path, "GLB chunk 0 is not JSON, expected the JSON chunk first");
  const uint64_t json_bytes = glb_u32(header, 12);
  if (json_bytes > size - json_at)
    fail(path, "GLB JSON chunk of " + std::to_string(json_bytes) + " bytes, but the file ends " +
                   std::to_string(size - json_at) + " bytes after its header");
  GltfDocument doc{parse_gltf_json(glb_bytes_at(path, json_at, json_bytes), path), std::nullopt};
  const uint64_t bin_at = json_at + json_bytes;
  if (size - bin_at >= kGlbChunkHeaderBytes) {
    const std::string bin = glb_bytes_at(path, bin_at, kGlbChunkHeaderBytes);
    const uint64_t bin_bytes = glb_u32(bin, 0);
    if (glb_u32(bin, 4) == kGlbChunkBin && bin_bytes > size - bin_at - kGlbChunkHeaderBytes)
      fail(path, "GLB BIN chunk of " + std::to_string(bin_bytes) + " bytes, but the file ends " +
                     std::to_string(size - bin_at - kGlbChunkHeaderBytes) + " bytes after its header");
    if (glb_u32(bin, 4) == kGlbChunkBin) doc.glb_bin_bytes = bin_bytes;
  }
  return doc;
}

// Field access in the names of the glTF JSON, each failure naming the field.
class GltfFields {
 public:
  GltfFields(const json& root, const std::string& path) : root_(root), path_(path) {}

  // root[key], an array (empty when absent).
  const json& array(const char* key) const {
    static const json empty = json::array();
    if (!root_.contains(key)) return empty;
    if (!root_[key].is_array()) fail(path_, std::string(key) + ": expected an array");
    return root_[key];
  }
  size_t count(const char* key) const { return array(key).size(); }

  // object[key], a whole number >= 0 (`fallback` when absent and not required).
  uint64_t whole(const json& object, const char* key, const std::string& field, std::optional<uint64_t> fallback) const {
    if (!object.is_object()) fail(path_, field + ": expected a JSON object");
    if (!object.contains(key)) {
      if (!fallback) fail(path_, field + "." + key + ": missing, expected a whole number");
      return *fallback;
    }
    if (!object[key].is_number_unsigned()) fail(path_, field + "." + key + " = " + object[key].dump() + ": expected a whole number >= 0");
    return object[key].get<uint64_t>();
  }

  // value, an index into root[array_key].
  void index(const json& value, const char* array_key, const std::string& field) const {
    if (!value.is_number_unsigned() || value.get<uint64_t>() >= count(array_key))
      fail(path_, field + " = " + value.dump() + ": expected an index into the " + std::to_string(count(array_key)) +
                      " " + array_key);
  }
  void optional_index(const json& object, const char* key, const char* array_key, const std::string& field) const {
    if (object.is_object() && object.contains(key)) index(object[key], array_key, field + "." + key);
  }
  void index_list(const json& object, const char* key, const char* array_key, const std::string& field) const {
    if (!object.is_object() || !object.contains(key)) return;
    if (!object[key].is_array()) fail(path_, field + "." + key + ": expected an array");
    for (size_t i = 0; i < object[key].size(); ++i)
      index(object[key][i], array_key, field + "." + key + "[" + std::to_string(i) + "]");
  }

  const std::string& path() const { return path_; }

 private:
  const json& root_;
  const std::string& path_;
};

std::string gltf_element(const char* array_key, size_t i) { return std::string(array_key) + "[" + std::to_string(i) + "]"; }

void check_buffers(const GltfFields& g, std::optional<uint64_t> glb_bin_bytes) {
  const json& buffers = g.array("buffers");
  for (size_t i = 0; i < buffers.size(); ++i) {
    const uint64_t bytes = g.whole(buffers[i], "byteLength", gltf_element("buffers", i), std::nullopt);
    if (buffers[i].contains("uri") || i != 0) continue;  // the GLB's own buffer is buffer 0 without a uri
    if (!glb_bin_bytes) fail(g.path(), "buffers[0] has no uri and the file no GLB BIN chunk, expected one of them");
    if (bytes > *glb_bin_bytes)
      fail(g.path(), "buffers[0].byteLength = " + std::to_string(bytes) + ", expected at most the GLB BIN chunk's " +
                         std::to_string(*glb_bin_bytes) + " bytes");
  }
  const json& views = g.array("bufferViews");
  for (size_t i = 0; i < views.size(); ++i) {
    g.index(views[i].is_object() && views[i].contains("buffer") ? views[i]["buffer"] : json(), "buffers",
            gltf_element("bufferViews", i) + ".buffer");
    const uint64_t offset = g.whole(views[i], "byteOffset", gltf_element("bufferViews", i), 0);
    const uint64_t bytes = g.whole(views[i], "byteLength", gltf_element("bufferViews", i), std::nullopt);
    const uint64_t buffer_bytes = buffers[views[i]["buffer"].get<uint64_t>()]["byteLength"].get<uint64_t>();
    if (offset > buffer_bytes || bytes > buffer_bytes - offset)
      fail(g.path(), gltf_element("bufferViews", i) + ": bytes " + std::to_string(offset) + " + " + std::to_string(bytes) +
                         ", expected inside its buffer's " + std::to_string(buffer_bytes) + " bytes");
  }
}

uint64_t component_bytes(uint64_t component_type) {
  switch (component_type) {
    case 5120: case 5121: return 1;  // (unsigned) byte
    case 5122: case 5123: return 2;  // (unsigned) short
    case 5125: case 5126: return 4;  // unsigned int, float
    default: return 0;
  }
}

uint64_t components_of(const json& type) {
  static const std::vector<std::pair<std::string, uint64_t>> types = {
      {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
  for (const auto& [name, n] : types)
    if (type == name) return n;
  return 0;
}

// An accessor's `count` elements of `element` bytes, `stride` apart from `offset`, end inside `length`.
bool elements_fit(uint64_t offset, uint64_t count, uint64_t stride, uint64_t element, uint64_t length) {
  if (count == 0) return offset <= length;
  if (offset > length || element > length - offset) return false;
  return count - 1 <= (length - offset - element) / stride;
}

void check_accessors(const GltfFields& g) {
  const json& accessors = g.array("accessors");
  const json& views = g.array("bufferViews");
  for (size_t i = 0; i < accessors.size(); ++i) {
    const std::string field = gltf_element("accessors", i);
    const json& a = accessors[i];
    const uint64_t count = g.whole(a, "count", field, std::nullopt);
    const uint64_t element = component_bytes(g.whole(a, "componentType", field, std::nullopt)) * components_of(a.value("type", json()));
    if (element == 0) fail(g.path(), field + ": componentType or type unknown, expected those of glTF 2.0");
    if (!a.contains("bufferView")) continue;  // all zeros (or sparse)
    g.index(a["bufferView"], "bufferViews", field + ".bufferView");
    const json& view = views[a["bufferView"].get<uint64_t>()];
    const uint64_t stride = g.whole(view, "byteStride", gltf_element("bufferViews", a["bufferView"].get<uint64_t>()), element);
    if (!elements_fit(g.whole(a, "byteOffset", field, 0), count, std::max<uint64_t>(stride, 1), element,
                      view["byteLength"].get<uint64_t>()))
      fail(g.path(), field + ": " + std::to_string(count) + " elements of " + std::to_string(element) +
                         " bytes, expected inside its buffer view's " + std::to_string(view["byteLength"].get<uint64_t>()) +
                         " bytes");
  }
}

void check_meshes(const GltfFields& g) {
  const json& meshes = g.array("meshes");
  for (size_t m = 0; m < meshes.size(); ++m) {
    const std::string field = gltf_element("meshes", m);
    if (!meshes[m].is_object() || !meshes[m].contains("primitives") || !meshes[m]["primitives"].is_array())
      fail(g.path(), field + ".primitives: expected an array");
    const json& primitives = meshes[m]["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      const std::string pf = field + ".primitives[" + std::to_string(p) + "]";
      if (!primitives[p].is_object() || !primitives[p].contains("attributes") || !primitives[p]["attributes"].is_object())
        fail(g.path(), pf + ".attributes: expected a JSON object");
      for (const auto& [name, accessor] : primitives[p]["attributes"].items())
        g.index(accessor, "accessors", pf + ".attributes." + name);
      g.optional_index(primitives[p], "indices", "accessors", pf);
    }
  }
}

// Indices in range, and the nodes a forest: no node has two parents or is its own ancestor
// (assimp follows children recursively).
void check_nodes(const GltfFields& g) {
  const json& nodes = g.array("nodes");
  std::vector<int64_t> parent(nodes.size(), -1);
  for (size_t n = 0; n < nodes.size(); ++n) {
    const std::string field = gltf_element("nodes", n);
    g.index_list(nodes[n], "children", "nodes", field);
    g.optional_index(nodes[n], "mesh", "meshes", field);
    g.optional_index(nodes[n], "skin", "skins", field);
    if (!nodes[n].contains("children")) continue;
    for (const json& c : nodes[n]["children"]) {
      if (parent[c.get<uint64_t>()] >= 0)
        fail(g.path(), gltf_element("nodes", c.get<uint64_t>()) + " is a child of two nodes, expected a tree of nodes");
      parent[c.get<uint64_t>()] = static_cast<int64_t>(n);
    }
  }
  for (size_t n = 0; n < nodes.size(); ++n) {
    int64_t up = parent[n];
    for (size_t steps = 0; up >= 0; ++steps, up = parent[up])
      if (up == static_cast<int64_t>(n) || steps > nodes.size())
        fail(g.path(), gltf_element("nodes", n) + " is its own ancestor, expected a tree of nodes");
  }
}

// assimp 5.2 reads every skin's inverseBindMatrices without checking that there are any.
void check_skins(const GltfFields& g) {
  const json& skins = g.array("skins");
  const json& accessors = g.array("accessors");
  for (size_t s = 0; s < skins.size(); ++s) {
    const std::string field = gltf_element("skins", s);
    g.index_list(skins[s], "joints", "nodes", field);
    g.optional_index(skins[s], "skeleton", "nodes", field);
    if (!skins[s].contains("inverseBindMatrices"))
      fail(g.path(), field + ".inverseBindMatrices: missing, expected an accessor (assimp cannot read a skin without)");
    g.index(skins[s]["inverseBindMatrices"], "accessors", field + ".inverseBindMatrices");
    const json& m = accessors[skins[s]["inverseBindMatrices"].get<uint64_t>()];
    const size_t joints = skins[s].value("joints", json::array()).size();
    if (m.value("type", json()) != "MAT4" || m.value("componentType", json()) != 5126 || m["count"].get<uint64_t>() < joints)
      fail(g.path(), field + ".inverseBindMatrices: expected MAT4 floats, one for each of its " +
                         std::to_string(joints) + " joints");
  }
}

void check_scenes(const GltfFields& g) {
  const json& scenes = g.array("scenes");
  for (size_t s = 0; s < scenes.size(); ++s) g.index_list(scenes[s], "nodes", "nodes", gltf_element("scenes", s));
}

}  // namespace

void check_gltf_structure(const std::string& path) {
  const uint64_t size = checked_file_size(path, "a rig", kMaxModelFileBytes);
  GltfDocument doc;
  if (size >= 4 && glb_u32(glb_bytes_at(path, 0, 4), 0) == kGlbMagic)
    doc = read_glb(path, size);
  else if (path.ends_with(".gltf"))
    doc.root = parse_gltf_json(read_checked_file(path, "a rig", kMaxModelFileBytes), path);
  else
    return;
  const GltfFields g(doc.root, path);
  check_buffers(g, doc.glb_bin_bytes);
  check_accessors(g);
  check_meshes(g);
  check_nodes(g);
  check_skins(g);
  check_scenes(g);
}

}  // namespace handforge::render
