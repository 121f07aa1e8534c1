// Exports of a track that other tools open (paper, section 2: the motion as
// commands a graphics program replays): BVH motion (the skeleton and per
// frame joint rotations), CSV of the 26 parameters, and the BVH reader the
// tests and `PosesFromBvh` use to replay an export.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "track/tracker.h"
#include "util/json_file.h"

namespace sleight {

struct BvhJoint {
  std::string name;
  int parent = -1;
  glm::dvec3 offset{
      0.0};  // from the parent, in the parent's rest axes (which are the world's)
  std::vector<std::string> channels;  // e.g. Xposition ... Zrotation Xrotation Yrotation
  bool end_site = false;
  glm::dvec3 end_offset{0.0};
};

struct BvhMotion {
  std::vector<BvhJoint> joints;  // parents first
  double frame_time = 1.0 / 30;
  std::vector<std::vector<double>> frames;  // one value per channel, joints in order
  int channel_count() const;
};

// The hand's 25 joints as a BVH skeleton in centimetres, the wrist the
// root (position and rotation), every other joint three rotations in
// ZXY order; one frame per track frame, in the track's camera frame.
BvhMotion MakeBvh(const HandRig& rig, const HandShape& shape,
                  const std::vector<HandPose>& poses, double fps);
std::string BvhText(const BvhMotion& motion);
// FileError naming `source` and the line for anything malformed.
BvhMotion ParseBvh(const std::string& text, const std::string& source);
// The poses back from a BVH this rig's skeleton wrote (exact up to the
// printed digits); FileError if its joints are not this skeleton's.
std::vector<HandPose> PosesFromBvh(const HandRig& rig, const HandShape& shape,
                                   const BvhMotion& motion, const std::string& source);

// frame,time_s,found,familiar,raw,letter, then the 26 parameters by name.
std::string TrackCsv(const Track& track);

std::vector<HandPose> TrackPoses(const Track& track);

// The track's 21 keypoints per frame alone, for programs that speak
// MediaPipe's landmarks: {"format": "sleight-landmarks", "version": 1,
// "width", "height", "fps", "hand": "left"|"right" (the person's),
// "mediapipe_handedness": "Right"|"Left" (MediaPipe's label for that hand
// in an unmirrored frame: the other word), "landmark_names",
// "camera": {"vertical_fov_deg", "fx", "fy", "cx", "cy"}, "frames":
// [{"frame", "found", "confidence", "points_px": [[u, v] x 21],
// "camera_m": [[x, y, z] x 21]}]}. A frame without a hand has "found":
// false, confidence 0 and the interpolated points. Frames of a track
// written before landmarks existed get them from `rig` and `shape`, and a
// confidence of 1 if familiar, 0.5 if not.
Json LandmarksJson(const Track& track, const HandRig& rig, const HandShape& shape);

}  // namespace sleight
