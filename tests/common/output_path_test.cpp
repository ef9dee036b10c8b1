// Output-path rules of write_file_atomic: devices, FIFOs and directories are refused, symbolic
// links are written through (the link stays, its target is replaced), an output equal to an
// input is refused.
#include "common/output_path.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common_test_dir.h"

namespace plcbc {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << fragment << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(OutputPath, DevicesAreRefusedAndLeftAlone) {
  expect_input_error([] { write_file_atomic("/dev/null", "x"); }, "character device");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(OutputPath, AFifoIsRefusedAndStaysAFifo) {
  ScratchDir d("fifo");
  const std::string fifo = d.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  expect_input_error([&] { write_file_atomic(fifo, "x"); }, "FIFO");
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(OutputPath, ADirectoryIsRefused) {
  ScratchDir d("dir");
  expect_input_error([&] { write_file_atomic(d.path.string(), "x"); }, "directory");
  EXPECT_TRUE(fs::is_directory(d.path));
}

TEST(OutputPath, ASymlinkIsWrittenThroughAndKept) {
  ScratchDir d("link");
  const std::string target = d.file("real.txt"), link = d.file("link.txt");
  write_file_atomic(target, "old");
  fs::create_symlink("real.txt", link);  // relative, resolved against the link's directory
  write_file_atomic(link, "new");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_file(target), "new");
  EXPECT_EQ(output_target(link), (d.path / "real.txt").string());
}

TEST(OutputPath, ADanglingSymlinkCreatesItsTarget) {
  ScratchDir d("dangling");
  const std::string link = d.file("link.txt");
  fs::create_symlink(d.file("later.txt"), link);
  write_file_atomic(link, "made");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_file(d.file("later.txt")), "made");
}

TEST(OutputPath, ASymlinkToADeviceIsRefused) {
  ScratchDir d("devlink");
  const std::string link = d.file("null");
  fs::create_symlink("/dev/null", link);
  expect_input_error([&] { write_file_atomic(link, "x"); }, "a link to '/dev/null'");
  EXPECT_TRUE(fs::is_symlink(link));
}

TEST(OutputPath, ALoopOfLinksIsAnInputError) {
  ScratchDir d("loop");
  fs::create_symlink(d.file("b"), d.file("a"));
  fs::create_symlink(d.file("a"), d.file("b"));
  expect_input_error([&] { write_file_atomic(d.file("a"), "x"); }, "symbolic links");
}

TEST(OutputPath, TheInputItselfOrALinkToItIsRefused) {
  ScratchDir d("same");
  const std::string in = d.file("in.yaml");
  write_file_atomic(in, "data");
  fs::create_symlink(in, d.file("alias.yaml"));
  expect_input_error([&] { require_distinct(in, in, "the problem file"); }, "the problem file");
  expect_input_error([&] { require_distinct(d.file("alias.yaml"), in, "the input"); }, "the input");
  EXPECT_NO_THROW(require_distinct(d.file("other.json"), in, "the input"));  // does not exist
  write_file_atomic(d.file("other.json"), "x");
  EXPECT_NO_THROW(require_distinct(d.file("other.json"), in, "the input"));
}

TEST(ReadFile, ADirectoryIsAnInputError) {
  ScratchDir d("readdir");
  expect_input_error([&] { read_file(d.path.string()); }, "is a directory");
}

}  // namespace
}  // namespace plcbc
