#include "util/atomic_file.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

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
  const std::string tmp = ".chunk-00000";
  const std::string dead = tmp + "1.tmp" + std::to_string(child) + "_7.bin";
  // Our own pid: a killed run's, in a container where every run is pid 1.
  const std::string mine = tmp + "2.tmp" + std::to_string(::getpid()) + "_0.bin";
  // A live process's: its writer may still be between creating and locking.
  const std::string alive = tmp + "3.tmp" + std::to_string(::getppid()) + "_0.bin";
  // A dead pid, but locked: a writer on another host or in another container.
  const std::string locked = tmp + "4.tmp" + std::to_string(child) + "_1.bin";
  for (const std::string& name :
       {dead, mine, alive, locked, std::string(".synth-state.json"),
        std::string("chunk-000001.bin"), std::string(".x.tmpabc_1.bin")})
    WriteFileAtomically(dir + "/" + name, "x");
  const int held = ::open((dir + "/" + locked).c_str(), O_RDONLY);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);
  EXPECT_EQ(RemoveStaleTemporaries(dir), 2);
  ::close(held);
  EXPECT_FALSE(fs::exists(dir + "/" + dead));
  EXPECT_FALSE(fs::exists(dir + "/" + mine));
  EXPECT_EQ(FilesIn(dir), 5u);
  EXPECT_EQ(RemoveStaleTemporaries("/nonexistent-dir"), 0);
}

TEST(AtomicFile, AWriteTakesAwayAKilledRunsLeftoversInItsFolder) {
  // #18 item 7: a killed animate left ".NAME.tmpPID_0.mp4", a killed export
  // ".m.tmpPID_2.glb.d/". The next write into that folder removes them.
  const std::string dir = testing::TempDir("atomic-leftovers");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string pid = std::to_string(child);
  fs::create_directories(dir + "/.m.tmp" + pid + "_2.glb.d");
  WriteFileAtomically(dir + "/.m.tmp" + pid + "_2.glb.d/m.glb", "half");
  std::ofstream(dir + "/.s.tmp" + pid + "_0.mp4") << "half";
  std::ofstream(dir + "/.mine.tmp" + std::to_string(::getpid()) + "_9.png")
      << "another thread's";
  WriteFileAtomically(dir + "/out.json", "{}");
  EXPECT_FALSE(fs::exists(dir + "/.m.tmp" + pid + "_2.glb.d"));
  EXPECT_FALSE(fs::exists(dir + "/.s.tmp" + pid + "_0.mp4"));
  EXPECT_TRUE(fs::exists(dir + "/.mine.tmp" + std::to_string(::getpid()) +
                         "_9.png"));  // this run's: kept
  EXPECT_EQ(FilesIn(dir), 2u);
}

// While WriteFileAtomically writes, and until it renames, its temporary is
// locked: a resumed run started beside it cannot take it.
TEST(AtomicFile, TemporaryIsLockedWhileWritten) {
  const std::string dir = testing::TempDir("atomic");
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    const std::string big(8 << 20, 'x');  // long enough to be seen mid-write
    while (!stop) WriteFileAtomically(dir + "/big.bin", big);
  });
  int seen = 0, locked_by_us = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (seen < 20 && std::chrono::steady_clock::now() < deadline) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().filename().string().rfind(".big.tmp", 0) != 0) continue;
      const int fd = ::open(e.path().c_str(), O_RDONLY);
      if (fd < 0) continue;  // renamed meanwhile
      // The writer creates the file, then locks it, then writes: an empty
      // file may be in the instant before its lock (which the pid covers),
      // and a loaded machine can stretch that instant over many of our
      // looks. Bytes in it mean the writer held the lock before our look.
      struct stat st {};
      if (::fstat(fd, &st) != 0 || st.st_size == 0) {
        ::close(fd);
        continue;
      }
      const bool took = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
      ::close(fd);
      if (!fs::exists(e.path()))
        continue;  // renamed between our open and lock: not an observation
      ++seen;
      locked_by_us += took;
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(seen, 0);
  EXPECT_EQ(locked_by_us, 0) << "a temporary being written could be taken by another";
}

TEST(AtomicFile, CheckWritable) {
  EXPECT_THROW(CheckWritable("/nonexistent-dir/x.png"), FileError);
  const std::string dir = testing::TempDir("atomic");
  EXPECT_NO_THROW(CheckWritable(dir + "/x.png"));
  EXPECT_THROW(CheckWritable(dir), FileError);  // a folder
  EXPECT_EQ(FilesIn(dir), 0u);                  // the probe file is gone
  // Permission bits are not enough (#18 item 9): as root every access()
  // check passes, yet no file can be made in /proc. The check makes one.
  const std::string in_proc =
      testing::ErrorOf([] { CheckWritable("/proc/sleight-output.json"); });
  EXPECT_NE(in_proc.find("/proc/sleight-output.json: cannot write"), std::string::npos)
      << in_proc;
  // Output folders: an existing one, or a new one in an existing parent.
  EXPECT_NO_THROW(CheckWritableFolder(dir));
  EXPECT_NO_THROW(CheckWritableFolder(dir + "/new"));
  EXPECT_NE(testing::ErrorOf([&] {
              CheckWritableFolder(dir + "/no/such");
            }).find("folder " + dir + "/no does not exist"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/new"));
  WriteFileAtomically(dir + "/file", "x");
  EXPECT_NE(testing::ErrorOf([&] {
              CheckWritableFolder(dir + "/file");
            }).find("exists and is not a folder"),
            std::string::npos);
  EXPECT_THROW(CheckWritableFolder("/proc/sleight-db"), FileError);
}

TEST(AtomicFile, FolderLockIsHeldByOneJobAtATime) {
  const std::string dir = testing::TempDir("lock");
  {
    const FolderLock held(dir, ".lock");
    // Another process asks for the same lock: refused, naming our pid.
    const pid_t child = ::fork();
    if (child == 0) {
      int status = 3;
      try {
        const FolderLock second(dir, ".lock");
        status = 1;
      } catch (const FileError& e) {
        status =
            std::string(e.what()).find("another run (pid " + std::to_string(::getppid()) +
                                       ")") != std::string::npos
                ? 0
                : 2;
      }
      ::_exit(status);
    }
    int status = -1;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0)
        << "1: the second lock was granted; 2: the message did not name the holder";
  }
  // Released when the holder goes: the next one gets it.
  EXPECT_NO_THROW(FolderLock(dir, ".lock"));
}

TEST(AtomicFile, WritesThroughLinksAndIntoDevicesAndFifos) {
  const std::string dir = testing::TempDir("atomic-links");
  // A link to a file: the target gets the bytes, the link stays a link.
  WriteFileAtomically(dir + "/target.txt", "old");
  fs::create_symlink("target.txt", dir + "/link.txt");
  WriteFileAtomically(dir + "/link.txt", "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/link.txt")));
  EXPECT_EQ(ReadFileBytes(dir + "/target.txt"), "new");
  // A dangling link: its target is created.
  fs::create_symlink("later.txt", dir + "/dangling.txt");
  CheckWritable(dir + "/dangling.txt");
  WriteFileAtomically(dir + "/dangling.txt", "made");
  EXPECT_EQ(ReadFileBytes(dir + "/later.txt"), "made");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/dangling.txt")));
  // A character device is written in place and stays a device; /dev/full
  // says it is full (it once became a regular file, exit 0).
  CheckWritable("/dev/null");
  WriteFileAtomically("/dev/null", "gone");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  if (fs::exists("/dev/full")) {
    EXPECT_NE(
        testing::ErrorOf([] { WriteFileAtomically("/dev/full", "x"); }).find("/dev/full"),
        std::string::npos);
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }
  // A link to a device (as /proc/self/fd/1 is): written through.
  fs::create_symlink("/dev/null", dir + "/null-link");
  WriteFileAtomically(dir + "/null-link", "gone");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/null-link")));
  // A FIFO: a reader gets the bytes, and it stays a FIFO.
  const std::string fifo = dir + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = ReadFileBytes(fifo); });
  WriteFileAtomically(fifo, "through the pipe");
  reader.join();
  EXPECT_EQ(got, "through the pipe");
  EXPECT_TRUE(fs::is_fifo(fifo));
  // A folder, or a link to one, is refused by name.
  fs::create_directory(dir + "/folder");
  fs::create_symlink("folder", dir + "/folder-link");
  EXPECT_NE(testing::ErrorOf([&] {
              WriteFileAtomically(dir + "/folder-link", "x");
            }).find("folder-link: cannot write: is a folder"),
            std::string::npos);
  EXPECT_TRUE(fs::is_directory(dir + "/folder"));
}

TEST(AtomicFile, ReadMissingFile) {
  EXPECT_THROW(ReadFileBytes("/nonexistent-file"), FileError);
}

}  // namespace
}  // namespace sleight
