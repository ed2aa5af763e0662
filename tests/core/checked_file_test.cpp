// Whole-file reads check what they open (core/checked_file.h, docs/reliability.md): a FIFO, a device
// or a folder is refused with one line without opening it (so a FIFO cannot block), and a file
// larger than its kind's limit is refused before it is read.
#include "core/checked_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge {
namespace {

namespace fs = std::filesystem;
using testing::error_of;
using testing::TempDir;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(CheckedFile, RefusesFifosDevicesAndFoldersWithoutOpeningThem) {
  TempDir dir;
  const std::string fifo = dir / "labels.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO with no writer blocks; the check must answer without opening it.
  EXPECT_EQ(error_of([&] { read_checked_file(fifo, "a label file", kMaxDocumentFileBytes); }),
            fifo + ": a FIFO (named pipe), expected a regular file");
  std::ifstream in;
  EXPECT_TRUE(contains(error_of([&] { open_checked_stream(in, fifo, "cannot read the frame records"); }), "a FIFO"));
  const std::string zero = dir / "depth.png";
  fs::create_symlink("/dev/zero", zero);
  EXPECT_EQ(error_of([&] { read_checked_file(zero, "an image file", kMaxImageFileBytes); }),
            zero + ": a character device, expected a regular file");
  EXPECT_EQ(error_of([&] { checked_file_size(dir.path.string(), "a model file", kMaxModelFileBytes); }),
            dir.path.string() + ": a folder, expected a regular file");
  EXPECT_EQ(error_of([&] { checked_file_size(dir / "missing", "a model file", kMaxModelFileBytes); }),
            dir / "missing" + ": no such file");
}

TEST(CheckedFile, SizeLimitAndItsOverride) {
  TempDir dir;
  const std::string path = dir / "big.json";
  std::ofstream(path) << std::string(3 * kMiB, ' ');
  EXPECT_EQ(read_checked_file(path, "a JSON document", kMaxDocumentFileBytes).size(), 3 * kMiB);
  EXPECT_EQ(error_of([&] { read_checked_file(path, "a JSON document", 2 * kMiB); }),
            path + ": 3.0 MB, more than the 2.0 MB limit for a JSON document (raise it with HANDFORGE_MAX_FILE_MB)");
  ::setenv("HANDFORGE_MAX_FILE_MB", "4", 1);
  EXPECT_EQ(read_checked_file(path, "a JSON document", 2 * kMiB).size(), 3 * kMiB);
  ::setenv("HANDFORGE_MAX_FILE_MB", "lots", 1);
  EXPECT_TRUE(contains(error_of([&] { checked_file_size(path, "a JSON document", 2 * kMiB); }),
                       "HANDFORGE_MAX_FILE_MB: 'lots', expected a whole number of mebibytes >= 1"));
  ::unsetenv("HANDFORGE_MAX_FILE_MB");
}

// A copy onto a hard link of the same file (a merge killed after linking a frame's file, before its
// record) leaves no temporary: rename() of a link onto a link of the same file does nothing.
TEST(AtomicFile, CopyOntoALinkOfTheSameFileLeavesNoTemporary) {
  TempDir dir;
  std::ofstream(dir / "a.png") << "pixels";
  fs::create_hard_link(dir / "a.png", dir / "b.png");
  copy_atomic(dir / "a.png", dir / "b.png", /*hard_link=*/true);
  EXPECT_FALSE(fs::exists(dir / "b.png.tmp"));
  EXPECT_EQ(testing::slurp(dir / "b.png"), "pixels");
}

}  // namespace
}  // namespace handforge
