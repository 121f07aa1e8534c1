#include "eval/demo.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>

#include "anim/animate.h"
#include "anim/animate_track.h"
#include "anim/report.h"
#include "eval/fit_pipeline.h"
#include "eval/photo_training.h"
#include "eval/sequence_video.h"
#include "eval/track_pipeline.h"
#include "fit/photo_fit.h"
#include "fit/synthetic_photo.h"
#include "models/basic_poses.h"
#include "models/collision.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "render/renderer.h"
#include "synth/database.h"
#include "synth/generator.h"
#include "synth/sequence.h"
#include "track/model.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/strings.h"

namespace sleight {
namespace fs = std::filesystem;

namespace {

// One line to options.log, printf-style.
void Say(const DemoOptions& o, const char* format, ...)
    __attribute__((format(printf, 2, 3)));
void Say(const DemoOptions& o, const char* format, ...) {
  if (!o.log) return;
  va_list args, copy;
  va_start(args, format);
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string line(size_t(std::max(0, n)) + 1, '\0');
  std::vsnprintf(line.data(), line.size(), format, args);
  va_end(args);
  line.resize(size_t(std::max(0, n)));
  o.log(line);
}

// The figure 7 lines as HTML.
std::string Figure7Html(const LabelComparison& c) {
  std::string pre = "<pre>";
  for (size_t at = 0; at < c.desired.size(); at += 100)
    pre += "desired  " + c.desired.substr(at, 100) + "\nraw      " +
           c.raw.substr(at, 100) + "\nfiltered " + c.filtered.substr(at, 100) + "\n\n";
  return pre + "</pre>";
}

// A spelled word with known truth, rendered with a seed the database never
// saw, as dir/input.mp4 (and its labels and truth).
std::string RenderTestVideo(const HandRig& rig, const UserProfile& profile,
                            const SequenceOptions& sequence, const fs::path& dir,
                            const DemoOptions& o, std::vector<std::string>* desired,
                            std::vector<HandPose>* truth) {
  SequenceVideoOptions video;
  video.sequence = sequence;
  video.out = (dir / "input.mp4").string();
  video.labels = (dir / "input-labels.txt").string();
  video.truth = (dir / "input-truth.json").string();
  const SequenceVideoSummary s = WriteSequenceVideo(rig, profile, video);
  for (const SequenceFrame& f : s.frames)
    desired->push_back(f.label), truth->push_back(f.pose);
  Say(o, "sequence: '%s', %zu frames; wrote %s (and input-labels.txt, input-truth.json)",
      sequence.word.c_str(), s.frames.size(), video.out.c_str());
  return video.out;
}

// The tracker's model trained on dir/db, written as dir/model.bin.
TrackModel TrainDemoModel(const HandRig& rig, const fs::path& dir, const DemoOptions& o) {
  const std::string model_path = (dir / "model.bin").string();
  TrainOptions train;
  train.nets = o.nets;
  ModelBuilder builder(train);
  const Json provenance = AddDatabase(rig, (dir / "db").string(), &builder);
  TrackModel model = FinishTraining(&builder, provenance, "networks");
  model.Write(model_path);
  Say(o, "train: %s; wrote %s", model.classifier.summary().ToString().c_str(),
      model_path.c_str());
  return model;
}

// The video tracked and written as dir/track.json; its figures in `summary`.
Track TrackDemoVideo(const ProfileTracker& tracker, Side hand, const std::string& video,
                     const fs::path& dir, const DemoOptions& o, DemoSummary* summary) {
  TrackedVideo tracked = tracker.TrackFile(video, nullptr, "refine");
  Track& track = tracked.track;
  track.provenance = {{"video", video},
                      {"profile", (dir / "profile").string()},
                      {"model", (dir / "model.bin").string()},
                      {"hand", SideName(hand)}};
  const std::string track_path = (dir / "track.json").string();
  WriteTrack(track_path, track);
  const double fps = tracked.fps();
  Say(o, "track: %zu frames, hand in %d, familiar %d, %.0f frames/s; wrote %s",
      track.frames.size(), track.frames_with_hand(), track.familiar_frames(), fps,
      track_path.c_str());
  if (tracker.tracker().options().refine.enabled) {
    summary->refine = tracked.refined.OneLine();
    Say(o, "refine: %s", summary->refine.c_str());
  }
  summary->video = video;
  summary->track_path = track_path;
  summary->frames = long(track.frames.size());
  summary->frames_with_hand = track.frames_with_hand();
  summary->familiar_frames = track.familiar_frames();
  summary->track_fps = fps;
  return std::move(tracked.track);
}

// Side by side: the input and the rendered hand (the track's own video,
// whose container may miscount: a frame it lacks shows the hand alone),
// its stills, and the hand regions found.
void AnimateDemo(const HandRig& rig, const UserProfile& profile,
                 const ProfileTracker& tracker, const Track& track,
                 const std::string& video, const fs::path& dir, const DemoOptions& o) {
  TrackAnimationOptions animation;
  animation.animate.layout = AnimationLayout::kSideBySide;
  animation.out = (dir / "side-by-side.mp4").string();
  animation.video = video;
  animation.refuse_short_video = false;
  animation.stills = 6;
  animation.progress_label = "";
  const TrackAnimationSummary animated = AnimateTrack(rig, profile, track, animation);
  WriteImage((dir / "side-by-side.png").string(),
             ComposeContactSheet(animated.stills, 2, "input | tracked hand"));
  WriteImage((dir / "regions.png").string(),
             RegionSheet(video, tracker.tracker(), track, 12));
  Say(o, "animate: wrote %s and side-by-side.png", animation.out.c_str());
}

// The report's summary table (its rows; the caller closes it).
std::string SummaryTable(const DemoSummary& s) {
  return "<table><tr><th>frames</th><td>" + std::to_string(s.frames) +
         "</td></tr><tr><th>hand found</th><td>" + std::to_string(s.frames_with_hand) +
         "</td></tr><tr><th>familiar</th><td>" + std::to_string(s.familiar_frames) +
         "</td></tr><tr><th>tracking speed</th><td>" +
         FormatNumber(std::round(s.track_fps)) +
         " frames/s (one core, decoding excluded)</td></tr>";
}

// Against the rendered word's truth: the letters and the joint angles, as
// the table's rows and the report's sections (and joint-error.png).
void ScoreAgainstTruth(const Track& track, const std::vector<std::string>& desired,
                       const std::vector<HandPose>& truth, const fs::path& dir,
                       const DemoOptions& o, DemoSummary* summary, std::string* table,
                       std::vector<ReportSection>* sections) {
  const LabelComparison c = CompareLabels(track, desired);
  const PoseComparison p = ComparePoses(track, truth);
  *table += "<tr><th>letter accuracy</th><td>" +
            FormatNumber(std::round(c.accuracy() * 1000) / 1000) + " (" +
            std::to_string(c.correct) + " of " + std::to_string(c.labelled) +
            " frames given a letter)</td></tr><tr><th>joint-angle RMS</th><td>" +
            FormatNumber(std::round(p.joint_rms_deg * 100) / 100) +
            " degrees over all frames</td></tr>";
  Say(o, "accuracy %.3f; joint angles RMS %.2f degrees", c.accuracy(), p.joint_rms_deg);
  summary->truth = true;
  summary->accuracy = c.accuracy();
  summary->joint_rms_deg = p.joint_rms_deg;
  WriteImage(
      (dir / "joint-error.png").string(),
      PlotSeries(p.frame_joint_rms_deg, "joint-angle RMS error per frame", "degrees",
                 "frame (" + FormatNumber(std::round(track.fps)) + " fps)"));
  sections->push_back({"Letters (the paper's figure 7)", Figure7Html(c)});
  sections->push_back({"Joint-angle error over time", "<img src=\"joint-error.png\">"});
}

// dir/report.html: the summary, the figures against truth (if any), the
// motion, the regions, the fit and the database.
void WriteDemoReport(const Track& track, const std::vector<std::string>& desired,
                     const std::vector<HandPose>& truth, const FitProfileResult& fitted,
                     const std::string& photo_label, const fs::path& dir,
                     const DemoOptions& o, DemoSummary* summary) {
  std::vector<ReportSection> sections;
  std::string table = SummaryTable(*summary);
  if (!desired.empty())
    ScoreAgainstTruth(track, desired, truth, dir, o, summary, &table, &sections);
  sections.insert(sections.begin(), {"Summary", table + "</table>"});
  sections.push_back({"Tracked motion",
                      "<video src=\"side-by-side.mp4\" controls loop></video>"
                      "<img src=\"side-by-side.png\">"});
  sections.push_back({"Hand regions found", "<img src=\"regions.png\">"});
  sections.push_back({"Fit of the user's hand (" + EscapeHtml(photo_label) + ")",
                      "<p>" + EscapeHtml(fitted.fit.summary.OneLine()) +
                          "</p><img src=\"profile/overlay.png\">"});
  sections.push_back({"Training database", "<img src=\"db-sheet.png\">"});
  summary->report_path = (dir / "report.html").string();
  WriteHtmlReport(summary->report_path, "Sleight demo", sections);
  Say(o, "wrote %s", summary->report_path.c_str());
}

// Train, make or take the video, track, animate, report.
void TrackAndReport(const HandRig& rig, const FitProfileResult& fitted,
                    const fs::path& dir, const std::string& user_video,
                    const SequenceOptions& sequence, const std::string& photo_label,
                    const DemoOptions& o, DemoSummary* summary) {
  const UserProfile& profile = fitted.profile;
  const TrackModel model = TrainDemoModel(rig, dir, o);
  TrackerOptions tracker_options = o.tracker;
  tracker_options.refine.enabled = !user_video.empty() && o.refine_video;
  const ProfileTracker tracker(model, rig, profile, tracker_options);
  std::string video = user_video;
  std::vector<std::string> desired;
  std::vector<HandPose> truth;
  if (video.empty())
    video = RenderTestVideo(rig, profile, sequence, dir, o, &desired, &truth);
  const Track track = TrackDemoVideo(tracker, profile.hand, video, dir, o, summary);
  AnimateDemo(rig, profile, tracker, track, video, dir, o);
  WriteDemoReport(track, desired, truth, fitted, photo_label, dir, o, summary);
}

// The renderer's contact sheets (both hands in the basic poses, the 24
// letters) and one rendered pose with every output.
void WriteSheets(const HandRig& rig, const fs::path& dir, const DemoOptions& o) {
  const std::string out_dir = dir.string();
  std::vector<NamedPose> poses;
  for (const std::string& name : BasicPoseNames())
    poses.push_back({name, BasicPose(name)});
  PoseSheetOptions options;
  options.threads = o.threads;
  options.yaw_views_deg = {-40, -20, 0, 20, 40};
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandRig side_rig = LoadDefaultRig(side);
    const std::string path =
        (fs::path(out_dir) / (std::string("sheet-") + SideName(side) + ".png")).string();
    WriteImage(path, RenderPoseSheet(side_rig, poses, options,
                                     std::string(SideName(side)) + " hand"));
    Say(o, "wrote %s", path.c_str());
  }
  std::vector<NamedPose> letters;
  for (const std::string& name : StaticLetters())
    letters.push_back({name, PoseLibrary::Builtin().Get(name).pose});
  PoseSheetOptions letter_options;
  letter_options.threads = o.threads;
  const std::string letters_path = (fs::path(out_dir) / "letters.png").string();
  WriteImage(letters_path,
             RenderPoseSheet(rig, letters, letter_options, "fingerspelling letters"));
  Say(o, "wrote %s", letters_path.c_str());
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
  Say(o, "wrote %s/relaxed{,-mask,-labels}.png and relaxed-depth.exr", out_dir.c_str());
}

SequenceOptions TestWord(const DemoOptions& o) {
  SequenceOptions sequence;
  sequence.word = o.word;
  sequence.seed = o.seed + 1000;  // never the database's
  return sequence;
}

// The database's options: the demo's letters, or for a user's video open
// to closed hands turned in the image plane well beyond a signer's.
SynthOptions DemoSynth(const DemoOptions& o) {
  SynthOptions synth;
  synth.per_view = o.per_view;
  synth.seed = o.seed;
  synth.threads = o.threads;
  if (!o.letters.empty()) {
    synth.letters = ConfigurationSet(o.letters);
  } else if (!o.video.empty()) {
    synth.letters = ConfigurationSet(DemoOptions::kVideoConfigurations);
  }
  if (!o.video.empty()) synth.perturbation.roll_deg = 90;
  synth.back_views = o.back_views;
  synth.builtin_forms = o.builtin_forms;
  for (const std::string& l : synth.letters)
    if (!PoseLibrary::Builtin().Has(l))
      throw OptionError("letters", "the pose library has no entry '" + l + "'");
  return synth;
}

// A small training database for the profile as dir/db (made anew each
// run: the demo's own folder), and a look at it; returns its samples.
long GenerateDemoDatabase(const HandRig& rig, const UserProfile& profile,
                          const SynthOptions& synth, const fs::path& dir,
                          const DemoOptions& o) {
  const std::string db = (dir / "db").string();
  std::error_code ec;
  fs::remove_all(db, ec);
  const SynthReport report =
      GenerateDatabase(rig, profile, PoseLibrary::Builtin(), synth, db);
  const std::string db_sheet = (dir / "db-sheet.png").string();
  WriteImage(db_sheet, DatabaseSheet(DatabaseReader(db), 6, o.seed, "training samples"));
  Say(o, "synth: %ld samples in %s, %.0f samples/s; wrote %s", report.samples, db.c_str(),
      report.samples_per_s, db_sheet.c_str());
  return report.samples;
}

}  // namespace

void DemoOptions::Check() const {
  if (per_view < 1 || per_view > 1000) throw OptionError("per_view", "must be 1..1000");
  if (frame < 0) throw OptionError("frame", "must be 0 or more");
  tracker.Check();
  fit.Check();
  nets.Check();
  TestWord(*this).Check();
}

std::string DemoSummary::OneLine() const {
  char line[512];
  std::snprintf(
      line, sizeof line, "demo: %ld frames, hand in %ld, familiar %ld%s; wrote %s",
      frames, frames_with_hand, familiar_frames,
      truth ? ("; accuracy " + FormatNumber(std::round(accuracy * 1000) / 1000) +
               ", joint angles RMS " +
               FormatNumber(std::round(joint_rms_deg * 100) / 100) + " degrees")
                  .c_str()
            : "",
      report_path.c_str());
  return line;
}

DemoSummary RunDemoPipeline(const DemoOptions& o) {
  // Everything that can fail on the options and the inputs, before any work.
  o.Check();
  if (!o.photo.empty()) ReadImage8(o.photo, 3);
  if (!o.video.empty()) VideoReader check(o.video);
  const SequenceOptions sequence = TestWord(o);
  const SynthOptions synth = DemoSynth(o);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw FileError(o.out_dir, "cannot create the folder: " + ec.message());
  DemoSummary summary;
  summary.out_dir = o.out_dir;
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const fs::path dir(o.out_dir);
  if (o.sheets) WriteSheets(rig, dir, o);
  // A photo of a made-up hand, fitted into a profile.
  const SyntheticPhoto photo =
      MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose, PhotoCamera{},
                         SyntheticPhotoOptions{}, o.seed);
  std::string user_photo = o.photo;
  if (user_photo.empty() && !o.video.empty())
    user_photo = ExtractVideoFrame(o.video, o.frame, (dir / "photo.png").string());
  std::string photo_path = user_photo;
  if (photo_path.empty()) {
    photo_path = (dir / "photo.png").string();
    WriteImage(photo_path, photo.rgb);
  }
  FitProfileOptions fit_options;
  fit_options.fit = o.fit;
  fit_options.rig = &rig;
  fit_options.library = &PoseLibrary::Builtin();
  // The user's own photo may show either hand: fit both, keep the better.
  const HandRig left = LoadDefaultRig(Side::kLeft);
  const FitProfileResult fitted =
      user_photo.empty() ? FitProfileFromPhoto(photo_path, fit_options)
                         : FitProfileEitherHand(photo_path, rig, left, fit_options);
  const HandRig& user_rig = fitted.profile.hand == Side::kLeft ? left : rig;
  const std::string profile_dir = (dir / "profile").string();
  WriteProfileFolder(fitted, profile_dir);
  summary.photo = photo_path;
  summary.hand = fitted.profile.hand;
  summary.fit = fitted.fit.summary.OneLine();
  Say(o, "fit %s: %s", photo_path.c_str(), summary.fit.c_str());
  if (user_photo.empty())
    Say(o,
        "  true scale %.3f, fitted %.3f; wrote %s (profile.json, texture.png, "
        "overlay.png)",
        photo.shape.scale, fitted.profile.shape.scale, profile_dir.c_str());

  summary.database_samples =
      GenerateDemoDatabase(user_rig, fitted.profile, synth, dir, o);
  Say(o, "hand: %s", SideName(fitted.profile.hand));
  TrackAndReport(user_rig, fitted, dir, o.video, sequence,
                 user_photo.empty() ? "a rendered photo" : user_photo, o, &summary);
  return summary;
}

}  // namespace sleight
