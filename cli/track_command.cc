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
#include "eval/track_pipeline.h"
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

// The rig of the database's hand (none without a database); a --hand that
// says otherwise is refused.
std::optional<HandRig> DatabaseRig(const std::string& db, const RigOptions& rig_options,
                                   bool hand_given) {
  if (db.empty()) return std::nullopt;
  const std::string db_hand = HandOfGenerator(DatabaseReader(db).manifest().generator);
  RigOptions rig_for_db = rig_options;
  if (!db_hand.empty() && rig_options.rig_path.empty()) {
    if (hand_given && rig_options.hand != db_hand)
      throw OptionError("--hand " + rig_options.hand + ": the database " + db +
                        " was rendered for a " + db_hand + " hand");
    rig_for_db.hand = db_hand;
  }
  return rig_for_db.Load();
}

// The default networks are not trained on a database over stream_above
// (ModelBuilder refuses that when --networks asks for them) nor on one too
// small for them (DefaultNetworkCount).
void DropNetworksForDatabaseSize(ModelTrainingOptions* options) {
  if (options->database.empty() || options->train.nets.networks == 0) return;
  const long samples = DatabaseReader(options->database).manifest().samples;
  options->train.nets.networks = DefaultNetworkCount(options->train, samples);
  if (options->train.nets.networks > 0) return;
  const std::string reason = NoDefaultNetworksReason(options->train, samples);
  if (!reason.empty())
    std::fprintf(stderr, "train: no silhouette networks: %s has %s\n",
                 options->database.c_str(), reason.c_str());
}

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
    if (!model_options.NetworksGiven()) DropNetworksForDatabaseSize(&options);
    if (db.empty()) model_options.UsePhotosAloneDefaults(&options.train);
    CheckWritable(out);
    const std::optional<HandRig> rig =
        DatabaseRig(db, rig_options, app.count("--hand") > 0);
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

// track's options: the pipeline's, the rig's and the finger configuration's name.
struct TrackArgs {
  TrackPipelineOptions pipeline;
  RigOptions rig;
  std::string configuration = FingerConfigurationName(TrackerOptions{}.configuration);
};

// The inputs and outputs: the video, profile, model and the files written.
void AddTrackFileOptions(CLI::App& app, TrackArgs* a) {
  TrackPipelineOptions& o = a->pipeline;
  app.add_option("video", o.video,
                 "The video: a file FFmpeg reads, an image sequence (frames/%06d.png, or "
                 "a folder of "
                 "frame-NNNNNN.png), a camera (0, /dev/video0) or a URL")
      ->required();
  app.add_option("--profile", o.profile,
                 "The user profile folder (sleight fit): skin colour and hand shape")
      ->required();
  app.add_option("--model", o.model, "The model file (sleight train)")->required();
  app.add_option("--out", o.out, "The track file (JSON); optional with --stream");
  app.add_flag("--stream", o.stream,
               "Print each frame as a JSON line on standard output as soon as it is "
               "final (window / 2 + f-min "
               "frames late); any other text goes to standard error");
  app.add_option("--labels", o.labels,
                 "Desired letters, one line per frame (- for none): prints figure 7");
  app.add_option("--report", o.report, "Write the figures as JSON");
  app.add_option(
      "--truth", o.truth,
      "Every frame's true pose (sleight synth sequence --truth): joint-angle error");
}

// The tracker's options (TrackerOptions).
void AddTrackerOptions(CLI::App& app, TrackArgs* a) {
  TrackerOptions& options = a->pipeline.tracker;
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
  app.add_option("--configuration", a->configuration,
                 "Finger angles of familiar frames: letter or sample")
      ->capture_default_str();
  app.add_option("--skin-threshold", options.regions.skin_threshold,
                 "Squared Mahalanobis distance counted as skin")
      ->capture_default_str();
  app.add_option(
         "--work-side", options.regions.work_side,
         "Frames are reduced first so that their longer side is at most this (0: never)")
      ->capture_default_str();
  app.add_option("--regions", a->pipeline.regions,
                 "Also write a PNG sheet of 12 frames with the hand regions drawn");
  AddHandChoiceOptions(app, &options);
  app.add_flag("--refine", options.refine.enabled,
               "Refine each frame's pose against its hand region's silhouette (analysis "
               "by synthesis: better "
               "keypoints, about a tenth of a second a frame; demo --video and eval "
               "video do it by default)");
}

// The profile's hand is the one tracked: a model rendered for the other
// hand, or a --hand that says otherwise, is refused, naming both.
void CheckHands(const TrackArgs& a, bool hand_given, const UserProfile& profile,
                const TrackModel& model) {
  const std::string profile_hand = SideName(profile.hand);
  const std::string& profile_dir = a.pipeline.profile;
  if (hand_given && a.rig.rig_path.empty() && a.rig.hand != profile_hand)
    throw OptionError("--hand " + a.rig.hand + ": the profile " + profile_dir + " is a " +
                      profile_hand + " hand");
  const std::string model_hand =
      model.provenance.is_object() && model.provenance.contains("generator")
          ? HandOfGenerator(model.provenance["generator"])
          : "";
  if (!model_hand.empty() && model_hand != profile_hand)
    throw OptionError("--model " + a.pipeline.model + " was trained on a " + model_hand +
                      " hand's database, but --profile " + profile_dir + " is a " +
                      profile_hand + " hand");
}

int RunTrack(int argc, char** argv) {
  CLI::App app(
      "Track a hand in a video: per frame the letter and all 26 pose parameters.",
      "sleight track");
  TrackArgs a;
  a.rig.AddTo(app);
  AddTrackFileOptions(app, &a);
  AddTrackerOptions(app, &a);
  const FlagOfField flags{{"majority_window", "--window"},
                          {"vertical_fov_deg", "--fov"},
                          {"familiar_scale", "--familiar-scale"},
                          {"familiar_scale", "--familiar-factor"},
                          {"forearm_cut_radii", "--forearm-cut"},
                          {"background_spread", "--background-spread"},
                          {"refine.side_margin", "--side-margin"},
                          {"refine.side_window", "--side-window"},
                          {"refine.neighbour_passes", "--neighbour-passes"},
                          {"refine.alternates", "--refine-alternates"},
                          {"refine.prior_weight", "--refine-prior-weight"},
                          {"refine.keypoint_window", "--keypoint-window"},
                          {"refine.shading_weight", "--shading-weight"}};
  return RunCommand(app, argc, argv, flags, [&] {
    TrackPipelineOptions& o = a.pipeline;
    o.tracker.configuration = ParseFingerConfiguration(a.configuration);
    const bool hand_given = app.count("--hand") > 0;
    o.check_inputs = [&](const UserProfile& profile, const TrackModel& model) {
      CheckHands(a, hand_given, profile, model);
    };
    o.load_rig = [&](Side hand) {
      RigOptions rig = a.rig;
      if (rig.rig_path.empty()) rig.hand = SideName(hand);
      return rig.Load();
    };
    // Standard output carries the frames alone, each line as soon as it is final.
    o.on_frame = [](const TrackFrame& frame) {
      std::fputs((TrackFrameToJson(frame).dump() + "\n").c_str(), stdout);
      std::fflush(stdout);
    };
    FILE* text = o.stream ? stderr : stdout;
    o.log = [text](const std::string& line) { std::fprintf(text, "%s\n", line.c_str()); };
    RunTrackPipeline(o);
    return 0;
  });
}

}  // namespace

int RunTrainCommand(int argc, char** argv) { return RunTrain(argc, argv); }
int RunClassifyCommand(int argc, char** argv) { return RunClassify(argc, argv); }
int RunTrackCommand(int argc, char** argv) { return RunTrack(argc, argv); }

}  // namespace sleight::cli
