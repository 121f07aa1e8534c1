#include "fit/forearm.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "render/cv_image.h"

namespace sleight {
namespace {

// The palm-to-tip distance is about three to four inscribed palm radii for
// an open hand, one for a fist, and six or more on the forearm.
constexpr double kMaxTipDistanceInPalmRadii = 4.5;
// A "palm" much thinner than the region's thickest part is a fingertip:
// the search failed, and the region is left whole.
constexpr double kMinPalmToThickest = 0.5;
// A wrist is about 1.4 palm radii wide, a finger under 0.5.
constexpr double kMinEntryWidthInPalmRadii = 1.0;

// The frame's perimeter as one closed path, clockwise from the top left.
std::vector<cv::Point> PerimeterPath(cv::Size frame) {
  std::vector<cv::Point> path;
  for (int u = 0; u < frame.width; ++u) path.emplace_back(u, 0);
  for (int v = 1; v < frame.height; ++v) path.emplace_back(frame.width - 1, v);
  for (int u = frame.width - 2; u >= 0; --u) path.emplace_back(u, frame.height - 1);
  for (int v = frame.height - 2; v > 0; --v) path.emplace_back(0, v);
  return path;
}

struct BorderRun {
  int begin = 0, length = 0;  // along the path (begin may pass its end: mod n)
};

// The runs of `on` along a closed path of n points, in order, walked from
// just after a point off it so that no run wraps; empty if none or all on.
template <typename On>
std::vector<BorderRun> RunsAlong(int n, const On& on) {
  int start = 0;
  while (start < n && on(start)) ++start;
  std::vector<BorderRun> runs;
  if (start == n) return runs;  // the component is the whole border
  for (int i = 1; i <= n;) {
    if (!on(start + i)) {
      ++i;
      continue;
    }
    BorderRun run{start + i, 0};
    while (i + run.length <= n && on(start + i + run.length)) ++run.length;
    i += run.length;
    runs.push_back(run);
  }
  return runs;
}

// Two runs of comparable widths (the narrower at least half the wider:
// the two sides of one arm, not a fingertip or a stray pixel beside it)
// across a gap at most as wide as both together are one crossing; never
// more than two, so that three or four fingers leaving the frame side by
// side stay apart (two are narrower than a wrist).
struct Crossing {
  std::vector<int> runs;
  int skin = 0;  // border pixels on the component
};
bool Joinable(const BorderRun& a, const BorderRun& b, int gap) {
  const int narrower = std::min(a.length, b.length), wider = std::max(a.length, b.length);
  return gap <= a.length + b.length && 2 * narrower >= wider;
}
std::vector<Crossing> Crossings(const std::vector<BorderRun>& runs, int n) {
  std::vector<Crossing> crossings;
  for (int r = 0; r < int(runs.size()); ++r) {
    if (!crossings.empty() && crossings.back().runs.size() == 1) {
      const BorderRun& before = runs[r - 1];
      if (Joinable(before, runs[r], runs[r].begin - (before.begin + before.length))) {
        crossings.back().runs.push_back(r);
        crossings.back().skin += runs[r].length;
        continue;
      }
    }
    crossings.push_back({{r}, runs[r].length});
  }
  // The last run and the first face each other across the walk's start.
  if (crossings.size() >= 2 && crossings.front().runs.size() == 1 &&
      crossings.back().runs.size() == 1) {
    const BorderRun &last = runs.back(), &first = runs.front();
    if (Joinable(last, first, first.begin + n - (last.begin + last.length))) {
      crossings.front().runs.push_back(int(runs.size()) - 1);
      crossings.front().skin += last.length;
      crossings.pop_back();
    }
  }
  return crossings;
}

}  // namespace

// Where the arm enters: the widest crossing of the component's pixels
// along the frame's border (a thumb or a fingertip may touch the border
// too, in narrower ones). A crossing is a run of border pixels, or two of
// comparable widths joined across a gap: a forearm's shadowed or hairy
// middle leaves a gap in its skin, and a forearm read as two narrow runs
// would pass for fingers leaving the frame and keep the whole arm. In box
// pixels; false if it does not touch.
bool BorderEntry(const cv::Mat& component, const cv::Rect& box, cv::Size frame, double* x,
                 double* y, double* width) {
  const std::vector<cv::Point> path = PerimeterPath(frame);
  const int n = int(path.size());
  const std::vector<BorderRun> runs = RunsAlong(n, [&](int i) {
    const cv::Point p = path[((i % n) + n) % n];
    return box.contains(p) && component.at<uint8_t>(p.y - box.y, p.x - box.x) != 0;
  });
  const std::vector<Crossing> crossings = Crossings(runs, n);
  const Crossing* widest = nullptr;
  for (const Crossing& c : crossings)
    if (!widest || c.skin > widest->skin) widest = &c;
  if (!widest || widest->skin < 3) return false;
  // The middle of its skin, and as its width the skin, not the span.
  double sx = 0, sy = 0;
  for (int r : widest->runs)
    for (int k = 0; k < runs[r].length; ++k) {
      const cv::Point p = path[(runs[r].begin + k) % n];
      sx += p.x - box.x;
      sy += p.y - box.y;
    }
  *x = sx / widest->skin;
  *y = sy / widest->skin;
  *width = widest->skin;
  return true;
}

bool CutForearm(Image8* mask, double entry_x, double entry_y, double entry_width,
                double cut_radii, ForearmCut* cut) {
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
      if (to_tip <= kMaxTipDistanceInPalmRadii * d[x])
        best = d[x], palm_x = x, palm_y = y;
    }
  }
  if (best < 2 || best < kMinPalmToThickest * thickest) return false;
  // An arm crosses the border about as wide as the palm; fingers leaving
  // the frame cross it in narrow runs, and are not cut off.
  if (entry_width < kMinEntryWidthInPalmRadii * best) return false;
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

bool CutForearmOfFrameMask(Image8* mask, double cut_radii) {
  cv::Mat m = View(*mask);
  cv::Mat labels, stats, centroids;
  const int n =
      cv::connectedComponentsWithStats(m > 0, labels, stats, centroids, 8, CV_32S);
  bool any = false;
  for (int i = 1; i < n; ++i) {
    const cv::Rect box(
        stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
        stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const cv::Mat component = labels(box) == i;
    Image8 crop(box.width, box.height, 1);
    for (int y = 0; y < box.height; ++y)
      std::copy_n(component.ptr<uint8_t>(y), box.width, crop.row(y));
    double x, y, width;
    if (!BorderEntry(View(crop), box, m.size(), &x, &y, &width) ||
        !CutForearm(&crop, x, y, width, cut_radii))
      continue;
    // Clear what the cut removed.
    for (int r = 0; r < box.height; ++r)
      for (int c = 0; c < box.width; ++c)
        if (component.at<uint8_t>(r, c) && !crop.at(c, r))
          m.at<uint8_t>(box.y + r, box.x + c) = 0;
    any = true;
  }
  return any;
}

}  // namespace sleight
