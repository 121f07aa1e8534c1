#include "util/image.h"

namespace sleight {

double MaskIoU(const Image8& a, const Image8& b) {
  SLEIGHT_ASSERT(a.pixels.size() == b.pixels.size(), "masks differ in size");
  long both = 0, either = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    both += a.pixels[i] && b.pixels[i];
    either += a.pixels[i] || b.pixels[i];
  }
  return either ? double(both) / either : 1.0;
}

}  // namespace sleight
