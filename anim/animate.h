// The paper's output (sections 2, 7): the tracked motion rendered as an
// animation of the user's textured hand, from the camera's viewpoint or
// another, alone, beside the input video, or over it; and the frame sinks
// that write a video or a folder of images.
#pragma once

#include <memory>
#include <string>

#include "fit/user_profile.h"
#include "models/hand_rig.h"
#include "render/renderer.h"
#include "track/tracker.h"
#include "util/image.h"

namespace sleight {

enum class AnimationLayout { kAlone, kSideBySide, kOverlay };

struct AnimateOptions {
  int width = 0, height = 0;  // 0: the track's frame size
  // Another viewpoint: the camera turned about the hand's mean position
  // (yaw about the vertical, pitch about the horizontal), degrees.
  double view_yaw_deg = 0, view_pitch_deg = 0;
  Lighting lighting;
  glm::dvec3 background_rgb{0.14, 0.15, 0.18};
  AnimationLayout layout = AnimationLayout::kAlone;
  double overlay_opacity = 0.65;
  void Check() const;  // OptionError naming the option
};

// Renders the track's frames one by one.
class TrackAnimator {
 public:
  // FileError if the track was made for the other hand than the profile's.
  TrackAnimator(const HandRig& rig, const UserProfile& profile, const Track& track,
                const AnimateOptions& options);
  // The rendered hand for frame k (RGB, the options' size) and its mask.
  void Render(int k, Image8* rgb, Image8* mask);
  // The output frame: the render alone, or composed with the input frame
  // (RGB, any size: it is scaled to the render's height).
  Image8 Compose(const Image8& rendered, const Image8& mask, const Image8* input) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  const UserProfile& profile_;
  const Track& track_;
  AnimateOptions options_;
  Renderer renderer_;
  std::shared_ptr<const Image8> texture_;
  Camera camera_;
  int width_, height_;
};

// How a video is to be used: watched (.mp4 in H.264, which browsers play)
// or tracked again (.mp4 in MPEG-4 part 2, as `synth sequence` writes: at
// the writer's default quality H.264 blurs the detail the tracker reads).
enum class VideoUse { kWatch, kTrack };

// Writes frames to a video (.mp4 as `use` says, .avi: Motion JPEG; written
// to a temporary file, renamed by Finish) or to a folder of frame-NNNNNN.png.
class FrameSink {
 public:
  FrameSink(const std::string& path, double fps, VideoUse use = VideoUse::kWatch);
  ~FrameSink();  // without Finish, removes what it wrote
  void Write(const Image8& rgb);
  void Finish();
  static bool IsVideoPath(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sleight
