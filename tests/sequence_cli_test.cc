// End-to-end: `sleight synth sequence` writes the video, the labels, the
// truth and the frames; a bad word or option is one error line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "synth/sequence.h"
#include "tests/support/test_support.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

int LineCount(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(SequenceCli, WritesVideoLabelsTruthAndFrames) {
  const std::string dir = testing::TempDir("sequencecli");
  for (const std::string video : {"seq.mp4", "seq.avi"}) {
    const testing::Outcome o = testing::Sleight(
        "synth sequence --word to --size 160,120 --hold 3 --transition 2 --lead 1 "
        "--out " +
        dir + "/" + video + " --labels " + dir + "/labels.txt --truth " + dir +
        "/truth.json --frames " + dir + "/frames");
    ASSERT_EQ(o.exit_code, 0) << o.output;
    const int expected = 2 * 3 + 2 * 1 + 2;
    cv::VideoCapture capture(dir + "/" + video);
    ASSERT_TRUE(capture.isOpened()) << video;
    int frames = 0;
    cv::Mat image;
    while (capture.read(image)) {
      ++frames;
      EXPECT_EQ(image.cols, 160);
      EXPECT_EQ(image.rows, 120);
    }
    EXPECT_EQ(frames, expected) << video;
    EXPECT_EQ(LineCount(dir + "/labels.txt"), expected);
    EXPECT_EQ(ReadSequenceTruth(dir + "/truth.json").frames.size(), size_t(expected));
    EXPECT_TRUE(fs::exists(dir + "/frames/frame-000000.png"));
    EXPECT_TRUE(fs::exists(dir + "/frames/frame-" +
                           std::string(6 - std::to_string(expected - 1).size(), '0') +
                           std::to_string(expected - 1) + ".png"));
  }
  // No temporary files are left beside the outputs.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_TRUE(e.path().filename() == "frames" ||
                e.path().filename().string().rfind("seq.", 0) == 0 ||
                e.path().filename() == "labels.txt" ||
                e.path().filename() == "truth.json")
        << e.path();
}

TEST(SequenceCli, BadWordIsAnOptionError) {
  const std::string dir = testing::TempDir("sequencecli");
  for (const char* word : {"jazz", "hello!"}) {
    const testing::Outcome o = testing::Sleight(std::string("synth sequence --word ") +
                                                word + " --out " + dir + "/seq.mp4");
    EXPECT_EQ(o.exit_code, 2) << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
    EXPECT_NE(o.output.find("--word"), std::string::npos) << o.output;
  }
  for (const char* bad : {"--out DIR/seq.mkv", "--out DIR/seq.mp4 --size 161,120",
                          "--out DIR/seq.mp4 --hold 0"}) {
    std::string args = bad;
    args.replace(args.find("DIR"), 3, dir);
    const testing::Outcome o = testing::Sleight("synth sequence --word ab " + args);
    EXPECT_EQ(o.exit_code, 2) << bad << ": " << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  }
  EXPECT_FALSE(fs::exists(dir + "/seq.mp4"));
}

}  // namespace
}  // namespace sleight
