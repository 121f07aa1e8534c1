#include "track/video.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

std::string SharedVideo(const std::string& name) {
  const std::string data = testing::SharedDataDir();
  if (data.empty() || !std::filesystem::exists(data + "/videos/" + name)) return "";
  return data + "/videos/" + name;
}

// Mean of one colour channel over the rows [y0, y1).
double MeanChannel(const Image8& image, int y0, int y1, int channel) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < image.width; ++x) sum += image.at(x, y, channel);
  return sum / (double(y1 - y0) * image.width);
}

// open-close-rotate.mp4 is coded 852x480 with a display matrix turning it a
// quarter clockwise: upright, a blue wall fills the top and a brown wooden
// floor the bottom. OpenCV 4.6 alone turns it the other way (upside down).
TEST(VideoReader, TurnsAPhoneVideoUpright) {
  const std::string video = SharedVideo("open-close-rotate.mp4");
  if (video.empty()) {
    if (std::getenv("CI")) FAIL() << "../shared/data/videos is missing under CI";
    GTEST_SKIP() << "../shared/data/videos is not here";
  }
  VideoReader reader(video);
  EXPECT_EQ(reader.width(), 480);
  EXPECT_EQ(reader.height(), 852);
  Image8 frame;
  ASSERT_TRUE(reader.Read(&frame));
  ASSERT_EQ(frame.width, 480);
  ASSERT_EQ(frame.height, 852);
  const int band = frame.height / 5;
  const double top_blue = MeanChannel(frame, 0, band, 2),
               top_red = MeanChannel(frame, 0, band, 0);
  const int y0 = frame.height - band;
  const double bottom_blue = MeanChannel(frame, y0, frame.height, 2);
  const double bottom_red = MeanChannel(frame, y0, frame.height, 0);
  EXPECT_GT(top_blue, top_red + 30) << "the top of the frame is not the blue wall";
  EXPECT_GT(bottom_red, bottom_blue)
      << "the bottom of the frame is not the floor and arm";
}

TEST(VideoReader, AMissingOrDamagedFileNamesIt) {
  const std::string dir = testing::TempDir("video");
  EXPECT_NE(
      testing::ErrorOf([&] { VideoReader r(dir + "/none.mp4"); }).find(dir + "/none.mp4"),
      std::string::npos);
}

}  // namespace
}  // namespace sleight
