#include "anim/animate.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "render/camera.h"
#include "render/camera_json.h"
#include "render/cv_image.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace fs = std::filesystem;
void AnimateOptions::Check() const {
  if (width < 0 || height < 0 || width > 8192 || height > 8192 ||
      (width == 0) != (height == 0))
    throw OptionError("width/height", "expected WIDTH,HEIGHT up to 8192, e.g. 640,480");
  if (width % 2 || height % 2)
    throw OptionError("width/height", "video encoders need even sizes");
  if (!(std::abs(view_yaw_deg) <= 180 && std::abs(view_pitch_deg) <= 89))
    throw OptionError("view_yaw_deg/view_pitch_deg",
                      "yaw within +-180 and pitch within +-89 degrees");
  lighting.Check();
  if (!(overlay_opacity > 0 && overlay_opacity <= 1))
    throw OptionError("overlay_opacity", "must be in (0, 1]");
}

TrackAnimator::TrackAnimator(const HandRig& rig, const UserProfile& profile,
                             const Track& track, const AnimateOptions& options)
    : profile_(profile), track_(track), options_(options), renderer_(rig) {
  options.Check();
  if (track.frames.empty()) throw OptionError("animate: the track has no frames");
  CheckTrackHand(track, profile.hand, "track");
  if (rig.side != profile.hand)
    throw OptionError("animate: the rig and the profile are of different hands");
  texture_ = std::make_shared<Image8>(profile.texture);
  // The track's camera, scaled to the output size: the same field of view.
  width_ = options.width ? options.width : track.width;
  height_ = options.height ? options.height : track.height;
  camera_ = VideoCamera(width_, height_, track.vertical_fov_deg);
  camera_.cam_from_world = track.camera.cam_from_world;
  if (options.view_yaw_deg != 0 || options.view_pitch_deg != 0) {
    // Orbit the hand's mean position: the camera turned about it.
    glm::dvec3 centre(0.0);
    for (const TrackFrame& f : track.frames)
      centre += f.pose.translation_m / double(track.frames.size());
    ViewPlacement view;
    view.yaw_deg = options.view_yaw_deg;
    view.pitch_deg = options.view_pitch_deg;
    view.distance_m = glm::length(centre);
    view.target_in_world = centre;
    camera_.cam_from_world = CamFromWorld(view);
  }
}

void TrackAnimator::Render(int k, Image8* rgb, Image8* mask) {
  RenderRequest request;
  request.pose = track_.frames[k].pose;
  request.shape = profile_.shape;
  request.camera = camera_;
  request.lighting = options_.lighting;
  request.appearance.texture = texture_;
  request.appearance.background_rgb = options_.background_rgb;
  request.outputs = kOutputColor | kOutputMask;
  RenderResult r = renderer_.Render(request);
  *rgb = std::move(r.color);
  *mask = std::move(r.mask);
}

Image8 TrackAnimator::Compose(const Image8& rendered, const Image8& mask,
                              const Image8* input) const {
  if (options_.layout == AnimationLayout::kAlone || input == nullptr) return rendered;
  cv::Mat frame;
  cv::resize(View(*input), frame, cv::Size(rendered.width, rendered.height), 0, 0,
             cv::INTER_AREA);
  if (options_.layout == AnimationLayout::kOverlay) {
    // The hand over the video where it is drawn, and its outline.
    const cv::Mat r = View(rendered), m = View(mask);
    cv::Mat blended;
    cv::addWeighted(r, options_.overlay_opacity, frame, 1 - options_.overlay_opacity, 0,
                    blended);
    blended.copyTo(frame, m > 0);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(m > 0, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(frame, contours, -1, cv::Scalar(255, 220, 40), 1, cv::LINE_AA);
    return ToImage(frame);
  }
  cv::Mat both;
  cv::hconcat(frame, View(rendered), both);
  return ToImage(both);
}

struct FrameSink::Impl {
  std::string path, target, tmp;  // as given, the file renamed over, the temporary
  double fps = 30;
  bool video = false, finished = false;
  VideoUse use = VideoUse::kWatch;
  cv::VideoWriter writer;
  int index = 0, width = 0, height = 0;
  cv::Mat bgr;
};

bool FrameSink::IsVideoPath(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".mp4" || ext == ".avi";
}

FrameSink::FrameSink(const std::string& path, double fps, VideoUse use)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->fps = fps;
  impl_->use = use;
  impl_->video = IsVideoPath(path);
  if (impl_->video) {
    CheckWritable(path);
    // Through a link to its target (the link stays), never over a device.
    impl_->target = RenameTarget(path);
    RemoveStaleTemporariesOf(impl_->target);  // a killed animate's video
    impl_->tmp = TemporaryPathFor(impl_->target);
  } else {
    if (fs::path(path).has_extension())
      throw OptionError(
          "path",
          "a video ends in .mp4 or .avi; anything else is a folder of PNGs, got '" +
              path + "'");
    std::error_code ec;
    fs::create_directories(path, ec);
    if (ec || !fs::is_directory(path))
      throw FileError(path, "cannot create the frames folder");
    CheckWritable((fs::path(path) / "frame-000000.png").string());
  }
}

FrameSink::~FrameSink() {
  if (impl_->finished) return;
  std::error_code ec;
  if (impl_->video) {
    impl_->writer.release();
    fs::remove(impl_->tmp, ec);
    return;
  }
  // A folder: the frames this sink wrote (a failed run leaves no new output).
  for (int i = 0; i < impl_->index; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06d.png", i);
    fs::remove(fs::path(impl_->path) / name, ec);
  }
}

void FrameSink::Write(const Image8& rgb) {
  SLEIGHT_ASSERT(rgb.channels == 3, "FrameSink writes RGB frames");
  if (!impl_->video) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06d.png", impl_->index++);
    WriteImage((fs::path(impl_->path) / name).string(), rgb);
    return;
  }
  if (!impl_->writer.isOpened()) {
    const bool mp4 = fs::path(impl_->path).extension() == ".mp4";
    impl_->width = rgb.width;
    impl_->height = rgb.height;
    // To watch: H.264 in an .mp4 (Debian's FFmpeg has libx264), else
    // MPEG-4 part 2; Motion JPEG in anything else.
    const int h264 = cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
              mpeg4 = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    std::vector<int> codecs{cv::VideoWriter::fourcc('M', 'J', 'P', 'G')};
    if (mp4)
      codecs = impl_->use == VideoUse::kWatch ? std::vector<int>{h264, mpeg4}
                                              : std::vector<int>{mpeg4};
    bool opened = false;
    for (size_t i = 0; i < codecs.size() && !opened; ++i)
      opened = impl_->writer.open(impl_->tmp, codecs[i], impl_->fps,
                                  cv::Size(rgb.width, rgb.height));
    if (!opened)
      throw FileError(impl_->path,
                      "cannot open a video writer for this container and codec");
  }
  SLEIGHT_ASSERT(rgb.width == impl_->width && rgb.height == impl_->height,
                 "frames of one size");
  cv::cvtColor(View(rgb), impl_->bgr, cv::COLOR_RGB2BGR);
  impl_->writer.write(impl_->bgr);
  ++impl_->index;
}

void FrameSink::Finish() {
  if (impl_->finished) return;
  impl_->finished = true;
  if (!impl_->video) return;
  impl_->writer.release();
  std::error_code ec;
  if (impl_->index == 0 || !fs::exists(impl_->tmp, ec) ||
      fs::file_size(impl_->tmp, ec) == 0) {
    fs::remove(impl_->tmp, ec);
    throw FileError(impl_->path, "the video writer wrote nothing (disk full?)");
  }
  fs::rename(impl_->tmp, impl_->target, ec);
  if (ec) {
    fs::remove(impl_->tmp, ec);
    throw FileError(impl_->path,
                    "cannot move the finished video into place: " + ec.message());
  }
}

}  // namespace sleight
