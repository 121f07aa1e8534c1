#include "models/inverse_kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "models/kinematics.h"
#include "util/error.h"
#include "util/optimize.h"

namespace sleight {
namespace {

constexpr int kPalmJoints[] = {
    kWrist,          kThumbMetacarpal, kIndexMetacarpal, kMiddleMetacarpal,
    kRingMetacarpal, kPinkyMetacarpal, kIndexProximal,   kMiddleProximal,
    kRingProximal,   kPinkyProximal};

// The joints whose bones a finger's four DoF turn, from the base outward.
std::array<int, 4> ChainOf(Finger finger) {
  if (finger == Finger::kThumb)
    return {kThumbMetacarpal, kThumbProximal, kThumbDistal, kThumbTip};
  const int proximal = kIndexProximal + 5 * (int(finger) - 1);
  return {proximal, proximal + 1, proximal + 2, proximal + 3};
}

std::array<int, 4> DofsOf(Finger finger) {
  const int base = finger == Finger::kThumb ? 0 : 4 + 4 * (int(finger) - 1);
  return {base, base + 1, base + 2, base + 3};
}

JointPositions RestInHand(const HandRig& rig) {
  const PosedSkeleton rest = PoseSkeleton(rig, {}, {});
  JointPositions p;
  for (int j = 0; j < kNumJoints; ++j) p[j] = rest.joint_in_world(j);
  return p;
}

JointPositions PosedInHand(const HandRig& rig, const HandPose& pose) {
  const PosedSkeleton skeleton = PoseSkeleton(rig, {}, pose);
  JointPositions p;
  for (int j = 0; j < kNumJoints; ++j) p[j] = skeleton.joint_in_world(j);
  return p;
}

// tracked -> hand frame, by Umeyama's similarity on the palm joints.
JointPositions AlignToRig(const HandRig& rig, const JointPositions& tracked,
                          double* scale) {
  const JointPositions rest = RestInHand(rig);
  constexpr int n = int(std::size(kPalmJoints));
  Eigen::Matrix<double, 3, n> from, to;
  for (int i = 0; i < n; ++i) {
    const glm::dvec3& a = tracked[kPalmJoints[i]];
    const glm::dvec3& b = rest[kPalmJoints[i]];
    from.col(i) << a.x, a.y, a.z;
    to.col(i) << b.x, b.y, b.z;
  }
  const Eigen::Matrix4d hand_from_tracked = Eigen::umeyama(from, to, true);
  if (!hand_from_tracked.allFinite())
    throw OptionError("inverse kinematics: degenerate palm");
  *scale = std::cbrt(hand_from_tracked.topLeftCorner<3, 3>().determinant());
  JointPositions aligned;
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector4d p =
        hand_from_tracked * Eigen::Vector4d(tracked[j].x, tracked[j].y, tracked[j].z, 1);
    aligned[j] = {p.x(), p.y(), p.z()};
  }
  return aligned;
}

glm::dvec3 Direction(const JointPositions& p, int from, int to) {
  const glm::dvec3 d = p[to] - p[from];
  const double n = glm::length(d);
  return n > 0 ? d / n : glm::dvec3(0);
}

void FillErrors(IkResult* result) {
  double sum = 0;
  result->max_error_m = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double e = glm::length(result->posed_in_hand[j] - result->tracked_in_hand[j]);
    sum += e;
    result->max_error_m = std::max(result->max_error_m, e);
  }
  result->mean_error_m = sum / kNumJoints;
}

}  // namespace

void IkOptions::Check() const {
  if (!(neutral_weight >= 0)) throw OptionError("neutral_weight", "must be >= 0");
  if (max_evaluations_per_finger < 10) throw OptionError("ik: too few evaluations");
}

IkResult SolveFingerAngles(const HandRig& rig, const JointPositions& tracked,
                           const IkOptions& options) {
  options.Check();
  IkResult result;
  result.tracked_in_hand = AlignToRig(rig, tracked, &result.scale);
  HandPose& pose = result.pose;
  for (int f = 0; f < kNumFingers; ++f) {
    const auto chain = ChainOf(Finger(f));
    const auto dofs = DofsOf(Finger(f));
    std::array<glm::dvec3, 3> target;
    for (int k = 0; k < 3; ++k)
      target[k] = Direction(result.tracked_in_hand, chain[k], chain[k + 1]);

    auto cost = [&](const std::vector<double>& x) {
      HandPose trial = pose;
      double neutral = 0;
      for (int k = 0; k < 4; ++k) {
        trial.angles_deg[dofs[k]] = x[k];
        neutral += std::pow(glm::radians(x[k]), 2);
      }
      const JointPositions p = PosedInHand(rig, trial);
      double c = options.neutral_weight * neutral;
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 d = Direction(p, chain[k], chain[k + 1]) - target[k];
        c += glm::dot(d, d);
      }
      return c;
    };
    MinimizeOptions minimize;
    minimize.algorithm = Optimizer::kBobyqa;
    minimize.max_evaluations = options.max_evaluations_per_finger;
    minimize.relative_tolerance = 1e-8;
    for (int k = 0; k < 4; ++k) {
      minimize.lower.push_back(DofLimits(dofs[k]).min_deg);
      minimize.upper.push_back(DofLimits(dofs[k]).max_deg);
    }
    // Bones seen end-on leave local minima: start from a straight, a half
    // and a nearly closed finger and keep the best.
    std::vector<double> x(4, 0.0);
    double best = INFINITY;
    for (double closure : {0.0, 0.5, 0.9}) {
      std::vector<double> start(4, 0.0);
      for (int k = 0; k < 4; ++k)
        if (!IsAbduction(dofs[k])) start[k] = closure * minimize.upper[k];
      const MinimizeSummary summary = Minimize(cost, &start, minimize);
      if (summary.final_cost < best) {
        best = summary.final_cost;
        x = start;
      }
    }
    for (int k = 0; k < 4; ++k) pose.angles_deg[dofs[k]] = x[k];
  }
  result.posed_in_hand = PosedInHand(rig, pose);
  FillErrors(&result);
  return result;
}

IkResult CompareToTracked(const HandRig& rig, const HandPose& pose,
                          const JointPositions& tracked) {
  IkResult result;
  result.pose = pose;
  result.pose.translation_m = glm::dvec3(0);
  result.pose.yaw_deg = result.pose.pitch_deg = result.pose.roll_deg = 0;
  result.tracked_in_hand = AlignToRig(rig, tracked, &result.scale);
  result.posed_in_hand = PosedInHand(rig, result.pose);
  FillErrors(&result);
  return result;
}

}  // namespace sleight
