#include "render/camera.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <string>

#include "util/error.h"

namespace sleight {

constexpr int kMaxImageSide = 8192;

Intrinsics IntrinsicsFromFov(int width, int height, double vertical_fov_deg) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(glm::radians(vertical_fov_deg) / 2);
  k.fx = k.fy;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

void Camera::Check() const {
  const Intrinsics& k = intrinsics;
  auto fail = [](const std::string& msg) { throw OptionError("camera: " + msg); };
  if (k.width < 1 || k.height < 1 || k.width > kMaxImageSide || k.height > kMaxImageSide)
    fail("image size " + std::to_string(k.width) + "x" + std::to_string(k.height) +
         " is outside 1.." + std::to_string(kMaxImageSide));
  if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.fx) || !std::isfinite(k.fy))
    fail("focal lengths must be positive");
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy))
    fail("principal point must be finite");
  if (!(near_m > 0) || !(far_m > near_m) || !std::isfinite(far_m))
    fail("need 0 < near < far");
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(cam_from_world[c][r]))
        fail("the camera placement is not finite");
  if (projection == Projection::kWeakPerspective && !(weak_depth_m > 0))
    fail("weak-perspective depth must be positive");
}

glm::dvec2 Camera::Project(const glm::dvec3& point_in_world, double* depth_m) const {
  const glm::dvec3 p = glm::dvec3(cam_from_world * glm::dvec4(point_in_world, 1.0));
  const double depth = -p.z;
  if (depth_m) *depth_m = depth;
  const double z = projection == Projection::kPerspective ? depth : weak_depth_m;
  return {intrinsics.fx * p.x / z + intrinsics.cx,
          intrinsics.cy - intrinsics.fy * p.y / z};
}

glm::dmat4 Camera::ClipFromCam() const {
  // Derived from Project(): NDC x = 2u/W - 1 and, so that memory row 0 is
  // the image's top row, NDC y = 2v/H - 1.
  const Intrinsics& k = intrinsics;
  const double w = k.width, h = k.height, n = near_m, f = far_m;
  glm::dmat4 m(0.0);  // m[column][row]
  if (projection == Projection::kPerspective) {
    m[0][0] = 2 * k.fx / w;
    m[2][0] = 1 - 2 * k.cx / w;
    m[1][1] = -2 * k.fy / h;
    m[2][1] = 1 - 2 * k.cy / h;
    m[2][2] = -(f + n) / (f - n);
    m[3][2] = -2 * f * n / (f - n);
    m[2][3] = -1;
  } else {
    const double z = weak_depth_m;
    m[0][0] = 2 * k.fx / (w * z);
    m[3][0] = 2 * k.cx / w - 1;
    m[1][1] = -2 * k.fy / (h * z);
    m[3][1] = 2 * k.cy / h - 1;
    m[2][2] = -2 / (f - n);
    m[3][2] = -(f + n) / (f - n);
    m[3][3] = 1;
  }
  return m;
}

glm::dmat4 CamFromWorld(const ViewPlacement& view) {
  // world_from_cam: translate to the target, turn, step back along +Z, roll.
  glm::dmat4 world_from_cam = glm::translate(glm::dmat4(1.0), view.target_in_world);
  world_from_cam =
      glm::rotate(world_from_cam, glm::radians(view.yaw_deg), glm::dvec3(0, 1, 0));
  world_from_cam =
      glm::rotate(world_from_cam, glm::radians(-view.pitch_deg), glm::dvec3(1, 0, 0));
  world_from_cam = glm::translate(world_from_cam, glm::dvec3(0, 0, view.distance_m));
  world_from_cam =
      glm::rotate(world_from_cam, glm::radians(view.roll_deg), glm::dvec3(0, 0, 1));
  return glm::inverse(world_from_cam);
}

Camera MakeCamera(int width, int height, const ViewPlacement& view, Projection projection,
                  double vertical_fov_deg) {
  if (!(view.distance_m > 0) || !std::isfinite(view.distance_m))
    throw OptionError("distance_m", "must be positive");
  for (double angle : {view.yaw_deg, view.pitch_deg, view.roll_deg})
    if (!std::isfinite(angle)) throw OptionError("camera: view angles must be finite");
  Camera camera;
  camera.intrinsics = IntrinsicsFromFov(width, height, vertical_fov_deg);
  camera.projection = projection;
  camera.cam_from_world = CamFromWorld(view);
  camera.weak_depth_m = view.distance_m;
  camera.Check();
  return camera;
}

}  // namespace sleight
