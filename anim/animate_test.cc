#include "anim/animate.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "tests/support/test_support.h"
#include "track/video.h"
#include "util/error.h"
#include "util/image.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

Image8 Frame(int shade) {
  Image8 frame(64, 48, 3);
  for (auto& p : frame.pixels) p = uint8_t(shade);
  return frame;
}

// A video written to a symbolic link goes to the link's target, and the
// link stays (the rule for every output: written through links, renamed
// over regular files only).
TEST(FrameSink, WritesThroughASymbolicLink) {
  const std::string dir = testing::TempDir("sink-link");
  fs::create_directory(dir + "/videos");
  { FrameSink(dir + "/videos/real.mp4", 30); }  // nothing written: nothing made
  EXPECT_FALSE(fs::exists(dir + "/videos/real.mp4"));
  fs::create_symlink("videos/real.mp4", dir + "/link.mp4");
  FrameSink sink(dir + "/link.mp4", 30, VideoUse::kTrack);
  for (int i = 0; i < 5; ++i) sink.Write(Frame(40 * i));
  sink.Finish();
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir + "/link.mp4")));
  ASSERT_TRUE(fs::is_regular_file(dir + "/videos/real.mp4"));
  VideoReader reader(dir + "/link.mp4");
  Image8 frame;
  int frames = 0;
  while (reader.Read(&frame)) ++frames;
  EXPECT_EQ(frames, 5);
  for (const auto& entry : fs::directory_iterator(dir + "/videos"))
    EXPECT_EQ(entry.path().filename(), "real.mp4") << "a temporary left behind";
}

// A FIFO cannot take the rename, and the encoder seeks: one error naming
// it, before any frame.
TEST(FrameSink, RefusesAFifo) {
  const std::string dir = testing::TempDir("sink-fifo");
  ASSERT_EQ(::mkfifo((dir + "/pipe.mp4").c_str(), 0600), 0);
  EXPECT_NE(testing::ErrorOf([&] { FrameSink sink(dir + "/pipe.mp4", 30); }).find(dir + "/pipe.mp4: cannot write: not a regular file"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
