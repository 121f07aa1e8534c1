// sleight eval video: a video tracked (by the demo's pipeline, or a given
// track) against per-frame reference landmarks from another tracker
// (MediaPipe Hands in ../shared/data/videos/): how often the hand is found,
// how often a hand is reported where the reference sees none, and the 21
// keypoints' error in fractions of the reference hand's size.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "anim/report.h"
#include "cli/commands.h"
#include "cli/track_options.h"
#include "cli/common.h"
#include "track/reference_landmarks.h"
#include "track/tracker.h"
#include "track/video.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"

namespace sleight::cli {
namespace fs = std::filesystem;

namespace {

Json ScoreJson(const LandmarkScore& s, const std::string& video, const std::string& reference,
               const std::string& track) {
  Json per_landmark = Json::object();
  for (int i = 0; i < kNumLandmarks; ++i)
    per_landmark[LandmarkName(i)] = {{"median_error", s.landmark_median[i]}, {"pck", s.landmark_pck[i]}};
  return {{"format", "sleight-eval-video"}, {"version", 1}, {"video", video}, {"reference", reference},
          {"track", track}, {"frames", s.frames}, {"reference_hands", s.reference_hands}, {"found", s.found},
          {"found_fraction", s.found_fraction()}, {"reference_empty", s.reference_empty},
          {"false_hands", s.false_hands}, {"false_fraction", s.false_fraction()},
          {"pck_threshold", s.threshold}, {"median_error", s.median_error}, {"pck", s.pck},
          {"wrist_and_tips_pck", s.wrist_and_tips_pck}, {"per_landmark", per_landmark},
          {"frame_median_error", s.frame_median}};
}

void PrintScore(const LandmarkScore& s) {
  std::printf("hand found in %ld of %ld reference frames (%.3f)", s.found, s.reference_hands, s.found_fraction());
  if (s.reference_empty > 0)
    std::printf("; a hand reported in %ld of the %ld frames without one (%.3f)", s.false_hands, s.reference_empty,
                s.false_fraction());
  std::printf("\nkeypoints: median error %.3f hand sizes, PCK@%.2g %.3f (wrist and fingertips %.3f)\n",
              s.median_error, s.threshold, s.pck, s.wrist_and_tips_pck);
  std::printf("  per point, PCK:");
  for (int i : kWristAndTips) std::printf(" %s %.2f", LandmarkName(i), s.landmark_pck[i]);
  std::printf("\n");
}

}  // namespace

int RunEvalVideo(int argc, char** argv) {
  CLI::App app("Track a video and judge its 21 keypoints per frame against reference landmarks (MediaPipe's).",
               "sleight eval video");
  std::string video, reference_path, track_path, report, out_dir = "eval-video-out";
  DemoOptions demo;
  double threshold = 0.2;
  app.add_option("video", video, "The video")->required();
  app.add_option("--reference", reference_path, "The reference landmarks (reference-landmarks JSON)")->required();
  app.add_option("--track", track_path, "Judge this track (sleight track) instead of tracking the video anew");
  app.add_option("--out", out_dir, "Folder for the pipeline's outputs and the pictures")->capture_default_str();
  app.add_option("--report", report, "Write the figures as JSON");
  app.add_option("--pck", threshold, "PCK's threshold, in hand sizes (wrist to middle-finger MCP)")
      ->capture_default_str();
  app.add_option("--seed", demo.seed, "Seed of the database rendered for the video")->capture_default_str()->check(SeedCheck());
  app.add_option("--frame", demo.frame, "The frame the profile is fitted to")->capture_default_str();
  app.add_option("--per-view", demo.per_view, "Database perturbations per letter and view")->capture_default_str();
  app.add_option("--letters", demo.letters, "The database's configurations (default: the demo's video set)");
  app.add_flag("--back", demo.back_views, "The database also sees every view from behind (the back of the hand)");
  AddHandChoiceOptions(app, &demo.tracker);
  app.add_flag("!--no-refine", demo.refine_video,
               "On a video: do not refine each frame's pose against its silhouette (faster, worse keypoints)");
  return RunCommand(app, argc, argv, [&] {
    if (!(threshold > 0 && threshold <= 10)) throw OptionError("--pck: must be in (0, 10]");
    if (!report.empty()) CheckWritable(report);
    // Everything that can fail on the inputs fails before the pipeline runs.
    const ReferenceLandmarks reference = ReadReferenceLandmarks(reference_path);
    {
      const VideoReader reader(video);
      if (reader.width() != reference.width || reader.height() != reference.height)
        throw FileError(reference_path, "frames of " + std::to_string(reference.width) + "x" +
                                            std::to_string(reference.height) + ", the video " + video + "'s are " +
                                            std::to_string(reader.width()) + "x" + std::to_string(reader.height()));
      // The container's count may be off by a frame or two; the exact check
      // follows the track.
      if (reader.frame_count() > 0 && std::abs(reader.frame_count() - long(reference.frames.size())) > 2)
        throw FileError(reference_path, std::to_string(reference.frames.size()) + " frames, the video " + video +
                                            " about " + std::to_string(reader.frame_count()));
    }
    if (track_path.empty()) {
      demo.out_dir = out_dir;
      demo.video = video;
      demo.sheets = false;
      RunDemoPipeline(demo);
      track_path = (fs::path(out_dir) / "track.json").string();
    }
    const TrackResult track = ReadTrack(track_path);
    const LandmarkScore score = CompareLandmarks(track, reference, reference_path, threshold);
    PrintScore(score);
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw FileError(out_dir, "cannot create the folder: " + ec.message());
    const std::string sheet = (fs::path(out_dir) / "landmarks.png").string();
    const std::string plot = (fs::path(out_dir) / "landmark-error.png").string();
    WriteImage(sheet, LandmarkSheet(video, track, reference, score, 12));
    std::vector<double> series;
    for (double e : score.frame_median) series.push_back(std::max(0.0, e));
    WriteImage(plot, PlotSeries(series, "median keypoint error per frame", "hand sizes", "frame"));
    std::printf("wrote %s and %s\n", sheet.c_str(), plot.c_str());
    if (!report.empty()) WriteJsonFile(report, ScoreJson(score, video, reference_path, track_path));
    return 0;
  });
}

}  // namespace sleight::cli
