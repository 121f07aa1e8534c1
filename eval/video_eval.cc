#include "eval/video_eval.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "anim/report.h"
#include "track/video.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace fs = std::filesystem;

namespace {

// The reference against the video: its frame size, and its frame count
// within the container's slack (the exact check follows the track).
void CheckReferenceFitsVideo(const ReferenceLandmarks& reference,
                             const VideoEvalOptions& o) {
  const VideoReader reader(o.video);
  if (reader.width() != reference.width || reader.height() != reference.height)
    throw FileError(o.reference, "frames of " + std::to_string(reference.width) + "x" +
                                     std::to_string(reference.height) + ", the video " +
                                     o.video + "'s are " +
                                     std::to_string(reader.width()) + "x" +
                                     std::to_string(reader.height()));
  if (reader.frame_count() > 0 &&
      std::abs(reader.frame_count() - long(reference.frames.size())) > 2)
    throw FileError(o.reference, std::to_string(reference.frames.size()) +
                                     " frames, the video " + o.video + " about " +
                                     std::to_string(reader.frame_count()));
}

}  // namespace

void VideoEvalOptions::Check() const {
  if (!(pck_threshold > 0 && pck_threshold <= 10))
    throw OptionError("pck_threshold", "must be in (0, 10]");
  if (track.empty()) demo.Check();
}

std::string VideoEvalSummary::Report() const {
  const LandmarkScore& s = score;
  char line[512];
  std::string out;
  std::snprintf(line, sizeof line, "hand found in %ld of %ld reference frames (%.3f)",
                s.found, s.reference_hands, s.found_fraction());
  out += line;
  if (s.reference_empty > 0) {
    std::snprintf(line, sizeof line,
                  "; a hand reported in %ld of the %ld frames without one (%.3f)",
                  s.false_hands, s.reference_empty, s.false_fraction());
    out += line;
  }
  std::snprintf(line, sizeof line,
                "\nkeypoints: median error %.3f hand sizes, PCK@%.2g %.3f (wrist and "
                "fingertips %.3f)\n",
                s.median_error, s.threshold, s.pck, s.wrist_and_tips_pck);
  out += line;
  std::snprintf(line, sizeof line,
                "palm or back: agrees with the reference in %ld of %ld frames (%.3f); "
                "the back in %ld of ours, %ld of the reference's\n",
                s.sides_agree, s.found, s.side_agreement(), s.track_backs,
                s.reference_backs);
  out += line;
  out += "  per point, PCK:";
  for (int i : kWristAndTips) {
    std::snprintf(line, sizeof line, " %s %.2f", LandmarkName(i), s.landmark_pck[i]);
    out += line;
  }
  return out + "\n";
}

Json VideoEvalSummary::ToJson() const {
  const LandmarkScore& s = score;
  Json per_landmark = Json::object();
  for (int i = 0; i < kNumLandmarks; ++i)
    per_landmark[LandmarkName(i)] = {{"median_error", s.landmark_median[i]},
                                     {"pck", s.landmark_pck[i]}};
  return {{"format", "sleight-eval-video"},
          {"version", 1},
          {"video", video},
          {"reference", reference},
          {"track", track},
          {"frames", s.frames},
          {"reference_hands", s.reference_hands},
          {"found", s.found},
          {"found_fraction", s.found_fraction()},
          {"reference_empty", s.reference_empty},
          {"false_hands", s.false_hands},
          {"false_fraction", s.false_fraction()},
          {"pck_threshold", s.threshold},
          {"median_error", s.median_error},
          {"pck", s.pck},
          {"wrist_and_tips_pck", s.wrist_and_tips_pck},
          {"side_agreement", s.side_agreement()},
          {"sides_agree", s.sides_agree},
          {"track_backs", s.track_backs},
          {"reference_backs", s.reference_backs},
          {"per_landmark", per_landmark},
          {"frame_median_error", s.frame_median}};
}

VideoEvalSummary EvaluateVideo(const VideoEvalOptions& o) {
  o.Check();
  // Everything that can fail on the inputs fails before the pipeline runs.
  const ReferenceLandmarks reference = ReadReferenceLandmarks(o.reference);
  CheckReferenceFitsVideo(reference, o);
  VideoEvalSummary summary;
  summary.video = o.video;
  summary.reference = o.reference;
  summary.track = o.track;
  if (summary.track.empty()) {
    DemoOptions demo = o.demo;
    demo.out_dir = o.out_dir;
    demo.video = o.video;
    demo.sheets = false;
    RunDemoPipeline(demo);
    summary.track = (fs::path(o.out_dir) / "track.json").string();
  }
  const Track track = ReadTrack(summary.track);
  summary.score = CompareLandmarks(track, reference, o.reference, o.pck_threshold);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw FileError(o.out_dir, "cannot create the folder: " + ec.message());
  summary.sheet = (fs::path(o.out_dir) / "landmarks.png").string();
  summary.plot = (fs::path(o.out_dir) / "landmark-error.png").string();
  WriteImage(summary.sheet, LandmarkSheet(o.video, track, reference, summary.score, 12));
  std::vector<double> series;
  for (double e : summary.score.frame_median) series.push_back(std::max(0.0, e));
  WriteImage(summary.plot, PlotSeries(series, "median keypoint error per frame",
                                      "hand sizes", "frame"));
  return summary;
}

}  // namespace sleight
