#include "models/joints.h"

#include <gtest/gtest.h>

#include <set>

namespace sleight {
namespace {

TEST(Joints, NamesRoundTripAndParentsComeFirst) {
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(JointByName(JointName(j)), j);
    EXPECT_LT(JointParent(j), j);
    if (JointChild(j) >= 0 && j != kWrist) {
      EXPECT_EQ(JointParent(JointChild(j)), j);
    }
  }
  EXPECT_EQ(JointByName("elbow"), -1);
  EXPECT_EQ(JointParent(kWrist), -1);
  EXPECT_EQ(JointParent(kThumbMetacarpal), kWrist);
  EXPECT_EQ(JointParent(kPinkyMetacarpal), kWrist);
  EXPECT_EQ(JointParent(kRingTip), kRingDistal);
}

TEST(Joints, PartsCoverPalmAndEveryPhalanx) {
  std::set<int> parts;
  for (int j = 0; j < kNumJoints; ++j) parts.insert(PartOfJoint(j));
  EXPECT_EQ(parts.size(), size_t(kNumParts - 1));  // all but the background
  EXPECT_EQ(*parts.begin(), 1);
  EXPECT_EQ(PartOfJoint(kIndexMetacarpal), 1);
  EXPECT_EQ(PartOfJoint(kIndexTip), PartOfJoint(kIndexDistal));
  EXPECT_STREQ(PartName(PartOfJoint(kMiddleIntermediate)), "middle-intermediate");
}

TEST(Joints, DofsMapToTheirJoints) {
  EXPECT_EQ(JointOfDof(kThumbCmcFlex), kThumbMetacarpal);
  EXPECT_EQ(JointOfDof(kThumbIpFlex), kThumbDistal);
  EXPECT_EQ(JointOfDof(kIndexMcpFlex), kIndexProximal);
  EXPECT_EQ(JointOfDof(kIndexMcpAbd), kIndexProximal);
  EXPECT_EQ(JointOfDof(kRingPipFlex), kRingIntermediate);
  EXPECT_EQ(JointOfDof(kPinkyDipFlex), kPinkyDistal);
  int abductions = 0;
  for (int d = 0; d < kNumFingerDofs; ++d) {
    EXPECT_EQ(DofByName(DofName(d)), d);
    abductions += IsAbduction(d);
    const DofLimit& limit = DofLimits(d);
    EXPECT_LT(limit.min_deg, 0);  // neutral is inside every range
    EXPECT_GT(limit.max_deg, 0);
  }
  EXPECT_EQ(abductions, 5);
  EXPECT_EQ(FingerOfDof(kMiddlePipFlex), Finger::kMiddle);
}

}  // namespace
}  // namespace sleight
