// What `sleight synth sequence` runs, and the demo's test video: a
// fingerspelled word planned (synth/sequence.h), rendered for a user's hand
// and written as a video with, on request, every frame as a PNG, the
// desired letter of every frame and every frame's true pose.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fit/user_profile.h"
#include "models/hand_rig.h"
#include "synth/sequence.h"

namespace sleight {

struct SequenceVideoOptions {
  SequenceOptions sequence;
  std::string out;         // the video: .mp4 (MPEG-4 part 2) or .avi (Motion JPEG)
  std::string frames_dir;  // also every frame as DIR/frame-NNNNNN.png ("" none)
  std::string labels;      // one line per frame: its letter, or - ("" none)
  std::string truth;       // every frame's pose, label and the camera ("" none)
  // OptionError naming the field: the sequence's, "out" (not a video path),
  // "width" (odd: the encoders round it down and the truth would not match).
  void Check() const;
};

struct SequenceVideoSummary {
  std::vector<SequenceFrame> frames;
  std::string word, out;
  double fps = 0;
  std::string OneLine() const;  // "48 frames of 'ab' (1.6 s at 30 fps) in OUT"
};

// Checks the options and that every output can be written (the frames
// folder made), before any frame; `per_frame(done, total)` after each frame
// written.
SequenceVideoSummary WriteSequenceVideo(
    const HandRig& rig, const UserProfile& profile, const SequenceVideoOptions& options,
    const std::function<void(long done, long total)>& per_frame = nullptr);

}  // namespace sleight
