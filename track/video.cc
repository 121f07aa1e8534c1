#include "track/video.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "util/error.h"

namespace sleight {

struct VideoReader::Impl {
  cv::VideoCapture capture;
  cv::Mat bgr, rgb;
  bool pending = false;  // bgr holds the first frame, read to learn the size
};

VideoReader::VideoReader(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileError(path, "no such video file");
  // FFmpeg's own complaints about a damaged file would precede our one
  // clear line; keep them quiet unless the user asks for them.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  if (!impl_->capture.open(path, cv::CAP_FFMPEG) || !impl_->capture.isOpened())
    throw FileError(path, "cannot decode this video (not a video, damaged, or an unsupported codec)");
  // The size of the frames as decoded (a phone video's rotation tag turns
  // them; the container's width and height would not).
  if (!impl_->capture.read(impl_->bgr) || impl_->bgr.empty())
    throw FileError(path, "cannot decode this video (no frame could be read)");
  impl_->pending = true;
  width_ = impl_->bgr.cols;
  height_ = impl_->bgr.rows;
  const double fps = impl_->capture.get(cv::CAP_PROP_FPS);
  fps_ = fps > 0 && fps < 1000 ? fps : 30;
  frame_count_ = std::max(0L, long(impl_->capture.get(cv::CAP_PROP_FRAME_COUNT)));
  if (width_ <= 0 || height_ <= 0) throw FileError(path, "cannot decode this video (no frame size)");
}

VideoReader::~VideoReader() = default;

bool VideoReader::Read(Image8* rgb) {
  if (impl_->pending) impl_->pending = false;
  else if (!impl_->capture.read(impl_->bgr) || impl_->bgr.empty()) return false;
  if (impl_->bgr.channels() == 1) cv::cvtColor(impl_->bgr, impl_->rgb, cv::COLOR_GRAY2RGB);
  else cv::cvtColor(impl_->bgr, impl_->rgb, cv::COLOR_BGR2RGB);
  const cv::Mat& m = impl_->rgb;
  if (rgb->width != m.cols || rgb->height != m.rows || rgb->channels != 3) *rgb = Image8(m.cols, m.rows, 3);
  for (int y = 0; y < m.rows; ++y) std::memcpy(rgb->row(y), m.ptr(y), size_t(m.cols) * 3);
  return true;
}

}  // namespace sleight
