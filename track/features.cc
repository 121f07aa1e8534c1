#include "track/features.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "util/error.h"

namespace sleight {
namespace {

cv::Mat View(const Image8& image) {
  return cv::Mat(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.pixels.data()));
}

}  // namespace

Circle CircumCircle(const Image8& mask) {
  SLEIGHT_ASSERT(mask.channels == 1, "CircumCircle needs a one-channel mask");
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat binary = View(mask) > 0;
  cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  std::vector<cv::Point> points;
  for (const auto& c : contours) points.insert(points.end(), c.begin(), c.end());
  if (points.empty()) return {};
  std::vector<cv::Point> hull;
  cv::convexHull(points, hull);
  cv::Point2f centre;
  float radius = 0;
  cv::minEnclosingCircle(hull, centre, radius);
  // Contour points are pixel centres; the circle encloses whole pixels.
  return {centre.x + 0.5, centre.y + 0.5, radius + 0.5};
}

void FeatureOptions::Check() const {
  if (circles < 1 || circles > 200) throw OptionError("features: circles must be 1..200");
  if (points_on_innermost < 1 || points_on_innermost > 100)
    throw OptionError("features: points_on_innermost must be 1..100");
  if (canonical_radius_px < 8 || canonical_radius_px > 512)
    throw OptionError("features: canonical_radius_px must be 8..512");
  if (!(smoothing_width_px >= 0 && smoothing_width_px <= 64))
    throw OptionError("features: smoothing_width_px must be 0..64");
}

int FeatureOptions::dimension() const { return points_on_innermost * circles * (circles + 1) / 2; }

std::vector<float> InvariantFeature(const Image8& grey, const Image8& mask, const FeatureOptions& options) {
  options.Check();
  SLEIGHT_ASSERT(grey.channels == 1 && mask.channels == 1 && grey.width == mask.width &&
                     grey.height == mask.height,
                 "InvariantFeature needs a grey image and a mask of one size");
  const Circle circle = CircumCircle(mask);
  if (circle.radius <= 0) return {};

  // Refer the masked grey image to the circle: centre at the middle of a
  // square of side 2R + 1, circum-radius R.
  const int r = options.canonical_radius_px, side = 2 * r + 1;
  const double s = r / circle.radius;
  const cv::Mat warp = (cv::Mat_<double>(2, 3) << s, 0, r + 0.5 - s * circle.cx, 0, s, r + 0.5 - s * circle.cy);
  cv::Mat masked = cv::Mat::zeros(grey.height, grey.width, CV_8UC1);
  View(grey).copyTo(masked, View(mask) > 0);
  cv::Mat canonical, canonical_mask;
  cv::warpAffine(masked, canonical, warp, cv::Size(side, side), cv::INTER_AREA, cv::BORDER_CONSTANT, 0);
  cv::warpAffine(View(mask) > 0, canonical_mask, warp, cv::Size(side, side), cv::INTER_LINEAR,
                 cv::BORDER_CONSTANT, 0);
  canonical_mask = canonical_mask >= 128;

  // Threshold at the hand's median grey level (the paper's lighting
  // normalisation), then smooth.
  std::vector<uint8_t> values;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      if (canonical_mask.at<uint8_t>(y, x)) values.push_back(canonical.at<uint8_t>(y, x));
  if (values.empty()) return {};
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const uint8_t median = values[values.size() / 2];
  cv::Mat binary = cv::Mat::zeros(side, side, CV_32F);
  binary.setTo(1.0f, (canonical > median) & canonical_mask);
  if (options.smoothing_width_px > 0)
    cv::GaussianBlur(binary, binary, cv::Size(), options.smoothing_width_px / 2.3548);

  // Equidistant points on concentric circles; DFT magnitudes per circle.
  std::vector<float> feature;
  feature.reserve(options.dimension());
  for (int k = 1; k <= options.circles; ++k) {
    const int n = options.points_on_innermost * k;
    const double rho = double(k) / options.circles * r;
    cv::Mat samples(1, n, CV_32F);
    for (int i = 0; i < n; ++i) {
      const double theta = 2 * M_PI * i / n;
      const float x = float(r + rho * std::cos(theta)), y = float(r + rho * std::sin(theta));
      cv::Mat pixel;
      cv::getRectSubPix(binary, cv::Size(1, 1), cv::Point2f(x, y), pixel);
      samples.at<float>(0, i) = pixel.at<float>(0, 0);
    }
    cv::Mat spectrum;
    cv::dft(samples, spectrum, cv::DFT_COMPLEX_OUTPUT);
    for (int i = 0; i < n; ++i) {
      const cv::Vec2f c = spectrum.at<cv::Vec2f>(0, i);
      feature.push_back(std::hypot(c[0], c[1]) / std::sqrt(float(n)));
    }
  }
  return feature;
}

}  // namespace sleight
