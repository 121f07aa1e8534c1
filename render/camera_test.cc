#include "render/camera.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

// Pixel coordinates the OpenGL pipeline gives a point: clip, divide, viewport.
glm::dvec2 PixelThroughClipSpace(const Camera& camera, const glm::dvec3& point) {
  const glm::dvec4 clip =
      camera.ClipFromCam() * camera.cam_from_world * glm::dvec4(point, 1);
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  // Window y counts rows in memory, which the projection keeps top-down.
  return {(ndc.x + 1) * 0.5 * camera.intrinsics.width,
          (ndc.y + 1) * 0.5 * camera.intrinsics.height};
}

TEST(Camera, ClipSpaceAgreesWithProject) {
  std::mt19937 rng(testing::kTestSeed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (Projection projection : {Projection::kPerspective, Projection::kWeakPerspective}) {
    ViewPlacement view{.yaw_deg = 25, .pitch_deg = -10, .roll_deg = 5};
    Camera camera = MakeCamera(320, 200, view, projection);
    camera.intrinsics.cx = 150;  // an off-centre principal point
    for (int i = 0; i < 50; ++i) {
      const glm::dvec3 p(u(rng), 0.08 + u(rng), u(rng));
      const glm::dvec2 a = camera.Project(p), b = PixelThroughClipSpace(camera, p);
      EXPECT_NEAR(a.x, b.x, 1e-6);
      EXPECT_NEAR(a.y, b.y, 1e-6);
    }
  }
}

TEST(Camera, PlacementConventions) {
  const ViewPlacement front{};
  const Camera camera = MakeCamera(256, 256, front);
  double depth = 0;
  const glm::dvec2 centre = camera.Project(front.target_in_world, &depth);
  EXPECT_NEAR(centre.x, 128, 1e-9);
  EXPECT_NEAR(centre.y, 128, 1e-9);
  EXPECT_NEAR(depth, front.distance_m, 1e-12);
  // Up in the world is up in the image; +X is to the right.
  EXPECT_LT(camera.Project(front.target_in_world + glm::dvec3(0, 0.05, 0)).y, 128);
  EXPECT_GT(camera.Project(front.target_in_world + glm::dvec3(0.05, 0, 0)).x, 128);

  // Positive yaw moves the camera toward +X: a point at +X comes nearer.
  const Camera yawed = MakeCamera(256, 256, ViewPlacement{.yaw_deg = 30});
  double near_depth = 0;
  yawed.Project(front.target_in_world + glm::dvec3(0.05, 0, 0), &near_depth);
  EXPECT_LT(near_depth, front.distance_m);
  // Positive pitch moves it up: a point above the target comes nearer.
  const Camera pitched = MakeCamera(256, 256, ViewPlacement{.pitch_deg = 30});
  pitched.Project(front.target_in_world + glm::dvec3(0, 0.05, 0), &near_depth);
  EXPECT_LT(near_depth, front.distance_m);
  // Roll turns the image about its centre.
  const Camera rolled = MakeCamera(256, 256, ViewPlacement{.roll_deg = 90});
  const glm::dvec2 up = rolled.Project(front.target_in_world + glm::dvec3(0, 0.05, 0));
  EXPECT_NEAR(up.y, 128, 1e-6);
  EXPECT_GT(up.x,
            150);  // positive roll turns the camera counter-clockwise: up goes right
}

TEST(Camera, WeakPerspectiveHasOneScale) {
  const Camera weak = MakeCamera(256, 256, ViewPlacement{}, Projection::kWeakPerspective);
  const glm::dvec3 t = ViewPlacement{}.target_in_world;
  const double near_offset = weak.Project(t + glm::dvec3(0.05, 0, 0.1)).x - 128;
  const double far_offset = weak.Project(t + glm::dvec3(0.05, 0, -0.1)).x - 128;
  EXPECT_NEAR(near_offset, far_offset, 1e-9);
}

TEST(Camera, AbsurdCamerasAreRejected) {
  EXPECT_THROW(MakeCamera(0, 256, ViewPlacement{}), OptionError);
  EXPECT_THROW(MakeCamera(100000, 256, ViewPlacement{}), OptionError);
  EXPECT_THROW(MakeCamera(256, 256, ViewPlacement{.distance_m = -1}), OptionError);
  Camera camera = MakeCamera(64, 64, ViewPlacement{});
  camera.near_m = 5;
  camera.far_m = 1;
  EXPECT_THROW(camera.Check(), OptionError);
}

}  // namespace
}  // namespace sleight
