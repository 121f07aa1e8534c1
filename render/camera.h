// Cameras: pinhole intrinsics with perspective or weak-perspective
// projection, placed around a target by out-of-plane yaw and pitch, in-plane
// roll and distance.
//
// Frames: the camera looks along its -Z axis with +Y up and +X right (the
// OpenGL convention). Pixels: origin at the top-left corner of the image, u
// to the right, v down; pixel (i, j) covers [i, i+1) x [j, j+1).
#pragma once

#include <glm/glm.hpp>

namespace sleight {

enum class Projection { kPerspective, kWeakPerspective };

// The camera every part of Sleight assumes unless told otherwise: a
// phone's or webcam's vertical field of view, and the hand at arm's length
// (the fit's, the database's and the tracker's start; the paper's own
// camera is not given).
constexpr double kDefaultVerticalFovDeg = 30.0;
constexpr double kDefaultCameraDistanceM = 0.55;

struct Intrinsics {
  int width = 256;
  int height = 256;
  double fx = 0, fy = 0;  // focal lengths in pixels
  double cx = 0, cy = 0;  // principal point in pixels
};

// Square pixels, principal point at the centre, vertical field of view.
Intrinsics IntrinsicsFromFov(int width, int height, double vertical_fov_deg);

// Where a camera sits: on a sphere of `distance_m` around `target_in_world`,
// turned by yaw about the world's vertical (Y) axis and by pitch about its X
// axis, then rolled about the viewing axis. Yaw 0 and pitch 0 look from +Z
// toward -Z, at the palm of a hand in its rest pose. Positive yaw moves the
// camera toward +X; positive pitch moves it up.
struct ViewPlacement {
  double yaw_deg = 0;
  double pitch_deg = 0;
  double roll_deg = 0;
  double distance_m = kDefaultCameraDistanceM;
  glm::dvec3 target_in_world{0.0, 0.085, 0.0};  // about the palm's centre at rest
};

struct Camera {
  Intrinsics intrinsics;
  Projection projection = Projection::kPerspective;
  glm::dmat4 cam_from_world{1.0};
  // Weak perspective: every point is projected as if at this depth.
  double weak_depth_m = kDefaultCameraDistanceM;
  double near_m = 0.02;
  double far_m = 20.0;

  // Throws OptionError if the size or clipping planes are absurd.
  void Check() const;
  // Pixel coordinates (u, v) of a world point; its depth in `depth_m` if given.
  glm::dvec2 Project(const glm::dvec3& point_in_world, double* depth_m = nullptr) const;
  // The OpenGL clip-from-camera matrix for this camera, with image rows
  // top-down in memory (so glReadPixels needs no flip; this mirrors the
  // winding, see renderer.cc).
  glm::dmat4 ClipFromCam() const;
};

glm::dmat4 CamFromWorld(const ViewPlacement& view);

// A camera of the given size placed by `view`, with `vertical_fov_deg`
// (30 by default; weak perspective: the same scale at the target's depth).
Camera MakeCamera(int width, int height, const ViewPlacement& view,
                  Projection projection = Projection::kPerspective,
                  double vertical_fov_deg = kDefaultVerticalFovDeg);

}  // namespace sleight
