#pragma once
// The structure of a glTF 2.0 file (glTF 2.0 specification, "GLB File Format Specification" and
// "Concepts"), checked before assimp reads it: assimp 5.2 follows the file's lengths and indices
// without checking them all, and a fuzzed rig whose skin lacks inverseBindMatrices crashed inside it
// (fuzz/findings/README.md, docs/reliability.md "Rigs").
#include <cstdint>
#include <string>

namespace handforge::render {

// The GLB container (glTF 2.0 specification, "GLB File Format Specification"): what the writer
// writes (gltf_writer.h) and the check reads.
inline constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
inline constexpr uint32_t kGlbChunkJson = 0x4E4F534A;
inline constexpr uint32_t kGlbChunkBin = 0x004E4942;

// For a .glb (by its magic) or .gltf file; any other file is left to assimp. Throws
// Error("PATH: FIELD ...") naming the first of these that fails: the GLB header's length is the
// file's, its chunks lie inside the file, the JSON chunk is a JSON object; every index (buffer,
// buffer view, accessor, mesh, node, skin) names an existing element; every buffer view lies inside
// its buffer (the GLB's own buffer inside its BIN chunk) and every accessor inside its buffer view;
// every skin has inverseBindMatrices, MAT4 floats, one per joint.
void check_gltf_structure(const std::string& path);

}  // namespace handforge::render
