#include "models/transitions.h"

#include <cmath>

#include "models/kinematics.h"
#include "util/error.h"

namespace sleight {
namespace {

// Capsules of the thumb that can slip under a finger, and of the fingers.
bool IsThumbPhalanx(int joint) {
  return joint == kThumbProximal || joint == kThumbDistal;
}
bool IsFingerPhalanx(int joint) { return FingerOfJoint(joint) != Finger::kThumb; }

// Lateral axis of the hand frame, positive toward the thumb side.
double Lateral(const glm::dvec3& p, Side side) {
  return side == Side::kRight ? p.x : -p.x;
}

glm::dvec3 Flatten(const glm::dvec3& p) { return {p.x, p.y, 0.0}; }

}  // namespace

std::string DescribeViolations(unsigned violations) {
  if (!violations) return "natural";
  std::string text;
  if (violations & kThumbUnderFinger) text += "thumb under a finger";
  if (violations & kFingersCrossed)
    text += std::string(text.empty() ? "" : ", ") + "fingers crossed";
  return text;
}

unsigned NaturalOrderViolations(const CollisionChecker& checker, const HandPose& pose,
                                std::string* detail) {
  // Work in the hand frame: the wrist's own rotation does not change the order.
  HandPose local = pose;
  local.translation_m = glm::dvec3(0);
  local.yaw_deg = local.pitch_deg = local.roll_deg = 0;
  const std::vector<Capsule> capsules = checker.Capsules(local);
  const Side side = checker.rig().side;
  unsigned violations = 0;
  std::string names;
  auto note = [&](const std::string& what) {
    names += (names.empty() ? "" : ", ") + what;
  };

  for (const Capsule& thumb : capsules) {
    if (!IsThumbPhalanx(thumb.joint)) continue;
    for (const Capsule& finger : capsules) {
      if (!IsFingerPhalanx(finger.joint)) continue;
      double s = 0, t = 0;
      const double flat = SegmentDistance(Flatten(thumb.a), Flatten(thumb.b),
                                          Flatten(finger.a), Flatten(finger.b), &s, &t);
      if (flat >= 0.9 * (thumb.radius_m + finger.radius_m))
        continue;  // apart, seen from the front
      const double thumb_z = thumb.a.z + s * (thumb.b.z - thumb.a.z);
      const double finger_z = finger.a.z + t * (finger.b.z - finger.a.z);
      if (finger_z - thumb_z > 0.25 * (thumb.radius_m + finger.radius_m)) {
        if (!(violations & kThumbUnderFinger) ||
            names.find(FingerName(FingerOfJoint(finger.joint))) == std::string::npos)
          note(std::string("thumb under ") + FingerName(FingerOfJoint(finger.joint)));
        violations |= kThumbUnderFinger;
      }
    }
  }

  const PosedSkeleton skeleton = PoseSkeleton(checker.rig(), checker.shape(), local);
  for (int f = int(Finger::kIndex); f < int(Finger::kPinky); ++f) {
    const int radial = kIndexProximal + 5 * (f - 1), ulnar = radial + 5;
    const double knuckles = Lateral(skeleton.joint_in_world(radial), side) -
                            Lateral(skeleton.joint_in_world(ulnar), side);
    const double tips = Lateral(skeleton.joint_in_world(radial + 3), side) -
                        Lateral(skeleton.joint_in_world(ulnar + 3), side);
    // Only straight-ish fingers can cross; curled tips wander sideways.
    auto reach = [&](int proximal) {
      return skeleton.joint_in_world(proximal + 3).y -
             skeleton.joint_in_world(proximal).y;
    };
    const double size = checker.shape().scale;
    const bool extended = reach(radial) > 0.04 * size && reach(ulnar) > 0.04 * size;
    if (extended && knuckles > 0 && tips < -0.005 * size) {
      violations |= kFingersCrossed;
      note(std::string("crossed ") + FingerName(Finger(f)) + "/" +
           FingerName(Finger(f + 1)));
    }
  }
  if (detail) *detail = names.empty() ? "natural" : names;
  return violations;
}

HandPose Interpolate(const HandPose& a, const HandPose& b, double t) {
  const auto va = a.ToVector(), vb = b.ToVector();
  std::array<double, HandPose::kNumParams> v{};
  for (size_t i = 0; i < v.size(); ++i) {
    double delta = vb[i] - va[i];
    if (i >= 3 && i < 6)
      delta = std::remainder(delta, 360.0);  // wrist angles: the shorter way
    v[i] = va[i] + t * delta;
  }
  return HandPose::FromVector(v);
}

int FirstCollision(const CollisionChecker& checker, const HandPose& a, const HandPose& b,
                   int steps) {
  SLEIGHT_ASSERT(steps >= 1, "FirstCollision needs at least one step");
  for (int k = 0; k <= steps; ++k)
    if (checker.Collides(Interpolate(a, b, double(k) / steps))) return k;
  return -1;
}

void TransitionOptions::Check() const {
  if (steps_per_segment < 1 || steps_per_segment > 1000)
    throw OptionError("steps_per_segment", "must be 1..1000");
}

TransitionPlan PlanTransition(const PoseLibrary& library, const CollisionChecker& checker,
                              const std::string& from, const std::string& to,
                              const TransitionOptions& options) {
  options.Check();
  TransitionPlan plan;
  auto push = [&](const std::string& name) {
    if (!plan.key_names.empty() && plan.key_names.back() == name) return;
    plan.key_names.push_back(name);
  };
  push(from);
  if (from != to) {
    const std::string& out = library.Get(from).disengagement;
    const std::string& in = library.Get(to).disengagement;
    if (!out.empty()) push(out);
    if (!in.empty()) push(in);
    push(to);
  }
  auto free = [&](const std::string& a, const std::string& b) {
    return FirstCollision(checker, library.Get(a).pose, library.Get(b).pose,
                          options.steps_per_segment) < 0;
  };
  std::vector<std::string> vias = library.Names(PoseKind::kDisengagement);
  for (const char* extra : {"relaxed", "5"})
    if (library.Has(extra)) vias.push_back(extra);

  plan.collision_free = true;
  for (size_t k = 0; k + 1 < plan.key_names.size(); ++k) {
    const std::string a = plan.key_names[k], b = plan.key_names[k + 1];
    if (free(a, b)) continue;
    bool mended = false;
    for (const std::string& via : vias) {
      if (via == a || via == b || !free(a, via) || !free(via, b)) continue;
      plan.key_names.insert(plan.key_names.begin() + long(k) + 1, via);
      ++k;  // both halves are known to be free
      mended = true;
      break;
    }
    if (!mended) plan.collision_free = false;
  }
  // The endpoints themselves may collide (a letter with a deep contact).
  for (const std::string& name : {from, to})
    if (checker.Collides(library.Get(name).pose)) plan.collision_free = false;
  for (const std::string& name : plan.key_names)
    plan.keys.push_back(library.Get(name).pose);
  return plan;
}

}  // namespace sleight
