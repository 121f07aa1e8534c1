#include "render/landmarks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "models/basic_poses.h"
#include "models/joints.h"
#include "models/kinematics.h"
#include "models/pose_library.h"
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
  EXPECT_EQ(JointOfLandmark(5),
            kIndexProximal);  // the MCP joint, not the metacarpal's base
  for (int tip : kWristAndTips)
    EXPECT_TRUE(tip == 0 || IsTip(JointOfLandmark(tip))) << tip;
}

// Every point lies on the rendered hand, for both hands and a shaped one:
// the skeleton the landmarks come from is the one the mesh is skinned to.
// Within 2 pixels of the mask: tips sit on the mesh's end.
bool NearTheMask(const Image8& mask, const glm::dvec2& point_px) {
  const int u = int(point_px.x), v = int(point_px.y);
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = std::clamp(u + dx, 0, mask.width - 1),
                y = std::clamp(v + dy, 0, mask.height - 1);
      if (mask.at(x, y) > 0) return true;
    }
  return false;
}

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
      const HandLandmarks l =
          ComputeLandmarks(rig, request.shape, request.pose, request.camera.intrinsics);
      // The wrist point is 0.15 of the way from the wrist joint (the pose's
      // translation) to the middle finger's MCP.
      const PosedSkeleton skeleton = PoseSkeleton(rig, request.shape, request.pose);
      const glm::dvec3 joint = skeleton.joint_in_world(kWrist);
      EXPECT_NEAR(glm::length(joint - request.pose.translation_m), 0, 1e-9);
      const glm::dvec3 middle_mcp = skeleton.joint_in_world(kMiddleProximal);
      EXPECT_NEAR(glm::length(l.camera_m[0] - (joint + 0.15 * (middle_mcp - joint))), 0,
                  1e-9);
      for (int i = 0; i < kNumLandmarks; ++i)
        EXPECT_TRUE(NearTheMask(mask, l.image_px[i]))
            << SideName(side) << " " << name << " " << LandmarkName(i);
    }
  }
}

// The fingertips are MediaPipe's, at the ends of the fingers rather than at
// the rig's tip joints inside the pads: on the open hand from the front and
// from behind, each lies within 4 pixels of where the mask ends along its
// distal bone (the thumb's end, seen from behind, is the farthest off the
// bone's line).
int PixelsToTheMasksEnd(const Image8& mask, glm::dvec2 at, glm::dvec2 along) {
  along /= glm::length(along);
  auto on = [&](const glm::dvec2& q) {
    return q.x >= 0 && q.y >= 0 && q.x < mask.width && q.y < mask.height &&
           mask.at(int(q.x), int(q.y)) > 0;
  };
  int steps = 0;  // beyond the point while still on the mask (positive) ...
  while (steps < 100 && on(at + double(steps + 1) * along)) ++steps;
  if (steps > 0 || on(at)) return steps;
  while (steps > -100 && !on(at + double(steps) * along)) --steps;  // ... or short of it
  return steps;
}

TEST(Landmarks, FingertipsAreAtTheEndsOfTheFingers) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  for (int f = 0; f < kNumFingers; ++f) {
    EXPECT_GT(rig.fingertip_reach[f], 1.3) << FingerName(Finger(f));
    EXPECT_LT(rig.fingertip_reach[f], 2.5) << FingerName(Finger(f));
  }
  Renderer renderer(rig);
  for (double yaw : {0.0, 180.0}) {
    RenderRequest request;
    request.pose = BasicPose("open");
    request.pose.translation_m = {0, -0.09, -0.45};
    request.pose.yaw_deg = yaw;
    request.camera.intrinsics = IntrinsicsFromFov(600, 600, 30);
    const Image8 mask = renderer.Render(request).mask;
    const HandLandmarks l =
        ComputeLandmarks(rig, request.shape, request.pose, request.camera.intrinsics);
    for (int tip : kWristAndTips) {
      if (tip == 0) continue;
      const int to_end = PixelsToTheMasksEnd(mask, l.image_px[tip],
                                             l.image_px[tip] - l.image_px[tip - 1]);
      EXPECT_LE(std::abs(to_end), 4) << LandmarkName(tip) << " yaw " << yaw;
    }
  }
}

// A camera placed around the hand (a database sample's): the points are in
// its frame and on its image of the hand.
TEST(Landmarks, FollowAPlacedCamera) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = BasicPose("relaxed");
  ViewPlacement view;
  view.yaw_deg = 35;
  view.pitch_deg = -15;
  view.roll_deg = 10;
  request.camera = MakeCamera(160, 160, view);
  const Image8 mask = renderer.Render(request).mask;
  const HandLandmarks l =
      ComputeLandmarks(rig, request.shape, request.pose, request.camera);
  const PosedSkeleton skeleton = PoseSkeleton(rig, request.shape, request.pose);
  const glm::dvec3 pip =
      glm::dvec3(request.camera.cam_from_world *
                 glm::dvec4(skeleton.joint_in_world(kMiddleIntermediate), 1));
  EXPECT_NEAR(glm::length(l.camera_m[10] - pip), 0, 1e-12);
  for (int i = 0; i < kNumLandmarks; ++i) {
    EXPECT_LT(l.camera_m[i].z, -0.4)
        << LandmarkName(i);  // in front of the camera, about 0.55 m away
    EXPECT_TRUE(NearTheMask(mask, l.image_px[i])) << LandmarkName(i);
  }
}

// The knuckles are MediaPipe's, a little beyond the rig's MCP joints along
// the proximal phalanx (the thumb's along its proximal bone): each MCP
// point lies on the segment from its joint to the next landmark's, nearer
// the joint, and not at it.
TEST(Landmarks, KnucklesLieAlongTheProximalPhalanx) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandPose pose = BasicPose("relaxed");
  pose.translation_m = {0, 0, -0.5};
  const HandShape shape;
  const HandLandmarks l =
      ComputeLandmarks(rig, shape, pose, IntrinsicsFromFov(320, 240, 30));
  const PosedSkeleton skeleton = PoseSkeleton(rig, shape, pose);
  for (int knuckle : {2, 5, 9, 13, 17}) {
    const glm::dvec3 joint = skeleton.joint_in_world(JointOfLandmark(knuckle));
    const glm::dvec3 next = l.camera_m[knuckle + 1];
    EXPECT_NEAR(glm::length(next - skeleton.joint_in_world(JointOfLandmark(knuckle + 1))),
                0, 1e-12);
    const glm::dvec3 bone = next - joint, offset = l.camera_m[knuckle] - joint;
    const double fraction = glm::dot(offset, bone) / glm::dot(bone, bone);
    EXPECT_GT(fraction, 0.02) << LandmarkName(knuckle);
    EXPECT_LT(fraction, 0.5) << LandmarkName(knuckle);
    EXPECT_NEAR(glm::length(offset - fraction * bone), 0, 1e-9) << LandmarkName(knuckle);
  }
}

// The left hand is the right one mirrored: so are its landmarks (within the
// few millimetres the two rigs' skeletons differ by).
TEST(Landmarks, LeftHandMirrorsTheRight) {
  const HandRig right = LoadDefaultRig(Side::kRight), left = LoadDefaultRig(Side::kLeft);
  HandPose pose = BasicPose("relaxed");
  pose.translation_m = {0, 0, -0.5};
  const Intrinsics camera = IntrinsicsFromFov(200, 200, 30);
  const HandLandmarks r = ComputeLandmarks(right, {}, pose, camera),
                      l = ComputeLandmarks(left, {}, pose, camera);
  for (int i = 0; i < kNumLandmarks; ++i) {
    EXPECT_NEAR(l.camera_m[i].x, -r.camera_m[i].x, 5e-3) << LandmarkName(i);
    EXPECT_NEAR(l.camera_m[i].y, r.camera_m[i].y, 5e-3) << LandmarkName(i);
  }
}

// The palm faces a camera on +Z at yaw 0 (models/hand_pose.h) and the
// back at yaw 180, whichever hand, however it is turned in the image.
TEST(Landmarks, TellThePalmFromTheBack) {
  const Intrinsics camera = IntrinsicsFromFov(200, 200, 30);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const HandRig rig = LoadDefaultRig(side);
    for (double roll : {0.0, 90.0, 200.0}) {
      for (double yaw : {-50.0, 0.0, 50.0, 130.0, 180.0, 230.0}) {
        HandPose pose = BasicPose("relaxed");
        pose.translation_m = {0, -0.05, -0.5};
        pose.roll_deg = roll;
        pose.yaw_deg = yaw;
        const bool palm = std::cos(yaw * M_PI / 180) > 0;
        EXPECT_EQ(PalmFacesCamera(ComputeLandmarks(rig, {}, pose, camera).image_px, side),
                  palm)
            << (side == Side::kLeft ? "left" : "right") << " roll " << roll << " yaw "
            << yaw;
      }
    }
  }
}

// The library's thumbs-up is the gesture as people make it: the thumb
// stands off the fist in the palm's plane, across the hand's axis
// (MediaPipe's world points on palm-to-thumbs-up's thumbs-up, frames
// 85-134: the thumb's MCP-to-tip 57-63 degrees from wrist-to-middle-MCP and
// 2-11 degrees out of the plane of the wrist and the index and pinky MCPs,
// medians 61 and 5), not lifted off the index toward the palm's normal,
// where a camera facing the fist sees the thumb end-on.
struct ThumbDirection {
  double from_axis_deg = 0, out_of_palm_deg = 0;
};
ThumbDirection ThumbDirectionOf(const HandRig& rig, const HandPose& configuration) {
  HandPose pose = configuration;
  pose.translation_m = {0, 0, -0.5};
  const HandLandmarks l =
      ComputeLandmarks(rig, {}, pose, IntrinsicsFromFov(320, 240, 30));
  const auto& p = l.camera_m;
  const glm::dvec3 axis = glm::normalize(p[kMiddleMcpLandmark] - p[0]);
  const glm::dvec3 thumb = glm::normalize(p[4] - p[2]);
  const glm::dvec3 normal = glm::normalize(glm::cross(p[5] - p[0], p[17] - p[0]));
  return {glm::degrees(std::acos(glm::dot(axis, thumb))),
          glm::degrees(std::asin(std::abs(glm::dot(normal, thumb))))};
}

TEST(Landmarks, TheThumbsUpsThumbStandsAcrossTheFist) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const PoseLibrary& library = PoseLibrary::Builtin();
  const ThumbDirection up = ThumbDirectionOf(rig, library.Get("thumbs-up").pose);
  EXPECT_GT(up.from_axis_deg, 45);
  EXPECT_LT(up.from_axis_deg, 80);
  EXPECT_LT(up.out_of_palm_deg, 25);  // 11.9 (the thumb before, lifted: 54.7)
  // The measure tells them apart: a's thumb lies along the index's side.
  EXPECT_GT(ThumbDirectionOf(rig, library.Get("a").pose).out_of_palm_deg, 40);  // 49.4
}

}  // namespace
}  // namespace sleight
