// Interpolation between configurations without finger collisions (paper,
// section 3): the natural finger order, disengagement configurations, and
// the key configurations to pass through between two library poses.
#pragma once

#include <string>
#include <vector>

#include "models/collision.h"
#include "models/pose_library.h"

namespace sleight {

// Ways a configuration leaves the natural order of the open hand.
enum OrderViolation : unsigned {
  kThumbUnderFinger =
      1u << 0,                // a finger covers the thumb from the palm side (t, m, n, e)
  kFingersCrossed = 1u << 1,  // two adjacent fingers swap sides (r)
};
std::string DescribeViolations(
    unsigned violations);  // "thumb under index, crossed index/middle"

// Which fingers break the natural order, from the capsules' geometry: the
// thumb is under a finger when, seen along the palm's normal, their capsules
// overlap and the finger lies on the palm side of the thumb; two adjacent
// fingers are crossed when their tips are in the opposite side-to-side order
// from their knuckles. `detail`, if given, names the fingers.
unsigned NaturalOrderViolations(const CollisionChecker& checker, const HandPose& pose,
                                std::string* detail = nullptr);

// Straight interpolation of every pose parameter: a at t = 0, b at t = 1;
// the wrist's angles turn the shorter way round.
HandPose Interpolate(const HandPose& a, const HandPose& b, double t);

// The first of `steps` + 1 evenly spaced poses on the straight path a -> b
// that collides deeply, or -1 if none does.
int FirstCollision(const CollisionChecker& checker, const HandPose& a, const HandPose& b,
                   int steps = 24);

struct TransitionPlan {
  std::vector<std::string> key_names;  // from, [disengagements, vias], to
  std::vector<HandPose> keys;
  bool collision_free = false;  // every straight segment between keys checked free
};

struct TransitionOptions {
  int steps_per_segment = 24;  // collision checks along each straight segment
  void Check() const;
};

// The paper's rule: leave an unnatural configuration through its
// disengagement and enter one through its own. If a straight segment still
// collides, one via configuration (a disengagement, "relaxed" or "5") is
// inserted into it where that frees both halves.
TransitionPlan PlanTransition(const PoseLibrary& library, const CollisionChecker& checker,
                              const std::string& from, const std::string& to,
                              const TransitionOptions& options = {});

}  // namespace sleight
