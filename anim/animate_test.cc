#include "anim/animate.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "anim/animate_track.h"
#include "fit/user_profile.h"
#include "models/rig_loader.h"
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
  EXPECT_NE(testing::ErrorOf([&] {
              FrameSink sink(dir + "/pipe.mp4", 30);
            }).find(dir + "/pipe.mp4: cannot write: not a regular file"),
            std::string::npos);
}

// The loop of `animate` and `demo`: every frame written, a video that
// runs short refused (or, for the track's own video, the rest shown alone),
// stills evenly spread.
TEST(AnimateTrack, WritesEveryFrameAndRefusesAShortVideo) {
  const std::string dir = testing::TempDir("animate-track");
  {
    FrameSink input(dir + "/in.mp4", 30, VideoUse::kTrack);
    for (int i = 0; i < 3; ++i) input.Write(Frame(60 + 40 * i));
    input.Finish();
  }
  Track track;
  track.width = 64;
  track.height = 48;
  track.frames.resize(5);
  for (size_t k = 0; k < track.frames.size(); ++k) {
    track.frames[k].index = int(k);
    track.frames[k].found = true;
    track.frames[k].letter = k < 2 ? "a" : "b";
  }
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const UserProfile profile = SyntheticProfile(Side::kRight, 3);
  TrackAnimationOptions alone;
  alone.out = dir + "/alone";
  alone.stills = 2;
  const TrackAnimationSummary s = AnimateTrack(rig, profile, track, alone);
  EXPECT_EQ(s.OneLine(), "5 frames at 64x48; wrote " + dir + "/alone");
  EXPECT_TRUE(fs::exists(dir + "/alone/frame-000004.png"));
  EXPECT_FALSE(fs::exists(dir + "/alone/frame-000005.png"));
  ASSERT_EQ(s.stills.size(), 2u);
  EXPECT_EQ(s.stills[0].caption, "frame 1: a");
  EXPECT_EQ(s.stills[0].image.width, 32);

  TrackAnimationOptions beside;
  beside.animate.layout = AnimationLayout::kSideBySide;
  beside.out = dir + "/beside";
  EXPECT_EQ(testing::ErrorOf([&] {
              AnimateTrack(rig, profile, track, beside);
            }).rfind("video: ", 0),
            0u);
  beside.video = dir + "/in.mp4";
  EXPECT_EQ(testing::ErrorOf([&] { AnimateTrack(rig, profile, track, beside); }),
            dir + "/in.mp4: has 3 frames; the track has 5");
  EXPECT_FALSE(fs::exists(dir + "/beside/frame-000000.png"));
  beside.refuse_short_video = false;
  const TrackAnimationSummary b = AnimateTrack(rig, profile, track, beside);
  EXPECT_EQ(b.input_frames, 3);
  EXPECT_EQ(b.OneLine(), "5 frames at 64x48, beside the video; wrote " + dir + "/beside");
  EXPECT_TRUE(fs::exists(dir + "/beside/frame-000004.png"));
}

}  // namespace
}  // namespace sleight
