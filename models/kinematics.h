// Forward kinematics of the shaped, posed hand, and the skinning matrices
// that carry the bind mesh along (linear blend skinning).
#pragma once

#include <array>
#include <glm/glm.hpp>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"

namespace sleight {

struct PosedSkeleton {
  // Rigid anatomical frame of each joint in the world (origin at the joint).
  std::array<glm::dmat4, kNumJoints> world_from_joint;
  // Skinning matrix per joint: a bind-mesh point (model space) to the world,
  // shape scaling included. A vertex goes to sum_k w_k * world_from_bind[j_k] * v.
  std::array<glm::mat4, kNumJoints> world_from_bind;

  glm::dvec3 joint_in_world(int joint) const {
    return glm::dvec3(world_from_joint[joint][3]);
  }
};

// world_from_hand for a pose: T(translation) * Rz(roll) * Rx(pitch) * Ry(yaw) * scale.
glm::dmat4 WorldFromHand(const HandPose& pose, double scale = 1.0);

// The same hand seen from another frame: the wrist's translation and
// yaw/pitch/roll such that WorldFromHand(result) = new_from_world *
// WorldFromHand(pose) (rigid; the finger angles are unchanged). With
// new_from_world a camera's cam_from_world, the pose in the camera's frame.
HandPose ReexpressPose(const HandPose& pose, const glm::dmat4& new_from_world);

// A rotation as R = Rz(z) * Rx(x) * Ry(y), degrees: (z, x, y). The hand's
// roll, pitch and yaw are these angles of world_from_hand; BVH's
// "Zrotation Xrotation Yrotation" channels are too.
glm::dvec3 EulerZxyDeg(const glm::dmat3& r);
glm::dmat3 RotationZxyDeg(double z, double x, double y);

// The rotation a joint turns by for the pose, in the joint's local frame.
glm::dmat3 JointRotation(const HandRig& rig, const HandPose& pose, int joint);

// The skeleton for a pose and shape. The shape acts linearly on the rest
// skeleton: palm bones (the wrist and the four finger metacarpals) by
// palm_width, palm_length and thickness along the hand frame's X, Y and Z;
// each finger bone by its finger's length along the bone and thickness
// across it. Children follow their parent bone's scaling, so bones and mesh
// stay together.
PosedSkeleton PoseSkeleton(const HandRig& rig, const HandShape& shape,
                           const HandPose& pose);

}  // namespace sleight
