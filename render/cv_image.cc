#include "render/cv_image.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace sleight {

double ReduceToSide(const cv::Mat& image, int max_side, cv::Mat* out) {
  const int side = std::max(image.cols, image.rows);
  if (side <= max_side || image.empty()) {
    *out = image;
    return 1;
  }
  const double scale = double(max_side) / side;
  const cv::Size target(std::max(1, int(std::lround(image.cols * scale))),
                        std::max(1, int(std::lround(image.rows * scale))));
  cv::Mat current = image;
  while (current.cols >= 2 * target.width && current.rows >= 2 * target.height) {
    // Even sides, so that OpenCV takes its exact 2x2 averaging path.
    const cv::Mat even = current(cv::Rect(0, 0, current.cols & ~1, current.rows & ~1));
    cv::Mat half;
    cv::resize(even, half, cv::Size(even.cols / 2, even.rows / 2), 0, 0, cv::INTER_AREA);
    current = half;
  }
  if (current.size() != target) {
    cv::Mat resized;
    cv::resize(current, resized, target, 0, 0, cv::INTER_LINEAR);
    current = resized;
  }
  *out = current;
  return double(target.width) / image.cols;
}

}  // namespace sleight
