#include "anim/animate_track.h"

#include <algorithm>
#include <memory>
#include <optional>

#include "track/video.h"
#include "util/error.h"
#include "util/progress.h"

namespace sleight {

void TrackAnimationOptions::Check() const {
  animate.Check();
  if (out.empty()) throw OptionError("out: the animation's video or folder is required");
  if (animate.layout != AnimationLayout::kAlone && video.empty())
    throw OptionError("video: the side-by-side and overlay layouts need the input video");
  if (stills < 0 || stills > 100) throw OptionError("stills: must be 0..100");
}

std::string TrackAnimationSummary::OneLine() const {
  const char* with = !with_video                           ? ""
                     : layout == AnimationLayout::kOverlay ? ", over the video"
                                                           : ", beside the video";
  return std::to_string(frames) + " frames at " + std::to_string(width) + "x" +
         std::to_string(height) + with + "; wrote " + out;
}

namespace {

// Half the frame's size, by taking every other pixel (the demo's stills).
Image8 HalfSize(const Image8& frame) {
  Image8 small(frame.width / 2, frame.height / 2, 3);
  for (int y = 0; y < small.height; ++y)
    for (int x = 0; x < small.width; ++x)
      for (int c = 0; c < 3; ++c) small.at(x, y, c) = frame.at(2 * x, 2 * y, c);
  return small;
}

}  // namespace

TrackAnimationSummary AnimateTrack(const HandRig& rig, const UserProfile& profile,
                                   const Track& track,
                                   const TrackAnimationOptions& options) {
  options.Check();
  const std::string& video = options.video;
  std::unique_ptr<VideoReader> reader;
  if (!video.empty()) reader = std::make_unique<VideoReader>(video);
  const auto too_short = [&](long frames) {
    return FileError(video, "has " + std::to_string(frames) + " frames; the track has " +
                                std::to_string(track.frames.size()));
  };
  // A video that says it is shorter than the track is refused before any
  // frame is rendered; one that runs out early, at its last frame.
  if (options.refuse_short_video && reader && reader->frame_count() > 0 &&
      reader->frame_count() < long(track.frames.size()))
    throw too_short(reader->frame_count());
  TrackAnimator animator(rig, profile, track, options.animate);
  FrameSink sink(options.out, track.fps);
  std::optional<Progress> bar;
  if (!options.progress_label.empty())
    bar.emplace(options.progress_label, long(track.frames.size()));
  TrackAnimationSummary summary;
  summary.frames = long(track.frames.size());
  summary.width = animator.width();
  summary.height = animator.height();
  summary.layout = options.animate.layout;
  summary.out = options.out;
  summary.with_video = reader != nullptr;
  const size_t step =
      options.stills > 0 ? std::max<size_t>(1, track.frames.size() / options.stills) : 0;
  Image8 rendered, mask, input;
  for (size_t k = 0; k < track.frames.size(); ++k) {
    animator.Render(int(k), &rendered, &mask);
    const bool have_input = reader && reader->Read(&input);
    if (reader && !have_input && options.refuse_short_video)
      throw too_short(summary.input_frames);  // the sink removes what it wrote
    const Image8 frame = animator.Compose(rendered, mask, have_input ? &input : nullptr);
    sink.Write(frame);
    summary.input_frames += have_input;
    if (step > 0 && k % step == step / 2 && int(summary.stills.size()) < options.stills) {
      const std::string& letter = track.frames[k].letter;
      summary.stills.push_back(
          {HalfSize(frame),
           "frame " + std::to_string(k) + (letter.empty() ? "" : ": " + letter)});
    }
    if (bar) bar->Add();
  }
  if (bar) bar->Finish();
  sink.Finish();
  return summary;
}

}  // namespace sleight
