#include "track/augment.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "render/cv_image.h"
#include "util/error.h"
#include "util/random.h"

namespace sleight {

void AugmentOptions::Check() const {
  if (variants < 0 || variants > 10000) throw OptionError("variants", "must be 0..10000");
  if (!(roll_deg >= 0 && roll_deg <= 180))
    throw OptionError("roll_deg", "must be 0..180");
  if (!(squash >= 0 && squash < 0.9)) throw OptionError("squash", "must be in [0, 0.9)");
  if (!(gain >= 0 && gain < 1)) throw OptionError("gain", "must be in [0, 1)");
  if (!(gamma >= 0 && gamma <= 2)) throw OptionError("gamma", "must be 0..2");
  if (!(gradient >= 0 && gradient < 1))
    throw OptionError("gradient", "must be in [0, 1)");
  if (!(blur_sigma_max >= 0 && blur_sigma_max <= 10))
    throw OptionError("blur_sigma_max", "must be 0..10");
  if (!(noise_sigma_max >= 0 && noise_sigma_max <= 50))
    throw OptionError("noise_sigma_max", "must be 0..50");
  if (!(fill_holes >= 0 && fill_holes <= 1))
    throw OptionError("fill_holes", "must be in [0, 1]");
  if (mask_edge_px < 0 || mask_edge_px > 20)
    throw OptionError("mask_edge_px", "must be 0..20");
}

namespace {

// One variant's random choices, drawn in a fixed order (so that variant v
// of a seed is the same whether drawn alone or among the others).
struct VariantDraw {
  double roll, squash, gain, gamma, blur, noise, slope, light_angle;
  int edge;
  uint64_t noise_seed;
  bool fill_holes = false;
};

VariantDraw Draw(std::mt19937_64& rng, const AugmentOptions& o) {
  VariantDraw d;
  d.roll = Uniform(rng, -o.roll_deg, o.roll_deg);
  d.squash = 1 - Uniform(rng, 0, o.squash);
  d.gain = 1 + Uniform(rng, -o.gain, o.gain);
  d.gamma = std::exp(Uniform(rng, -o.gamma, o.gamma));
  d.blur = Uniform(rng, 0, o.blur_sigma_max);
  d.noise = Uniform(rng, 0, o.noise_sigma_max);
  d.edge = int(std::lround(Uniform(rng, -o.mask_edge_px - 0.49, o.mask_edge_px + 0.49)));
  d.slope = Uniform(rng, 0, o.gradient);
  d.light_angle = Uniform(rng, 0, 2 * M_PI);
  d.noise_seed = d.noise > 0.05 ? rng() : 0;
  // Drawn only when asked for, so that a seed's variants without it are
  // those of the code before it.
  if (o.fill_holes > 0) d.fill_holes = Uniform(rng, 0, 1) < o.fill_holes;
  return d;
}

// The turned mask's edge moved and its holes filled as `d` says.
void ChangeMask(const VariantDraw& d, cv::Mat* mask) {
  if (d.edge != 0) {
    const cv::Mat disc = cv::getStructuringElement(
        cv::MORPH_ELLIPSE, cv::Size(2 * std::abs(d.edge) + 1, 2 * std::abs(d.edge) + 1));
    if (d.edge > 0)
      cv::dilate(*mask, *mask, disc);
    else
      cv::erode(*mask, *mask, disc);
  }
  if (d.fill_holes) {
    std::vector<std::vector<cv::Point>> outlines;
    cv::findContours(mask->clone(), outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(*mask, outlines, -1, 255, cv::FILLED);
  }
}

// The hand of (grey, mask) changed by `d`; false if nothing of the mask is left.
bool Apply(const cv::Mat& g, const cv::Mat& m, int mask_edge_px, const VariantDraw& d,
           GreyAndMask* out) {
  const cv::Moments moments = cv::moments(m, /*binaryImage=*/true);
  if (moments.m00 <= 0) return false;
  const cv::Point2d centre(moments.m10 / moments.m00, moments.m01 / moments.m00);
  // A canvas that holds the hand turned any way: the diagonal, centred on it.
  const int side = int(std::ceil(std::hypot(g.cols, g.rows))) + 2 * mask_edge_px + 4;
  // Squash across the hand's column, then turn, about the mask's centroid.
  cv::Mat a = cv::getRotationMatrix2D(centre, d.roll, 1.0);
  a.at<double>(0, 0) *= d.squash;
  a.at<double>(1, 0) *= d.squash;
  a.at<double>(0, 2) =
      side / 2.0 - (a.at<double>(0, 0) * centre.x + a.at<double>(0, 1) * centre.y);
  a.at<double>(1, 2) =
      side / 2.0 - (a.at<double>(1, 0) * centre.x + a.at<double>(1, 1) * centre.y);
  cv::Mat g2, m2;
  cv::warpAffine(g, g2, a, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 0);
  cv::warpAffine(m, m2, a, cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 0);
  m2 = m2 >= 128;
  ChangeMask(d, &m2);
  // Contrast, then sharpness, then noise, as a camera would add them.
  cv::Mat f;
  g2.convertTo(f, CV_32F, 1 / 255.0);
  cv::pow(f, d.gamma, f);
  f *= 255 * d.gain;
  if (d.slope > 0) {
    // The ramp runs across the hand's extent on the canvas (its centroid
    // is the canvas's centre; the extent about the original's diagonal / 2).
    const double half = 0.5 * std::hypot(g.cols, g.rows) * d.squash;
    const double ux = std::cos(d.light_angle) / half, uy = std::sin(d.light_angle) / half;
    for (int y = 0; y < f.rows; ++y) {
      float* row = f.ptr<float>(y);
      for (int x = 0; x < f.cols; ++x)
        row[x] *= float(
            std::max(0.0, 1 + d.slope * ((x - side / 2.0) * ux + (y - side / 2.0) * uy)));
    }
  }
  if (d.blur > 0.05) cv::GaussianBlur(f, f, cv::Size(), d.blur);
  if (d.noise > 0.05) {
    cv::Mat n(f.size(), CV_32F);
    cv::RNG cv_rng(d.noise_seed);
    cv_rng.fill(n, cv::RNG::NORMAL, 0, d.noise);
    f += n;
  }
  f.convertTo(g2, CV_8U);  // saturates
  if (cv::countNonZero(m2) == 0) return false;
  *out = {ToImage(g2), ToImage(m2)};
  return true;
}

void CheckInputs(const Image8& grey, const Image8& mask, const AugmentOptions& options) {
  options.Check();
  SLEIGHT_ASSERT(grey.channels == 1 && mask.channels == 1 && grey.width == mask.width &&
                     grey.height == mask.height,
                 "AugmentHand needs a grey image and a mask of one size");
}

}  // namespace

std::vector<GreyAndMask> AugmentHand(const Image8& grey, const Image8& mask,
                                     const AugmentOptions& options) {
  CheckInputs(grey, mask, options);
  std::mt19937_64 rng(SplitMix64(options.seed));
  std::vector<GreyAndMask> out;
  GreyAndMask variant;
  for (int v = 0; v < options.variants; ++v)
    if (Apply(View(grey), View(mask), options.mask_edge_px, Draw(rng, options), &variant))
      out.push_back(variant);
  return out;
}

bool AugmentVariant(const Image8& grey, const Image8& mask, const AugmentOptions& options,
                    int index, GreyAndMask* out) {
  CheckInputs(grey, mask, options);
  std::mt19937_64 rng(SplitMix64(options.seed));
  for (int v = 0; v < index; ++v) Draw(rng, options);
  return Apply(View(grey), View(mask), options.mask_edge_px, Draw(rng, options), out);
}

}  // namespace sleight
