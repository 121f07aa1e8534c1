#include "models/kinematics.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace sleight {
namespace {

bool IsPalmBone(int joint) {
  return joint == kWrist || joint == kIndexMetacarpal || joint == kMiddleMetacarpal ||
         joint == kRingMetacarpal || joint == kPinkyMetacarpal;
}

glm::dmat3 AxisAngle(const glm::dvec3& axis, double degrees) {
  if (degrees == 0 || axis == glm::dvec3(0)) return glm::dmat3(1.0);
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(degrees), axis));
}

// The shape's linear map of a bone, in model space.
glm::dmat3 BoneScaleInModel(const HandRig& rig, const HandShape& shape, int joint) {
  if (IsPalmBone(joint)) {
    const glm::dmat3 model_from_hand(rig.model_from_hand);
    const glm::dmat3 scale(glm::dvec3(shape.palm_width, 0, 0),
                           glm::dvec3(0, shape.palm_length, 0),
                           glm::dvec3(0, 0, shape.thickness));
    return model_from_hand * scale * glm::transpose(model_from_hand);
  }
  const glm::dmat3& r = rig.model_from_joint_rotation[joint];
  const double length = shape.finger_length[int(FingerOfJoint(joint))];
  const glm::dmat3 scale(glm::dvec3(shape.thickness, 0, 0),
                         glm::dvec3(0, shape.thickness, 0), glm::dvec3(0, 0, length));
  return r * scale * glm::transpose(r);
}

}  // namespace

glm::dmat4 WorldFromHand(const HandPose& pose, double scale) {
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), pose.translation_m);
  m = glm::rotate(m, glm::radians(pose.roll_deg), glm::dvec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(pose.pitch_deg), glm::dvec3(1, 0, 0));
  m = glm::rotate(m, glm::radians(pose.yaw_deg), glm::dvec3(0, 1, 0));
  return glm::scale(m, glm::dvec3(scale));
}

HandPose ReexpressPose(const HandPose& pose, const glm::dmat4& new_from_world) {
  const glm::dmat4 m = new_from_world * WorldFromHand(pose);
  HandPose out = pose;
  out.translation_m = glm::dvec3(m[3]);
  const glm::dvec3 zxy = EulerZxyDeg(glm::dmat3(m));
  out.roll_deg = zxy.x;
  out.pitch_deg = zxy.y;
  out.yaw_deg = zxy.z;
  return out;
}

// R's third row is (-cos x sin y, sin x, cos x cos y) and its second column
// (-sin z cos x, cos z cos x, sin x); glm indexes [column][row].
glm::dvec3 EulerZxyDeg(const glm::dmat3& m) {
  const double s = std::clamp(m[1][2], -1.0, 1.0);
  return {glm::degrees(std::atan2(-m[1][0], m[1][1])), glm::degrees(std::asin(s)),
          glm::degrees(std::atan2(-m[0][2], m[2][2]))};
}

glm::dmat3 RotationZxyDeg(double z, double x, double y) {
  return AxisAngle({0, 0, 1}, z) * AxisAngle({1, 0, 0}, x) * AxisAngle({0, 1, 0}, y);
}

glm::dmat3 JointRotation(const HandRig& rig, const HandPose& pose, int joint) {
  double flex = 0, abduction = 0;
  for (int d = 0; d < kNumFingerDofs; ++d) {
    if (JointOfDof(d) != joint) continue;
    (IsAbduction(d) ? abduction : flex) = pose.angles_deg[d];
  }
  return AxisAngle(rig.abduction_axis[joint], abduction) *
         AxisAngle(rig.flex_axis[joint], flex);
}

PosedSkeleton PoseSkeleton(const HandRig& rig, const HandShape& shape,
                           const HandPose& pose) {
  const auto& rest = rig.joint_in_model;
  std::array<glm::dmat3, kNumJoints> scale_in_model;
  std::array<glm::dvec3, kNumJoints> shaped;  // shaped rest positions, model space
  std::array<glm::dmat4, kNumJoints> model_from_joint;  // posed, rigid
  // Parents come before children in joint order.
  for (int j = 0; j < kNumJoints; ++j) {
    scale_in_model[j] = BoneScaleInModel(rig, shape, j);
    const glm::dmat3& rotation = rig.model_from_joint_rotation[j];
    const glm::dmat3 posed_rotation = JointRotation(rig, pose, j);
    const int parent = JointParent(j);
    if (parent < 0) {
      shaped[j] = rest[j];
      model_from_joint[j] = glm::dmat4(rotation * posed_rotation);
      model_from_joint[j][3] = glm::dvec4(rest[j], 1);
      continue;
    }
    shaped[j] = shaped[parent] + scale_in_model[parent] * (rest[j] - rest[parent]);
    const glm::dmat3 parent_rotation_t =
        glm::transpose(rig.model_from_joint_rotation[parent]);
    glm::dmat4 parent_from_joint(parent_rotation_t * rotation * posed_rotation);
    parent_from_joint[3] =
        glm::dvec4(parent_rotation_t * (shaped[j] - shaped[parent]), 1);
    model_from_joint[j] = model_from_joint[parent] * parent_from_joint;
  }

  const glm::dmat4 world_from_model =
      WorldFromHand(pose, shape.scale) * glm::inverse(rig.model_from_hand);
  PosedSkeleton skeleton;
  for (int j = 0; j < kNumJoints; ++j) {
    const glm::dmat3& rotation = rig.model_from_joint_rotation[j];
    glm::dmat4 joint_from_bind(glm::transpose(rotation) * scale_in_model[j]);
    joint_from_bind[3] =
        glm::dvec4(-(glm::transpose(rotation) * scale_in_model[j] * rest[j]), 1);
    skeleton.world_from_joint[j] = world_from_model * model_from_joint[j];
    skeleton.world_from_bind[j] =
        glm::mat4(skeleton.world_from_joint[j] * joint_from_bind);
  }
  return skeleton;
}

}  // namespace sleight
