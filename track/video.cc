#include "track/video.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "util/error.h"

namespace sleight {

struct VideoReader::Impl {
  cv::VideoCapture capture;
  cv::Mat coded, bgr, rgb;
  int rotate_code = -1;  // cv::RotateFlags turning a coded frame upright, or -1
  bool pending = false;  // bgr holds the first frame, read to learn the size

  bool ReadUpright() {
    if (!capture.read(coded) || coded.empty()) return false;
    if (rotate_code < 0)
      bgr = coded;
    else
      cv::rotate(coded, bgr, rotate_code);
    return true;
  }
};

namespace {

// A phone's video carries a display matrix saying how to turn its frames
// upright; OpenCV reports its counter-clockwise angle (FFmpeg's, modulo 360).
// OpenCV 4.6, Debian 12's, turns the frames the other way (upside down for
// a phone held upright), so the reader turns them itself.
int RotateCodeForDisplayAngle(double counter_clockwise_deg) {
  switch ((int(std::lround(counter_clockwise_deg)) % 360 + 360) % 360) {
    case 90:
      return cv::ROTATE_90_COUNTERCLOCKWISE;
    case 180:
      return cv::ROTATE_180;
    case 270:
      return cv::ROTATE_90_CLOCKWISE;
    default:
      return -1;
  }
}

}  // namespace

VideoSource ParseVideoSource(const std::string& path) {
  VideoSource source;
  const bool digits = !path.empty() && path.size() <= 3 &&
                      path.find_first_not_of("0123456789") == std::string::npos;
  const std::string device = "/dev/video";
  std::error_code ec;
  if (digits ||
      (path.rfind(device, 0) == 0 && path.size() > device.size() &&
       path.size() <= device.size() + 3 &&
       path.find_first_not_of("0123456789", device.size()) == std::string::npos)) {
    source.kind = VideoSource::kCamera;
    source.camera = std::stoi(digits ? path : path.substr(device.size()));
  } else if (path.find("://") != std::string::npos) {
    source.kind = VideoSource::kUrl;
  } else if (path.find('%') != std::string::npos) {
    source.kind = VideoSource::kSequence;
    source.pattern = path;
  } else if (std::filesystem::is_directory(path, ec)) {
    // A folder of frames as `animate --out DIR` and `synth sequence --frames` write them.
    source.kind = VideoSource::kSequence;
    source.pattern = (std::filesystem::path(path) / "frame-%06d.png").string();
  } else {
    source.kind = VideoSource::kFile;
  }
  return source;
}

namespace {
// The first frame of an image sequence: OpenCV starts at the first of
// indices 0 to 4 that exists.
bool SequenceHasAFrame(const std::string& pattern) {
  for (int first = 0; first < 5; ++first) {
    char name[4096];
    if (std::snprintf(name, sizeof name, pattern.c_str(), first) < 0) return false;
    std::error_code ec;
    if (std::filesystem::is_regular_file(name, ec)) return true;
  }
  return false;
}

// Opens a video file with FFmpeg.
void OpenFile(const std::string& path, cv::VideoCapture* capture) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw FileError(path, "no such video file");
  if (!capture->open(path, cv::CAP_FFMPEG) || !capture->isOpened())
    throw FileError(
        path, "cannot decode this video (not a video, damaged, or an unsupported codec)");
}

// Opens an image sequence; only "%d"-style patterns: anything else in a
// printf format is refused.
void OpenSequence(const std::string& path, const std::string& pattern,
                  cv::VideoCapture* capture) {
  const size_t percent = pattern.find('%');
  const size_t d = pattern.find('d', percent);
  if (d == std::string::npos || pattern.find('%', percent + 1) != std::string::npos ||
      pattern.find_first_not_of("0123456789", percent + 1) != d)
    throw FileError(path,
                    "an image sequence is a pattern with one %d or %0Nd, such as "
                    "frames/%06d.png");
  if (!SequenceHasAFrame(pattern))
    throw FileError(path, "no frame of this image sequence exists");
  if (!capture->open(pattern, cv::CAP_IMAGES) || !capture->isOpened())
    throw FileError(path, "cannot read this image sequence");
}

// Opens camera /dev/videoN, checked first: OpenCV would print its own
// warning for a missing device.
void OpenCamera(const std::string& path, int camera, cv::VideoCapture* capture) {
  std::error_code ec;
  if (!std::filesystem::exists("/dev/video" + std::to_string(camera), ec))
    throw FileError(path, "cannot open camera " + std::to_string(camera) +
                              " (no /dev/video" + std::to_string(camera) + ")");
  if (!capture->open(camera, cv::CAP_V4L2) || !capture->isOpened())
    throw FileError(path, "cannot open camera " + std::to_string(camera) +
                              " (/dev/video" + std::to_string(camera) +
                              ": no such device, or in use)");
}

// Opens the source with the backend its kind needs, or FileError.
void OpenCapture(const std::string& path, const VideoSource& source,
                 cv::VideoCapture* capture) {
  switch (source.kind) {
    case VideoSource::kFile:
      OpenFile(path, capture);
      break;
    case VideoSource::kSequence:
      OpenSequence(path, source.pattern, capture);
      break;
    case VideoSource::kCamera:
      OpenCamera(path, source.camera, capture);
      break;
    case VideoSource::kUrl:
      if (!capture->open(path, cv::CAP_FFMPEG) || !capture->isOpened())
        throw FileError(path, "cannot open this stream");
      break;
  }
}
}  // namespace

VideoReader::VideoReader(const std::string& path)
    : impl_(std::make_unique<Impl>()), path_(path) {
  // FFmpeg's own complaints about a damaged file are kept quiet by the
  // process's settings (ConfigureProcessDefaults, util/process_defaults.h).
  source_ = ParseVideoSource(path);
  OpenCapture(path, source_, &impl_->capture);
  impl_->capture.set(cv::CAP_PROP_ORIENTATION_AUTO, 0);
  impl_->rotate_code =
      RotateCodeForDisplayAngle(impl_->capture.get(cv::CAP_PROP_ORIENTATION_META));
  // The size of the frames upright (a phone video's display matrix turns
  // them; the container's width and height would not).
  if (!impl_->ReadUpright())
    throw FileError(path, "cannot decode this video (no frame could be read)");
  impl_->pending = true;
  width_ = impl_->bgr.cols;
  height_ = impl_->bgr.rows;
  const double fps = impl_->capture.get(cv::CAP_PROP_FPS);
  fps_ = fps > 0 && fps < 1000 ? fps : 30;
  // A camera or a stream has no length; a file's and a sequence's is claimed.
  frame_count_ =
      live() ? 0 : std::max(0L, long(impl_->capture.get(cv::CAP_PROP_FRAME_COUNT)));
  if (width_ <= 0 || height_ <= 0)
    throw FileError(path, "cannot decode this video (no frame size)");
}

VideoReader::~VideoReader() = default;

bool VideoReader::Read(Image8* rgb) {
  if (impl_->pending) {
    impl_->pending = false;
  } else if (!impl_->ReadUpright()) {
    // Containers' counts can be a frame or two off (a count estimated from
    // the duration); a file cut in half is far off.
    if (frame_count_ > 0 && frames_read_ < frame_count_ - std::max(2L, frame_count_ / 20))
      throw FileError(path_, "ends after " + std::to_string(frames_read_) + " of the " +
                                 std::to_string(frame_count_) +
                                 " frames it claims (cut short?)");
    return false;
  }
  if (impl_->bgr.channels() == 1)
    cv::cvtColor(impl_->bgr, impl_->rgb, cv::COLOR_GRAY2RGB);
  else
    cv::cvtColor(impl_->bgr, impl_->rgb, cv::COLOR_BGR2RGB);
  const cv::Mat& m = impl_->rgb;
  if (m.cols != width_ || m.rows != height_)
    throw FileError(path_, "frame " + std::to_string(frames_read_) + " is " +
                               std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                               ", the video's first " + std::to_string(width_) + "x" +
                               std::to_string(height_));
  ++frames_read_;
  if (rgb->width != m.cols || rgb->height != m.rows || rgb->channels != 3)
    *rgb = Image8(m.cols, m.rows, 3);
  for (int y = 0; y < m.rows; ++y) std::memcpy(rgb->row(y), m.ptr(y), size_t(m.cols) * 3);
  return true;
}

}  // namespace sleight
