// sleight demo: the whole pipeline on a built-in default (or the user's own
// photo and video): the renderer's contact sheets and the 24 letters; a
// profile fitted to a photo of a hand; a training database rendered with
// it; the tracker's model; a spelled word rendered with known truth (or the
// user's video), tracked, animated side by side; and a one-page report.
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/track_options.h"
#include "cli/common.h"
#include "fit/photo_fit.h"
#include "fit/synthetic_photo.h"
#include "models/basic_poses.h"
#include "synth/generator.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "render/renderer.h"
#include "util/error.h"
#include "util/image_io.h"
#include "anim/animate.h"
#include "anim/report.h"
#include "models/collision.h"
#include "synth/sequence.h"
#include "track/model.h"
#include "track/tracker.h"
#include "track/video.h"
#include "util/progress.h"
#include "util/strings.h"
#include "util/atomic_file.h"

namespace sleight::cli {
namespace fs = std::filesystem;

namespace {

// The figure 7 lines as HTML.
std::string Figure7Html(const LabelComparison& c) {
  std::string pre = "<pre>";
  for (size_t at = 0; at < c.desired.size(); at += 100)
    pre += "desired  " + c.desired.substr(at, 100) + "\nraw      " + c.raw.substr(at, 100) + "\nfiltered " +
           c.filtered.substr(at, 100) + "\n\n";
  return pre + "</pre>";
}

// Train, make or take the video, track, animate, report.
void TrackAndReport(const HandRig& rig, const FitProfileResult& fitted, const fs::path& dir,
                    const std::string& user_video, const SequenceOptions& sequence, const std::string& photo_label,
                    const TrackerOptions& tracker_options) {
  const UserProfile& profile = fitted.profile;
  const std::string model_path = (dir / "model.bin").string();
  const TrackModel model = TrainFromDatabase(rig, (dir / "db").string(), TrainOptions{});
  model.Write(model_path);
  std::printf("train: %s; wrote %s\n", model.classifier.summary().ToString().c_str(), model_path.c_str());

  const CollisionChecker checker(rig, profile.shape);
  std::string video = user_video;
  std::vector<std::string> desired;
  std::vector<HandPose> truth;
  if (video.empty()) {
    // A spelled word with known truth, rendered with a seed the database never saw.
    const std::vector<SequenceFrame> frames = PlanSequence(PoseLibrary::Builtin(), checker, sequence);
    video = (dir / "input.mp4").string();
    FrameSink sink(video, sequence.fps, VideoUse::kTrack);
    RenderSequence(rig, profile, frames, sequence, [&](int, const Image8& rgb) { sink.Write(rgb); });
    sink.Finish();
    for (const SequenceFrame& f : frames) desired.push_back(f.label), truth.push_back(f.pose);
    WriteFileAtomically((dir / "input-labels.txt").string(), SequenceLabelsText(frames));
    WriteSequenceTruth((dir / "input-truth.json").string(), MakeSequenceTruth(sequence, profile, frames));
    std::printf("sequence: '%s', %zu frames; wrote %s (and input-labels.txt, input-truth.json)\n",
                sequence.word.c_str(), frames.size(), video.c_str());
  }
  const Tracker tracker(model, PoseLibrary::Builtin(), checker, profile.skin, tracker_options);
  double observe_seconds = 0;
  RefineSummary refined;
  TrackResult track = TrackVideoFile(tracker, video, nullptr, &observe_seconds, &refined);
  track.provenance = {{"video", video}, {"profile", (dir / "profile").string()}, {"model", model_path},
                      {"hand", SideName(profile.hand)}};
  const std::string track_path = (dir / "track.json").string();
  WriteTrack(track_path, track);
  const double fps = track.frames.size() / std::max(1e-9, observe_seconds);
  std::printf("track: %zu frames, hand in %d, familiar %d, %.0f frames/s; wrote %s\n", track.frames.size(),
              track.frames_with_hand(), track.familiar_frames(), fps, track_path.c_str());
  if (tracker_options.refine.enabled) std::printf("refine: %s\n", refined.OneLine().c_str());

  // Side by side: the input and the rendered hand.
  AnimateOptions animate;
  animate.layout = AnimationLayout::kSideBySide;
  TrackAnimator animator(rig, profile, track, animate);
  const std::string animation = (dir / "side-by-side.mp4").string();
  FrameSink sink(animation, track.fps);
  VideoReader input(video);
  Image8 rendered, mask, frame;
  std::vector<SheetTile> stills;
  const size_t step = std::max<size_t>(1, track.frames.size() / 6);
  for (size_t k = 0; k < track.frames.size(); ++k) {
    animator.Render(int(k), &rendered, &mask);
    const bool have = input.Read(&frame);
    const Image8 both = animator.Compose(rendered, mask, have ? &frame : nullptr);
    sink.Write(both);
    if (k % step == step / 2 && stills.size() < 6) {
      Image8 small(both.width / 2, both.height / 2, 3);
      for (int y = 0; y < small.height; ++y)
        for (int x = 0; x < small.width; ++x)
          for (int c = 0; c < 3; ++c) small.at(x, y, c) = both.at(2 * x, 2 * y, c);
      const std::string& letter = track.frames[k].letter;
      stills.push_back({small, "frame " + std::to_string(k) + (letter.empty() ? "" : ": " + letter)});
    }
  }
  sink.Finish();
  WriteImage((dir / "side-by-side.png").string(), ComposeContactSheet(stills, 2, "input | tracked hand"));
  WriteImage((dir / "regions.png").string(), RegionSheet(video, tracker, track, 12));
  std::printf("animate: wrote %s and side-by-side.png\n", animation.c_str());

  std::vector<ReportSection> sections;
  std::string summary = "<table><tr><th>frames</th><td>" + std::to_string(track.frames.size()) +
                        "</td></tr><tr><th>hand found</th><td>" + std::to_string(track.frames_with_hand()) +
                        "</td></tr><tr><th>familiar</th><td>" + std::to_string(track.familiar_frames()) +
                        "</td></tr><tr><th>tracking speed</th><td>" + FormatNumber(std::round(fps)) +
                        " frames/s (one core, decoding excluded)</td></tr>";
  if (!desired.empty()) {
    const LabelComparison c = CompareLabels(track, desired);
    const PoseComparison p = ComparePoses(track, truth);
    summary += "<tr><th>letter accuracy</th><td>" + FormatNumber(std::round(c.accuracy() * 1000) / 1000) + " (" +
               std::to_string(c.correct) + " of " + std::to_string(c.labelled) +
               " frames given a letter)</td></tr><tr><th>joint-angle RMS</th><td>" +
               FormatNumber(std::round(p.joint_rms_deg * 100) / 100) + " degrees over all frames</td></tr>";
    std::printf("accuracy %.3f; joint angles RMS %.2f degrees\n", c.accuracy(), p.joint_rms_deg);
    WriteImage((dir / "joint-error.png").string(),
               PlotSeries(p.frame_joint_rms_deg, "joint-angle RMS error per frame", "degrees",
                          "frame (" + FormatNumber(std::round(track.fps)) + " fps)"));
    sections.push_back({"Letters (the paper's figure 7)", Figure7Html(c)});
    sections.push_back({"Joint-angle error over time", "<img src=\"joint-error.png\">"});
  }
  sections.insert(sections.begin(), {"Summary", summary + "</table>"});
  sections.push_back({"Tracked motion", "<video src=\"side-by-side.mp4\" controls loop></video>"
                                        "<img src=\"side-by-side.png\">"});
  sections.push_back({"Hand regions found", "<img src=\"regions.png\">"});
  sections.push_back({"Fit of the user's hand (" + EscapeHtml(photo_label) + ")",
                      "<p>" + EscapeHtml(fitted.fit.summary.OneLine()) + "</p><img src=\"profile/overlay.png\">"});
  sections.push_back({"Training database", "<img src=\"db-sheet.png\">"});
  WriteHtmlReport((dir / "report.html").string(), "Sleight demo", sections);
  std::printf("wrote %s\n", (dir / "report.html").string().c_str());
}

// The renderer's contact sheets (both hands in the basic poses, the 24
// letters) and one rendered pose with every output.
void WriteSheets(const HandRig& rig, const fs::path& dir, int threads) {
  const std::string out_dir = dir.string();
  std::vector<NamedPose> poses;
  for (const std::string& name : BasicPoseNames()) poses.push_back({name, BasicPose(name)});
  PoseSheetOptions options;
  options.threads = threads;
  options.yaw_views_deg = {-40, -20, 0, 20, 40};
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandRig side_rig = LoadDefaultRig(side);
    const std::string path = (fs::path(out_dir) / (std::string("sheet-") + SideName(side) + ".png")).string();
    WriteImage(path, RenderPoseSheet(side_rig, poses, options, std::string(SideName(side)) + " hand"));
    std::printf("wrote %s\n", path.c_str());
  }
  std::vector<NamedPose> letters;
  for (const std::string& name : StaticLetters()) letters.push_back({name, PoseLibrary::Builtin().Get(name).pose});
  PoseSheetOptions letter_options;
  letter_options.threads = threads;
  const std::string letters_path = (fs::path(out_dir) / "letters.png").string();
  WriteImage(letters_path, RenderPoseSheet(rig, letters, letter_options, "fingerspelling letters"));
  std::printf("wrote %s\n", letters_path.c_str());
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = BasicPose("relaxed");
  request.camera = MakeCamera(256, 256, ViewPlacement{.yaw_deg = 20});
  request.outputs = kOutputColor | kOutputMask | kOutputDepth | kOutputLabels;
  const RenderResult result = renderer.Render(request);
  WriteImage((dir / "relaxed.png").string(), result.color);
  WriteImage((dir / "relaxed-mask.png").string(), result.mask);
  WriteImage((dir / "relaxed-depth.exr").string(), result.depth);
  WriteImage((dir / "relaxed-labels.png").string(), result.labels);
  std::printf("wrote %s/relaxed{,-mask,-labels}.png and relaxed-depth.exr\n", out_dir.c_str());
}

}  // namespace

void RunDemoPipeline(DemoOptions o) {
  if (o.per_view < 1 || o.per_view > 1000) throw OptionError("--per-view: must be 1..1000");
  if (!o.photo.empty()) ReadImage8(o.photo, 3);  // a bad photo fails before any work
  if (!o.video.empty()) VideoReader check(o.video);
  if (o.frame < 0) throw OptionError("--frame: must be 0 or more");
  o.tracker.Check();
  SequenceOptions sequence;
  sequence.word = o.word;
  sequence.seed = o.seed + 1000;  // never the database's
  sequence.Check();
  const std::string& out_dir = o.out_dir;
  const int threads = o.threads;
  const unsigned seed = o.seed;
  std::string user_photo = o.photo;
  const std::string& user_video = o.video;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw FileError(out_dir, "cannot create the folder: " + ec.message());
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const fs::path dir(out_dir);
  if (o.sheets) WriteSheets(rig, dir, threads);
  // A photo of a made-up hand, fitted into a profile.
  const SyntheticPhoto photo = MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose,
                                                  PhotoCamera{}, SyntheticPhotoOptions{}, seed);
  if (user_photo.empty() && !user_video.empty()) user_photo = ExtractFrame(user_video, o.frame, (dir / "photo.png").string());
  std::string photo_path = user_photo;
  if (photo_path.empty()) {
    photo_path = (dir / "photo.png").string();
    WriteImage(photo_path, photo.rgb);
  }
  FitProfileOptions fit_options;
  fit_options.rig = &rig;
  fit_options.library = &PoseLibrary::Builtin();
  // The user's own photo may show either hand: fit both, keep the better.
  const HandRig left = LoadDefaultRig(Side::kLeft);
  const FitProfileResult fitted = user_photo.empty() ? FitProfileFromPhoto(photo_path, fit_options)
                                                     : FitProfileEitherHand(photo_path, rig, left, fit_options);
  const HandRig& user_rig = fitted.profile.hand == Side::kLeft ? left : rig;
  const std::string profile_dir = (dir / "profile").string();
  fitted.profile.Write(profile_dir);
  WriteImage((dir / "profile" / "overlay.png").string(),
             DrawFitOverlay(fitted.photo, fitted.fit.fitted_mask, fitted.photo_mask));
  std::printf("fit %s: %s\n", photo_path.c_str(), fitted.fit.summary.OneLine().c_str());
  if (user_photo.empty())
    std::printf("  true scale %.3f, fitted %.3f; wrote %s (profile.json, texture.png, overlay.png)\n",
                photo.shape.scale, fitted.profile.shape.scale, profile_dir.c_str());

  // A small training database for that profile, and a look at it.
  SynthOptions synth;
  synth.per_view = o.per_view;
  synth.seed = seed;
  synth.threads = threads;
  if (!o.letters.empty()) {
    synth.letters = ConfigurationSet(o.letters);
  } else if (!user_video.empty()) {
    // Footage that is not fingerspelling: open, half-closed and closed
    // hands. Chosen on open-close-rotate.mp4 over the "motion" set, which
    // measured worse on both shared videos (README).
    synth.letters = ConfigurationSet("video");
  }
  // A user's hand turns in the image plane well beyond a signer's.
  if (!user_video.empty()) synth.perturbation.roll_deg = 90;
  synth.back_views = o.back_views;
  for (const std::string& l : synth.letters)
    if (!PoseLibrary::Builtin().Has(l)) throw OptionError("--letters: the pose library has no entry '" + l + "'");
  const std::string db = (dir / "db").string();
  fs::remove_all(db, ec);  // the demo's own folder: made anew each run
  const SynthReport report = GenerateDatabase(user_rig, fitted.profile, PoseLibrary::Builtin(), synth, db);
  const std::string db_sheet = (dir / "db-sheet.png").string();
  WriteImage(db_sheet, DatabaseSheet(DatabaseReader(db), 6, seed, "training samples"));
  std::printf("synth: %ld samples in %s, %.0f samples/s; wrote %s\n", report.samples, db.c_str(),
              report.samples_per_s, db_sheet.c_str());
  std::printf("hand: %s\n", SideName(fitted.profile.hand));
  TrackerOptions tracker = o.tracker;
  tracker.refine.enabled = !user_video.empty() && o.refine_video;
  TrackAndReport(user_rig, fitted, dir, user_video, sequence, user_photo.empty() ? "a rendered photo" : user_photo,
                 tracker);
}

int RunDemo(int argc, char** argv) {
  CLI::App app("Run the pipeline on its built-in default and write the results to a folder.",
               "sleight demo");
  DemoOptions o;
  app.add_option("--out", o.out_dir, "Folder for the results")->capture_default_str();
  app.add_option("--threads", o.threads, "Render threads (0: one per core)")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of the made-up hand and the database")->capture_default_str()->check(SeedCheck());
  app.add_option("--photo", o.photo,
                 "Your own photo of the open hand (default: a rendered one, or with --video its --frame)");
  app.add_option("--frame", o.frame, "With --video and no --photo: the frame to fit the profile to")
      ->capture_default_str();
  app.add_option("--video", o.video, "Your own video to track (instead of a rendered word; no truth then)");
  app.add_option("--word", o.word, "The word the rendered test video spells")->capture_default_str();
  app.add_option("--per-view", o.per_view, "Database perturbations per letter and view")->capture_default_str();
  app.add_option("--letters", o.letters,
                 "The database's configurations: names and sets (letters, motion, video); default letters, "
                 "with --video the video set");
  app.add_flag("--back", o.back_views, "The database also sees every view from behind (the back of the hand)");
  AddHandChoiceOptions(app, &o.tracker);
  app.add_flag("!--no-refine", o.refine_video,
               "On a video: do not refine each frame's pose against its silhouette (faster, worse keypoints)");
  return RunCommand(app, argc, argv, [&] {
    RunDemoPipeline(o);
    return 0;
  });
}

}  // namespace sleight::cli
