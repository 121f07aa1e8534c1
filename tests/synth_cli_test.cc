// End-to-end: sleight synth, synth merge and synth sheet; an interrupted run
// killed with SIGKILL resumes to the same bytes; bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include "fit/user_profile.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/image_io.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

using testing::Outcome;
using testing::Sleight;

std::map<std::string, std::string> Files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == "manifest.json" || name.rfind("chunk-", 0) == 0)
      files[name] = ReadFileBytes(e.path().string());
  }
  return files;
}

int Chunks(const std::string& dir) {
  int n = 0;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().rfind("chunk-", 0) == 0;
  return n;
}

class SynthCli : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = testing::TempDir("synthcli");
    profile_ = root_ + "/profile";
    SyntheticProfile(Side::kRight, 11).Write(profile_);
  }
  std::string root_, profile_;
};

TEST_F(SynthCli, GenerateShardMergeAndSheet) {
  const std::string common =
      " --profile " + profile_ +
      " --letters a,b,l --views 5 --per-view 2 --size 40 --chunk-size 7";
  Outcome o =
      Sleight("synth" + common + " --out " + root_ + "/db --report " + root_ + "/r.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("30 samples"), std::string::npos) << o.output;
  for (int i = 0; i < 2; ++i) {
    o = Sleight("synth" + common + " --out " + root_ + "/part" + std::to_string(i) +
                " --shard " + std::to_string(i) + "/2");
    ASSERT_EQ(o.exit_code, 0) << o.output;
  }
  o = Sleight("synth merge " + root_ + "/part0 " + root_ + "/part1 --out " + root_ +
              "/merged");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(Files(root_ + "/merged"), Files(root_ + "/db"));
  o = Sleight("synth sheet " + root_ + "/db --per-letter 4 --out " + root_ +
              "/sheet.png");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(ReadImage8(root_ + "/sheet.png").width, 4 * (40 + 4) + 4);
}

// Starts `args` in the background, waits until `dir` holds `chunks` chunks,
// then a further `extra_ms`, and SIGKILLs it. Returns its pid, or 0 if the
// run ended first.
// Whether any thread of process `pid` is left: its files (the folder's
// lock) close with the last one. A killed process's main thread turns
// zombie first, while its other threads still exit; and a zombie whose
// threads are all gone holds nothing (a container's init may never reap it).
bool Running(const std::string& pid) {
  std::error_code ec;
  int alive = 0;
  for (const auto& task : fs::directory_iterator("/proc/" + pid + "/task", ec)) {
    std::ifstream status(task.path() / "status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("State:", 0) == 0)
        alive +=
            line.find('Z') == std::string::npos && line.find('X') == std::string::npos;
  }
  return alive > 0;
}

int KillMidway(const std::string& args, const std::string& dir, int chunks,
               int extra_ms) {
  std::string pid;
  testing::RunCommand(
      testing::SleightBinary() + " " + args + " >/dev/null 2>&1 & echo $!", &pid);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Chunks(dir) < chunks && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms));
  std::string ignored;
  const bool killed = testing::RunCommand("kill -9 " + pid, &ignored) == 0;
  // Until it is gone: a loaded machine takes a while to tear down a killed
  // process of many threads, and until then it holds the folder's lock
  // (the next run would find "another run is writing this folder").
  const auto gone_by = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (Running(pid) && std::chrono::steady_clock::now() < gone_by)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return killed && !fs::exists(dir + "/manifest.json") ? std::stoi(pid) : 0;
}

// Files in `dir` other than chunks, the manifest, the resume state and the
// lock: the temporaries a killed run left.
std::vector<std::string> Leftovers(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name != "manifest.json" && name != ".synth-state.json" && name != ".synth-lock" &&
        name.rfind("chunk-", 0) != 0)
      names.push_back(name);
  }
  return names;
}

TEST_F(SynthCli, KilledAtRandomPointsAndResumedEqualsUninterrupted) {
  const std::string common =
      " --profile " + profile_ + " --per-view 8 --size 48 --chunk-size 150";
  Outcome o = Sleight("synth" + common + " --out " + root_ + "/whole");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const int total_chunks = Chunks(root_ + "/whole");
  ASSERT_GT(total_chunks, 10);
  // Kill the same run three times, each at a point drawn from the test seed:
  // after a random number of further chunks and a random 0-40 ms.
  const std::string cut = root_ + "/cut";
  std::mt19937 random(testing::kTestSeed);
  int chunks = 0, killed_pid = 0;
  for (int kill = 0; kill < 3; ++kill) {
    chunks += std::uniform_int_distribution<int>(1, total_chunks / 4)(random);
    const int extra_ms = std::uniform_int_distribution<int>(0, 40)(random);
    SCOPED_TRACE("kill " + std::to_string(kill) + " after " + std::to_string(chunks) +
                 " chunks and " + std::to_string(extra_ms) + " ms");
    killed_pid = KillMidway("synth" + common + " --out " + cut, cut, chunks, extra_ms);
    ASSERT_NE(killed_pid, 0) << "the run finished before it was killed";
    EXPECT_GE(Chunks(cut), chunks);
    EXPECT_LT(Chunks(cut), total_chunks);
  }
  // A kill inside a chunk's writing leaves its temporary (the write is too
  // quick to hit by chance): plant one under the killed run's pid.
  const std::string half = ReadFileBytes(root_ + "/whole/chunk-000001.bin");
  WriteFileAtomically(cut + "/.chunk-000001.tmp" + std::to_string(killed_pid) + "_0.bin",
                      half.substr(0, half.size() / 2));
  o = Sleight("synth" + common + " --out " + cut);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("kept"), std::string::npos) << o.output;
  EXPECT_EQ(Files(cut), Files(root_ + "/whole"));
  EXPECT_EQ(Leftovers(cut), std::vector<std::string>{})
      << "a killed run's temporary was left behind";
}

TEST_F(SynthCli, AFullDiskLeavesNoCorruptDatabase) {
  const std::string disk = root_ + "/small";
  fs::create_directories(disk);
  std::string output;
  if (testing::RunCommand("mount -t tmpfs -o size=200k tmpfs " + disk, &output) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): " << output;
  const Outcome o =
      Sleight("synth --profile " + profile_ + " --out " + disk +
              "/db --letters a --views 2 --per-view 100 --size 64 --chunk-size 20");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("No space left on device"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(disk + "/db/manifest.json"));
  // Whatever chunks made it are whole; no temporary file is left.
  for (const auto& e : fs::directory_iterator(disk + "/db")) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == ".synth-state.json" || name == ".synth-lock" ||
                name.rfind("chunk-", 0) == 0)
        << name;
  }
  testing::RunCommand("umount " + disk, &output);
}

TEST_F(SynthCli, OneRunAFolderAndAFailedMergeLeavesNothing) {
  // #18 "Also": a second synth into a folder another is writing is refused,
  // naming the folder and the first run's pid, and renders nothing.
  const std::string db = root_ + "/db";
  const std::string args = "synth --profile " + profile_ +
                           " --per-view 40 --size 48 --chunk-size 50 --out " + db;
  std::string pid;
  testing::RunCommand(
      testing::SleightBinary() + " " + args + " >/dev/null 2>&1 & echo $!", &pid);
  while (pid.back() == '\n') pid.pop_back();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Chunks(db) < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const Outcome second = Sleight(args);
  std::string ignored;
  testing::RunCommand("kill -9 " + pid, &ignored);
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_NE(
      second.output.find(db + ": another run (pid " + pid + ") is writing this folder"),
      std::string::npos)
      << second.output;
  EXPECT_EQ(std::count(second.output.begin(), second.output.end(), '\n'), 1)
      << second.output;
  // (Once a run is killed its folder is free: KilledAtRandomPoints resumes one.)

  // No command makes missing parents (#18 item 10): synth, like fit.
  const Outcome nested = Sleight("synth --profile " + profile_ + " --letters a --out " +
                                 root_ + "/no/such/db");
  EXPECT_EQ(nested.exit_code, 1) << nested.output;
  EXPECT_NE(nested.output.find("folder " + root_ + "/no/such does not exist"),
            std::string::npos)
      << nested.output;
  EXPECT_FALSE(fs::exists(root_ + "/no"));

  // A merge whose second shard's chunk is corrupt writes nothing (#18 item
  // 7): it used to leave chunk-000000.bin in a new folder.
  const std::string common =
      " --profile " + profile_ +
      " --letters a,b --views 2 --per-view 2 --size 32 --chunk-size 2";
  for (int i = 0; i < 2; ++i) {
    const Outcome part =
        Sleight("synth" + common + " --out " + root_ + "/part" + std::to_string(i) +
                " --shard " + std::to_string(i) + "/2");
    ASSERT_EQ(part.exit_code, 0) << part.output;
    // The progress counts this shard's 4 samples, not one more (#18 item 10).
    EXPECT_NE(part.output.find("synth: 4/4 (100%)"), std::string::npos) << part.output;
  }
  const std::string chunk = root_ + "/part1/chunk-000001.bin";
  std::string bytes = ReadFileBytes(chunk);
  bytes[bytes.size() / 2] ^= 0x40;
  WriteFileAtomically(chunk, bytes);
  const Outcome merge = Sleight("synth merge " + root_ + "/part0 " + root_ +
                                "/part1 --out " + root_ + "/merged");
  EXPECT_EQ(merge.exit_code, 1) << merge.output;
  EXPECT_NE(merge.output.find("chunk-000001.bin: corrupt or truncated"),
            std::string::npos)
      << merge.output;
  EXPECT_FALSE(fs::exists(root_ + "/merged"));
}

TEST_F(SynthCli, TheBuiltinFormsShareTheirLettersSamplesUnlessLeftOut) {
  // The built-in letter forms: rendered by default, sharing their letter's
  // samples; --no-builtin-forms leaves them out.
  for (const bool forms : {true, false}) {
    const std::string db = root_ + (forms ? "/with-forms" : "/library-only");
    ASSERT_EQ(Sleight("synth --profile " + profile_ +
                      " --letters a,5 --views 1 --per-view 2 --size 32 --out " + db +
                      (forms ? "" : " --no-builtin-forms"))
                  .exit_code,
              0);
    const Json manifest = ReadJsonFile(db + "/manifest.json");
    EXPECT_EQ(manifest["samples"].get<int>(), 2 * 2);
    EXPECT_EQ(manifest.dump().find("a~handy") != std::string::npos, forms) << manifest;
  }
}

TEST_F(SynthCli, BadInput) {
  const std::string out = root_ + "/bad";
  struct Case {
    std::string args;
    int exit_code;
    std::string mentions;
  };
  fs::create_directories(root_ + "/broken");
  WriteFileAtomically(root_ + "/broken/profile.json",
                      "{\"format\": \"sleight-profile\",");
  const std::vector<Case> cases = {
      {"synth --profile /nonexistent --out " + out, 1, "/nonexistent"},
      {"synth --profile " + root_ + "/broken --out " + out, 1, "profile.json"},
      {"synth --profile " + profile_ + " --letters a,zz --out " + out, 2, "'zz'"},
      {"synth --profile " + profile_ + " --per-view 0 --out " + out, 2, "--per-view"},
      {"synth --profile " + profile_ + " --shard 3/2 --out " + out, 2, "--shard"},
      {"synth --profile " + profile_ + " --shard x --out " + out, 2, "--shard"},
      {"synth sheet /nonexistent-db --out " + root_ + "/s.png", 1, "/nonexistent-db"},
      {"synth merge " + root_ + " --out " + out, 1, "no shard manifest"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Outcome o = Sleight(c.args);
    EXPECT_EQ(o.exit_code, c.exit_code) << o.output;
    EXPECT_NE(o.output.find(c.mentions), std::string::npos) << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  }
  // A truncated chunk is named when the database is read.
  Outcome o =
      Sleight("synth --profile " + profile_ +
              " --letters a --views 2 --per-view 2 --size 32 --chunk-size 2 --out " +
              root_ + "/t");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const std::string chunk = root_ + "/t/chunk-000001.bin";
  const std::string bytes = ReadFileBytes(chunk);
  WriteFileAtomically(chunk, bytes.substr(0, bytes.size() / 2));
  o = Sleight("synth sheet " + root_ + "/t --out " + root_ + "/s.png");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.output.find("chunk-000001.bin"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace sleight
