// Joint angles from tracked joint positions: align the tracked palm to the
// rig's by a similarity transform, then solve each finger's four DoF within
// their limits so that its bones point where the tracked bones point.
#pragma once

#include <array>
#include <glm/glm.hpp>

#include "models/hand_pose.h"
#include "models/hand_rig.h"

namespace sleight {

using JointPositions = std::array<glm::dvec3, kNumJoints>;

struct IkOptions {
  // Weight of the pull toward neutral angles (per radian squared); it settles
  // DoFs the bones do not determine, such as the abduction of a curled finger.
  double neutral_weight = 0.01;
  int max_evaluations_per_finger = 2000;
  void Check() const;
};

struct IkResult {
  HandPose pose;                   // finger angles; wrist at the hand frame's origin
  JointPositions tracked_in_hand;  // the tracked joints after the similarity alignment
  JointPositions posed_in_hand;    // the rig's joints in the solved pose
  double scale = 1;                // the alignment's scale: rig size / tracked size
  double mean_error_m = 0;         // mean joint distance, tracked vs solved (rig-sized)
  double max_error_m = 0;
};

// `tracked` in any frame and unit; the palm joints (wrist, metacarpals,
// knuckles) fix the alignment.
IkResult SolveFingerAngles(const HandRig& rig, const JointPositions& tracked,
                           const IkOptions& options = {});

// Joint distances between a pose of the rig and tracked positions, aligned
// the same way (for reporting how far an edited pose is from its reference).
IkResult CompareToTracked(const HandRig& rig, const HandPose& pose,
                          const JointPositions& tracked);

}  // namespace sleight
