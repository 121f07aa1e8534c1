// A few named configurations that need no pose library: the rest pose and
// simple shapes used by the demo, the benchmark and tests.
#pragma once

#include <string>
#include <vector>

#include "models/hand_pose.h"

namespace sleight {

// "rest", "open", "relaxed", "fist", "point".
const std::vector<std::string>& BasicPoseNames();
// Throws OptionError for an unknown name.
HandPose BasicPose(const std::string& name);
// A basic pose (BasicPoseNames()), else an entry of the built-in pose
// library (letters, digits), else a pose file.
HandPose PoseFromNameOrFile(const std::string& name_or_path);

}  // namespace sleight
