#include "util/atomic_file.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

size_t FilesIn(const std::string& dir) {
  return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, WritesAndReadsBack) {
  const std::string dir = testing::TempDir("atomic");
  const std::string path = dir + "/a.txt";
  WriteFileAtomically(path, "hello");
  EXPECT_EQ(ReadFileBytes(path), "hello");
  WriteFileAtomically(path, "again");
  EXPECT_EQ(ReadFileBytes(path), "again");
  EXPECT_EQ(FilesIn(dir), 1u);  // no temporary left behind
}

TEST(AtomicFile, FailedWriterLeavesNothingAndKeepsTheOldFile) {
  const std::string dir = testing::TempDir("atomic");
  const std::string path = dir + "/b.txt";
  WriteFileAtomically(path, "old");
  EXPECT_THROW(WriteAtomically(path,
                               [&](const std::string& tmp) {
                                 WriteFileAtomically(tmp, "half");
                                 throw FileError(tmp, "disk full");
                               }),
               FileError);
  EXPECT_EQ(ReadFileBytes(path), "old");
  EXPECT_EQ(FilesIn(dir), 1u);
}

TEST(AtomicFile, ErrorNamesTheDestination) {
  try {
    WriteFileAtomically("/nonexistent-dir/x.txt", "x");
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), "/nonexistent-dir/x.txt");
  }
}

TEST(AtomicFile, TemporaryKeepsTheExtension) {
  EXPECT_EQ(fs::path(TemporaryPathFor("/a/b/hand.png")).extension(), ".png");
  EXPECT_EQ(fs::path(TemporaryPathFor("/a/b/hand.png")).parent_path(), "/a/b");
}

TEST(AtomicFile, RemovesOnlyTheTemporariesOfDeadWriters) {
  const std::string dir = testing::TempDir("atomic");
  // A pid that was running and is no more: a child that has exited.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = ".chunk-000003.tmp" + std::to_string(child) + "_7.bin";
  const std::string alive = ".chunk-000004.tmp" + std::to_string(::getppid()) + "_0.bin";
  const std::string mine = fs::path(TemporaryPathFor(dir + "/chunk-000005.bin")).filename().string();
  for (const std::string& name : {dead, alive, mine, std::string(".synth-state.json"),
                                  std::string("chunk-000001.bin"), std::string(".x.tmpabc_1.bin")})
    WriteFileAtomically(dir + "/" + name, "x");
  EXPECT_EQ(RemoveStaleTemporaries(dir), 1);
  EXPECT_FALSE(fs::exists(dir + "/" + dead));
  EXPECT_EQ(FilesIn(dir), 5u);
  EXPECT_EQ(RemoveStaleTemporaries("/nonexistent-dir"), 0);
}

TEST(AtomicFile, CheckWritable) {
  EXPECT_THROW(CheckWritable("/nonexistent-dir/x.png"), FileError);
  const std::string dir = testing::TempDir("atomic");
  EXPECT_NO_THROW(CheckWritable(dir + "/x.png"));
  EXPECT_THROW(CheckWritable(dir), FileError);  // a folder
}

TEST(AtomicFile, ReadMissingFile) {
  EXPECT_THROW(ReadFileBytes("/nonexistent-file"), FileError);
}

}  // namespace
}  // namespace sleight
