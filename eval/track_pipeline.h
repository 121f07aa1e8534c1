// What `sleight track` runs: a video tracked for a user's profile with a
// trained model (sections 2, 3 and 6 of the paper), the track written, and
// its figures against desired letters (the paper's figure 7) and true poses
// (a rendered sequence's). The demo tracks its video with the same
// ProfileTracker (eval/demo.h).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fit/user_profile.h"
#include "models/collision.h"
#include "models/hand_rig.h"
#include "track/model.h"
#include "track/refine.h"
#include "track/tracker.h"
#include "util/json_file.h"

namespace sleight {

// A video tracked (TrackVideoFile or TrackVideoStream) and how long it took.
struct TrackedVideo {
  Track track;
  double observe_seconds = 0;  // observing the frames, decoding excluded
  RefineSummary refined;       // with refinement on, not streamed
  double fps() const;          // frames observed a second
};

// The tracker of one user: the collision checker of the profile's shape on
// `rig`, its skin colours, and refinement against its texture (if any).
// Keeps references to `model` and `rig`.
class ProfileTracker {
 public:
  ProfileTracker(const TrackModel& model, const HandRig& rig, const UserProfile& profile,
                 TrackerOptions options);
  ProfileTracker(const ProfileTracker&) = delete;
  ProfileTracker& operator=(const ProfileTracker&) = delete;

  const Tracker& tracker() const { return *tracker_; }
  const CollisionChecker& checker() const { return checker_; }
  // Every frame of `video` (TrackVideoFile); `per_frame` as there. With a
  // `refine_label`, the refinement shows a progress bar of that label.
  TrackedVideo TrackFile(
      const std::string& video,
      const std::function<void(long frames, long expected)>& per_frame = nullptr,
      const std::string& refine_label = "") const;
  // Live (TrackVideoStream): `emit` gets each frame as soon as it is final.
  TrackedVideo TrackStream(const std::string& video,
                           const std::function<void(const TrackFrame&)>& emit) const;

 private:
  CollisionChecker checker_;
  std::unique_ptr<Tracker> tracker_;
};

struct TrackPipelineOptions {
  std::string video;    // a file, an image sequence, a camera or a URL (VideoSource)
  std::string profile;  // the user profile folder (skin colour, hand shape and side)
  std::string model;    // the model file (TrackModel)
  std::string out;      // the track file ("": none, only with stream)
  std::string labels;   // desired letters, a line per frame: figure 7 ("": none)
  std::string truth;    // every frame's true pose (sequence truth): joint-angle error
  std::string report;   // the figures as JSON ("": none)
  std::string regions;  // a PNG sheet of 12 frames with the hand regions drawn ("": none)
  bool stream = false;  // each frame to on_frame as soon as it is final
  TrackerOptions tracker;
  // Called once the profile and the model are read, before the rig is
  // loaded: a front end's checks of the two together (nullptr: none).
  std::function<void(const UserProfile& profile, const TrackModel& model)> check_inputs;
  // The rig of the profile's hand (nullptr: the default rig of that side).
  std::function<HandRig(Side hand)> load_rig;
  // With stream: each frame, as soon as it is final.
  std::function<void(const TrackFrame& frame)> on_frame;
  std::string progress_label = "track";  // without stream: a progress bar ("": none)
  // Each line of the summary (TrackPipelineSummary::ToString) as soon as it
  // is known; nullptr: none.
  std::function<void(const std::string& line)> log;
  void Check() const;  // OptionError naming the field (out, the tracker's)
};

struct TrackPipelineSummary {
  std::string video, out, regions;  // the files written ("" if none)
  long frames = 0, frames_with_hand = 0, familiar_frames = 0;
  double observe_fps = 0;  // decoding excluded
  std::string refine;      // refinement's one line ("" if not refined or streamed)
  std::optional<LabelComparison> labels;  // with labels
  std::optional<PoseComparison> poses;    // with truth
  long truth_frames = 0;
  // "track: N frames, hand in H, familiar F, R frames/s (decoding excluded)[; wrote
  // OUT]".
  std::string OneLine() const;
  // The figure 7 lines, 90 frames a block, and the accuracy (with labels).
  std::string Figure7() const;
  // "joint angles: RMS ..." (with truth).
  std::string JointLine() const;
  // The lines of the summary, one a line: OneLine, refine, Figure7,
  // JointLine, the regions sheet written.
  std::vector<std::string> Lines() const;
  std::string ToString() const;  // Lines(), each ended by a newline
  Json ToJson() const;  // the report file (format sleight-track-report, version 1)
};

// Tracks options.video and writes the track, the report and the regions
// sheet. Everything that can fail on the options and the inputs (outputs
// not writable, labels the model lacks or far from the video's length)
// fails before any frame is tracked; labels or truth of another length
// than the track, before anything is written.
TrackPipelineSummary RunTrackPipeline(const TrackPipelineOptions& options);

}  // namespace sleight
