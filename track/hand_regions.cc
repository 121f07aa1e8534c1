#include "track/hand_regions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "util/error.h"

namespace sleight {
namespace {

cv::Mat View(const Image8& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), const_cast<uint8_t*>(image.pixels.data()));
}

Image8 ToImage(const cv::Mat& mat) {
  SLEIGHT_ASSERT(mat.depth() == CV_8U, "8-bit image");
  Image8 out(mat.cols, mat.rows, mat.channels());
  for (int y = 0; y < mat.rows; ++y) std::memcpy(out.row(y), mat.ptr(y), size_t(mat.cols) * mat.channels());
  return out;
}

// Geometry of a mask crop, moved to input pixels: offset (x0, y0) in working
// pixels, `scale` working pixels per input pixel.
void SetGeometry(const Image8& mask, double x0, double y0, double scale, HandRegion* region) {
  const Circle c = CircumCircle(mask);
  region->circle = {(c.cx + x0) / scale, (c.cy + y0) / scale, c.radius / scale};
  Ellipse e = MomentEllipse(mask);
  e.cx = (e.cx + x0) / scale;
  e.cy = (e.cy + y0) / scale;
  e.major /= scale;
  e.minor /= scale;
  region->ellipse = e;
}

// Where the arm enters: the middle of the longest run of the component's
// pixels along the frame's border (a thumb or a fingertip may touch the
// border too, in shorter runs). In box pixels; false if it does not touch.
bool BorderEntry(const cv::Mat& component, const cv::Rect& box, cv::Size frame, double* x, double* y) {
  // The frame's perimeter as one closed path, clockwise from the top left.
  std::vector<cv::Point> path;
  for (int u = 0; u < frame.width; ++u) path.emplace_back(u, 0);
  for (int v = 1; v < frame.height; ++v) path.emplace_back(frame.width - 1, v);
  for (int u = frame.width - 2; u >= 0; --u) path.emplace_back(u, frame.height - 1);
  for (int v = frame.height - 2; v > 0; --v) path.emplace_back(0, v);
  const int n = int(path.size());
  auto on = [&](int i) {
    const cv::Point p = path[((i % n) + n) % n];
    return box.contains(p) && component.at<uint8_t>(p.y - box.y, p.x - box.x) != 0;
  };
  // Start the walk just after a pixel off the component, so no run wraps.
  int start = 0;
  while (start < n && on(start)) ++start;
  if (start == n) return false;  // the component is the whole border
  int best_begin = 0, best_length = 0;
  for (int i = 1; i <= n;) {
    if (!on(start + i)) { ++i; continue; }
    int length = 0;
    while (i + length <= n && on(start + i + length)) ++length;
    if (length > best_length) best_begin = start + i, best_length = length;
    i += length;
  }
  if (best_length < 3) return false;
  double sx = 0, sy = 0;
  for (int k = 0; k < best_length; ++k) {
    const cv::Point p = path[(best_begin + k) % n];
    sx += p.x - box.x;
    sy += p.y - box.y;
  }
  *x = sx / best_length;
  *y = sy / best_length;
  return true;
}

// The palm-to-tip distance is about three to four inscribed palm radii for
// an open hand, one for a fist, and six or more on the forearm.
constexpr double kMaxTipDistanceInPalmRadii = 4.5;
// A "palm" much thinner than the region's thickest part is a fingertip:
// the search failed, and the region is left whole.
constexpr double kMinPalmToThickest = 0.5;

}  // namespace

bool CutForearm(Image8* mask, double entry_x, double entry_y, double cut_radii, ForearmCut* cut) {
  cv::Mat m = View(*mask);
  // The farthest pixel from the entry: a fingertip, or the fist's end.
  double tip_x = 0, tip_y = 0, far2 = -1;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      if (!m.at<uint8_t>(y, x)) continue;
      const double d2 = (x - entry_x) * (x - entry_x) + (y - entry_y) * (y - entry_y);
      if (d2 > far2) far2 = d2, tip_x = x, tip_y = y;
    }
  if (far2 < 0) return false;
  // Inscribed radii; the padding makes the frame's border count as outside.
  cv::Mat padded, distance;
  cv::copyMakeBorder(m, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::distanceTransform(padded, distance, cv::DIST_L2, cv::DIST_MASK_5);
  double best = 0, palm_x = 0, palm_y = 0, thickest = 0;
  for (int y = 0; y < m.rows; ++y) {
    const float* d = distance.ptr<float>(y + 1) + 1;
    for (int x = 0; x < m.cols; ++x) {
      thickest = std::max<double>(thickest, d[x]);
      if (d[x] <= best) continue;
      const double to_tip = std::hypot(x - tip_x, y - tip_y);
      if (to_tip <= kMaxTipDistanceInPalmRadii * d[x]) best = d[x], palm_x = x, palm_y = y;
    }
  }
  if (best < 2 || best < kMinPalmToThickest * thickest) return false;
  double ux = entry_x - palm_x, uy = entry_y - palm_y;
  const double length = std::hypot(ux, uy);
  if (length < 1e-6) return false;
  ux /= length;
  uy /= length;
  const double limit = cut_radii * best;
  for (int y = 0; y < m.rows; ++y) {
    uint8_t* row = m.ptr<uint8_t>(y);
    for (int x = 0; x < m.cols; ++x)
      if (row[x] && (x - palm_x) * ux + (y - palm_y) * uy > limit) row[x] = 0;
  }
  // What stays on the palm's side of the cut, in one piece.
  cv::Mat labels;
  cv::connectedComponents(m, labels, 8, CV_32S);
  const int palm_label = labels.at<int>(int(palm_y), int(palm_x));
  if (palm_label > 0) m.setTo(0, labels != palm_label);
  if (cut) *cut = {palm_x, palm_y, best, entry_x, entry_y};
  return true;
}

void RegionOptions::Check() const {
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 20)) throw OptionError("regions: blur_sigma_px must be 0..20");
  if (!(skin_threshold > 0 && skin_threshold <= 1000)) throw OptionError("--skin-threshold: must be in (0, 1000]");
  if (!(closing_fraction >= 0 && closing_fraction <= 0.1)) throw OptionError("regions: closing_fraction must be 0..0.1");
  if (!(min_area_fraction >= 0 && min_area_fraction < max_area_fraction && max_area_fraction <= 1))
    throw OptionError("--min-area: must be in [0, max area) and max area at most 1");
  if (max_regions < 1 || max_regions > 16) throw OptionError("regions: max_regions must be 1..16");
  if (work_width != 0 && (work_width < 64 || work_width > 8192))
    throw OptionError("--work-width: must be 0 or 64..8192");
  if (!(forearm_cut_radii == 0 || (forearm_cut_radii >= 0.5 && forearm_cut_radii <= 10)))
    throw OptionError("--forearm-cut: must be 0 (never) or 0.5..10 palm radii");
}

HandRegionFinder::HandRegionFinder(const SkinColorModel& skin, const RegionOptions& options)
    : options_(options), table_(16 * 256 * 256) {
  options.Check();
  skin.Check();
  for (int cr = 0; cr < 256; ++cr)
    for (int cb = 0; cb < 256; ++cb) {
      if (skin.Distance2(cr, cb) > options.skin_threshold) continue;
      for (int y = 0; y < 16; ++y)
        table_[(y * 256 + cr) * 256 + cb] =
            options.use_background && skin.BackgroundLikelier(16 * y + 8, cr, cb) ? 0 : 255;
    }
}

std::vector<HandRegion> HandRegionFinder::Find(const Image8& rgb) const {
  SLEIGHT_ASSERT(rgb.channels == 3, "Find needs an RGB frame");
  cv::Mat frame = View(rgb), work;
  double scale = 1;
  if (options_.work_width > 0 && rgb.width > options_.work_width) {
    scale = double(options_.work_width) / rgb.width;
    cv::resize(frame, work, cv::Size(options_.work_width, std::max(1, int(std::lround(rgb.height * scale)))), 0,
               0, cv::INTER_AREA);
  } else {
    work = frame;
  }
  cv::Mat smooth = work;
  const double sigma = options_.blur_sigma_px * scale;
  if (sigma > 0.3) cv::GaussianBlur(work, smooth, cv::Size(), sigma);
  cv::Mat ycrcb, grey;
  cv::cvtColor(smooth, ycrcb, cv::COLOR_RGB2YCrCb);
  cv::cvtColor(work, grey, cv::COLOR_RGB2GRAY);
  cv::Mat skin(work.rows, work.cols, CV_8UC1);
  for (int y = 0; y < work.rows; ++y) {
    const uint8_t* p = ycrcb.ptr<uint8_t>(y);
    uint8_t* s = skin.ptr<uint8_t>(y);
    for (int x = 0; x < work.cols; ++x) s[x] = table_[((p[3 * x] >> 4) * 256 + p[3 * x + 1]) * 256 + p[3 * x + 2]];
  }
  const int radius = std::max(1, int(std::lround(options_.closing_fraction * std::max(work.cols, work.rows))));
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::morphologyEx(skin, skin, cv::MORPH_CLOSE, kernel);

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(skin, labels, stats, centroids, 8, CV_32S);
  const double pixels = double(work.rows) * work.cols;
  std::vector<int> keep;
  for (int i = 1; i < n; ++i) {
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area >= options_.min_area_fraction * pixels && area <= options_.max_area_fraction * pixels) keep.push_back(i);
  }
  std::sort(keep.begin(), keep.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  if (int(keep.size()) > options_.max_regions) keep.resize(options_.max_regions);

  std::vector<HandRegion> regions;
  for (int label : keep) {
    cv::Rect box(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                 stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    Image8 mask = ToImage(labels(box) == label);
    double entry_x, entry_y;
    if (options_.forearm_cut_radii > 0 && BorderEntry(View(mask), box, work.size(), &entry_x, &entry_y) &&
        CutForearm(&mask, entry_x, entry_y, options_.forearm_cut_radii)) {
      const cv::Rect kept = cv::boundingRect(View(mask));
      if (kept.area() == 0) continue;
      mask = ToImage(View(mask)(kept));
      box = cv::Rect(box.x + kept.x, box.y + kept.y, kept.width, kept.height);
    }
    HandRegion region;
    region.work_scale = scale;
    region.area_px = cv::countNonZero(View(mask)) / (scale * scale);
    region.x = int(box.x / scale);
    region.y = int(box.y / scale);
    region.width = int(std::ceil(box.width / scale));
    region.height = int(std::ceil(box.height / scale));
    region.mask = std::move(mask);
    region.grey = ToImage(grey(box));
    SetGeometry(region.mask, box.x, box.y, scale, &region);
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
  const int n = cv::connectedComponentsWithStats(View(mask) > 0, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (best == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  if (best == 0) return region;
  const cv::Rect box(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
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

HandRegion RegionOfPhoto(const Image8& rgb, const SkinColorModel& prior, const SegmentationOptions& options) {
  const Segmentation s = SegmentSkin(rgb, prior, options);
  if (s.mask.empty()) return {};
  return RegionFromMask(GreyOf(rgb), s.mask);
}

Image8 DrawRegions(const Image8& rgb, const std::vector<HandRegion>& regions, int out_width) {
  SLEIGHT_ASSERT(rgb.channels == 3, "DrawRegions needs an RGB image");
  cv::Mat out = View(rgb).clone();
  const int thickness = std::max(1, int(std::lround(std::max(out.cols, out.rows) / 300.0)));
  for (const HandRegion& r : regions) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(View(r.mask).clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (std::vector<cv::Point>& contour : contours)
      for (cv::Point& p : contour)
        p = cv::Point(int(std::lround(r.x + p.x / r.work_scale)), int(std::lround(r.y + p.y / r.work_scale)));
    cv::polylines(out, contours, true, cv::Scalar(40, 230, 40), thickness, cv::LINE_AA);
    cv::circle(out, cv::Point(int(r.circle.cx), int(r.circle.cy)), int(r.circle.radius), cv::Scalar(240, 220, 30),
               thickness, cv::LINE_AA);
    const double a = r.ellipse.angle_deg * M_PI / 180, half = r.ellipse.major / 2;
    const cv::Point2d centre(r.ellipse.cx, r.ellipse.cy), axis(std::cos(a) * half, -std::sin(a) * half);
    cv::line(out, centre - axis, centre + axis, cv::Scalar(230, 40, 230), thickness, cv::LINE_AA);
  }
  if (out_width > 0 && out.cols > out_width)
    cv::resize(out, out, cv::Size(out_width, std::max(1, out.rows * out_width / out.cols)), 0, 0, cv::INTER_AREA);
  return ToImage(out);
}

Image8 GreyOf(const Image8& rgb) {
  SLEIGHT_ASSERT(rgb.channels == 3, "GreyOf needs an RGB image");
  cv::Mat grey;
  cv::cvtColor(View(rgb), grey, cv::COLOR_RGB2GRAY);
  return ToImage(grey);
}

}  // namespace sleight
