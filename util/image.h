// A plain interleaved image: rows top to bottom, `channels` values a pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "util/error.h"

namespace sleight {

template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<T> pixels;  // width * height * channels values

  Image() = default;
  Image(int w, int h, int c, T fill = T{})
      : width(w), height(h), channels(c), pixels(size_t(w) * h * c, fill) {}

  bool empty() const { return pixels.empty(); }
  T& at(int x, int y, int c = 0) {
    return pixels[(size_t(y) * width + x) * channels + c];
  }
  const T& at(int x, int y, int c = 0) const {
    return pixels[(size_t(y) * width + x) * channels + c];
  }
  T* row(int y) { return pixels.data() + size_t(y) * width * channels; }
  const T* row(int y) const { return pixels.data() + size_t(y) * width * channels; }
};

using Image8 = Image<uint8_t>;
using ImageF = Image<float>;

// Intersection over union of two masks of one size (non-zero is set); 1 if both are
// empty.
double MaskIoU(const Image8& a, const Image8& b);

}  // namespace sleight
