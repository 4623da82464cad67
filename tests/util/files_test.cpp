// Checked writes: a failed or short write is one WriteError naming the file and the
// cause, and leaves the file as it was (no temporary, no half line).
#include "../scratch.hpp"
#include "hns/util/files.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>

namespace fs = std::filesystem;

namespace hns {
namespace {

std::string scratch(const std::string& name) {
  return (test_scratch_folder("hns_files_test_") / name).string();
}

TEST(CheckedWrites, AFullDeviceIsOneErrorNamingTheFileAndTheCause) {
  try {
    append_to_file("/dev/full", "a line\n");
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error, ENOSPC);
    EXPECT_EQ(std::string(e.what()), "/dev/full: cannot append: No space left on device");
  }
}

TEST(CheckedWrites, AnAtomicWriteReplacesWholeAndLeavesNoTemporary) {
  const std::string path = scratch("whole.txt");
  write_file_atomically(path, "first\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(read_file(path).value(), "second\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(CheckedWrites, AFailedAtomicWriteKeepsTheOldFile) {
  const std::string path = scratch("kept.txt");
  write_file_atomically(path, "old\n");
  fs::create_directory(path + ".tmp");  // the temporary cannot be created
  EXPECT_THROW(write_file_atomically(path, "new\n"), WriteError);
  EXPECT_EQ(read_file(path).value(), "old\n");
  fs::remove(path + ".tmp");
}

TEST(CheckedWrites, SeveralFilesAreWrittenAllOrNone) {
  const std::string a = scratch("a.txt"), b = scratch("b.txt");
  write_files_atomically({{a, "a1"}, {b, "b1"}});
  fs::create_directory(b + ".tmp");  // the second temporary fails after the first is written
  EXPECT_THROW(write_files_atomically({{a, "a2"}, {b, "b2"}}), WriteError);
  EXPECT_EQ(read_file(a).value(), "a1");
  EXPECT_EQ(read_file(b).value(), "b1");
  EXPECT_FALSE(fs::exists(a + ".tmp"));
  fs::remove(b + ".tmp");
}

TEST(CheckedWrites, AppendsAddWholeLines) {
  const std::string path = scratch("log.txt");
  fs::remove(path);
  append_to_file(path, "one\n");
  append_to_file(path, "two\n");
  EXPECT_EQ(read_file(path).value(), "one\ntwo\n");
  EXPECT_THROW(append_to_file(scratch("no/such/folder.txt"), "x"), WriteError);
}

}  // namespace
}  // namespace hns
