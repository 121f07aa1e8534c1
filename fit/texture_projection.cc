#include "fit/texture_projection.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "models/kinematics.h"
#include "render/renderer.h"
#include "render/skinning.h"
#include "util/error.h"

namespace sleight {
namespace {

glm::dvec3 Bilinear(const Image8& image, double u, double v) {
  const double x = std::clamp(u - 0.5, 0.0, image.width - 1.0);
  const double y = std::clamp(v - 0.5, 0.0, image.height - 1.0);
  const int x0 = int(x), y0 = int(y);
  const int x1 = std::min(x0 + 1, image.width - 1),
            y1 = std::min(y0 + 1, image.height - 1);
  const double fx = x - x0, fy = y - y0;
  glm::dvec3 out;
  for (int c = 0; c < 3; ++c)
    out[c] = (1 - fy) * ((1 - fx) * image.at(x0, y0, c) + fx * image.at(x1, y0, c)) +
             fy * ((1 - fx) * image.at(x0, y1, c) + fx * image.at(x1, y1, c));
  return out;
}

}  // namespace

void TextureOptions::Check() const {
  if (size < 16 || size > 8192) throw OptionError("size", "must be 16..8192");
  if (!(depth_tolerance_m > 0))
    throw OptionError("depth_tolerance_m", "must be positive");
  if (!(min_relative_brightness >= 0 && min_relative_brightness < 1))
    throw OptionError("min_relative_brightness", "must be in [0, 1)");
}

namespace {

// The fitted hand's depth map: what the camera sees of it.
ImageF FittedDepth(const HandRig& rig, const HandShape& shape, const HandPose& pose,
                   const Camera& camera) {
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = pose;
  request.shape = shape;
  request.camera = camera;
  request.outputs = kOutputDepth;
  return renderer.Render(request).depth;
}

// The photo's mask eroded: sample only well inside the photo's hand, since
// its edge mixes in the background.
cv::Mat WellInside(const Image8& photo_mask) {
  cv::Mat inside;
  cv::Mat mask(photo_mask.height, photo_mask.width, CV_8UC1,
               const_cast<uint8_t*>(photo_mask.pixels.data()));
  const int r = std::max(1, std::max(photo_mask.width, photo_mask.height) / 200);
  cv::erode(mask > 0, inside,
            cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  return inside;
}

// The median of the channels' sum over the pixels `inside` the hand.
double MedianBrightness(const Image8& photo, const cv::Mat& inside) {
  std::vector<int> sums;
  for (int y = 0; y < photo.height; ++y)
    for (int x = 0; x < photo.width; ++x)
      if (inside.at<uint8_t>(y, x))
        sums.push_back(photo.at(x, y, 0) + photo.at(x, y, 1) + photo.at(x, y, 2));
  if (sums.empty()) return 0;
  std::nth_element(sums.begin(), sums.begin() + sums.size() / 2, sums.end());
  return sums[sums.size() / 2];
}

// What the photo shows of the posed mesh.
struct PhotoView {
  const Camera& camera;
  const Image8& photo;
  const cv::Mat& inside;  // WellInside
  const ImageF& depth;    // FittedDepth
  double min_brightness;  // the channels' sum, below which a pixel is not skin
  glm::dvec3 camera_in_world;
  const TextureOptions& options;
};

// The photo's colour at a surface point, if the photo sees it there: in
// view, well inside the hand, not hidden, and facing the camera.
bool SeenColour(const PhotoView& view, const glm::dvec3& point, const glm::dvec3& normal,
                glm::dvec3* colour) {
  double point_depth = 0;
  const glm::dvec2 pixel = view.camera.Project(point, &point_depth);
  const int px = int(pixel.x), py = int(pixel.y);
  if (px < 0 || py < 0 || px >= view.photo.width || py >= view.photo.height) return false;
  if (!view.inside.at<uint8_t>(py, px)) return false;
  if (point_depth > view.depth.at(px, py) + view.options.depth_tolerance_m)
    return false;  // hidden
  if (glm::dot(normal, glm::normalize(view.camera_in_world - point)) <
      view.options.min_facing)
    return false;
  *colour = Bilinear(view.photo, pixel.x, pixel.y);
  return (*colour)[0] + (*colour)[1] + (*colour)[2] >= view.min_brightness;
}

// Rasterises triangle t in texture space (n by n texels): each texel it
// covers is marked on the mesh (1), and coloured and marked seen (2) where
// the photo sees its point. A texel already seen is kept.
void ProjectTriangle(const PhotoView& view, const HandRig& rig,
                     const std::vector<SkinnedVertex>& skinned, size_t t, int n,
                     std::vector<uint8_t>* state, Image8* rgb) {
  const uint32_t* tri = &rig.indices[3 * t];
  glm::dvec2 uv[3];
  glm::dvec3 p[3], nrm[3];
  for (int k = 0; k < 3; ++k) {
    uv[k] = glm::dvec2(rig.uvs[tri[k]]) * double(n);
    p[k] = glm::dvec3(skinned[tri[k]].position_in_world);
    nrm[k] = glm::dvec3(skinned[tri[k]].normal_in_world);
  }
  const double area = (uv[1].x - uv[0].x) * (uv[2].y - uv[0].y) -
                      (uv[2].x - uv[0].x) * (uv[1].y - uv[0].y);
  if (std::abs(area) < 1e-12) return;
  const int x_lo = std::max(0, int(std::floor(std::min({uv[0].x, uv[1].x, uv[2].x}))));
  const int x_hi = std::min(n - 1, int(std::ceil(std::max({uv[0].x, uv[1].x, uv[2].x}))));
  const int y_lo = std::max(0, int(std::floor(std::min({uv[0].y, uv[1].y, uv[2].y}))));
  const int y_hi = std::min(n - 1, int(std::ceil(std::max({uv[0].y, uv[1].y, uv[2].y}))));
  for (int y = y_lo; y <= y_hi; ++y) {
    for (int x = x_lo; x <= x_hi; ++x) {
      const glm::dvec2 q(x + 0.5, y + 0.5);
      const double w1 = ((q.x - uv[0].x) * (uv[2].y - uv[0].y) -
                         (uv[2].x - uv[0].x) * (q.y - uv[0].y)) /
                        area;
      const double w2 = ((uv[1].x - uv[0].x) * (q.y - uv[0].y) -
                         (q.x - uv[0].x) * (uv[1].y - uv[0].y)) /
                        area;
      const double w0 = 1 - w1 - w2;
      if (w0 < -1e-6 || w1 < -1e-6 || w2 < -1e-6) continue;
      uint8_t& s = (*state)[size_t(y) * n + x];
      if (s == 2) continue;
      s = 1;
      const glm::dvec3 point = w0 * p[0] + w1 * p[1] + w2 * p[2];
      const glm::dvec3 normal = glm::normalize(w0 * nrm[0] + w1 * nrm[1] + w2 * nrm[2]);
      glm::dvec3 c;
      if (!SeenColour(view, point, normal, &c)) continue;
      for (int k = 0; k < 3; ++k)
        rgb->at(x, y, k) = uint8_t(std::clamp(c[k] + 0.5, 0.0, 255.0));
      s = 2;
    }
  }
}

// Fills every texel not seen with `fill_rgb`; the fraction of the mesh's
// texels seen.
double FillUnseen(const std::vector<uint8_t>& state, int n, const glm::dvec3& fill_rgb,
                  Image8* rgb) {
  long on_mesh = 0, seen = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint8_t s = state[size_t(y) * n + x];
      on_mesh += s > 0;
      seen += s == 2;
      if (s != 2)
        for (int k = 0; k < 3; ++k)
          rgb->at(x, y, k) = uint8_t(std::clamp(fill_rgb[k], 0.0, 255.0));
    }
  return on_mesh ? double(seen) / on_mesh : 0;
}

}  // namespace

ProjectedTexture ProjectTexture(const HandRig& rig, const HandShape& shape,
                                const HandPose& pose, const Camera& camera,
                                const Image8& photo, const Image8& photo_mask,
                                const glm::dvec3& fill_rgb,
                                const TextureOptions& options) {
  options.Check();
  SLEIGHT_ASSERT(photo.channels == 3 && photo_mask.channels == 1 &&
                     photo.width == photo_mask.width && photo.height == photo_mask.height,
                 "ProjectTexture needs an RGB photo and a mask of its size");
  const ImageF depth = FittedDepth(rig, shape, pose, camera);
  const cv::Mat inside = WellInside(photo_mask);
  std::vector<SkinnedVertex> skinned;
  SkinMesh(rig, PoseSkeleton(rig, shape, pose), &skinned);
  const PhotoView view{camera,
                       photo,
                       inside,
                       depth,
                       options.min_relative_brightness * MedianBrightness(photo, inside),
                       glm::dvec3(glm::inverse(camera.cam_from_world)[3]),
                       options};

  const int n = options.size;
  ProjectedTexture out;
  out.rgb = Image8(n, n, 3);
  std::vector<uint8_t> state(size_t(n) * n, 0);  // 0 off the mesh, 1 unseen, 2 seen
  for (size_t t = 0; t < rig.num_triangles(); ++t)
    ProjectTriangle(view, rig, skinned, t, n, &state, &out.rgb);
  out.coverage = FillUnseen(state, n, fill_rgb, &out.rgb);
  return out;
}

}  // namespace sleight
