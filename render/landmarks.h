// The 21 hand keypoints in MediaPipe Hands' order (wrist, then thumb to
// pinky, four each, from the palm out), from a posed skeleton: what
// another program that speaks MediaPipe's landmarks can take from a track.
//
// Frames: `camera_m` is in the video camera's frame (at the origin looking
// down -Z, +Y up, metres), `image_px` in the frame's pixels (origin at the
// top-left corner, v down), through the track's pinhole camera.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <utility>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/camera.h"
#include "util/json_file.h"

namespace sleight {

constexpr int kNumLandmarks = 21;

// MediaPipe's names: "wrist", "thumb_cmc", ..., "pinky_tip".
const char* LandmarkName(int landmark);
// The rig's joint at each landmark: the wrist, the thumb's metacarpal
// (CMC), proximal (MCP), distal (IP) and tip, and per finger its proximal
// (MCP), intermediate (PIP), distal (DIP) and tip joints. Every landmark
// is at its joint but the wrist's, which lies on the wrist crease (0.15 of
// the way from the wrist joint to the middle finger's MCP joint), the five
// MCPs, a little beyond their joints toward the next ones, and the five
// fingertips, which lie where the mesh ends along the distal bone beyond
// the tip joint (HandRig::fingertip_reach), as MediaPipe's do.
int JointOfLandmark(int landmark);

// The landmarks MediaPipe's accuracy figures single out: the wrist and
// the five fingertips.
constexpr std::array<int, 6> kWristAndTips{0, 4, 8, 12, 16, 20};
// The middle finger's MCP: with the wrist, the hand's size (MediaPipe's own
// normalisation uses the same two points).
constexpr int kMiddleMcpLandmark = 9;

// The 21 bones MediaPipe draws between landmarks (HAND_CONNECTIONS), by
// landmark index: each finger's chain, and the palm's outline.
constexpr std::array<std::pair<int, int>, 21> kLandmarkConnections{
    {{0, 1},   {1, 2},   {2, 3},   {3, 4},   {0, 5},   {5, 6},   {6, 7},
     {7, 8},   {5, 9},   {9, 10},  {10, 11}, {11, 12}, {9, 13},  {13, 14},
     {14, 15}, {15, 16}, {13, 17}, {0, 17},  {17, 18}, {18, 19}, {19, 20}}};

struct HandLandmarks {
  std::array<glm::dvec3, kNumLandmarks> camera_m{};
  std::array<glm::dvec2, kNumLandmarks> image_px{};
};

// Whether the palm (true) or the back of a `side` hand faces the camera,
// from its image points (v down): the sign of the 2D cross product of the
// wrist-to-index-MCP and wrist-to-pinky-MCP vectors, positive for a left
// palm and a right back. What `eval video` compares with a reference's.
bool PalmFacesCamera(const std::array<glm::dvec2, kNumLandmarks>& image_px, Side side);

// The landmarks of the shaped hand in `pose_in_camera`, projected by the
// pinhole `camera` (cam_from_world = identity).
HandLandmarks ComputeLandmarks(const HandRig& rig, const HandShape& shape,
                               const HandPose& pose_in_camera, const Intrinsics& camera);

// The same for a hand posed in the world and seen by `camera` (its
// cam_from_world and projection): `camera_m` in that camera's frame.
HandLandmarks ComputeLandmarks(const HandRig& rig, const HandShape& shape,
                               const HandPose& pose_in_world, const Camera& camera);

// The JSON forms track.json and the landmarks export share: the 21 names,
// [[u, v] x 21] pixels and [[x, y, z] x 21] metres.
Json LandmarkNamesJson();
Json ImagePointsJson(const HandLandmarks& landmarks);
Json CameraPointsJson(const HandLandmarks& landmarks);

}  // namespace sleight
