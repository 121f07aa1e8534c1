// Tracked reference poses: the handy.js recordings of WebXR joint positions
// (handy-poses.json, kept outside the repository), used to author the pose
// library.
#pragma once

#include <string>
#include <vector>

#include "models/hand_rig.h"
#include "models/inverse_kinematics.h"

namespace sleight {

struct TrackedPose {
  std::vector<std::string> names;  // e.g. {"asl s", "fist"}
  Side side = Side::kRight;
  JointPositions joints;  // metres, in the recording's wrist frame
};

// Reads handy-poses.json ({"jointNames": [...25], "poses": [{"names", "handedness",
// "jointPositions"}]}, millimetres). FileError names the file and key.
std::vector<TrackedPose> ReadHandyPoses(const std::string& path);

// The first pose of `side` that has `name` among its names; null if none.
const TrackedPose* FindTracked(const std::vector<TrackedPose>& poses,
                               const std::string& name, Side side);

}  // namespace sleight
