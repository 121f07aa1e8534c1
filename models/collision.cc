#include "models/collision.h"

#include <algorithm>
#include <cmath>

#include "models/kinematics.h"
#include "util/error.h"
#include "util/optimize.h"

namespace sleight {
namespace {

// Capsule base joints: three phalanges per finger, two for the thumb. The
// thumb's metacarpal is left out: it is palm (the thenar eminence), on which
// curled fingertips rest in a fist.
constexpr int kCapsuleJoints[] = {kThumbProximal,      kThumbDistal,  kIndexProximal,
                                  kIndexIntermediate,  kIndexDistal,  kMiddleProximal,
                                  kMiddleIntermediate, kMiddleDistal, kRingProximal,
                                  kRingIntermediate,   kRingDistal,   kPinkyProximal,
                                  kPinkyIntermediate,  kPinkyDistal};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

void CollisionOptions::Check() const {
  if (!(deep_fraction > 0 && deep_fraction <= 2))
    throw OptionError("deep_fraction", "must be in (0, 2]");
  if (!(min_deep_m >= 0 && min_deep_m < 0.05))
    throw OptionError("min_deep_m", "must be in [0, 0.05)");
}

double SegmentDistance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                       const glm::dvec3& q1, double* s_out, double* t_out) {
  const glm::dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  constexpr double kEpsilon = 1e-18;
  double s = 0, t = 0;
  if (a <= kEpsilon && e <= kEpsilon) {
    s = t = 0;
  } else if (a <= kEpsilon) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= kEpsilon) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), denom = a * e - b * b;
      s = denom > kEpsilon ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  if (s_out) *s_out = s;
  if (t_out) *t_out = t;
  return glm::length((p0 + d1 * s) - (q0 + d2 * t));
}

CollisionChecker::CollisionChecker(const HandRig& rig, const HandShape& shape,
                                   CollisionOptions options)
    : rig_(rig), shape_(shape), options_(options) {
  options_.Check();
  shape_.Check();
  std::array<std::vector<double>, kNumJoints> distances;
  for (size_t v = 0; v < rig.num_vertices(); ++v) {
    int best = 0;
    for (int k = 1; k < 4; ++k)
      if (rig.weights[v][k] > rig.weights[v][best]) best = k;
    int joint = rig.joint_ids[v][best];
    if (IsTip(joint))
      joint = JointParent(joint);  // the tip belongs to the distal phalanx
    const int child = JointChild(joint);
    if (child < 0 || joint == kWrist) continue;
    distances[joint].push_back(
        SegmentDistance(glm::dvec3(rig.positions[v]), glm::dvec3(rig.positions[v]),
                        rig.joint_in_model[joint], rig.joint_in_model[child]));
  }
  for (int j : kCapsuleJoints) {
    radius_m_[j] = Median(distances[j]);
    if (!(radius_m_[j] > 0))
      throw FileError(rig.source, std::string("no skin on ") + JointName(j));
  }
}

std::vector<Capsule> CollisionChecker::Capsules(const HandPose& pose) const {
  const PosedSkeleton skeleton = PoseSkeleton(rig_, shape_, pose);
  std::vector<Capsule> capsules;
  for (int j : kCapsuleJoints) {
    Capsule c;
    c.a = skeleton.joint_in_world(j);
    c.b = skeleton.joint_in_world(JointChild(j));
    c.radius_m = radius_m_[j] * shape_.thickness * shape_.scale;
    c.joint = j;
    capsules.push_back(c);
  }
  return capsules;
}

std::vector<Penetration> CollisionChecker::Penetrations(const HandPose& pose,
                                                        double min_depth_m) const {
  const std::vector<Capsule> capsules = Capsules(pose);
  std::vector<Penetration> found;
  for (size_t i = 0; i < capsules.size(); ++i) {
    for (size_t k = i + 1; k < capsules.size(); ++k) {
      const Capsule &a = capsules[i], &b = capsules[k];
      if (FingerOfJoint(a.joint) == FingerOfJoint(b.joint)) continue;
      const double depth = a.radius_m + b.radius_m - SegmentDistance(a.a, a.b, b.a, b.b);
      if (depth <= min_depth_m) continue;
      found.push_back(
          {a.joint, b.joint, depth, depth / std::min(a.radius_m, b.radius_m)});
    }
  }
  return found;
}

Penetration CollisionChecker::Deepest(const HandPose& pose) const {
  Penetration deepest;
  deepest.depth_m = -INFINITY;
  deepest.depth_fraction = -INFINITY;
  for (const Penetration& p : Penetrations(pose, -INFINITY))
    if (p.depth_fraction > deepest.depth_fraction) deepest = p;
  return deepest;
}

bool CollisionChecker::IsDeep(const Penetration& p) const {
  return p.depth_m > options_.min_deep_m && p.depth_fraction > options_.deep_fraction;
}

HandPose ThumbOutOfDeepCollision(const CollisionChecker& checker, const HandPose& pose,
                                 double* moved_deg) {
  if (moved_deg) *moved_deg = 0;
  if (!checker.Collides(pose)) return pose;
  constexpr Dof kThumb[] = {Dof::kThumbCmcFlex, Dof::kThumbCmcAbd, Dof::kThumbMcpFlex,
                            Dof::kThumbIpFlex};
  const double allowed_m = 0.8 * checker.options().min_deep_m;
  auto posed = [&](const std::vector<double>& x) {
    HandPose trial = pose;
    for (int k = 0; k < 4; ++k) trial.angle(kThumb[k]) = x[k];
    return trial;
  };
  auto cost = [&](const std::vector<double>& x) {
    double c = 0;
    for (int k = 0; k < 4; ++k) c += std::pow(x[k] - pose.angle(kThumb[k]), 2);
    // An exact penalty: a millimetre too deep costs what a 32-degree change does,
    // so the minimum lies on the allowance's edge, not inside the finger.
    for (const Penetration& p : checker.Penetrations(posed(x), allowed_m))
      c += 1e6 * (p.depth_m - allowed_m);
    return c;
  };
  MinimizeOptions minimize;
  std::vector<double> x;
  for (Dof d : kThumb) {
    x.push_back(pose.angle(d));
    minimize.lower.push_back(DofLimits(int(d)).min_deg);
    minimize.upper.push_back(DofLimits(int(d)).max_deg);
  }
  minimize.max_evaluations = 4000;
  // A thumb between two fingers can settle where their penalties balance:
  // again with wider first steps from there, until it is out.
  for (double step : {10.0, 25.0, 45.0}) {
    minimize.initial_step.assign(4, step);
    Minimize(cost, &x, minimize);
    if (!checker.Collides(posed(x))) break;
  }
  const HandPose out = posed(x);
  if (moved_deg)
    for (int k = 0; k < 4; ++k)
      *moved_deg = std::max(*moved_deg, std::abs(x[k] - pose.angle(kThumb[k])));
  return out;
}

}  // namespace sleight
