#include "render/landmarks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "models/basic_poses.h"
#include "models/joints.h"
#include "models/rig_loader.h"
#include "render/renderer.h"

namespace sleight {
namespace {

TEST(Landmarks, FollowMediaPipesOrder) {
  EXPECT_STREQ(LandmarkName(0), "wrist");
  EXPECT_STREQ(LandmarkName(4), "thumb_tip");
  EXPECT_STREQ(LandmarkName(kMiddleMcpLandmark), "middle_mcp");
  EXPECT_STREQ(LandmarkName(20), "pinky_tip");
  EXPECT_EQ(JointOfLandmark(4), kThumbTip);
  EXPECT_EQ(JointOfLandmark(5), kIndexProximal);  // the MCP joint, not the metacarpal's base
  for (int tip : kWristAndTips) EXPECT_TRUE(tip == 0 || IsTip(JointOfLandmark(tip))) << tip;
}

// Every point lies on the rendered hand, for both hands and a shaped one:
// the skeleton the landmarks come from is the one the mesh is skinned to.
TEST(Landmarks, LieOnTheRenderedHand) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const HandRig rig = LoadDefaultRig(side);
    Renderer renderer(rig);
    for (const char* name : {"open", "relaxed", "fist"}) {
      RenderRequest request;
      request.pose = BasicPose(name);
      request.pose.translation_m = {0.02, -0.08, -0.5};
      request.pose.roll_deg = 20;
      request.shape.scale = 1.1;
      request.shape.finger_length[1] = 1.15;
      request.camera.intrinsics = IntrinsicsFromFov(320, 240, 30);
      const Image8 mask = renderer.Render(request).mask;
      const HandLandmarks l = ComputeLandmarks(rig, request.shape, request.pose, request.camera.intrinsics);
      EXPECT_NEAR(l.camera_m[0].z, -0.5, 1e-9);  // the wrist is the pose's translation
      for (int i = 0; i < kNumLandmarks; ++i) {
        const int u = int(l.image_px[i].x), v = int(l.image_px[i].y);
        bool on_hand = false;  // within 2 pixels: tips sit on the mesh's end
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int x = std::clamp(u + dx, 0, mask.width - 1), y = std::clamp(v + dy, 0, mask.height - 1);
            on_hand = on_hand || mask.at(x, y) > 0;
          }
        EXPECT_TRUE(on_hand) << SideName(side) << " " << name << " " << LandmarkName(i) << " at " << u << ", " << v;
      }
    }
  }
}

// The left hand is the right one mirrored: so are its landmarks (within the
// few millimetres the two rigs' skeletons differ by).
TEST(Landmarks, LeftHandMirrorsTheRight) {
  const HandRig right = LoadDefaultRig(Side::kRight), left = LoadDefaultRig(Side::kLeft);
  HandPose pose = BasicPose("relaxed");
  pose.translation_m = {0, 0, -0.5};
  const Intrinsics camera = IntrinsicsFromFov(200, 200, 30);
  const HandLandmarks r = ComputeLandmarks(right, {}, pose, camera), l = ComputeLandmarks(left, {}, pose, camera);
  for (int i = 0; i < kNumLandmarks; ++i) {
    EXPECT_NEAR(l.camera_m[i].x, -r.camera_m[i].x, 5e-3) << LandmarkName(i);
    EXPECT_NEAR(l.camera_m[i].y, r.camera_m[i].y, 5e-3) << LandmarkName(i);
  }
}

}  // namespace
}  // namespace sleight
