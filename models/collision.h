// Finger collisions: capsules fitted to the phalanges of the shape in use,
// and the test whether two fingers (the thumb included) interpenetrate.
// Contact is allowed (a thumb resting on a finger); deep interpenetration is
// not (paper, section 3: straight interpolation between some letters would
// drive fingers through each other).
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"

namespace sleight {

// One capsule per phalanx (the thumb's proximal and distal, three per finger):
// from a joint to the next, with a radius.
struct Capsule {
  glm::dvec3 a, b;
  double radius_m = 0;
  int joint = -1;  // the joint at the capsule's base
};

struct Penetration {
  int joint_a = -1, joint_b = -1;  // the capsules' base joints
  double depth_m = 0;              // sum of radii minus distance (negative: a gap)
  double depth_fraction = 0;       // depth over the smaller radius
};

struct CollisionOptions {
  // Deep when the depth exceeds this fraction of the thinner phalanx's radius...
  double deep_fraction = 0.5;
  // ...and this many metres. Touching fingers overlap a little: capsules are
  // rounder than fingers, which flatten where they press together.
  double min_deep_m = 0.003;
  void Check() const;
};

class CollisionChecker {
 public:
  // Capsule radii are the median distance of each phalanx's skin vertices
  // (those it dominates) from its bone, scaled by the shape's thickness and scale.
  CollisionChecker(const HandRig& rig, const HandShape& shape = {},
                   CollisionOptions options = {});
  CollisionChecker(HandRig&&, const HandShape& = {},
                   CollisionOptions = {}) = delete;  // keeps a reference

  std::vector<Capsule> Capsules(const HandPose& pose) const;
  // Every pair of phalanges of different fingers whose depth exceeds `min_depth_m`.
  std::vector<Penetration> Penetrations(const HandPose& pose,
                                        double min_depth_m = 0) const;
  // The deepest pair, by depth fraction.
  Penetration Deepest(const HandPose& pose) const;
  bool IsDeep(const Penetration& p) const;
  bool Collides(const HandPose& pose) const { return IsDeep(Deepest(pose)); }

  const HandRig& rig() const { return rig_; }
  const HandShape& shape() const { return shape_; }
  const CollisionOptions& options() const { return options_; }

 private:
  const HandRig& rig_;
  HandShape shape_;
  CollisionOptions options_;
  std::array<double, kNumJoints> radius_m_{};  // per capsule base joint, unshaped
};

// The pose nearest `pose` in the thumb's four angles (within their limits)
// that no finger runs deep into: the thumb moved out of the finger it
// passes through, as little as it takes (Nelder-Mead on the squared change
// plus the depth beyond 80% of the deep limit). `pose` itself when it is
// free already; `*moved_deg`, if given, the largest change.
HandPose ThumbOutOfDeepCollision(const CollisionChecker& checker, const HandPose& pose,
                                 double* moved_deg = nullptr);

// Closest distance between segments [p0, p1] and [q0, q1]; the closest
// points' parameters in s and t (Ericson, Real-Time Collision Detection, 5.1.9).
double SegmentDistance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                       const glm::dvec3& q1, double* s = nullptr, double* t = nullptr);

}  // namespace sleight
