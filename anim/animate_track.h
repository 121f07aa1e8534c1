// The animation loop (sections 2, 7): a track rendered frame by frame with
// the user's hand into a video or a folder of images, alone, beside its
// input video or over it; what `sleight animate` and `sleight demo` run.
#pragma once

#include <string>
#include <vector>

#include "anim/animate.h"
#include "render/contact_sheet.h"

namespace sleight {

struct TrackAnimationOptions {
  AnimateOptions animate;
  std::string out;    // a video (.mp4, .avi) or a folder for frame-NNNNNN.png
  std::string video;  // the input frames to compose with; required beside or over it
  // A video that says it has fewer frames than the track, or runs out
  // early: a FileError naming it (true), or the rest of the frames shown
  // without it (false: the track's own video, whose container may miscount).
  bool refuse_short_video = true;
  int stills = 0;  // this many output frames kept at half size, evenly spread
  std::string progress_label = "animate";  // "": no progress output
  void Check() const;                      // OptionError naming the field
};

struct TrackAnimationSummary {
  long frames = 0;
  int width = 0, height = 0;  // the rendering's
  AnimationLayout layout = AnimationLayout::kAlone;
  bool with_video = false;
  long input_frames = 0;  // frames composed with the input video
  std::string out;
  std::vector<SheetTile> stills;  // captioned "frame K: LETTER"
  // "N frames at WxH[, beside the video | , over the video]; wrote OUT".
  std::string OneLine() const;
};

// Renders `track` with `profile`'s hand into options.out (written whole or
// not at all: FrameSink). FileError if the video cannot be read or is too
// short (above), or the track is of the other hand.
TrackAnimationSummary AnimateTrack(const HandRig& rig, const UserProfile& profile,
                                   const Track& track,
                                   const TrackAnimationOptions& options);

}  // namespace sleight
