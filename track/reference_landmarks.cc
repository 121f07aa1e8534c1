#include "track/reference_landmarks.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/contact_sheet.h"
#include "render/cv_image.h"
#include "track/video.h"
#include "util/error.h"

namespace sleight {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double FractionBelow(const std::vector<double>& v, double threshold) {
  if (v.empty()) return 0;
  return double(std::count_if(v.begin(), v.end(),
                              [&](double e) { return e <= threshold; })) /
         v.size();
}

}  // namespace

ReferenceLandmarks ReadReferenceLandmarks(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return ReferenceFromJson(JsonView(json, path));
}

ReferenceLandmarks ReferenceFromJson(const JsonView& j) {
  j.CheckFormat("reference-landmarks", 1);
  ReferenceLandmarks r;
  r.source = j.Has("source") ? j.At("source").String() : "";
  r.width = j.At("width").IntIn(1, 16384);
  r.height = j.At("height").IntIn(1, 16384);
  int index = 0;
  for (const JsonView& f : j.At("per_frame").Elements()) {
    f.At("frame").IntIn(index, index);
    ReferenceFrame frame;
    const std::optional<JsonView> points = f.Find("points_px");
    frame.hand = points && !points->json().is_null();
    if (f.Has("hand") && f.At("hand").json().is_null()) frame.hand = false;
    if (frame.hand) {
      const std::vector<JsonView> p = points->Elements();
      if (p.size() != kNumLandmarks)
        points->Fail("expected " + std::to_string(kNumLandmarks) + " points");
      for (int i = 0; i < kNumLandmarks; ++i) {
        const std::vector<double> xy = p[i].Numbers(2);
        // Points of a hand partly out of the frame lie outside it, not far.
        for (double v : xy)
          if (!(std::abs(v) < 1e5)) p[i].Fail("a coordinate out of range");
        frame.points_px[i] = {xy[0], xy[1]};
      }
      if (glm::distance(frame.points_px[0], frame.points_px[kMiddleMcpLandmark]) < 1e-3)
        points->Fail("the wrist and the middle finger's MCP coincide: no hand size");
      frame.handedness = f.Has("handedness") ? f.At("handedness").String() : "";
      frame.score = f.Has("score") ? f.At("score").NumberIn(0, 1) : 0;
    }
    r.frames.push_back(frame);
    ++index;
  }
  if (r.frames.empty()) j.At("per_frame").Fail("no frames");
  return r;
}

Side ReferenceHand(const ReferenceLandmarks& reference, Side fallback) {
  long left = 0, right = 0;
  for (const ReferenceFrame& f : reference.frames) {
    left += f.hand && f.handedness ==
                          "Right";  // a mirrored image's right hand is the person's left
    right += f.hand && f.handedness == "Left";
  }
  if (left == right) return fallback;
  return left > right ? Side::kLeft : Side::kRight;
}

LandmarkScore CompareLandmarks(const Track& track, const ReferenceLandmarks& reference,
                               const std::string& reference_path, double threshold) {
  if (reference.frames.size() != track.frames.size())
    throw FileError(reference_path, std::to_string(reference.frames.size()) +
                                        " frames, the track has " +
                                        std::to_string(track.frames.size()));
  if (reference.width != track.width || reference.height != track.height)
    throw FileError(reference_path,
                    "frames of " + std::to_string(reference.width) + "x" +
                        std::to_string(reference.height) + ", the track's are " +
                        std::to_string(track.width) + "x" + std::to_string(track.height));
  LandmarkScore s;
  s.threshold = threshold;
  s.frames = long(track.frames.size());
  std::vector<double> all, tips;
  std::array<std::vector<double>, kNumLandmarks> per_landmark;
  s.frame_median.assign(track.frames.size(), -1);
  const Side reference_hand = ReferenceHand(reference, track.hand);
  for (size_t k = 0; k < track.frames.size(); ++k) {
    const TrackFrame& ours = track.frames[k];
    const ReferenceFrame& ref = reference.frames[k];
    if (!ref.hand) {
      ++s.reference_empty;
      s.false_hands += ours.found;
      continue;
    }
    ++s.reference_hands;
    if (!ours.found) continue;
    ++s.found;
    if (!ours.has_landmarks)
      throw FileError(reference_path, "the track has no landmarks (track it again)");
    const double size =
        glm::distance(ref.points_px[0], ref.points_px[kMiddleMcpLandmark]);
    std::vector<double> frame;
    for (int i = 0; i < kNumLandmarks; ++i) {
      const double e = glm::distance(ours.landmarks.image_px[i], ref.points_px[i]) / size;
      frame.push_back(e);
      per_landmark[i].push_back(e);
      all.push_back(e);
      if (std::find(kWristAndTips.begin(), kWristAndTips.end(), i) != kWristAndTips.end())
        tips.push_back(e);
    }
    s.frame_median[k] = Median(frame);
    const bool reference_palm = PalmFacesCamera(ref.points_px, reference_hand);
    const bool our_palm = PalmFacesCamera(ours.landmarks.image_px, track.hand);
    s.reference_backs += !reference_palm;
    s.track_backs += !our_palm;
    s.sides_agree += reference_palm == our_palm;
  }
  s.compared_points = long(all.size());
  s.median_error = Median(all);
  s.pck = FractionBelow(all, threshold);
  s.wrist_and_tips_pck = FractionBelow(tips, threshold);
  for (int i = 0; i < kNumLandmarks; ++i) {
    s.landmark_median[i] = Median(per_landmark[i]);
    s.landmark_pck[i] = FractionBelow(per_landmark[i], threshold);
  }
  return s;
}

const std::vector<std::pair<int, int>>& LandmarkConnections() {
  static const std::vector<std::pair<int, int>> kBones{
      {0, 1},   {1, 2},   {2, 3},   {3, 4},   {0, 5},   {5, 6},   {6, 7},
      {7, 8},   {5, 9},   {9, 10},  {10, 11}, {11, 12}, {9, 13},  {13, 14},
      {14, 15}, {15, 16}, {13, 17}, {0, 17},  {17, 18}, {18, 19}, {19, 20}};
  return kBones;
}

namespace {

void DrawSkeleton(cv::Mat* image, const std::array<glm::dvec2, kNumLandmarks>& points,
                  const cv::Scalar& colour, int thickness) {
  auto at = [&](int i) { return cv::Point2d(points[i].x, points[i].y); };
  for (const auto& [a, b] : LandmarkConnections())
    cv::line(*image, at(a), at(b), colour, thickness, cv::LINE_AA);
  for (int i = 0; i < kNumLandmarks; ++i)
    cv::circle(*image, at(i), thickness + 1, colour, -1, cv::LINE_AA);
}

}  // namespace

Image8 LandmarkSheet(const std::string& video, const Track& track,
                     const ReferenceLandmarks& reference, const LandmarkScore& score,
                     int tiles) {
  VideoReader reader(video);
  const size_t n = std::min(track.frames.size(), reference.frames.size());
  const size_t step = std::max<size_t>(1, (n + tiles - 1) / tiles);
  const int tile_width = 320;
  std::vector<SheetTile> sheet;
  Image8 rgb;
  for (size_t k = 0; k < n && reader.Read(&rgb); ++k) {
    if (k % step != step / 2) continue;
    cv::Mat out = View(rgb).clone();
    const int thickness =
        std::max(1, int(std::lround(std::max(out.cols, out.rows) / 300.0)));
    if (reference.frames[k].hand)
      DrawSkeleton(&out, reference.frames[k].points_px, cv::Scalar(40, 220, 40),
                   thickness);
    if (track.frames[k].found && track.frames[k].has_landmarks)
      DrawSkeleton(&out, track.frames[k].landmarks.image_px, cv::Scalar(230, 40, 230),
                   thickness);
    if (out.cols > tile_width)
      cv::resize(out, out,
                 cv::Size(tile_width, std::max(1, out.rows * tile_width / out.cols)), 0,
                 0, cv::INTER_AREA);
    char caption[96];
    if (k < score.frame_median.size() && score.frame_median[k] >= 0)
      std::snprintf(caption, sizeof caption, "frame %zu: error %.2f", k,
                    score.frame_median[k]);
    else
      std::snprintf(caption, sizeof caption, "frame %zu: %s", k,
                    track.frames[k].found ? "no reference" : "no hand found");
    sheet.push_back({ToImage(out), caption});
  }
  return ComposeContactSheet(
      sheet, 4, "reference (green) and tracked (magenta) keypoints; error in hand sizes");
}

}  // namespace sleight
