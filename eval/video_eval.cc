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
  if (repeats < 1 || repeats > 100) throw OptionError("repeats", "must be 1..100");
  if (repeats > 1 && !track.empty())
    throw OptionError("repeats", "draws databases: it cannot judge a given --track");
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

namespace {

double Figure(const VideoEvalSummary& s, const std::string& name) {
  const LandmarkScore& score = s.score;
  if (name == "median_error") return score.median_error;
  if (name == "pck") return score.pck;
  if (name == "wrist_and_tips_pck") return score.wrist_and_tips_pck;
  if (name == "side_agreement") return score.side_agreement();
  return score.found_fraction();
}

}  // namespace

VideoEvalRepeats EvaluateVideoRepeats(const VideoEvalOptions& o) {
  o.Check();
  VideoEvalRepeats r;
  for (int k = 0; k < o.repeats; ++k) {
    VideoEvalOptions one = o;
    one.repeats = 1;
    one.demo.seed = o.demo.seed + unsigned(k);
    one.out_dir =
        (fs::path(o.out_dir) / ("seed-" + std::to_string(one.demo.seed))).string();
    r.seeds.push_back(one.demo.seed);
    r.draws.push_back(EvaluateVideo(one));
  }
  for (const char* name : {"median_error", "pck", "wrist_and_tips_pck", "side_agreement",
                           "found_fraction"}) {
    VideoEvalRepeats::Figure f{name, 0, 1e300, -1e300};
    for (const VideoEvalSummary& d : r.draws) {
      const double v = Figure(d, name);
      f.mean += v / double(r.draws.size());
      f.low = std::min(f.low, v), f.high = std::max(f.high, v);
    }
    r.figures.push_back(f);
  }
  return r;
}

std::string VideoEvalRepeats::Report() const {
  std::string out;
  char line[256];
  for (size_t k = 0; k < draws.size(); ++k) {
    const LandmarkScore& s = draws[k].score;
    std::snprintf(
        line, sizeof line,
        "seed %u: median error %.3f, PCK %.3f (wrist and fingertips %.3f), palm "
        "or back %.3f, found %.3f\n",
        seeds[k], s.median_error, s.pck, s.wrist_and_tips_pck, s.side_agreement(),
        s.found_fraction());
    out += line;
  }
  std::snprintf(line, sizeof line,
                "over %zu databases, mean (lowest-highest):", draws.size());
  out += line;
  for (const Figure& f : figures) {
    std::snprintf(line, sizeof line, " %s %.3f (%.3f-%.3f)", f.name.c_str(), f.mean,
                  f.low, f.high);
    out += line;
  }
  return out + "\n";
}

Json VideoEvalRepeats::ToJson() const {
  Json mean = Json::object(), each = Json::array();
  for (const Figure& f : figures)
    mean[f.name] = {{"mean", f.mean}, {"low", f.low}, {"high", f.high}};
  for (size_t k = 0; k < draws.size(); ++k) {
    Json d = draws[k].ToJson();
    d["seed"] = seeds[k];
    each.push_back(d);
  }
  return {{"format", "sleight-eval-video-repeats"},
          {"version", 1},
          {"repeats", draws.size()},
          {"mean", mean},
          {"draws", each}};
}

}  // namespace sleight
