#include "render/cv_image.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace sleight {
namespace {

cv::Mat Noise(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, 0, 255);
  return image;
}

// A 640x480 frame to 320 is one exact halving: the pixels of a plain
// INTER_AREA resize (what the tracker did before), so its regions stay.
TEST(ReduceToSide, HalvesALandscapeFrameAsInterAreaDid) {
  const cv::Mat frame = Noise(640, 480);
  cv::Mat reduced, area;
  EXPECT_DOUBLE_EQ(ReduceToSide(frame, 320, &reduced), 0.5);
  cv::resize(frame, area, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  EXPECT_EQ(cv::norm(reduced, area, cv::NORM_INF), 0);
}

// A portrait phone frame is bounded by its longer side, and its mean
// survives (averaged, not sampled); an odd side is no obstacle.
TEST(ReduceToSide, BoundsTheLongerSideOfAnyShape) {
  const cv::Mat frame = Noise(481, 853);
  cv::Mat reduced;
  const double scale = ReduceToSide(frame, 320, &reduced);
  EXPECT_EQ(reduced.rows, 320);
  EXPECT_EQ(reduced.cols, 180);
  EXPECT_NEAR(scale, 180.0 / 481, 1e-12);
  EXPECT_NEAR(cv::mean(reduced)[0], cv::mean(frame)[0], 1.5);
  // Averaged: noise of a uniform distribution loses most of its spread.
  cv::Scalar mean, spread, full_spread;
  cv::meanStdDev(reduced, mean, spread);
  cv::meanStdDev(frame, mean, full_spread);
  EXPECT_LT(spread[0], 0.6 * full_spread[0]);
}

TEST(ReduceToSide, LeavesASmallFrameAlone) {
  const cv::Mat frame = Noise(200, 100);
  cv::Mat out;
  EXPECT_EQ(ReduceToSide(frame, 320, &out), 1);
  EXPECT_EQ(out.data, frame.data);
}

}  // namespace
}  // namespace sleight
