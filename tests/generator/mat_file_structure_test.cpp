// The MAT-file check before matio (generator/formats/mat_file_structure.h): a NYU joint_data.mat
// whose arrays claim more than their bytes hold is refused with one line, before matio allocates
// what they claim; valid files, also with compressed arrays, import as before.
#include "generator/formats/mat_file_structure.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "tests/generator/formats_support.h"

namespace handforge::generator {
namespace {

namespace fs = std::filesystem;
using namespace handforge::generator::testing;

uint32_t get_u32(const std::string& b, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // the writer's files are little-endian, as this machine
  return v;
}
void put_u32(std::string& b, size_t at, uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

// Offsets of the top-level elements after the 128-byte header.
std::vector<size_t> elements(const std::string& b) {
  std::vector<size_t> at;
  for (size_t p = 128; p < b.size(); p += 8 + get_u32(b, p + 4)) at.push_back(p);
  return at;
}
// Where dimension k of the array at top-level offset `at` is stored: its tag, the array flags
// sub-element (16 bytes), the dimensions' tag (8).
size_t dimension(size_t at, int k) { return at + 8 + 16 + 8 + 4 * size_t(k); }

// The same file with every top-level array wrapped in a miCOMPRESSED element, as MATLAB saves.
std::string compressed(const std::string& b) {
  std::string out = b.substr(0, 128);
  for (size_t at : elements(b)) {
    const std::string element = b.substr(at, 8 + get_u32(b, at + 4));
    uLongf n = compressBound(element.size());
    std::string z(n, '\0');
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(element.data()), element.size(), 6), Z_OK);
    z.resize(n);
    std::string tag(8, '\0');
    put_u32(tag, 0, 15);
    put_u32(tag, 4, uint32_t(n));
    out += tag + z;
  }
  return out;
}

struct NyuExport {
  TempDir tmp;
  std::string mat, good;
  NyuExport() {
    generate_small(tmp / "g", "nyu", 2);
    export_to(tmp / "g", "nyu", tmp / "n");
    mat = tmp / "n/joint_data.mat";
    good = slurp(mat);
  }
  void write(const std::string& bytes) const { std::ofstream(mat, std::ios::binary | std::ios::trunc) << bytes; }
  std::string error_of(const std::string& bytes) const {
    write(bytes);
    try {
      check_mat_structure(mat);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};

// The fuzzer's input (its byte 0 chose the label file): joint_names, a cell array of 2,600 bytes,
// claims 1 x 1,431,194,404 cells, for which matio's Mat_VarReadInfo calloc'd 11 GB.
TEST(MatFileStructure, TheCellArrayThatMadeMatioCalloc11GbIsRefused) {
  NyuExport f;
  f.write(slurp(std::string(HANDFORGE_SOURCE_DIR) + "/fuzz/findings/nyu-matio-readinfo-calloc.mat").substr(1));
  expect_error(run_cli("dataset import " + f.tmp / "n" + " --format nyu --quiet --out " + f.tmp / "i"),
               "joint_data.mat: MAT-file array at byte 136 claims more values than its 2600 bytes can hold");
  EXPECT_FALSE(fs::exists(f.tmp / "i"));
}

TEST(MatFileStructure, ArraysThatClaimMoreThanTheirBytesAreRefused) {
  NyuExport f;
  EXPECT_EQ(f.error_of(f.good), "");
  const std::vector<size_t> at = elements(f.good);
  ASSERT_EQ(at.size(), 3u);  // joint_names (a cell), joint_uvd, joint_xyz (1 x cameras x 36 x 3 doubles)
  std::string b = f.good;
  put_u32(b, dimension(at[0], 1), 1000);  // 1000 cells fit 2600 bytes at one byte each, not at 8
  EXPECT_NE(f.error_of(b).find("claims 1000 cells or fields, but holds"), std::string::npos) << f.error_of(b);
  b = f.good;
  put_u32(b, dimension(at[1], 2), 35);  // 35 joints: the data holds 36
  EXPECT_NE(f.error_of(b).find("1728 bytes of type 9, expected 210 values"), std::string::npos) << f.error_of(b);
  b = f.good;
  put_u32(b, dimension(at[2], 0), uint32_t(-1));
  EXPECT_NE(f.error_of(b).find("MAT-file dimension -1 at byte"), std::string::npos) << f.error_of(b);
  b = f.good;
  put_u32(b, at[1] + 16, 17);  // array class 17: opaque, which matio cannot read
  EXPECT_NE(f.error_of(b).find("MAT-file array class 17 at byte"), std::string::npos) << f.error_of(b);
  b = f.good;
  put_u32(b, at[0] + 8 + 16 + 16 + 24 + 4, 10000);  // after flags, dims, name: the first cell's tag claims 10000 bytes
  EXPECT_NE(f.error_of(b).find("truncated MAT-file: the cell or field at byte"), std::string::npos) << f.error_of(b);
}

TEST(MatFileStructure, CompressedArraysImportAsUncompressedOnesAndAreChecked) {
  NyuExport f;
  const std::string import = "dataset import " + f.tmp / "n" + " --format nyu --quiet --out ";
  ASSERT_EQ(run_cli(import + f.tmp / "plain").exit_code, 0);
  f.write(compressed(f.good));
  ASSERT_EQ(run_cli(import + f.tmp / "zipped").exit_code, 0);
  EXPECT_EQ(slurp(f.tmp / "zipped/frames.jsonl"), slurp(f.tmp / "plain/frames.jsonl"));
  const std::vector<size_t> at = elements(f.good);
  std::string b = f.good;
  put_u32(b, dimension(at[0], 1), 0x40000000);
  EXPECT_NE(f.error_of(compressed(b)).find("claims more values than its 2600 bytes can hold"), std::string::npos);
  b = f.good;
  put_u32(b, at[0] + 4, 0x7fffffff);  // inflated size: 2 GB from a few hundred compressed bytes
  EXPECT_NE(f.error_of(compressed(b)).find("more than deflate can expand"), std::string::npos) << f.error_of(compressed(b));
  std::string garbage = compressed(f.good);
  garbage[128 + 8] ^= 0x55;  // the zlib header
  EXPECT_NE(f.error_of(garbage).find("is not a zlib stream"), std::string::npos) << f.error_of(garbage);
}

}  // namespace
}  // namespace handforge::generator
