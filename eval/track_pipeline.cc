#include "eval/track_pipeline.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "synth/sequence.h"
#include "track/track.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/progress.h"

namespace sleight {

namespace {

// printf into a string.
template <typename... Args>
std::string Format(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  std::string text(size_t(std::max(0, n)) + 1, '\0');
  std::snprintf(text.data(), text.size(), format, args...);
  text.resize(size_t(std::max(0, n)));
  return text;
}

void Log(const TrackPipelineOptions& o, const std::string& line) {
  if (o.log) o.log(line);
}

TrackerOptions WithTexture(TrackerOptions options, const UserProfile& profile) {
  if (!profile.texture.empty())
    options.refine.appearance.texture = std::make_shared<Image8>(profile.texture);
  return options;
}

std::vector<HandPose> ReadTruthPoses(const std::string& path) {
  std::vector<HandPose> truth;
  if (path.empty()) return truth;
  for (const SequenceFrame& f : ReadSequenceTruth(path).frames) truth.push_back(f.pose);
  return truth;
}

// The labels against the model and the video before any frame is tracked:
// a label the model cannot give, or a count far from the video's length
// (the container's claim; exact after tracking).
void CheckLabels(const std::vector<std::string>& desired, const TrackModel& model,
                 const TrackPipelineOptions& o) {
  if (desired.empty()) return;
  CheckLabelsKnown(desired, model.labels, o.labels);
  const long claimed = ParseVideoSource(o.video).kind == VideoSource::kCamera
                           ? 0
                           : VideoReader(o.video).frame_count();
  if (claimed > 0 &&
      std::abs(claimed - long(desired.size())) > std::max(2L, claimed / 20))
    throw OptionError("labels", std::to_string(desired.size()) + " labels for " +
                                    o.video + "'s " + std::to_string(claimed) +
                                    " frames");
}

// The track file's provenance: its inputs and the tracker's options.
Json Provenance(const TrackPipelineOptions& o, Side hand) {
  const TrackerOptions& t = o.tracker;
  return {{"video", o.video},
          {"profile", o.profile},
          {"model", o.model},
          {"hand", SideName(hand)},
          {"options",
           {{"window", t.majority_window},
            {"f_min", t.f_min},
            {"smoothing", t.smoothing},
            {"configuration", FingerConfigurationName(t.configuration)},
            {"faces", t.erase_faces},
            {"face_interval", t.face_interval},
            {"candidates", t.candidates},
            {"mirror", MirrorsViews(t, o.stream)},
            {"stream", o.stream},
            {"refine", t.refine.enabled},
            {"decide_side", t.refine.decide_side}}}};
}

// The video tracked: streamed frame by frame, or read whole with a progress bar.
TrackedVideo TrackInput(const ProfileTracker& tracker, const TrackPipelineOptions& o) {
  if (o.stream)
    return tracker.TrackStream(o.video, [&](const TrackFrame& frame) {
      if (o.on_frame) o.on_frame(frame);
    });
  std::unique_ptr<Progress> bar;
  TrackedVideo tracked = tracker.TrackFile(
      o.video,
      [&](long, long expected) {
        if (o.progress_label.empty()) return;
        if (!bar) bar = std::make_unique<Progress>(o.progress_label, expected);
        bar->Add();
      },
      o.progress_label.empty() ? "" : "refine");
  if (bar) bar->Finish();
  return tracked;
}

}  // namespace

double TrackedVideo::fps() const {
  return track.frames.size() / std::max(1e-9, observe_seconds);
}

ProfileTracker::ProfileTracker(const TrackModel& model, const HandRig& rig,
                               const UserProfile& profile, TrackerOptions options)
    : checker_(rig, profile.shape),
      tracker_(std::make_unique<Tracker>(model, PoseLibrary::Builtin(), checker_,
                                         profile.skin,
                                         WithTexture(std::move(options), profile))) {}

TrackedVideo ProfileTracker::TrackFile(
    const std::string& video,
    const std::function<void(long frames, long expected)>& per_frame,
    const std::string& refine_label) const {
  std::unique_ptr<Progress> bar;  // made on the first call, when the total is known
  const RefineProgress progress = [&](long, long total) {
    if (!bar) bar = std::make_unique<Progress>(refine_label, total);
    bar->Add();
  };
  TrackedVideo tracked;
  tracked.track =
      TrackVideoFile(*tracker_, video, per_frame, &tracked.observe_seconds,
                     &tracked.refined, refine_label.empty() ? nullptr : progress);
  if (bar) bar->Finish();
  return tracked;
}

TrackedVideo ProfileTracker::TrackStream(
    const std::string& video, const std::function<void(const TrackFrame&)>& emit) const {
  TrackedVideo tracked;
  tracked.track = TrackVideoStream(
      *tracker_, video, [&](const Track&, const TrackFrame& frame) { emit(frame); },
      &tracked.observe_seconds);
  return tracked;
}

void TrackPipelineOptions::Check() const {
  tracker.Check();
  if (out.empty() && !stream)
    throw OptionError("out", "the track file is required (or stream)", {"stream"});
}

std::string TrackPipelineSummary::OneLine() const {
  return Format(
      "track: %ld frames, hand in %ld, familiar %ld, %.0f frames/s (decoding "
      "excluded)%s%s",
      frames, frames_with_hand, familiar_frames, observe_fps,
      out.empty() ? "" : "; wrote ", out.c_str());
}

std::string TrackPipelineSummary::Figure7() const {
  if (!labels) return "";
  const LabelComparison& c = *labels;
  const size_t width = 90;
  std::string text;
  for (size_t at = 0; at < c.desired.size(); at += width)
    text += "desired  " + c.desired.substr(at, width) + "\nraw      " +
            c.raw.substr(at, width) + "\nfiltered " + c.filtered.substr(at, width) +
            "\n\n";
  return text + Format(
                    "accuracy %.3f (%ld of %ld frames given a letter); %ld of %ld "
                    "desired-letter frames recovered",
                    c.accuracy(), c.correct, c.labelled, c.recovered, c.desired_letters);
}

std::string TrackPipelineSummary::JointLine() const {
  if (!poses) return "";
  return Format(
      "joint angles: RMS %.2f degrees over all %ld frames; wrist %.1f mm in the image "
      "plane, depth %.1f%% (means)",
      poses->joint_rms_deg, truth_frames, poses->wrist_mm, 100 * poses->depth_error);
}

std::vector<std::string> TrackPipelineSummary::Lines() const {
  std::vector<std::string> lines{OneLine()};
  if (!refine.empty()) lines.push_back("refine: " + refine);
  if (labels) lines.push_back(Figure7());
  if (poses) lines.push_back(JointLine());
  if (!regions.empty()) lines.push_back("wrote " + regions);
  return lines;
}

std::string TrackPipelineSummary::ToString() const {
  std::string text;
  for (const std::string& line : Lines()) text += line + "\n";
  return text;
}

Json TrackPipelineSummary::ToJson() const {
  Json j{{"format", "sleight-track-report"},
         {"version", 1},
         {"video", video},
         {"frames", frames},
         {"frames_with_hand", frames_with_hand},
         {"familiar_frames", familiar_frames},
         {"observe_fps", observe_fps}};
  if (labels) {
    j["accuracy"] = labels->accuracy();
    j["labelled"] = labels->labelled;
    j["recall"] = labels->recall();
    j["figure7"] = {{"desired", labels->desired},
                    {"raw", labels->raw},
                    {"filtered", labels->filtered}};
  }
  if (poses) {
    j["joint_rms_deg"] = poses->joint_rms_deg;
    j["frame_joint_rms_deg"] = poses->frame_joint_rms_deg;
    j["wrist_mm"] = poses->wrist_mm;
    j["depth_error"] = poses->depth_error;
  }
  return j;
}

TrackPipelineSummary RunTrackPipeline(const TrackPipelineOptions& o) {
  // Everything that can fail on the options and the inputs, before any frame.
  o.Check();
  if (!o.regions.empty()) CheckWritable(o.regions);
  if (!o.out.empty()) CheckWritable(o.out);
  if (!o.report.empty()) CheckWritable(o.report);
  const std::vector<std::string> desired =
      o.labels.empty() ? std::vector<std::string>{} : ReadLabels(o.labels);
  const std::vector<HandPose> truth = ReadTruthPoses(o.truth);
  const UserProfile profile = UserProfile::Read(o.profile);
  const TrackModel model = TrackModel::Read(o.model);
  if (o.check_inputs) o.check_inputs(profile, model);
  const HandRig rig =
      o.load_rig ? o.load_rig(profile.hand) : LoadDefaultRig(profile.hand);
  TrackerOptions tracker_options = o.tracker;
  tracker_options.mirror_views = MirrorsViews(o.tracker, o.stream);
  const ProfileTracker tracker(model, rig, profile, tracker_options);
  CheckLabels(desired, model, o);

  TrackedVideo tracked = TrackInput(tracker, o);
  Track& track = tracked.track;
  track.provenance = Provenance(o, profile.hand);
  // Everything that can still fail (labels or truth of another length)
  // before anything is written.
  TrackPipelineSummary summary;
  summary.video = o.video;
  summary.out = o.out;
  summary.frames = long(track.frames.size());
  summary.frames_with_hand = track.frames_with_hand();
  summary.familiar_frames = track.familiar_frames();
  summary.observe_fps = tracked.fps();
  if (!desired.empty()) summary.labels = CompareLabels(track, desired);
  if (!truth.empty()) {
    summary.poses = ComparePoses(track, truth);
    summary.truth_frames = long(truth.size());
  }
  if (o.tracker.refine.enabled && !o.stream) summary.refine = tracked.refined.OneLine();
  if (!o.out.empty()) WriteTrack(o.out, track);
  for (const std::string& line : summary.Lines()) Log(o, line);
  if (!o.report.empty()) WriteJsonFile(o.report, summary.ToJson());
  if (!o.regions.empty()) {
    WriteImage(o.regions, RegionSheet(o.video, tracker.tracker(), track, 12));
    summary.regions = o.regions;
    Log(o, "wrote " + o.regions);
  }
  return summary;
}

}  // namespace sleight
