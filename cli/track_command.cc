// sleight train, classify and track: the tracker's model, still images, video.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/track_options.h"
#include "eval/photo_training.h"
#include "fit/user_profile.h"
#include "models/collision.h"
#include "models/pose_library.h"
#include "render/contact_sheet.h"
#include "synth/database.h"
#include "synth/sequence.h"
#include "track/hand_regions.h"
#include "track/model.h"
#include "track/tracker.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/progress.h"
#include "util/strings.h"

namespace sleight::cli {
namespace fs = std::filesystem;
namespace {

int RunTrain(int argc, char** argv) {
  CLI::App app(
      "Train the tracker's model on a database (sleight synth), labelled photos, or "
      "both.",
      "sleight train");
  std::string db, images, out;
  ModelOptions model_options;
  model_options.AddTo(app);
  RigOptions rig_options;
  rig_options.AddTo(app);
  int threads = 0, variants = -1;
  uint64_t seed = 1;
  app.add_option("database", db, "A database folder (sleight synth)");
  app.add_option("--images", images,
                 "A folder of labelled photos with index.csv (path, class, person, ...)");
  app.add_option("--variants", variants,
                 "Variants of each photo (-1: 100 for at most 3 photos a letter, as in "
                 "enrolment, else 0)")
      ->capture_default_str();
  app.add_option("--seed", seed, "The variants' seed")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_option("--out", out, "The model file")->required();
  app.add_option("--threads", threads, "Feature threads (0: one per core)")
      ->capture_default_str();
  return RunCommand(app, argc, argv, ModelOptions::Flags(), [&] {
    ModelTrainingOptions options;
    options.train = model_options.Resolve();
    options.train.threads = threads;
    options.database = db;
    options.images = images;
    options.variants = variants;  // of photos: none without
    options.seed = seed;
    if (db.empty() && images.empty())
      throw OptionError("train: give a database folder, --images, or both");
    WithFlags({{"variants", "--variants"}}, [&] { options.Check(); });
    CheckWritable(out);
    // The rig is the database's hand; a --hand that says otherwise is refused.
    std::optional<HandRig> rig;
    if (!db.empty()) {
      const std::string db_hand =
          HandOfGenerator(DatabaseReader(db).manifest().generator);
      RigOptions rig_for_db = rig_options;
      if (!db_hand.empty() && rig_options.rig_path.empty()) {
        if (app.count("--hand") > 0 && rig_options.hand != db_hand)
          throw OptionError("--hand " + rig_options.hand + ": the database " + db +
                            " was rendered for a " + db_hand + " hand");
        rig_for_db.hand = db_hand;
      }
      rig = rig_for_db.Load();
    }
    ModelTrainingSummary summary;
    const TrackModel model = TrainModel(rig ? &*rig : nullptr, options, &summary);
    if (!images.empty())
      std::fprintf(stderr, "train: %s\n", summary.PhotosLine().c_str());
    model.Write(out);
    std::printf("train: %s; %zu ambiguous views; unfamiliar beyond %.4g; wrote %s\n",
                model.classifier.summary().ToString().c_str(),
                model.ambiguous_views.size(), model.familiar_distance, out.c_str());
    return 0;
  });
}

int RunClassify(int argc, char** argv) {
  CLI::App app("Classify still photos of a hand with a trained model.",
               "sleight classify");
  std::string model_path;
  std::vector<std::string> images;
  bool json = false;
  app.add_option("model", model_path, "The model file (sleight train)")->required();
  app.add_option("images", images, "Photos")->required();
  app.add_flag("--json", json, "Print JSON lines instead of text");
  return RunCommand(app, argc, argv, [&] {
    const TrackModel model = TrackModel::Read(model_path);
    int failures = 0;
    for (const std::string& path : images) {
      const ImageMatch match = ClassifyPhoto(model, ReadImage8(path, 3));
      if (!match.found) {
        std::fprintf(stderr, "sleight classify: error: %s: %s\n", path.c_str(),
                     match.no_hand.c_str());
        ++failures;
        continue;
      }
      const Prediction& p = match.prediction;
      const SampleRecord& s = model.samples[p.sample];
      const bool familiar = match.familiar;
      if (json) {
        const Json line{{"image", path},
                        {"letter", model.labels[p.label]},
                        {"familiar", familiar},
                        {"view", s.view},
                        {"yaw_deg", s.pose_in_camera.yaw_deg},
                        {"distance", p.distance},
                        {"residual", p.residual},
                        {"sample", p.sample}};
        std::printf("%s\n", line.dump().c_str());
      } else {
        std::printf("%s: %s%s (view %d, yaw %.0f, distance %.4f, residual %.4f)\n",
                    path.c_str(), model.labels[p.label].c_str(),
                    familiar ? "" : " [unfamiliar]", s.view, s.pose_in_camera.yaw_deg,
                    p.distance, p.residual);
      }
    }
    return failures ? 1 : 0;
  });
}

void PrintFigure7(const LabelComparison& c, FILE* out = stdout) {
  const size_t width = 90;
  for (size_t at = 0; at < c.desired.size(); at += width) {
    std::fprintf(out, "desired  %s\n", c.desired.substr(at, width).c_str());
    std::fprintf(out, "raw      %s\n", c.raw.substr(at, width).c_str());
    std::fprintf(out, "filtered %s\n\n", c.filtered.substr(at, width).c_str());
  }
  std::fprintf(out,
               "accuracy %.3f (%ld of %ld frames given a letter); %ld of %ld "
               "desired-letter frames recovered\n",
               c.accuracy(), c.correct, c.labelled, c.recovered, c.desired_letters);
}

int RunTrack(int argc, char** argv) {
  CLI::App app(
      "Track a hand in a video: per frame the letter and all 26 pose parameters.",
      "sleight track");
  std::string video, profile_dir, model_path, out, labels_path, report, truth_path,
      regions_sheet;
  TrackerOptions options;
  RigOptions rig_options;
  rig_options.AddTo(app);
  app.add_option("video", video,
                 "The video: a file FFmpeg reads, an image sequence (frames/%06d.png, or "
                 "a folder of "
                 "frame-NNNNNN.png), a camera (0, /dev/video0) or a URL")
      ->required();
  app.add_option("--profile", profile_dir,
                 "The user profile folder (sleight fit): skin colour and hand shape")
      ->required();
  app.add_option("--model", model_path, "The model file (sleight train)")->required();
  bool stream = false;
  app.add_option("--out", out, "The track file (JSON); optional with --stream");
  app.add_flag("--stream", stream,
               "Print each frame as a JSON line on standard output as soon as it is "
               "final (window / 2 + f-min "
               "frames late); any other text goes to standard error");
  app.add_option("--labels", labels_path,
                 "Desired letters, one line per frame (- for none): prints figure 7");
  app.add_option("--report", report, "Write the figures as JSON");
  app.add_option(
      "--truth", truth_path,
      "Every frame's true pose (sleight synth sequence --truth): joint-angle error");
  app.add_option("--window", options.majority_window, "Majority filter window, frames")
      ->capture_default_str();
  app.add_option("--f-min", options.f_min, "Minimum transition, frames")
      ->capture_default_str();
  app.add_option("--smoothing", options.smoothing, "Exponential smoother's rho (0: none)")
      ->capture_default_str();
  app.add_option("--familiar-scale", options.familiar_scale,
                 "Multiplies the model's familiar distance")
      ->capture_default_str();
  app.add_option("--familiar-factor", options.familiar_scale,
                 "Deprecated: --familiar-scale")
      ->group("");
  app.add_option("--fov", options.vertical_fov_deg,
                 "The video camera's vertical field of view, degrees")
      ->capture_default_str();
  std::string configuration = FingerConfigurationName(options.configuration);
  app.add_option("--configuration", configuration,
                 "Finger angles of familiar frames: letter or sample")
      ->capture_default_str();
  app.add_option("--skin-threshold", options.regions.skin_threshold,
                 "Squared Mahalanobis distance counted as skin")
      ->capture_default_str();
  app.add_option(
         "--work-side", options.regions.work_side,
         "Frames are reduced first so that their longer side is at most this (0: never)")
      ->capture_default_str();
  app.add_option("--forearm-cut", options.regions.forearm_cut_radii,
                 "A region entering across the border is cut this many palm radii beyond "
                 "the palm (0: never)")
      ->capture_default_str();
  app.add_option("--regions", regions_sheet,
                 "Also write a PNG sheet of 12 frames with the hand regions drawn");
  AddHandChoiceOptions(app, &options);
  app.add_flag("--refine", options.refine.enabled,
               "Refine each frame's pose against its hand region's silhouette (analysis "
               "by synthesis: better "
               "keypoints, about a tenth of a second a frame; demo --video and eval "
               "video do it by default)");
  const FlagOfField flags{{"majority_window", "--window"},
                          {"vertical_fov_deg", "--fov"},
                          {"familiar_scale", "--familiar-scale"},
                          {"familiar_scale", "--familiar-factor"},
                          {"forearm_cut_radii", "--forearm-cut"}};
  return RunCommand(app, argc, argv, flags, [&] {
    options.configuration = ParseFingerConfiguration(configuration);
    options.Check();
    if (out.empty() && !stream)
      throw OptionError("--out: the track file is required (or --stream)");
    if (!regions_sheet.empty()) CheckWritable(regions_sheet);
    if (!out.empty()) CheckWritable(out);
    if (!report.empty()) CheckWritable(report);
    const std::vector<std::string> desired =
        labels_path.empty() ? std::vector<std::string>{} : ReadLabels(labels_path);
    std::vector<HandPose> truth;
    if (!truth_path.empty())
      for (const SequenceFrame& f : ReadSequenceTruth(truth_path).frames)
        truth.push_back(f.pose);
    const UserProfile profile = UserProfile::Read(profile_dir);
    const TrackModel model = TrackModel::Read(model_path);
    // The profile's hand is the one tracked: a model rendered for the other
    // hand, or a --hand that says otherwise, is refused, naming both.
    const std::string profile_hand = SideName(profile.hand);
    if (app.count("--hand") > 0 && rig_options.rig_path.empty() &&
        rig_options.hand != profile_hand)
      throw OptionError("--hand " + rig_options.hand + ": the profile " + profile_dir +
                        " is a " + profile_hand + " hand");
    const std::string model_hand =
        model.provenance.is_object() && model.provenance.contains("generator")
            ? HandOfGenerator(model.provenance["generator"])
            : "";
    if (!model_hand.empty() && model_hand != profile_hand)
      throw OptionError("--model " + model_path + " was trained on a " + model_hand +
                        " hand's database, but --profile " + profile_dir + " is a " +
                        profile_hand + " hand");
    RigOptions rig_for_profile = rig_options;
    if (rig_for_profile.rig_path.empty()) rig_for_profile.hand = SideName(profile.hand);
    const HandRig rig = rig_for_profile.Load();
    const CollisionChecker checker(rig, profile.shape);
    if (!profile.texture.empty())
      options.refine.appearance.texture = std::make_shared<Image8>(profile.texture);
    const Tracker tracker(model, PoseLibrary::Builtin(), checker, profile.skin, options);
    // The labels against the model and the video before any frame is tracked:
    // a label the model cannot give, or a count far from the video's length
    // (the container's claim; exact after tracking).
    if (!desired.empty()) {
      CheckLabelsKnown(desired, model.labels, labels_path);
      const long claimed = ParseVideoSource(video).kind == VideoSource::kCamera
                               ? 0
                               : VideoReader(video).frame_count();
      if (claimed > 0 &&
          std::abs(claimed - long(desired.size())) > std::max(2L, claimed / 20))
        throw OptionError("--labels: " + std::to_string(desired.size()) + " labels for " +
                          video + "'s " + std::to_string(claimed) + " frames");
    }

    std::unique_ptr<Progress> bar;
    double observe_seconds = 0;
    RefineSummary refined;
    Track track;
    if (stream) {
      // Standard output carries the frames alone, each line as soon as it is final.
      track = TrackVideoStream(
          tracker, video,
          [](const Track&, const TrackFrame& frame) {
            std::fputs((TrackFrameToJson(frame).dump() + "\n").c_str(), stdout);
            std::fflush(stdout);
          },
          &observe_seconds);
    } else {
      track = TrackVideoFile(
          tracker, video,
          [&](long done, long expected) {
            if (!bar) bar = std::make_unique<Progress>("track", expected);
            bar->Add();
          },
          &observe_seconds, &refined);
    }
    if (bar) bar->Finish();
    FILE* text = stream ? stderr : stdout;
    const std::vector<TrackFrame>& frames = track.frames;
    track.provenance = {
        {"video", video},
        {"profile", profile_dir},
        {"model", model_path},
        {"hand", SideName(profile.hand)},
        {"options",
         {{"window", options.majority_window},
          {"f_min", options.f_min},
          {"smoothing", options.smoothing},
          {"configuration", FingerConfigurationName(options.configuration)},
          {"faces", options.erase_faces},
          {"face_interval", options.face_interval},
          {"candidates", options.candidates},
          {"stream", stream},
          {"refine", options.refine.enabled},
          {"decide_side", options.refine.decide_side}}}};
    // Everything that can still fail (labels or truth of another length)
    // before anything is written.
    const double observe_fps = frames.size() / std::max(1e-9, observe_seconds);
    Json summary{{"format", "sleight-track-report"},
                 {"version", 1},
                 {"video", video},
                 {"frames", frames.size()},
                 {"frames_with_hand", track.frames_with_hand()},
                 {"familiar_frames", track.familiar_frames()},
                 {"observe_fps", observe_fps}};
    std::optional<LabelComparison> labels;
    if (!desired.empty()) {
      labels = CompareLabels(track, desired);
      summary["accuracy"] = labels->accuracy();
      summary["labelled"] = labels->labelled;
      summary["recall"] = labels->recall();
      summary["figure7"] = {{"desired", labels->desired},
                            {"raw", labels->raw},
                            {"filtered", labels->filtered}};
    }
    std::optional<PoseComparison> poses;
    if (!truth.empty()) {
      poses = ComparePoses(track, truth);
      summary["joint_rms_deg"] = poses->joint_rms_deg;
      summary["frame_joint_rms_deg"] = poses->frame_joint_rms_deg;
      summary["wrist_mm"] = poses->wrist_mm;
      summary["depth_error"] = poses->depth_error;
    }
    if (!out.empty()) WriteTrack(out, track);
    std::fprintf(text,
                 "track: %zu frames, hand in %d, familiar %d, %.0f frames/s (decoding "
                 "excluded)%s%s\n",
                 frames.size(), track.frames_with_hand(), track.familiar_frames(),
                 observe_fps, out.empty() ? "" : "; wrote ", out.c_str());
    if (options.refine.enabled && !stream)
      std::fprintf(text, "refine: %s\n", refined.OneLine().c_str());
    if (labels) PrintFigure7(*labels, text);
    if (poses)
      std::fprintf(text,
                   "joint angles: RMS %.2f degrees over all %zu frames; wrist %.1f mm in "
                   "the image plane, depth "
                   "%.1f%% (means)\n",
                   poses->joint_rms_deg, truth.size(), poses->wrist_mm,
                   100 * poses->depth_error);
    if (!report.empty()) WriteJsonFile(report, summary);
    if (!regions_sheet.empty()) {
      WriteImage(regions_sheet, RegionSheet(video, tracker, track, 12));
      std::fprintf(text, "wrote %s\n", regions_sheet.c_str());
    }
    return 0;
  });
}

}  // namespace

int RunTrainCommand(int argc, char** argv) { return RunTrain(argc, argv); }
int RunClassifyCommand(int argc, char** argv) { return RunClassify(argc, argv); }
int RunTrackCommand(int argc, char** argv) { return RunTrack(argc, argv); }

}  // namespace sleight::cli
