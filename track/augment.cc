#include "track/augment.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "render/cv_image.h"
#include "util/error.h"
#include "util/random.h"

namespace sleight {

void AugmentOptions::Check() const {
  if (variants < 0 || variants > 10000) throw OptionError("variants: must be 0..10000");
  if (!(roll_deg >= 0 && roll_deg <= 180)) throw OptionError("roll_deg: must be 0..180");
  if (!(squash >= 0 && squash < 0.9)) throw OptionError("squash: must be in [0, 0.9)");
  if (!(gain >= 0 && gain < 1)) throw OptionError("gain: must be in [0, 1)");
  if (!(gamma >= 0 && gamma <= 2)) throw OptionError("gamma: must be 0..2");
  if (!(gradient >= 0 && gradient < 1)) throw OptionError("gradient: must be in [0, 1)");
  if (!(blur_sigma_max >= 0 && blur_sigma_max <= 10)) throw OptionError("blur_sigma_max: must be 0..10");
  if (!(noise_sigma_max >= 0 && noise_sigma_max <= 50)) throw OptionError("noise_sigma_max: must be 0..50");
  if (mask_edge_px < 0 || mask_edge_px > 20) throw OptionError("mask_edge_px: must be 0..20");
}

std::vector<GreyAndMask> AugmentHand(const Image8& grey, const Image8& mask, const AugmentOptions& options) {
  options.Check();
  SLEIGHT_ASSERT(grey.channels == 1 && mask.channels == 1 && grey.width == mask.width && grey.height == mask.height,
                 "AugmentHand needs a grey image and a mask of one size");
  const cv::Mat g = View(grey), m = View(mask);
  const cv::Moments moments = cv::moments(m, /*binaryImage=*/true);
  if (moments.m00 <= 0) return {};
  const cv::Point2d centre(moments.m10 / moments.m00, moments.m01 / moments.m00);
  // A canvas that holds the hand turned any way: the diagonal, centred on it.
  const int side = int(std::ceil(std::hypot(g.cols, g.rows))) + 2 * options.mask_edge_px + 4;
  std::mt19937_64 rng(SplitMix64(options.seed));
  std::vector<GreyAndMask> out;
  for (int v = 0; v < options.variants; ++v) {
    const double roll = Uniform(rng, -options.roll_deg, options.roll_deg);
    const double squash = 1 - Uniform(rng, 0, options.squash);
    const double gain = 1 + Uniform(rng, -options.gain, options.gain);
    const double gamma = std::exp(Uniform(rng, -options.gamma, options.gamma));
    const double blur = Uniform(rng, 0, options.blur_sigma_max);
    const double noise = Uniform(rng, 0, options.noise_sigma_max);
    const int edge = int(std::lround(Uniform(rng, -options.mask_edge_px - 0.49, options.mask_edge_px + 0.49)));
    const double slope = Uniform(rng, 0, options.gradient), light_angle = Uniform(rng, 0, 2 * M_PI);
    // Squash across the hand's column, then turn, about the mask's centroid.
    cv::Mat a = cv::getRotationMatrix2D(centre, roll, 1.0);
    a.at<double>(0, 0) *= squash;
    a.at<double>(1, 0) *= squash;
    a.at<double>(0, 2) = side / 2.0 - (a.at<double>(0, 0) * centre.x + a.at<double>(0, 1) * centre.y);
    a.at<double>(1, 2) = side / 2.0 - (a.at<double>(1, 0) * centre.x + a.at<double>(1, 1) * centre.y);
    cv::Mat g2, m2;
    cv::warpAffine(g, g2, a, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::warpAffine(m, m2, a, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    m2 = m2 >= 128;
    if (edge != 0) {
      const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * std::abs(edge) + 1, 2 * std::abs(edge) + 1));
      if (edge > 0) cv::dilate(m2, m2, disc);
      else cv::erode(m2, m2, disc);
    }
    // Contrast, then sharpness, then noise, as a camera would add them.
    cv::Mat f;
    g2.convertTo(f, CV_32F, 1 / 255.0);
    cv::pow(f, gamma, f);
    f *= 255 * gain;
    if (slope > 0) {
      // The ramp runs across the hand's extent on the canvas (its centroid
      // is the canvas's centre; the extent about the original's diagonal / 2).
      const double half = 0.5 * std::hypot(g.cols, g.rows) * squash;
      const double ux = std::cos(light_angle) / half, uy = std::sin(light_angle) / half;
      for (int y = 0; y < f.rows; ++y) {
        float* row = f.ptr<float>(y);
        for (int x = 0; x < f.cols; ++x)
          row[x] *= float(std::max(0.0, 1 + slope * ((x - side / 2.0) * ux + (y - side / 2.0) * uy)));
      }
    }
    if (blur > 0.05) cv::GaussianBlur(f, f, cv::Size(), blur);
    if (noise > 0.05) {
      cv::Mat n(f.size(), CV_32F);
      cv::RNG cv_rng(rng());
      cv_rng.fill(n, cv::RNG::NORMAL, 0, noise);
      f += n;
    }
    f.convertTo(g2, CV_8U);  // saturates
    if (cv::countNonZero(m2) == 0) continue;
    out.push_back({ToImage(g2), ToImage(m2)});
  }
  return out;
}

}  // namespace sleight
