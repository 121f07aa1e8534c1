// Reading video frames with OpenCV (FFmpeg underneath), as RGB images.
#pragma once

#include <memory>
#include <string>

#include "util/image.h"

namespace sleight {

// Where frames come from: a video file; an image sequence (a printf
// pattern such as frames/%06d.png, or a folder of frame-NNNNNN.png as
// `animate` writes them); a camera ("0", "/dev/video0"); or a URL OpenCV's
// FFmpeg opens (rtsp://, http://).
struct VideoSource {
  enum Kind { kFile, kSequence, kCamera, kUrl } kind = kFile;
  std::string pattern;  // kSequence: the printf pattern
  int camera = 0;       // kCamera: the device number
};
VideoSource ParseVideoSource(const std::string& path);

class VideoReader {
 public:
  // Any VideoSource. FileError naming the source if it is missing, cannot
  // be opened or its first frame cannot be decoded.
  explicit VideoReader(const std::string& path);
  ~VideoReader();
  // The next frame, or false at the end. FileError naming the file if the
  // video ends well before the frames its container claims (a file cut
  // short) or a frame changes size.
  bool Read(Image8* rgb);
  double fps() const { return fps_; }
  int width() const { return width_; }
  int height() const { return height_; }
  long frame_count() const {
    return frame_count_;
  }  // the container's claim; may be 0 or wrong
  // A camera or a stream: no length, frames as they come.
  bool live() const {
    return source_.kind == VideoSource::kCamera || source_.kind == VideoSource::kUrl;
  }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  VideoSource source_;
  double fps_ = 30;
  int width_ = 0, height_ = 0;
  long frame_count_ = 0;
  long frames_read_ = 0;
};

}  // namespace sleight
