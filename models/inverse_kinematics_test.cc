#include "models/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "models/kinematics.h"
#include "models/rig_loader.h"
#include "models/tracked_poses.h"
#include "tests/support/test_support.h"

namespace sleight {
namespace {

JointPositions Positions(const HandRig& rig, const HandPose& pose,
                         const HandShape& shape = {}) {
  const PosedSkeleton skeleton = PoseSkeleton(rig, shape, pose);
  JointPositions p;
  for (int j = 0; j < kNumJoints; ++j) p[j] = skeleton.joint_in_world(j);
  return p;
}

TEST(InverseKinematics, RecoversKnownAnglesFromJointPositions) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  std::mt19937 rng(testing::kTestSeed);
  for (int trial = 0; trial < 5; ++trial) {
    HandPose truth;
    for (int d = 0; d < kNumFingerDofs; ++d) {
      const DofLimit& l = DofLimits(d);
      // Away from the limits, where the solution is unique.
      truth.angles_deg[d] = std::uniform_real_distribution<double>(
          IsAbduction(d) ? -8 : 5, IsAbduction(d) ? 8 : 0.7 * l.max_deg)(rng);
    }
    // Tracked in another frame, unit and size: millimetres, turned, 10% larger.
    HandPose placed;
    placed.translation_m = {0.3, -0.1, 0.2};
    placed.yaw_deg = 35;
    placed.roll_deg = -20;
    JointPositions tracked = Positions(rig, truth);
    const glm::dmat4 away = WorldFromHand(placed, 1.1);
    for (glm::dvec3& p : tracked) p = glm::dvec3(away * glm::dvec4(p, 1)) * 1000.0;

    const IkResult ik =
        SolveFingerAngles(rig, tracked, IkOptions{.neutral_weight = 1e-6});
    EXPECT_NEAR(ik.scale, 1 / 1100.0, 1e-6);
    EXPECT_LT(ik.mean_error_m, 0.001) << trial;
    for (int d = 0; d < kNumFingerDofs; ++d)
      EXPECT_NEAR(ik.pose.angles_deg[d], truth.angles_deg[d], 2.0)
          << DofName(d) << " " << trial;
    EXPECT_NO_THROW(ik.pose.Check());
  }
}

TEST(InverseKinematics, StaysWithinTheJointLimits) {
  // Tracked fingers bent backwards beyond any limit: the solution clamps.
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandPose impossible;
  impossible.angle(kIndexMcpFlex) = -80;
  impossible.angle(kMiddlePipFlex) = -60;
  impossible.angle(kThumbCmcAbd) = -60;
  const IkResult ik = SolveFingerAngles(rig, Positions(rig, impossible));
  EXPECT_NO_THROW(ik.pose.Check());
  EXPECT_NEAR(ik.pose.angle(kIndexMcpFlex), DofLimits(kIndexMcpFlex).min_deg, 1.0);
}

TEST(InverseKinematics, CompareToTrackedIsZeroForTheSamePose) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandPose pose;
  pose.angle(kMiddlePipFlex) = 40;
  const IkResult same = CompareToTracked(rig, pose, Positions(rig, pose));
  EXPECT_LT(same.max_error_m, 1e-9);
  HandPose other = pose;
  other.angle(kMiddleMcpFlex) = 60;
  EXPECT_GT(CompareToTracked(rig, other, Positions(rig, pose)).max_error_m, 0.02);
}

TEST(TrackedPoses, HandyRecordingsHaveEveryLetterOnBothHands) {
  const std::string data = testing::SharedDataDir();
  if (data.empty()) {
    if (std::getenv("CI")) FAIL() << "../shared/data is missing under CI";
    GTEST_SKIP() << "../shared/data/poses/handy-poses.json is not here";
  }
  const std::vector<TrackedPose> poses = ReadHandyPoses(data + "/poses/handy-poses.json");
  const HandRig rig = LoadDefaultRig(Side::kRight);
  for (const char* letter : {"a", "b", "l", "y"}) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      const TrackedPose* pose = FindTracked(poses, std::string("asl ") + letter, side);
      ASSERT_NE(pose, nullptr) << letter;
      EXPECT_LT(glm::length(pose->joints[kWrist]), 1e-9);  // relative to the wrist
    }
    // The conversion lands within a couple of centimetres on average: the
    // recorded hand's proportions differ from the rig's.
    const IkResult ik = SolveFingerAngles(
        rig, FindTracked(poses, std::string("asl ") + letter, Side::kRight)->joints);
    EXPECT_LT(ik.mean_error_m, 0.015) << letter;
  }
}

}  // namespace
}  // namespace sleight
