#include "render/landmarks.h"

#include "models/joints.h"
#include "models/kinematics.h"
#include "util/error.h"

namespace sleight {

namespace {

constexpr std::array<const char*, kNumLandmarks> kNames{
    "wrist",      "thumb_cmc", "thumb_mcp", "thumb_ip",   "thumb_tip",  "index_mcp",
    "index_pip",  "index_dip", "index_tip", "middle_mcp", "middle_pip", "middle_dip",
    "middle_tip", "ring_mcp",  "ring_pip",  "ring_dip",   "ring_tip",   "pinky_mcp",
    "pinky_pip",  "pinky_dip", "pinky_tip"};

// The WebXR joints at MediaPipe's points: the thumb's four from its
// metacarpal's base, the fingers' four from the proximal phalanx's base
// (their metacarpal bases, inside the palm, have no MediaPipe point).
constexpr std::array<int, kNumLandmarks> kJoints{
    kWrist,     kThumbMetacarpal, kThumbProximal,      kThumbDistal,
    kThumbTip,  kIndexProximal,   kIndexIntermediate,  kIndexDistal,
    kIndexTip,  kMiddleProximal,  kMiddleIntermediate, kMiddleDistal,
    kMiddleTip, kRingProximal,    kRingIntermediate,   kRingDistal,
    kRingTip,   kPinkyProximal,   kPinkyIntermediate,  kPinkyDistal,
    kPinkyTip};

// MediaPipe's wrist point lies on the wrist crease, nearer the knuckles
// than the rig's wrist joint (the centre of the hand's rotation, inside
// the carpus): this fraction of the way from the joint to the middle
// finger's MCP. Chosen on open-close-rotate's MediaPipe reference (a sweep
// of 0 to 0.3 in 0.05 steps: its wrist PCK@0.2 0.53 -> 0.69 at 0.1-0.15,
// median error 0.19 -> 0.12 hand sizes at 0.15); palm-to-thumbs-up, held
// out, gets wrist PCK 0.13 -> 0.37 (README, "eval video").
constexpr double kWristCreaseFraction = 0.15;

// MediaPipe's fingertips are at the ends of the fingers, beyond the rig's
// tip joints (which lie inside the pads): each is moved along its distal
// bone to where the mesh ends (HandRig::fingertip_reach). On
// open-close-rotate's reference the rig's distal-joint-to-tip segment was
// 0.30-0.59 times MediaPipe's (README, "eval video").
//
// MediaPipe's knuckles (the MCP points) lie further along the proximal
// phalanx than the rig's MCP joints: on open-close-rotate's open-hand
// frames our MCP-to-PIP segments were 1.12-1.23 times the reference's and
// the thumb's MCP-to-IP 1.25, the segments before them 0.90-0.99. So each
// MCP point is this fraction of the way from its joint to the next one.
// Chosen on open-close-rotate's reference (README, "eval video").
constexpr double kFingerKnuckleFraction = 0.05;
constexpr double kThumbKnuckleFraction = 0.2;

bool IsKnuckle(int landmark) {
  return landmark == 2 || landmark == 5 || landmark == 9 || landmark == 13 ||
         landmark == 17;
}

glm::dvec3 LandmarkInWorld(const HandRig& rig, const PosedSkeleton& skeleton,
                           int landmark) {
  const int joint = kJoints[landmark];
  if (IsTip(joint)) {
    const glm::dvec3 distal = skeleton.joint_in_world(JointParent(joint));
    const double reach = rig.fingertip_reach[int(FingerOfJoint(joint))];
    return distal + reach * (skeleton.joint_in_world(joint) - distal);
  }
  if (IsKnuckle(landmark)) {
    const glm::dvec3 mcp = skeleton.joint_in_world(joint);
    const double fraction =
        landmark == 2 ? kThumbKnuckleFraction : kFingerKnuckleFraction;
    return mcp + fraction * (skeleton.joint_in_world(kJoints[landmark + 1]) - mcp);
  }
  if (landmark != 0) return skeleton.joint_in_world(joint);
  const glm::dvec3 wrist = skeleton.joint_in_world(kWrist);
  return wrist +
         kWristCreaseFraction * (skeleton.joint_in_world(kMiddleProximal) - wrist);
}

}  // namespace

const char* LandmarkName(int landmark) {
  SLEIGHT_ASSERT(landmark >= 0 && landmark < kNumLandmarks, "landmark id in range");
  return kNames[landmark];
}

int JointOfLandmark(int landmark) {
  SLEIGHT_ASSERT(landmark >= 0 && landmark < kNumLandmarks, "landmark id in range");
  return kJoints[landmark];
}

HandLandmarks ComputeLandmarks(const HandRig& rig, const HandShape& shape,
                               const HandPose& pose_in_camera, const Intrinsics& camera) {
  const PosedSkeleton skeleton = PoseSkeleton(rig, shape, pose_in_camera);
  Camera pinhole;
  pinhole.intrinsics = camera;
  HandLandmarks out;
  for (int i = 0; i < kNumLandmarks; ++i) {
    out.camera_m[i] = LandmarkInWorld(rig, skeleton, i);
    out.image_px[i] = pinhole.Project(out.camera_m[i]);
  }
  return out;
}

HandLandmarks ComputeLandmarks(const HandRig& rig, const HandShape& shape,
                               const HandPose& pose_in_world, const Camera& camera) {
  const PosedSkeleton skeleton = PoseSkeleton(rig, shape, pose_in_world);
  HandLandmarks out;
  for (int i = 0; i < kNumLandmarks; ++i) {
    const glm::dvec3 p = LandmarkInWorld(rig, skeleton, i);
    out.camera_m[i] = glm::dvec3(camera.cam_from_world * glm::dvec4(p, 1.0));
    out.image_px[i] = camera.Project(p);
  }
  return out;
}

Json LandmarkNamesJson() {
  Json names = Json::array();
  for (const char* name : kNames) names.push_back(name);
  return names;
}

Json ImagePointsJson(const HandLandmarks& landmarks) {
  Json a = Json::array();
  for (const glm::dvec2& p : landmarks.image_px) a.push_back({p.x, p.y});
  return a;
}

Json CameraPointsJson(const HandLandmarks& landmarks) {
  Json a = Json::array();
  for (const glm::dvec3& p : landmarks.camera_m) a.push_back({p.x, p.y, p.z});
  return a;
}

bool PalmFacesCamera(const std::array<glm::dvec2, kNumLandmarks>& image_px, Side side) {
  const glm::dvec2 a = image_px[5] - image_px[0], b = image_px[17] - image_px[0];
  const double cross = a.x * b.y - a.y * b.x;
  return side == Side::kLeft ? cross > 0 : cross < 0;
}

}  // namespace sleight
