// check_gltf_structure (render/hand/gltf_structure.h): the glTF lengths and indices that assimp
// would follow unchecked are refused with one line naming the field, before assimp reads the file.
#include "render/hand/gltf_structure.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "render/hand/rig_loader.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::render {
namespace {

using handforge::testing::error_of;
using handforge::testing::slurp;
using handforge::testing::TempDir;
using nlohmann::json;

const std::string kSourceDir = HANDFORGE_SOURCE_DIR;

uint32_t le32(const std::string& b, size_t at) {
  const auto u = [&](size_t i) { return uint32_t(static_cast<unsigned char>(b[at + i])); };
  return u(0) | u(1) << 8 | u(2) << 16 | u(3) << 24;
}

std::string le32_bytes(uint32_t v) {
  return {char(v & 0xff), char(v >> 8 & 0xff), char(v >> 16 & 0xff), char(v >> 24 & 0xff)};
}

struct Glb {
  json gltf;
  std::string bin_chunk;  // the BIN chunk with its header
};

Glb read_glb_file(const std::string& path) {
  const std::string bytes = slurp(path);
  const uint32_t json_bytes = le32(bytes, 12);
  return {json::parse(bytes.substr(20, json_bytes)), bytes.substr(20 + json_bytes)};
}

std::string glb_bytes(const Glb& g) {
  std::string text = g.gltf.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  const uint32_t total = static_cast<uint32_t>(20 + text.size() + g.bin_chunk.size());
  return "glTF" + le32_bytes(2) + le32_bytes(total) + le32_bytes(static_cast<uint32_t>(text.size())) + "JSON" +
         text + g.bin_chunk;
}

// The message for the committed default hand with `edit` applied to its JSON.
std::string error_after(const std::function<void(json&)>& edit) {
  TempDir dir;
  Glb g = read_glb_file(kSourceDir + "/assets/models/default_hand.glb");
  edit(g.gltf);
  const std::string path = dir / "edited.glb";
  std::ofstream(path, std::ios::binary) << glb_bytes(g);
  return error_of([&] { check_gltf_structure(path); });
}

bool mentions(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(GltfStructure, WhatTheWriterWritesPasses) {
  for (const char* name : {"default_hand.glb", "fitting_hand.glb"})
    EXPECT_EQ(error_of([&] { check_gltf_structure(kSourceDir + "/assets/models/" + name); }), "") << name;
  EXPECT_EQ(error_after([](json&) {}), "");  // the test's own GLB writing is faithful
}

// The fuzzer's input (fuzz/findings/README.md) crashed inside assimp: its skin names no
// inverseBindMatrices (a misspelt key).
TEST(GltfStructure, TheSkinThatCrashedAssimpIsRefusedByTheRigLoader) {
  const std::string path = kSourceDir + "/fuzz/findings/rig-assimp-segv.glb";
  const std::string e = error_of([&] { load_hand_model(path); });
  EXPECT_TRUE(mentions(e, path + ": skins[0].inverseBindMatrices: missing")) << e;
  EXPECT_FALSE(mentions(e, "\n")) << e;
}

TEST(GltfStructure, LengthsOutsideTheirContainerAreRefused) {
  std::string e = error_after([](json& g) { g["bufferViews"][6]["byteLength"] = 4096; });
  EXPECT_TRUE(mentions(e, "bufferViews[6]: bytes ") && mentions(e, " + 4096, expected inside its buffer's")) << e;
  e = error_after([](json& g) { g["buffers"][0]["byteLength"] = 1 << 30; });
  EXPECT_TRUE(mentions(e, "buffers[0].byteLength = 1073741824, expected at most the GLB BIN chunk's")) << e;
  e = error_after([](json& g) { g["accessors"][0]["count"] = g["accessors"][0]["count"].get<int>() + 1; });
  EXPECT_TRUE(mentions(e, "accessors[0]: ") && mentions(e, "expected inside its buffer view's")) << e;
  e = error_after([](json& g) { g["skins"][0]["joints"].push_back(0); });
  EXPECT_TRUE(mentions(e, "skins[0].inverseBindMatrices: expected MAT4 floats, one for each of its")) << e;

  TempDir dir;
  const std::string bytes = slurp(kSourceDir + "/assets/models/default_hand.glb");
  std::ofstream(dir / "cut.glb", std::ios::binary) << bytes.substr(0, bytes.size() - 1);
  e = error_of([&] { check_gltf_structure(dir / "cut.glb"); });
  EXPECT_TRUE(mentions(e, "GLB header length " + std::to_string(bytes.size()))) << e;
  std::ofstream(dir / "header.glb", std::ios::binary) << bytes.substr(0, 10);
  e = error_of([&] { check_gltf_structure(dir / "header.glb"); });
  EXPECT_TRUE(mentions(e, "10 bytes, expected a GLB header")) << e;
}

TEST(GltfStructure, IndicesOutsideTheirArrayAndNodeCyclesAreRefused) {
  std::string e = error_after([](json& g) { g["nodes"][0]["children"].push_back(99); });
  EXPECT_TRUE(mentions(e, "nodes[0].children[5] = 99: expected an index into the")) << e;
  e = error_after([](json& g) { g["meshes"][0]["primitives"][0]["indices"] = -1; });
  EXPECT_TRUE(mentions(e, "meshes[0].primitives[0].indices = -1: expected an index into the")) << e;
  e = error_after([](json& g) { g["accessors"][0]["bufferView"] = 7; });
  EXPECT_TRUE(mentions(e, "accessors[0].bufferView = 7: expected an index into the 7 bufferViews")) << e;
  e = error_after([](json& g) { g["nodes"][1]["children"].push_back(0); });  // the wrist under its thumb
  EXPECT_TRUE(mentions(e, "is its own ancestor")) << e;
  e = error_after([](json& g) { g["nodes"][4]["children"].push_back(2); });  // the thumb's bone, twice
  EXPECT_TRUE(mentions(e, "nodes[2] is a child of two nodes")) << e;
  e = error_after([](json& g) { g["skins"][0]["joints"][3] = "three"; });
  EXPECT_TRUE(mentions(e, "skins[0].joints[3] = \"three\": expected an index")) << e;
  TempDir dir;
  std::ofstream(dir / "text.gltf") << "[1, 2]";
  e = error_of([&] { check_gltf_structure(dir / "text.gltf"); });
  EXPECT_TRUE(mentions(e, "text.gltf: the glTF JSON is array, expected a JSON object")) << e;
}

}  // namespace
}  // namespace handforge::render
