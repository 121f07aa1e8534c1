// Reading video frames with OpenCV (FFmpeg underneath), as RGB images.
#pragma once

#include <memory>
#include <string>

#include "util/image.h"

namespace sleight {

class VideoReader {
 public:
  // FileError naming the file if it is missing or cannot be decoded.
  explicit VideoReader(const std::string& path);
  ~VideoReader();
  // The next frame, or false at the end. FileError naming the file if the
  // video ends well before the frames its container claims (a file cut
  // short) or a frame changes size.
  bool Read(Image8* rgb);
  double fps() const { return fps_; }
  int width() const { return width_; }
  int height() const { return height_; }
  long frame_count() const { return frame_count_; }  // the container's claim; may be 0 or wrong

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  double fps_ = 30;
  int width_ = 0, height_ = 0;
  long frame_count_ = 0;
  long frames_read_ = 0;
};

}  // namespace sleight
