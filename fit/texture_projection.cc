#include "fit/texture_projection.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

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
    throw OptionError("texture: depth tolerance must be positive");
}

ProjectedTexture ProjectTexture(const HandRig& rig, const HandShape& shape,
                                const HandPose& pose, const Camera& camera,
                                const Image8& photo, const Image8& photo_mask,
                                const glm::dvec3& fill_rgb,
                                const TextureOptions& options) {
  options.Check();
  SLEIGHT_ASSERT(photo.channels == 3 && photo_mask.channels == 1 &&
                     photo.width == photo_mask.width && photo.height == photo_mask.height,
                 "ProjectTexture needs an RGB photo and a mask of its size");
  // What the camera sees of the fitted hand: its depth map.
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = pose;
  request.shape = shape;
  request.camera = camera;
  request.outputs = kOutputDepth;
  const ImageF depth = renderer.Render(request).depth;

  // Sample only well inside the photo's hand: its edge mixes in the background.
  cv::Mat inside;
  {
    cv::Mat mask(photo_mask.height, photo_mask.width, CV_8UC1,
                 const_cast<uint8_t*>(photo_mask.pixels.data()));
    const int r = std::max(1, std::max(photo.width, photo.height) / 200);
    cv::erode(
        mask > 0, inside,
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  }

  std::vector<SkinnedVertex> skinned;
  SkinMesh(rig, PoseSkeleton(rig, shape, pose), &skinned);
  const glm::dvec3 camera_in_world(glm::inverse(camera.cam_from_world)[3]);

  const int n = options.size;
  ProjectedTexture out;
  out.rgb = Image8(n, n, 3);
  std::vector<uint8_t> state(size_t(n) * n, 0);  // 0 off the mesh, 1 unseen, 2 seen
  for (size_t t = 0; t < rig.num_triangles(); ++t) {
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
    if (std::abs(area) < 1e-12) continue;
    const int x_lo = std::max(0, int(std::floor(std::min({uv[0].x, uv[1].x, uv[2].x}))));
    const int x_hi =
        std::min(n - 1, int(std::ceil(std::max({uv[0].x, uv[1].x, uv[2].x}))));
    const int y_lo = std::max(0, int(std::floor(std::min({uv[0].y, uv[1].y, uv[2].y}))));
    const int y_hi =
        std::min(n - 1, int(std::ceil(std::max({uv[0].y, uv[1].y, uv[2].y}))));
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
        uint8_t& s = state[size_t(y) * n + x];
        if (s == 2) continue;
        s = 1;
        const glm::dvec3 point = w0 * p[0] + w1 * p[1] + w2 * p[2];
        const glm::dvec3 normal = glm::normalize(w0 * nrm[0] + w1 * nrm[1] + w2 * nrm[2]);
        double point_depth = 0;
        const glm::dvec2 pixel = camera.Project(point, &point_depth);
        const int px = int(pixel.x), py = int(pixel.y);
        if (px < 0 || py < 0 || px >= photo.width || py >= photo.height) continue;
        if (!inside.at<uint8_t>(py, px)) continue;
        if (point_depth > depth.at(px, py) + options.depth_tolerance_m)
          continue;  // hidden
        if (glm::dot(normal, glm::normalize(camera_in_world - point)) <
            options.min_facing)
          continue;
        const glm::dvec3 c = Bilinear(photo, pixel.x, pixel.y);
        for (int k = 0; k < 3; ++k)
          out.rgb.at(x, y, k) = uint8_t(std::clamp(c[k] + 0.5, 0.0, 255.0));
        s = 2;
      }
    }
  }
  long on_mesh = 0, seen = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint8_t s = state[size_t(y) * n + x];
      on_mesh += s > 0;
      seen += s == 2;
      if (s != 2)
        for (int k = 0; k < 3; ++k)
          out.rgb.at(x, y, k) = uint8_t(std::clamp(fill_rgb[k], 0.0, 255.0));
    }
  out.coverage = on_mesh ? double(seen) / on_mesh : 0;
  return out;
}

}  // namespace sleight
