#include "models/kinematics.h"

#include <gtest/gtest.h>

#include "models/rig_loader.h"

namespace sleight {
namespace {

class KinematicsTest : public ::testing::TestWithParam<Side> {
 protected:
  void SetUp() override { rig_ = LoadDefaultRig(GetParam()); }
  glm::dvec3 Joint(const HandPose& pose, int joint, const HandShape& shape = {}) const {
    return PoseSkeleton(rig_, shape, pose).joint_in_world(joint);
  }
  // +X of the hand frame is the thumb side for a right hand.
  double ThumbSide() const { return GetParam() == Side::kRight ? 1.0 : -1.0; }
  HandRig rig_;
};

double AngleDeg(const glm::dvec3& a, const glm::dvec3& b) {
  return glm::degrees(
      std::acos(glm::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)));
}

TEST_P(KinematicsTest, RestSkeletonIsTheRigsInTheHandFrame) {
  const PosedSkeleton skeleton = PoseSkeleton(rig_, {}, {});
  const glm::dmat4 hand_from_model = glm::inverse(rig_.model_from_hand);
  for (int j = 0; j < kNumJoints; ++j) {
    const glm::dvec3 expected(hand_from_model * glm::dvec4(rig_.joint_in_model[j], 1));
    EXPECT_LT(glm::length(skeleton.joint_in_world(j) - expected), 1e-9);
  }
  EXPECT_LT(glm::length(skeleton.joint_in_world(kWrist)), 1e-12);
  // Fingers point up (+Y); the palm faces +Z.
  EXPECT_GT(skeleton.joint_in_world(kMiddleTip).y, 0.15);
  EXPECT_GT(ThumbSide() * skeleton.joint_in_world(kThumbTip).x, 0.03);
}

TEST_P(KinematicsTest, BendingTheMcpSwingsTheFingerTowardThePalmByTheAngle) {
  HandPose bent;
  bent.angle(kIndexMcpFlex) = 90;
  const glm::dvec3 mcp = Joint({}, kIndexProximal);
  const glm::dvec3 tip_rest = Joint({}, kIndexTip), tip_bent = Joint(bent, kIndexTip);
  EXPECT_LT(glm::length(Joint(bent, kIndexProximal) - mcp), 1e-12);  // the pivot stays
  EXPECT_NEAR(glm::length(tip_bent - mcp), glm::length(tip_rest - mcp), 1e-9);  // rigid
  // The next joint lies on the bone, perpendicular to the flexion axis: it
  // turns by exactly the angle; the tip, a little off the bone's line, nearly.
  const glm::dvec3 pip_rest = Joint({}, kIndexIntermediate);
  const glm::dvec3 pip_bent = Joint(bent, kIndexIntermediate);
  EXPECT_NEAR(AngleDeg(pip_rest - mcp, pip_bent - mcp), 90.0, 1e-6);
  EXPECT_NEAR(AngleDeg(tip_rest - mcp, tip_bent - mcp), 90.0, 0.5);
  EXPECT_GT(tip_bent.z - mcp.z,
            0.8 * glm::length(tip_rest - mcp));  // toward the palm (+Z)
  // Other fingers do not move.
  EXPECT_LT(glm::length(Joint(bent, kMiddleTip) - Joint({}, kMiddleTip)), 1e-12);
}

TEST_P(KinematicsTest, PipAndDipBendOnlyWhatLiesBeyondThem) {
  HandPose bent;
  bent.angle(kRingPipFlex) = 60;
  bent.angle(kRingDipFlex) = 30;
  EXPECT_LT(glm::length(Joint(bent, kRingIntermediate) - Joint({}, kRingIntermediate)),
            1e-12);
  const glm::dvec3 pip = Joint({}, kRingIntermediate);
  const glm::dvec3 dip_rest = Joint({}, kRingDistal), dip_bent = Joint(bent, kRingDistal);
  EXPECT_NEAR(AngleDeg(dip_rest - pip, dip_bent - pip), 60.0, 1e-6);
  EXPECT_GT(dip_bent.z, dip_rest.z);
}

TEST_P(KinematicsTest, AbductionSpreadsAwayFromTheMiddleFinger) {
  HandPose spread;
  spread.angle(kIndexMcpAbd) = 15;
  spread.angle(kPinkyMcpAbd) = 15;
  const double thumb_side = ThumbSide();
  EXPECT_GT(thumb_side * (Joint(spread, kIndexTip).x - Joint({}, kIndexTip).x), 0.01);
  EXPECT_LT(thumb_side * (Joint(spread, kPinkyTip).x - Joint({}, kPinkyTip).x), -0.01);
  HandPose middle;
  middle.angle(kMiddleMcpAbd) = 10;
  EXPECT_GT(thumb_side * (Joint(middle, kMiddleTip).x - Joint({}, kMiddleTip).x), 0.005);
}

TEST_P(KinematicsTest, ThumbMotions) {
  HandPose across;
  across.angle(kThumbCmcFlex) = 40;
  EXPECT_LT(ThumbSide() * (Joint(across, kThumbTip).x - Joint({}, kThumbTip).x), -0.02);
  HandPose palmar;
  palmar.angle(kThumbCmcAbd) = 40;
  EXPECT_GT(Joint(palmar, kThumbTip).z - Joint({}, kThumbTip).z,
            0.02);  // out of the palm
  HandPose curled;
  curled.angle(kThumbIpFlex) = 60;
  const glm::dvec3 ip = Joint({}, kThumbDistal);
  EXPECT_NEAR(AngleDeg(Joint({}, kThumbTip) - ip, Joint(curled, kThumbTip) - ip), 60.0,
              1e-6);
}

TEST_P(KinematicsTest, WristPoseMovesTheWholeHand) {
  HandPose moved;
  moved.translation_m = {0.1, -0.2, 0.3};
  EXPECT_LT(glm::length(Joint(moved, kWrist) - moved.translation_m), 1e-12);
  HandPose rolled;
  rolled.roll_deg = 90;  // in-plane: fingers from +Y to -X
  EXPECT_LT(Joint(rolled, kMiddleTip).x, -0.15);
  HandPose yawed;
  yawed.yaw_deg = 90;  // about the long axis: the palm from +Z to +X
  const glm::dvec3 d = Joint(yawed, kMiddleTip);
  EXPECT_GT(d.y, 0.15);
  EXPECT_NEAR(glm::length(d), glm::length(Joint({}, kMiddleTip)), 1e-9);
}

TEST_P(KinematicsTest, ShapeScalesBonesConsistently) {
  HandShape longer;
  longer.finger_length[int(Finger::kIndex)] = 1.2;
  const double rest = glm::length(Joint({}, kIndexTip) - Joint({}, kIndexProximal));
  EXPECT_NEAR(
      glm::length(Joint({}, kIndexTip, longer) - Joint({}, kIndexProximal, longer)),
      1.2 * rest, 1e-3 * rest);
  EXPECT_LT(glm::length(Joint({}, kIndexProximal, longer) - Joint({}, kIndexProximal)),
            1e-12);

  HandShape wide;
  wide.palm_width = 1.25;
  const double knuckles = Joint({}, kIndexProximal).x - Joint({}, kPinkyProximal).x;
  EXPECT_NEAR(Joint({}, kIndexProximal, wide).x - Joint({}, kPinkyProximal, wide).x,
              1.25 * knuckles, 1e-9);

  HandShape big;
  big.scale = 1.1;
  EXPECT_NEAR(glm::length(Joint({}, kMiddleTip, big)),
              1.1 * glm::length(Joint({}, kMiddleTip)), 1e-9);
}

TEST_P(KinematicsTest, RestSkinningMatricesAreTheHandFrame) {
  const PosedSkeleton skeleton = PoseSkeleton(rig_, {}, {});
  const glm::mat4 expected(glm::inverse(rig_.model_from_hand));
  for (int j = 0; j < kNumJoints; ++j)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        EXPECT_NEAR(skeleton.world_from_bind[j][c][r], expected[c][r], 1e-5);
}

INSTANTIATE_TEST_SUITE_P(BothHands, KinematicsTest,
                         ::testing::Values(Side::kLeft, Side::kRight),
                         [](const auto& info) {
                           return std::string(SideName(info.param));
                         });

}  // namespace
}  // namespace sleight
