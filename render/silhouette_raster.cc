#include "render/silhouette_raster.h"

#include <algorithm>
#include <cmath>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "util/error.h"

namespace sleight {
namespace {

constexpr int kSubpixelBits = 8;  // llvmpipe's FIXED_ORDER
constexpr float kSubpixels = float(1 << kSubpixelBits);
// Vertices farther than this from the image (pixels) send the request to
// OpenGL, which clips them; it keeps the edge functions well inside 64 bits.
constexpr float kGuardBand = 16384.0f;

struct FixedVertex {
  int32_t x, y;  // window coordinates minus half a pixel, in 1/256 pixel
};

// Round to nearest, ties to even (lrintf, as Mesa's util_iround), without
// the library call.
inline int32_t RoundToInt(float x) {
#if defined(__SSE__)
  return _mm_cvtss_si32(_mm_set_ss(x));
#else
  return int32_t(std::lrint(x));
#endif
}

// Ceiling of x / 256 for any integer x.
inline int64_t CeilPixel(int64_t x) {
  return (x + (1 << kSubpixelBits) - 1) >> kSubpixelBits;
}
inline int64_t FloorPixel(int64_t x) { return x >> kSubpixelBits; }

// One triangle, counter-clockwise (positive area) in window coordinates.
void FillTriangle(FixedVertex a, FixedVertex b, FixedVertex c, int width, int height,
                  uint8_t* pixels) {
  const int64_t min_x = std::max<int64_t>(0, CeilPixel(std::min({a.x, b.x, c.x})));
  const int64_t max_x =
      std::min<int64_t>(width - 1, FloorPixel(std::max({a.x, b.x, c.x})));
  const int64_t min_y = std::max<int64_t>(0, CeilPixel(std::min({a.y, b.y, c.y})));
  const int64_t max_y =
      std::min<int64_t>(height - 1, FloorPixel(std::max({a.y, b.y, c.y})));
  if (min_x > max_x || min_y > max_y) return;
  // Edge p -> q: e(s) = (q.x - p.x)(s.y - p.y) - (q.y - p.y)(s.x - p.x), positive inside.
  // A pixel centre on an edge counts for left edges (going down) and top
  // edges (horizontal, going left): the bias makes e >= 0 the test.
  int64_t step_x[3], step_y[3], row_start[3];
  const FixedVertex from[3] = {a, b, c}, to[3] = {b, c, a};
  const int64_t sx = min_x * (1 << kSubpixelBits), sy = min_y * (1 << kSubpixelBits);
  for (int e = 0; e < 3; ++e) {
    const int64_t dx = int64_t(to[e].x) - from[e].x, dy = int64_t(to[e].y) - from[e].y;
    const bool top_left = dy < 0 || (dy == 0 && dx < 0);
    step_x[e] = -dy * (1 << kSubpixelBits);
    step_y[e] = dx * (1 << kSubpixelBits);
    row_start[e] = dx * (sy - from[e].y) - dy * (sx - from[e].x) - (top_left ? 0 : 1);
  }
  for (int64_t y = min_y; y <= max_y; ++y) {
    int64_t e0 = row_start[0], e1 = row_start[1], e2 = row_start[2];
    uint8_t* row = pixels + y * width;
    for (int64_t x = min_x; x <= max_x; ++x) {
      if ((e0 | e1 | e2) >= 0) row[x] = 255;
      e0 += step_x[0], e1 += step_x[1], e2 += step_x[2];
    }
    row_start[0] += step_y[0], row_start[1] += step_y[1], row_start[2] += step_y[2];
  }
}

}  // namespace

bool RasterizeSilhouette(const std::vector<glm::vec4>& positions_in_clip,
                         const std::vector<uint32_t>& indices, bool cull_back_faces,
                         Image8* mask) {
  SLEIGHT_ASSERT(mask->channels == 1 &&
                     mask->pixels.size() == size_t(mask->width) * size_t(mask->height),
                 "the silhouette mask must be one channel of width x height");
  SLEIGHT_ASSERT(indices.size() % 3 == 0, "three indices a triangle");
  const int width = mask->width, height = mask->height;
  // The viewport transform as OpenGL does it (float), then the snap.
  const float half_w = 0.5f * width, half_h = 0.5f * height;
  thread_local std::vector<FixedVertex> fixed;
  fixed.resize(positions_in_clip.size());
  for (size_t v = 0; v < positions_in_clip.size(); ++v) {
    const glm::vec4& p = positions_in_clip[v];
    if (!(p.w > 0) || !(p.z >= -p.w && p.z <= p.w)) return false;
    const float inv_w = 1.0f / p.w;
    const float x = p.x * inv_w * half_w + half_w, y = p.y * inv_w * half_h + half_h;
    if (!(std::abs(x) < kGuardBand + width && std::abs(y) < kGuardBand + height))
      return false;
    fixed[v] = {RoundToInt((x - 0.5f) * kSubpixels), RoundToInt((y - 0.5f) * kSubpixels)};
  }
  uint8_t* pixels = mask->pixels.data();
  for (size_t t = 0; t < indices.size(); t += 3) {
    SLEIGHT_ASSERT(std::max({indices[t], indices[t + 1], indices[t + 2]}) < fixed.size(),
                   "a triangle's index is past the vertices");
    const FixedVertex a = fixed[indices[t]], b = fixed[indices[t + 1]],
                      c = fixed[indices[t + 2]];
    const int64_t area = (int64_t(b.x) - a.x) * (int64_t(c.y) - a.y) -
                         (int64_t(c.x) - a.x) * (int64_t(b.y) - a.y);
    if (area == 0) continue;
    // Counter-clockwise in window coordinates is a back face here (glFrontFace(GL_CW)).
    if (area > 0) {
      if (cull_back_faces) continue;
      FillTriangle(a, b, c, width, height, pixels);
    } else {
      FillTriangle(a, c, b, width, height, pixels);
    }
  }
  return true;
}

}  // namespace sleight
