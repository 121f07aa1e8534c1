// End-to-end: sleight synth, synth merge and synth sheet; an interrupted run
// killed with SIGKILL resumes to the same bytes; bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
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
    if (name == "manifest.json" || name.rfind("chunk-", 0) == 0) files[name] = ReadFileBytes(e.path().string());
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
  const std::string common = " --profile " + profile_ + " --letters a,b,l --views 5 --per-view 2 --size 40 --chunk-size 7";
  Outcome o = Sleight("synth" + common + " --out " + root_ + "/db --report " + root_ + "/r.json");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("30 samples"), std::string::npos) << o.output;
  for (int i = 0; i < 2; ++i) {
    o = Sleight("synth" + common + " --out " + root_ + "/part" + std::to_string(i) + " --shard " +
                std::to_string(i) + "/2");
    ASSERT_EQ(o.exit_code, 0) << o.output;
  }
  o = Sleight("synth merge " + root_ + "/part0 " + root_ + "/part1 --out " + root_ + "/merged");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(Files(root_ + "/merged"), Files(root_ + "/db"));
  o = Sleight("synth sheet " + root_ + "/db --per-letter 4 --out " + root_ + "/sheet.png");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(ReadImage8(root_ + "/sheet.png").width, 4 * (40 + 4) + 4);
}

TEST_F(SynthCli, KilledAndResumedEqualsUninterrupted) {
  const std::string common = " --profile " + profile_ + " --per-view 8 --size 48 --chunk-size 150";
  Outcome o = Sleight("synth" + common + " --out " + root_ + "/whole");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const int total_chunks = Chunks(root_ + "/whole");
  ASSERT_GT(total_chunks, 10);
  // Start the same run in the background and SIGKILL it midway.
  const std::string cut = root_ + "/cut";
  std::string pid;
  testing::RunCommand(testing::SleightBinary() + " synth" + common + " --out " + cut +
                          " >/dev/null 2>&1 & echo $!", &pid);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Chunks(cut) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::string ignored;
  testing::RunCommand("kill -9 " + pid, &ignored);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const int left = Chunks(cut);
  EXPECT_GE(left, 3);
  EXPECT_LT(left, total_chunks) << "the run finished before it was killed";
  EXPECT_FALSE(fs::exists(cut + "/manifest.json"));
  o = Sleight("synth" + common + " --out " + cut);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(Files(cut), Files(root_ + "/whole"));
}

TEST_F(SynthCli, AFullDiskLeavesNoCorruptDatabase) {
  const std::string disk = root_ + "/small";
  fs::create_directories(disk);
  std::string output;
  if (testing::RunCommand("mount -t tmpfs -o size=200k tmpfs " + disk, &output) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): " << output;
  const Outcome o = Sleight("synth --profile " + profile_ + " --out " + disk +
                            "/db --letters a --views 2 --per-view 100 --size 64 --chunk-size 20");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("No space left on device"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(disk + "/db/manifest.json"));
  // Whatever chunks made it are whole; no temporary file is left.
  for (const auto& e : fs::directory_iterator(disk + "/db")) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == ".synth-state.json" || name.rfind("chunk-", 0) == 0) << name;
  }
  testing::RunCommand("umount " + disk, &output);
}

TEST_F(SynthCli, BadInput) {
  const std::string out = root_ + "/bad";
  struct Case {
    std::string args;
    int exit_code;
    std::string mentions;
  };
  fs::create_directories(root_ + "/broken");
  WriteFileAtomically(root_ + "/broken/profile.json", "{\"format\": \"sleight-profile\",");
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
  Outcome o = Sleight("synth --profile " + profile_ + " --letters a --views 2 --per-view 2 --size 32 --chunk-size 2 --out " + root_ + "/t");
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
