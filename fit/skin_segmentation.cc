#include "fit/skin_segmentation.h"

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "util/error.h"

namespace sleight {
namespace {

cv::Mat View(const Image8& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels),
                 const_cast<uint8_t*>(image.pixels.data()));
}

// The largest 8-connected component of a binary mask; counts the others of
// at least a tenth of its area in `significant`.
cv::Mat LargestComponent(const cv::Mat& binary, int* significant) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  int best = 0, best_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area > best_area) best = i, best_area = area;
  }
  *significant = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) * 10 >= best_area) ++*significant;
  cv::Mat out = cv::Mat::zeros(binary.size(), CV_8U);
  if (best > 0) out.setTo(255, labels == best);
  return out;
}

cv::Mat Close(const cv::Mat& mask, int radius) {
  if (radius <= 0) return mask;
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::Mat closed;
  cv::morphologyEx(mask, closed, cv::MORPH_CLOSE, kernel);
  return closed;
}

SkinColorModel ModelOf(const cv::Mat& ycrcb, const cv::Mat& rgb, const cv::Mat& mask,
                       const SkinColorModel& fallback) {
  double n = 0, cr = 0, cb = 0, rgb_sum[3] = {0, 0, 0};
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<uint8_t>(y, x)) continue;
      const cv::Vec3b c = ycrcb.at<cv::Vec3b>(y, x), p = rgb.at<cv::Vec3b>(y, x);
      cr += c[1], cb += c[2], n += 1;
      for (int k = 0; k < 3; ++k) rgb_sum[k] += p[k];
    }
  if (n < 50) return fallback;
  SkinColorModel m;
  m.mean_cr = cr / n;
  m.mean_cb = cb / n;
  double vrr = 0, vbb = 0, vrb = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (!mask.at<uint8_t>(y, x)) continue;
      const cv::Vec3b c = ycrcb.at<cv::Vec3b>(y, x);
      const double dr = c[1] - m.mean_cr, db = c[2] - m.mean_cb;
      vrr += dr * dr, vbb += db * db, vrb += dr * db;
    }
  // A floor keeps the model usable under other light than the photo's.
  m.var_cr = std::max(vrr / n, 4.0);
  m.var_cb = std::max(vbb / n, 4.0);
  m.cov_crcb = vrb / n;
  const double det = m.var_cr * m.var_cb - m.cov_crcb * m.cov_crcb;
  if (det <= 1.0) m.cov_crcb = 0;
  for (int k = 0; k < 3; ++k) m.mean_rgb[k] = rgb_sum[k] / n;
  return m;
}

cv::Mat Likely(const cv::Mat& ycrcb, const SkinColorModel& model, double threshold) {
  cv::Mat mask(ycrcb.size(), CV_8U);
  for (int y = 0; y < ycrcb.rows; ++y)
    for (int x = 0; x < ycrcb.cols; ++x) {
      const cv::Vec3b c = ycrcb.at<cv::Vec3b>(y, x);
      // Very dark pixels carry no chrominance to speak of.
      mask.at<uint8_t>(y, x) = c[0] > 30 && model.Distance2(c[1], c[2]) < threshold ? 255 : 0;
    }
  return mask;
}

}  // namespace

double SkinColorModel::Distance2(double cr, double cb) const {
  const double dr = cr - mean_cr, db = cb - mean_cb;
  const double det = var_cr * var_cb - cov_crcb * cov_crcb;
  return (var_cb * dr * dr - 2 * cov_crcb * dr * db + var_cr * db * db) / det;
}

void SkinColorModel::Check() const {
  if (!(var_cr > 0 && var_cb > 0 && var_cr * var_cb - cov_crcb * cov_crcb > 0))
    throw OptionError("skin model: the covariance must be positive definite");
}

Json SkinModelToJson(const SkinColorModel& m) {
  return Json{{"space", "YCrCb"},
              {"mean_crcb", {m.mean_cr, m.mean_cb}},
              {"covariance_crcb", {m.var_cr, m.cov_crcb, m.var_cb}},
              {"mean_rgb", {m.mean_rgb[0], m.mean_rgb[1], m.mean_rgb[2]}}};
}

SkinColorModel SkinModelFromJson(const JsonView& json) {
  json.RejectUnknownKeys({"space", "mean_crcb", "covariance_crcb", "mean_rgb"});
  if (json.At("space").String() != "YCrCb") json.At("space").Fail("expected \"YCrCb\"");
  SkinColorModel m;
  const auto mean = json.At("mean_crcb").Numbers(2);
  const auto cov = json.At("covariance_crcb").Numbers(3);
  const auto rgb = json.At("mean_rgb").Numbers(3);
  m.mean_cr = mean[0], m.mean_cb = mean[1];
  m.var_cr = cov[0], m.cov_crcb = cov[1], m.var_cb = cov[2];
  for (int k = 0; k < 3; ++k) m.mean_rgb[k] = rgb[k];
  try {
    m.Check();
  } catch (const OptionError&) {
    json.At("covariance_crcb").Fail("not positive definite");
  }
  return m;
}

void SegmentationOptions::Check() const {
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20)) throw OptionError("segmentation: blur sigma in [0, 20]");
  if (!(prior_threshold > 0)) throw OptionError("segmentation: threshold must be positive");
  if (closing_radius_px < 0 || closing_radius_px > 50) throw OptionError("segmentation: closing radius 0..50");
  if (grabcut_iterations < 0 || grabcut_iterations > 20) throw OptionError("segmentation: GrabCut iterations 0..20");
}

Segmentation SegmentSkin(const Image8& rgb, const SkinColorModel& prior,
                         const SegmentationOptions& options) {
  options.Check();
  prior.Check();
  SLEIGHT_ASSERT(rgb.channels == 3 && !rgb.empty(), "SegmentSkin needs an RGB image");
  Segmentation result;
  const cv::Mat image = View(rgb);
  cv::Mat smooth;
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(image, smooth, cv::Size(), options.blur_sigma_px);
  } else {
    smooth = image;
  }
  cv::Mat ycrcb;
  cv::cvtColor(smooth, ycrcb, cv::COLOR_RGB2YCrCb);
  const int radius = std::max(1, int(std::lround(options.closing_radius_px *
                                                 std::max(rgb.width, rgb.height) / 400.0)));

  cv::Mat mask = LargestComponent(Close(Likely(ycrcb, prior, options.prior_threshold), radius),
                                  &result.components);
  SkinColorModel skin = ModelOf(ycrcb, smooth, mask, prior);

  if (options.refine_with_grabcut && cv::countNonZero(mask) > 100) {
    // Seed GrabCut: the prior's component is probably hand, its eroded core
    // surely; far from it surely background.
    cv::Mat seeds(mask.size(), CV_8U, cv::Scalar(cv::GC_PR_BGD));
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
    cv::Mat core, halo;
    cv::erode(mask, core, kernel, {-1, -1}, 2);
    cv::dilate(mask, halo, kernel, {-1, -1}, 6);
    seeds.setTo(cv::GC_BGD, halo == 0);
    seeds.setTo(cv::GC_PR_FGD, mask);
    seeds.setTo(cv::GC_FGD, core);
    // On the unsmoothed photo, and with only a light closing afterwards: the
    // boundary it finds is sharper than the prior's, and closing would fill
    // the gaps between spread fingers. GrabCut needs both kinds of samples.
    const int background = cv::countNonZero((seeds == cv::GC_BGD) | (seeds == cv::GC_PR_BGD));
    if (background > 100) {
      cv::Mat bgd, fgd;
      // GrabCut seeds its colour models with k-means on OpenCV's per-thread
      // generator: fix it, so that a photo segments the same on any thread.
      cv::theRNG().state = 0x5eed;
      cv::grabCut(image, seeds, cv::Rect(), bgd, fgd, options.grabcut_iterations, cv::GC_INIT_WITH_MASK);
      cv::Mat refined = (seeds == cv::GC_FGD) | (seeds == cv::GC_PR_FGD);
      int components = 0;  // the other hands were seeded as background: keep the prior's count
      cv::Mat candidate = LargestComponent(Close(refined, 1), &components);
      if (cv::countNonZero(candidate) > 0) {
        mask = candidate;
        skin = ModelOf(ycrcb, smooth, mask, skin);
      }
    }
  }

  result.skin = skin;
  result.area_fraction = double(cv::countNonZero(mask)) / (rgb.width * rgb.height);
  if (result.area_fraction < options.min_area_fraction) {
    result.warning = "no hand found (no skin-coloured region of at least " +
                     std::to_string(int(100 * options.min_area_fraction)) + "% of the image)";
    mask.setTo(0);
  } else if (result.components > 1) {
    result.warning = std::to_string(result.components) +
                     " skin-coloured regions of similar size (two hands, or a face?); kept the largest";
  }
  result.mask = Image8(rgb.width, rgb.height, 1);
  std::memcpy(result.mask.pixels.data(), mask.data, result.mask.pixels.size());
  return result;
}

}  // namespace sleight
