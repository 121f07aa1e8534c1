#include "fit/skin_segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "fit/face_detector.h"
#include "render/cv_image.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {

// The largest 8-connected component of a binary mask; counts the others of
// at least a tenth of its area in `significant`.
cv::Mat LargestComponent(const cv::Mat& binary, int* significant) {
  cv::Mat labels, stats, centroids;
  const int n =
      cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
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
  const cv::Mat kernel = cv::getStructuringElement(
      cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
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
      mask.at<uint8_t>(y, x) =
          c[0] > 30 && model.Distance2(c[1], c[2]) < threshold ? 255 : 0;
    }
  return mask;
}

// The histogram of the photo away from the hand (a margin of a few closing
// radii keeps its blurred edge out), lightly spread to the neighbouring
// bins so that the next frame's slightly different floor still counts.
BackgroundColors BackgroundOf(const cv::Mat& ycrcb, const cv::Mat& hand, int radius,
                              double hand_fraction) {
  BackgroundColors b;
  cv::Mat near_hand;
  const cv::Mat kernel = cv::getStructuringElement(
      cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::dilate(hand, near_hand, kernel, {-1, -1}, 3);
  std::vector<double> counts(BackgroundColors::kBins, 0.0);
  double total = 0;
  for (int y = 0; y < ycrcb.rows; ++y) {
    const uint8_t* p = ycrcb.ptr<uint8_t>(y);
    const uint8_t* m = near_hand.ptr<uint8_t>(y);
    for (int x = 0; x < ycrcb.cols; ++x)
      if (!m[x])
        counts[BackgroundColors::Bin(p[3 * x], p[3 * x + 1], p[3 * x + 2])] += 1,
            total += 1;
  }
  if (total < 100) return b;
  b.hand_fraction = hand_fraction;
  b.fraction.assign(BackgroundColors::kBins, 0.0f);
  constexpr int Y = BackgroundColors::kYBins, C = BackgroundColors::kCBins;
  // A 3 x 3 x 3 box spread, each bin keeping half its own count.
  for (int iy = 0; iy < Y; ++iy)
    for (int ir = 0; ir < C; ++ir)
      for (int ib = 0; ib < C; ++ib) {
        const double c = counts[(iy * C + ir) * C + ib];
        if (c == 0) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dr = -1; dr <= 1; ++dr)
            for (int db = -1; db <= 1; ++db) {
              const int y = iy + dy, r = ir + dr, bb = ib + db;
              if (y < 0 || y >= Y || r < 0 || r >= C || bb < 0 || bb >= C) continue;
              const double share = dy == 0 && dr == 0 && db == 0 ? 0.5 : 0.5 / 26;
              b.fraction[(y * C + r) * C + bb] += float(share * c / total);
            }
      }
  return b;
}

// GrabCut's foreground (255) for `seeds` (GC_* labels) on `image`. It
// works on the seeds' uncertain region (all but sure background) with a
// margin of sure background, scaled down so that this window's longer side
// is at most options.grabcut_hand_side_px (area averaging for the image,
// nearest neighbour for the seeds); the result is grown back bilinearly,
// cut at one half and held to the sure seeds. Outside the window is
// background, as the seeds say.
cv::Mat GrabCutForeground(const cv::Mat& image, const cv::Mat& seeds,
                          const SegmentationOptions& options) {
  cv::Mat bgd, fgd;
  if (options.grabcut_hand_side_px == 0) {
    cv::Mat labels = seeds.clone();
    cv::grabCut(image, labels, cv::Rect(), bgd, fgd, options.grabcut_iterations,
                cv::GC_INIT_WITH_MASK);
    return (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
  }
  cv::Rect window = cv::boundingRect(seeds != cv::GC_BGD);
  const int margin = std::max(8, std::max(window.width, window.height) / 8);
  window = cv::Rect(window.x - margin, window.y - margin, window.width + 2 * margin,
                    window.height + 2 * margin) &
           cv::Rect(0, 0, image.cols, image.rows);
  const double scale = std::min(
      1.0, double(options.grabcut_hand_side_px) / std::max(window.width, window.height));
  const cv::Size small(std::max(1, int(std::lround(window.width * scale))),
                       std::max(1, int(std::lround(window.height * scale))));
  cv::Mat small_image, labels;
  cv::resize(image(window), small_image, small, 0, 0, cv::INTER_AREA);
  cv::resize(seeds(window), labels, small, 0, 0, cv::INTER_NEAREST);
  const int background =
      cv::countNonZero((labels == cv::GC_BGD) | (labels == cv::GC_PR_BGD));
  const int foreground =
      cv::countNonZero((labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD));
  cv::Mat result = cv::Mat::zeros(seeds.size(), CV_8U);
  if (background < 50 || foreground < 50) {  // GrabCut needs both kinds of samples
    result.setTo(255, (seeds == cv::GC_FGD) | (seeds == cv::GC_PR_FGD));
    return result;
  }
  cv::grabCut(small_image, labels, cv::Rect(), bgd, fgd, options.grabcut_iterations,
              cv::GC_INIT_WITH_MASK);
  const cv::Mat small_foreground = (labels == cv::GC_FGD) | (labels == cv::GC_PR_FGD);
  cv::Mat grown;
  cv::resize(small_foreground, grown, window.size(), 0, 0, cv::INTER_LINEAR);
  result(window).setTo(255, grown >= 128);
  result.setTo(0, seeds == cv::GC_BGD);
  result.setTo(255, seeds == cv::GC_FGD);
  return result;
}

}  // namespace

double SkinColorModel::Distance2(double cr, double cb) const {
  const double dr = cr - mean_cr, db = cb - mean_cb;
  const double det = var_cr * var_cb - cov_crcb * cov_crcb;
  return (var_cb * dr * dr - 2 * cov_crcb * dr * db + var_cr * db * db) / det;
}

bool SkinColorModel::BackgroundLikelier(int y, int cr, int cb, int y_spread) const {
  if (background.fraction.empty()) return false;
  const int y_bin = y >> 4;
  float b = 0;
  for (int bin = std::max(0, y_bin - y_spread);
       bin <= std::min(BackgroundColors::kYBins - 1, y_bin + y_spread); ++bin)
    b = std::max(b, background.fraction[BackgroundColors::Bin(16 * bin, cr, cb)]);
  if (b <= 0) return false;
  // The Gaussian's mass in this bin's 8 x 8 chrominance square, spread over
  // the 16 brightness bins.
  const double det = var_cr * var_cb - cov_crcb * cov_crcb;
  const double density = std::exp(-0.5 * Distance2(cr, cb)) / (2 * M_PI * std::sqrt(det));
  const double skin = density * 64 / BackgroundColors::kYBins;
  const double h = std::clamp(background.hand_fraction, 0.01, 0.99);
  return (1 - h) * b > h * skin;
}

void SkinColorModel::Check() const {
  if (!(var_cr > 0 && var_cb > 0 && var_cr * var_cb - cov_crcb * cov_crcb > 0))
    throw OptionError("skin model: the covariance must be positive definite");
}

Json SkinModelToJson(const SkinColorModel& m) {
  Json json{{"space", "YCrCb"},
            {"mean_crcb", {m.mean_cr, m.mean_cb}},
            {"covariance_crcb", {m.var_cr, m.cov_crcb, m.var_cb}},
            {"mean_rgb", {m.mean_rgb[0], m.mean_rgb[1], m.mean_rgb[2]}}};
  if (!m.background.fraction.empty()) {
    // Sparse: [bin, fraction] pairs of the occupied bins.
    Json bins = Json::array();
    for (int i = 0; i < BackgroundColors::kBins; ++i)
      if (m.background.fraction[i] > 0) bins.push_back({i, m.background.fraction[i]});
    json["background"] = {{"bins", "y/16,cr/8,cb/8"},
                          {"hand_fraction", m.background.hand_fraction},
                          {"fractions", bins}};
  }
  return json;
}

namespace {

BackgroundColors BackgroundFromJson(const JsonView& json) {
  json.RejectUnknownKeys({"bins", "hand_fraction", "fractions"});
  if (json.At("bins").String() != "y/16,cr/8,cb/8")
    json.At("bins").Fail("expected \"y/16,cr/8,cb/8\"");
  BackgroundColors b;
  b.hand_fraction = json.At("hand_fraction").NumberIn(0, 1);
  b.fraction.assign(BackgroundColors::kBins, 0.0f);
  double total = 0;
  for (const JsonView& pair : json.At("fractions").Elements()) {
    const std::vector<double> v = pair.Numbers(2);
    if (v[0] < 0 || v[0] >= BackgroundColors::kBins || v[0] != std::floor(v[0]))
      pair.Fail("a bin must be an integer in 0.." +
                std::to_string(BackgroundColors::kBins - 1));
    if (!(v[1] >= 0 && v[1] <= 1)) pair.Fail("a fraction must be in [0, 1]");
    if (b.fraction[size_t(v[0])] > 0)
      pair.Fail("bin " + FormatNumber(v[0]) + " is listed twice");
    b.fraction[size_t(v[0])] = float(v[1]);
    total += v[1];
  }
  // The fractions of the background's pixels in each bin: they add up to 1
  // (a little over, from rounding to float), or to 0 with no background.
  if (total > 1.001)
    json.At("fractions")
        .Fail("the fractions add up to " + FormatNumber(total) + ", more than 1");
  return b;
}

}  // namespace

SkinColorModel SkinModelFromJson(const JsonView& json) {
  json.RejectUnknownKeys(
      {"space", "mean_crcb", "covariance_crcb", "mean_rgb", "background"});
  if (json.At("space").String() != "YCrCb") json.At("space").Fail("expected \"YCrCb\"");
  SkinColorModel m;
  const auto mean = json.At("mean_crcb").Numbers(2);
  const auto cov = json.At("covariance_crcb").Numbers(3);
  const auto rgb = json.At("mean_rgb").Numbers(3);
  // Colours of 8-bit images: anything outside 0..255 is not a skin colour.
  for (double v : mean)
    if (v < 0 || v > 255)
      json.At("mean_crcb").Fail("value " + FormatNumber(v) + " is outside [0, 255]");
  for (double v : rgb)
    if (v < 0 || v > 255)
      json.At("mean_rgb").Fail("value " + FormatNumber(v) + " is outside [0, 255]");
  m.mean_cr = mean[0], m.mean_cb = mean[1];
  m.var_cr = cov[0], m.cov_crcb = cov[1], m.var_cb = cov[2];
  for (int k = 0; k < 3; ++k) m.mean_rgb[k] = rgb[k];
  if (const auto background = json.Find("background"))
    m.background = BackgroundFromJson(*background);
  try {
    m.Check();
  } catch (const OptionError&) {
    json.At("covariance_crcb").Fail("not positive definite");
  }
  return m;
}

void SegmentationOptions::Check() const {
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20))
    throw OptionError("blur_sigma_px", "must be in [0, 20]");
  if (!(prior_threshold > 0)) throw OptionError("prior_threshold", "must be positive");
  if (closing_radius_px < 0 || closing_radius_px > 50)
    throw OptionError("closing_radius_px", "must be 0..50");
  if (grabcut_iterations < 0 || grabcut_iterations > 20)
    throw OptionError("grabcut_iterations", "must be 0..20");
  if (grabcut_hand_side_px != 0 &&
      (grabcut_hand_side_px < 32 || grabcut_hand_side_px > 8192))
    throw OptionError("grabcut_hand_side_px",
                      "0 (the whole photo at full size) or 32..8192 pixels");
}

bool SpansTheImage(const cv::Rect& box, double area_px, const cv::Size& image,
                   double max_fraction) {
  const bool every_border = box.x <= 0 && box.y <= 0 &&
                            box.x + box.width >= image.width &&
                            box.y + box.height >= image.height;
  return every_border || area_px > max_fraction * double(image.width) * image.height;
}

namespace {

// GrabCut on the unsmoothed photo, seeded from the prior's mask: its
// component is probably hand, its eroded core surely; far from it surely
// background, and so are the erased faces. Replaces `mask` and refits
// `skin` if GrabCut keeps a region.
void RefineWithGrabCut(const cv::Mat& image, const cv::Mat& ycrcb, const cv::Mat& smooth,
                       int radius, const cv::Mat& face_region,
                       const SegmentationOptions& options, cv::Mat* mask,
                       SkinColorModel* skin) {
  cv::Mat seeds(mask->size(), CV_8U, cv::Scalar(cv::GC_PR_BGD));
  const cv::Mat kernel = cv::getStructuringElement(
      cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::Mat core, halo;
  cv::erode(*mask, core, kernel, {-1, -1}, 2);
  cv::dilate(*mask, halo, kernel, {-1, -1}, 6);
  seeds.setTo(cv::GC_BGD, halo == 0);
  seeds.setTo(cv::GC_PR_FGD, *mask);
  seeds.setTo(cv::GC_FGD, core);
  if (!face_region.empty()) seeds.setTo(cv::GC_BGD, face_region);
  // On the unsmoothed photo, and with only a light closing afterwards: the
  // boundary it finds is sharper than the prior's, and closing would fill
  // the gaps between spread fingers. GrabCut needs both kinds of samples.
  const int background =
      cv::countNonZero((seeds == cv::GC_BGD) | (seeds == cv::GC_PR_BGD));
  if (background <= 100) return;
  // GrabCut seeds its colour models with k-means on OpenCV's per-thread
  // generator: fix it, so that a photo segments the same on any thread.
  cv::theRNG().state = 0x5eed;
  const cv::Mat refined = GrabCutForeground(image, seeds, options);
  int components =
      0;  // the other hands were seeded as background: keep the prior's count
  cv::Mat candidate = LargestComponent(Close(refined, 1), &components);
  if (cv::countNonZero(candidate) > 0) {
    *mask = candidate;
    *skin = ModelOf(ycrcb, smooth, *mask, *skin);
  }
}

// The warnings of a mask with `mask_area` pixels: no hand (it spans the
// image, or is too small: the mask is cleared), several regions, faces left
// out.
void JudgeMask(int mask_area, const SegmentationOptions& options, cv::Mat* mask,
               Segmentation* result) {
  const std::string faces_left_out =
      result->faces == 0   ? ""
      : result->faces == 1 ? "a face was left out"
                           : std::to_string(result->faces) + " faces were left out";
  const bool spans =
      mask_area > 0 && SpansTheImage(cv::boundingRect(*mask), mask_area, mask->size());
  if (spans) {
    result->warning = "no hand found (the skin-coloured region " +
                      std::string(result->area_fraction > 0.9 ? "covers most of the image"
                                                              : "touches every border") +
                      ": a wall, or skin filling the view, not a hand)";
    mask->setTo(0);
    result->area_fraction = 0;
  } else if (result->area_fraction < options.min_area_fraction) {
    result->warning = "no hand found (no skin-coloured region of at least " +
                      std::to_string(int(100 * options.min_area_fraction)) +
                      "% of the image" +
                      (faces_left_out.empty() ? "" : "; " + faces_left_out) + ")";
    mask->setTo(0);
  } else if (result->components > 1) {
    result->warning = std::to_string(result->components) +
                      " skin-coloured regions of similar size (two hands, or a face?); "
                      "kept the largest";
  }
  if (!faces_left_out.empty() && !spans &&
      result->area_fraction >= options.min_area_fraction)
    result->warning += (result->warning.empty() ? "" : "; ") + faces_left_out;
}

}  // namespace

Segmentation SegmentSkin(const Image8& rgb, const SkinColorModel& prior,
                         const SegmentationOptions& options) {
  options.Check();
  prior.Check();
  SLEIGHT_ASSERT(rgb.channels == 3 && !rgb.empty(), "SegmentSkin needs an RGB image");
  Segmentation result;
  if (rgb.width < 32 || rgb.height < 32) {
    result.warning = "no hand found (the image is " + std::to_string(rgb.width) + "x" +
                     std::to_string(rgb.height) +
                     ": too small to hold a hand; at least 32x32)";
    result.mask = Image8(rgb.width, rgb.height, 1);
    return result;
  }
  const cv::Mat image = View(rgb);
  cv::Mat smooth;
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(image, smooth, cv::Size(), options.blur_sigma_px);
  } else {
    smooth = image;
  }
  cv::Mat ycrcb;
  cv::cvtColor(smooth, ycrcb, cv::COLOR_RGB2YCrCb);
  const int radius =
      std::max(1, int(std::lround(options.closing_radius_px *
                                  std::max(rgb.width, rgb.height) / 400.0)));

  cv::Mat likely = Likely(ycrcb, prior, options.prior_threshold);
  cv::Mat face_region;  // where faces were erased: GrabCut must not take them back
  if (options.erase_faces)
    result.faces =
        EraseFaces(FaceDetector::Shared().Detect(rgb), 1.0, &likely, &face_region);
  cv::Mat mask = LargestComponent(Close(likely, radius), &result.components);
  SkinColorModel skin = ModelOf(ycrcb, smooth, mask, prior);
  if (options.refine_with_grabcut && cv::countNonZero(mask) > 100)
    RefineWithGrabCut(image, ycrcb, smooth, radius, face_region, options, &mask, &skin);

  result.skin = skin;
  const int mask_area = cv::countNonZero(mask);
  result.area_fraction = double(mask_area) / (rgb.width * rgb.height);
  result.skin.background = BackgroundOf(ycrcb, mask, radius, result.area_fraction);
  JudgeMask(mask_area, options, &mask, &result);
  result.mask = Image8(rgb.width, rgb.height, 1);
  std::memcpy(result.mask.pixels.data(), mask.data, result.mask.pixels.size());
  return result;
}

}  // namespace sleight
