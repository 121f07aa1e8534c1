#include "track/hand_regions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "render/cv_image.h"
#include "util/error.h"

namespace sleight {
namespace {

// Geometry of a mask crop, moved to input pixels: offset (x0, y0) in working
// pixels, `scale` working pixels per input pixel.
void SetGeometry(const Image8& mask, double x0, double y0, double scale,
                 HandRegion* region) {
  const Circle c = CircumCircle(mask);
  region->circle = {(c.cx + x0) / scale, (c.cy + y0) / scale, c.radius / scale};
  Ellipse e = MomentEllipse(mask);
  e.cx = (e.cx + x0) / scale;
  e.cy = (e.cy + y0) / scale;
  e.major /= scale;
  e.minor /= scale;
  region->ellipse = e;
}

}  // namespace

void RegionOptions::Check() const {
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20))
    throw OptionError("blur_sigma_px", "must be 0..20");
  if (!(skin_threshold > 0 && skin_threshold <= 1000))
    throw OptionError("skin_threshold", "must be in (0, 1000]");
  if (!(closing_fraction >= 0 && closing_fraction <= 0.1))
    throw OptionError("closing_fraction", "must be 0..0.1");
  if (!(min_area_fraction >= 0 && min_area_fraction < max_area_fraction &&
        max_area_fraction <= 1))
    throw OptionError("min_area_fraction",
                      "must be in [0, max_area_fraction) and max_area_fraction at most 1",
                      {"max_area_fraction"});
  if (background_spread < 0 || background_spread > 15)
    throw OptionError("background_spread", "must be 0..15");
  if (max_regions < 1 || max_regions > 16)
    throw OptionError("max_regions", "must be 1..16");
  if (work_side != 0 && (work_side < 64 || work_side > 8192))
    throw OptionError("work_side", "must be 0 or 64..8192");
  if (!(forearm_cut_radii == 0 || (forearm_cut_radii >= 0.5 && forearm_cut_radii <= 10)))
    throw OptionError("forearm_cut_radii", "must be 0 (never) or 0.5..10 palm radii");
}

HandRegionFinder::HandRegionFinder(const SkinColorModel& skin,
                                   const RegionOptions& options)
    : options_(options), table_(16 * 256 * 256) {
  options.Check();
  skin.Check();
  for (int cr = 0; cr < 256; ++cr)
    for (int cb = 0; cb < 256; ++cb) {
      if (skin.Distance2(cr, cb) > options.skin_threshold) continue;
      for (int y = 0; y < 16; ++y)
        table_[(y * 256 + cr) * 256 + cb] =
            options.use_background &&
                    skin.BackgroundLikelier(16 * y + 8, cr, cb, options.background_spread)
                ? 0
                : 255;
    }
}

namespace {

// The skin pixels of a YCrCb image through the finder's table (255 skin, 0 not).
cv::Mat LookUpSkin(const cv::Mat& ycrcb, const std::vector<uint8_t>& table) {
  cv::Mat skin(ycrcb.rows, ycrcb.cols, CV_8UC1);
  for (int y = 0; y < ycrcb.rows; ++y) {
    const uint8_t* p = ycrcb.ptr<uint8_t>(y);
    uint8_t* s = skin.ptr<uint8_t>(y);
    for (int x = 0; x < ycrcb.cols; ++x)
      s[x] = table[((p[3 * x] >> 4) * 256 + p[3 * x + 1]) * 256 + p[3 * x + 2]];
  }
  return skin;
}

cv::Rect Box(const cv::Mat& stats, int label) {
  return cv::Rect(
      stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
      stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
}

// The labels of the components that may be hands, largest first, at most
// options.max_regions: large enough, and not skin across the whole image.
std::vector<int> CandidateComponents(const cv::Mat& stats, int n, const cv::Size& size,
                                     const RegionOptions& options) {
  const double pixels = double(size.height) * size.width;
  std::vector<int> keep;
  for (int i = 1; i < n; ++i) {
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    // Skin touching all four borders is a wall or a close-up, not a hand.
    if (area >= options.min_area_fraction * pixels &&
        !SpansTheImage(Box(stats, i), area, size, options.max_area_fraction))
      keep.push_back(i);
  }
  std::sort(keep.begin(), keep.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  if (int(keep.size()) > options.max_regions) keep.resize(options.max_regions);
  return keep;
}

// Component `label` of the work image as a region in input pixels, its
// forearm cut off if it enters from the border; false if nothing is left.
bool ComponentRegion(const cv::Mat& labels, const cv::Mat& stats, int label,
                     const cv::Mat& grey, double scale, const RegionOptions& options,
                     HandRegion* region) {
  cv::Rect box = Box(stats, label);
  Image8 mask = ToImage(labels(box) == label);
  double entry_x, entry_y, entry_width;
  if (options.forearm_cut_radii > 0 &&
      BorderEntry(View(mask), box, grey.size(), &entry_x, &entry_y, &entry_width) &&
      CutForearm(&mask, entry_x, entry_y, entry_width, options.forearm_cut_radii)) {
    const cv::Rect kept = cv::boundingRect(View(mask));
    if (kept.area() == 0) return false;
    mask = ToImage(View(mask)(kept));
    box = cv::Rect(box.x + kept.x, box.y + kept.y, kept.width, kept.height);
  }
  region->work_scale = scale;
  region->work_x = box.x;
  region->work_y = box.y;
  region->area_px = cv::countNonZero(View(mask)) / (scale * scale);
  region->x = int(box.x / scale);
  region->y = int(box.y / scale);
  region->width = int(std::ceil(box.width / scale));
  region->height = int(std::ceil(box.height / scale));
  region->mask = std::move(mask);
  region->grey = ToImage(grey(box));
  SetGeometry(region->mask, box.x, box.y, scale, region);
  return true;
}

}  // namespace

std::vector<HandRegion> HandRegionFinder::Find(const Image8& rgb,
                                               const std::vector<FaceBox>& faces,
                                               int* faces_erased) const {
  SLEIGHT_ASSERT(rgb.channels == 3, "Find needs an RGB frame");
  cv::Mat work;
  const double scale =
      options_.work_side > 0 ? ReduceToSide(View(rgb), options_.work_side, &work) : 1;
  if (options_.work_side == 0) work = View(rgb);
  cv::Mat smooth = work;
  const double sigma = options_.blur_sigma_px * scale;
  if (sigma > 0.3) cv::GaussianBlur(work, smooth, cv::Size(), sigma);
  cv::Mat ycrcb, grey;
  cv::cvtColor(smooth, ycrcb, cv::COLOR_RGB2YCrCb);
  cv::cvtColor(work, grey, cv::COLOR_RGB2GRAY);
  cv::Mat skin = LookUpSkin(ycrcb, table_);
  // Before the closing, which would fill the eyes' holes that tell a face.
  const int erased = faces.empty() ? 0 : EraseFaces(faces, scale, &skin);
  if (faces_erased) *faces_erased = erased;
  const int radius = std::max(
      1, int(std::lround(options_.closing_fraction * std::max(work.cols, work.rows))));
  const cv::Mat kernel = cv::getStructuringElement(
      cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::morphologyEx(skin, skin, cv::MORPH_CLOSE, kernel);

  cv::Mat labels, stats, centroids;
  const int n =
      cv::connectedComponentsWithStats(skin, labels, stats, centroids, 8, CV_32S);
  std::vector<HandRegion> regions;
  for (int label : CandidateComponents(stats, n, work.size(), options_)) {
    HandRegion region;
    if (ComponentRegion(labels, stats, label, grey, scale, options_, &region))
      regions.push_back(std::move(region));
  }
  return regions;
}

HandRegion RegionFromMask(const Image8& grey, const Image8& mask) {
  SLEIGHT_ASSERT(grey.channels == 1 && mask.channels == 1 && grey.width == mask.width &&
                     grey.height == mask.height,
                 "RegionFromMask needs a grey image and a mask of one size");
  HandRegion region;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(View(mask) > 0, labels, stats, centroids,
                                                 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (best == 0 ||
        stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA))
      best = i;
  if (best == 0) return region;
  const cv::Rect box(
      stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
      stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
  region.x = box.x;
  region.y = box.y;
  region.width = box.width;
  region.height = box.height;
  region.area_px = stats.at<int>(best, cv::CC_STAT_AREA);
  region.mask = ToImage(labels(box) == best);
  region.grey = ToImage(View(grey)(box));
  SetGeometry(region.mask, box.x, box.y, 1, &region);
  return region;
}

HandRegion RegionOfPhoto(const Image8& rgb, const SkinColorModel& prior,
                         const SegmentationOptions& options, std::string* warning) {
  const Segmentation s = SegmentSkin(rgb, prior, options);
  if (warning) *warning = s.warning;
  if (s.mask.empty()) return {};
  return RegionFromMask(GreyOf(rgb), s.mask);
}

Image8 DrawRegions(const Image8& rgb, const std::vector<HandRegion>& regions,
                   int out_width, const std::vector<FaceBox>& faces) {
  SLEIGHT_ASSERT(rgb.channels == 3, "DrawRegions needs an RGB image");
  cv::Mat out = View(rgb).clone();
  const int thickness =
      std::max(1, int(std::lround(std::max(out.cols, out.rows) / 300.0)));
  for (const FaceBox& f : faces)
    cv::rectangle(out, cv::Rect(int(f.x), int(f.y), int(f.width), int(f.height)),
                  cv::Scalar(230, 40, 40), thickness, cv::LINE_AA);
  for (const HandRegion& r : regions) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(View(r.mask).clone(), contours, cv::RETR_EXTERNAL,
                     cv::CHAIN_APPROX_SIMPLE);
    for (std::vector<cv::Point>& contour : contours)
      for (cv::Point& p : contour)
        p = cv::Point(int(std::lround(r.x + p.x / r.work_scale)),
                      int(std::lround(r.y + p.y / r.work_scale)));
    cv::polylines(out, contours, true, cv::Scalar(40, 230, 40), thickness, cv::LINE_AA);
    cv::circle(out, cv::Point(int(r.circle.cx), int(r.circle.cy)), int(r.circle.radius),
               cv::Scalar(240, 220, 30), thickness, cv::LINE_AA);
    const double a = r.ellipse.angle_deg * M_PI / 180, half = r.ellipse.major / 2;
    const cv::Point2d centre(r.ellipse.cx, r.ellipse.cy),
        axis(std::cos(a) * half, -std::sin(a) * half);
    cv::line(out, centre - axis, centre + axis, cv::Scalar(230, 40, 230), thickness,
             cv::LINE_AA);
  }
  if (out_width > 0 && out.cols > out_width)
    cv::resize(out, out,
               cv::Size(out_width, std::max(1, out.rows * out_width / out.cols)), 0, 0,
               cv::INTER_AREA);
  return ToImage(out);
}

Image8 GreyOf(const Image8& rgb) {
  SLEIGHT_ASSERT(rgb.channels == 3, "GreyOf needs an RGB image");
  cv::Mat grey;
  cv::cvtColor(View(rgb), grey, cv::COLOR_RGB2GRAY);
  return ToImage(grey);
}

}  // namespace sleight
