// An Image8 seen as a cv::Mat (no copy) and a cv::Mat copied into an Image8,
// for the libraries that hand images to OpenCV (render, fit, track, anim).
#pragma once

#include <cstring>
#include <opencv2/core.hpp>

#include "util/error.h"
#include "util/image.h"

namespace sleight {

// A header over the image's pixels: writes through it change the image.
inline cv::Mat View(const Image8& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels),
                 const_cast<uint8_t*>(image.pixels.data()));
}

inline Image8 ToImage(const cv::Mat& mat) {
  SLEIGHT_ASSERT(mat.depth() == CV_8U, "8-bit image");
  Image8 out(mat.cols, mat.rows, mat.channels());
  for (int y = 0; y < mat.rows; ++y)
    std::memcpy(out.row(y), mat.ptr(y), size_t(mat.cols) * mat.channels());
  return out;
}

// The image reduced so that its longer side is at most `max_side` pixels,
// its shape kept, and quickly: halved by averaging 2x2 blocks (OpenCV's
// fast INTER_AREA path) while it is still at least twice the target's
// size, then bilinear for the rest. (INTER_AREA at a ratio that is not a
// whole number costs ten times as much: 5 ms of a 480x852 frame's 10.)
// Returns the scale, output pixels per input pixel along x; 1, with `out`
// sharing `image`'s pixels, if it is no larger.
double ReduceToSide(const cv::Mat& image, int max_side, cv::Mat* out);

}  // namespace sleight
