#include "models/hand_rig.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace sleight {
namespace {

glm::dvec3 Unit(const glm::dvec3& v, const HandRig& rig, const char* what) {
  const double n = glm::length(v);
  if (!(n > 1e-9))
    throw FileError(rig.source, std::string("degenerate skeleton: ") + what);
  return v / n;
}

// Component of v orthogonal to the unit vector d, normalised.
glm::dvec3 OrthogonalTo(const glm::dvec3& v, const glm::dvec3& d, const HandRig& rig) {
  return Unit(v - glm::dot(v, d) * d, rig, "axis parallel to a bone");
}

// Thumb phalanges flex toward a direction between the palm's normal and the
// little-finger side: the thumb's pad faces roughly that way when it lies
// beside the index finger. The angle (from the palm normal toward the
// little-finger side) was read off the WebXR rig's thumb joint frames.
constexpr double kThumbPadAngleDeg = 55.0;

}  // namespace

const char* SideName(Side side) { return side == Side::kLeft ? "left" : "right"; }

Side ParseSide(const std::string& text) {
  if (text == "left") return Side::kLeft;
  if (text == "right") return Side::kRight;
  throw OptionError("hand: '" + text + "' is not left or right");
}

namespace {

// The palm's directions in model space: toward the middle knuckle, toward
// the thumb's side, and out of the palm.
struct PalmAxes {
  glm::dvec3 up, radial, palm;
};

PalmAxes PalmAxesOf(const HandRig& rig) {
  const auto& p = rig.joint_in_model;
  PalmAxes axes;
  axes.up = Unit(p[kMiddleProximal] - p[kWrist], rig, "wrist at middle knuckle");
  axes.radial = Unit(p[kIndexProximal] - p[kPinkyProximal], rig, "knuckles coincide");
  // The palm faces radial x up for a right hand and the opposite for a left.
  glm::dvec3 palm =
      Unit(glm::cross(axes.radial, axes.up), rig, "knuckles in line with the wrist");
  if (rig.side == Side::kLeft) palm = -palm;
  axes.palm = OrthogonalTo(palm, axes.up, rig);
  return axes;
}

// Fingers at rest curl slightly toward the palm; a clear curl the other way
// means the rig is the other hand: FileError.
void CheckFingersCurlToPalm(const HandRig& rig, const glm::dvec3& palm) {
  const auto& p = rig.joint_in_model;
  double curl = 0;
  for (int f = 1; f < kNumFingers; ++f) {
    const int prox = kIndexProximal + 5 * (f - 1);
    curl += glm::dot(p[prox + 3] - p[prox], palm);
  }
  if (curl < -0.004)
    throw FileError(rig.source,
                    std::string("the fingers curl away from the palm: this looks "
                                "like a ") +
                        (rig.side == Side::kLeft ? "right" : "left") + " hand, not a " +
                        SideName(rig.side) + " one");
}

// Joint j's frame (z back along its bone, y away from the side it flexes
// toward) and its flexion and abduction axes in that frame.
void BuildJointFrame(int j, const PalmAxes& axes, const glm::dvec3& thumb_pad,
                     HandRig* rig) {
  const auto& p = rig->joint_in_model;
  const glm::dvec3& palm = axes.palm;
  const glm::dvec3& radial = axes.radial;
  int from = j, to = JointChild(j);
  if (to < 0) {  // tips take their parent's direction
    from = JointParent(j);
    to = j;
  }
  const glm::dvec3 bone = Unit(p[to] - p[from], *rig, JointName(j));
  const Finger finger = FingerOfJoint(j);
  const glm::dvec3 front =
      finger == Finger::kThumb && j != kThumbMetacarpal ? thumb_pad : palm;
  const glm::dvec3 z = -bone;
  const glm::dvec3 y = OrthogonalTo(-front, z, *rig);
  const glm::dmat3 model_from_joint(glm::cross(y, z), y, z);
  rig->model_from_joint_rotation[j] = model_from_joint;
  const glm::dmat3 joint_from_model = glm::transpose(model_from_joint);

  // A positive rotation about cross(bone, target) turns the bone toward target.
  auto axis_toward = [&](const glm::dvec3& target) {
    return joint_from_model * Unit(glm::cross(bone, target), *rig, "bone along a motion");
  };
  rig->flex_axis[j] = glm::dvec3(0);
  rig->abduction_axis[j] = glm::dvec3(0);
  if (j == kThumbMetacarpal) {
    rig->flex_axis[j] = axis_toward(-radial);    // across the palm
    rig->abduction_axis[j] = axis_toward(palm);  // out of the palm's plane
  } else if (j == kThumbProximal || j == kThumbDistal) {
    rig->flex_axis[j] = axis_toward(thumb_pad);
  } else if (finger != Finger::kThumb && j != kWrist && !IsTip(j) &&
             j != kIndexMetacarpal + 5 * (int(finger) - 1)) {
    rig->flex_axis[j] = axis_toward(palm);
    const bool is_mcp = j == kIndexProximal + 5 * (int(finger) - 1);
    if (is_mcp) {
      const bool radial_positive = finger == Finger::kIndex || finger == Finger::kMiddle;
      rig->abduction_axis[j] = axis_toward(radial_positive ? radial : -radial);
    }
  }
}

// Each vertex's part: that of the joint weighing most on it.
void AssignVertexParts(HandRig* rig) {
  rig->vertex_parts.resize(rig->num_vertices());
  for (size_t v = 0; v < rig->num_vertices(); ++v) {
    int best = 0;
    for (int k = 1; k < 4; ++k)
      if (rig->weights[v][k] > rig->weights[v][best]) best = k;
    rig->vertex_parts[v] = uint8_t(PartOfJoint(rig->joint_ids[v][best]));
  }
}

// Each finger's fingertip_reach: the farthest of its distal part's bind
// vertices along the distal bone, over the distal joint's distance to the tip.
void MeasureFingertipReach(HandRig* rig) {
  for (int tip = 0; tip < kNumJoints; ++tip) {
    if (!IsTip(tip)) continue;
    const int distal = JointParent(tip), part = PartOfJoint(distal);
    const glm::dvec3 base = rig->joint_in_model[distal];
    const glm::dvec3 bone = rig->joint_in_model[tip] - base;
    const double length2 = glm::dot(bone, bone);
    double reach = 1;
    for (size_t v = 0; v < rig->num_vertices() && length2 > 0; ++v)
      if (rig->vertex_parts[v] == part)
        reach = std::max(reach,
                         glm::dot(glm::dvec3(rig->positions[v]) - base, bone) / length2);
    rig->fingertip_reach[int(FingerOfJoint(tip))] = reach;
  }
}

}  // namespace

void BuildSkeletonFrames(HandRig* rig) {
  const PalmAxes axes = PalmAxesOf(*rig);
  CheckFingersCurlToPalm(*rig, axes.palm);

  const glm::dvec3 x_hand = glm::cross(axes.up, axes.palm);
  rig->model_from_hand =
      glm::dmat4(glm::dvec4(x_hand, 0), glm::dvec4(axes.up, 0), glm::dvec4(axes.palm, 0),
                 glm::dvec4(rig->joint_in_model[kWrist], 1));

  const double pad = glm::radians(kThumbPadAngleDeg);
  const glm::dvec3 thumb_pad = std::cos(pad) * axes.palm - std::sin(pad) * axes.radial;
  for (int j = 0; j < kNumJoints; ++j) BuildJointFrame(j, axes, thumb_pad, rig);
  AssignVertexParts(rig);
  MeasureFingertipReach(rig);
}

}  // namespace sleight
