#include "models/collision.h"

#include <gtest/gtest.h>

#include "models/pose_library.h"
#include "models/rig_loader.h"

namespace sleight {
namespace {

TEST(SegmentDistance, KnownCases) {
  const glm::dvec3 o(0.0);
  // Crossing segments at right angles, one unit apart in z.
  EXPECT_NEAR(SegmentDistance({-1, 0, 0}, {1, 0, 0}, {0, -1, 1}, {0, 1, 1}), 1.0, 1e-12);
  // Parallel, offset.
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 2, 0}), 2.0, 1e-12);
  // End to end along a line.
  double s = 0, t = 0;
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {5, 0, 0}, &s, &t), 2.0,
              1e-12);
  EXPECT_EQ(s, 1.0);
  EXPECT_EQ(t, 0.0);
  // Skew segments whose closest point lies beyond q's end (the t > 1 clamp).
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {4, 0, 0}, {1, 1, 0}, {3, 3, 0}, &s, &t), 1.0,
              1e-12);
  EXPECT_NEAR(s, 0.25, 1e-12);
  EXPECT_EQ(t, 0.0);
  EXPECT_NEAR(SegmentDistance({0, 0, 0}, {4, 0, 0}, {-3, 3, 0}, {1, 1, 1}, &s, &t),
              std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s, 0.25, 1e-12);
  EXPECT_EQ(t, 1.0);
  // Degenerate: points.
  EXPECT_NEAR(SegmentDistance(o, o, {0, 3, 4}, {0, 3, 4}), 5.0, 1e-12);
}

class CollisionTest : public ::testing::Test {
 protected:
  CollisionTest() : rig_(LoadDefaultRig(Side::kRight)), checker_(rig_) {}
  HandRig rig_;
  CollisionChecker checker_;
};

TEST_F(CollisionTest, CapsulesFitTheFingers) {
  const std::vector<Capsule> capsules = checker_.Capsules({});
  EXPECT_EQ(capsules.size(), 14u);
  for (const Capsule& c : capsules) {
    EXPECT_GT(c.radius_m, 0.005) << JointName(c.joint);  // finger radii are 5-11 mm
    EXPECT_LT(c.radius_m, 0.012) << JointName(c.joint);
  }
  // A thicker, larger hand has fatter capsules.
  HandShape big;
  big.thickness = 1.2;
  big.scale = 1.1;
  const CollisionChecker fat(rig_, big);
  EXPECT_NEAR(fat.Capsules({})[0].radius_m, 1.32 * capsules[0].radius_m, 1e-9);
}

TEST_F(CollisionTest, TheOpenHandTouchesNothing) {
  EXPECT_FALSE(checker_.Collides({}));
  EXPECT_FALSE(checker_.Collides(PoseLibrary::Builtin().Get("5").pose));
}

// s's fist with its straight thumb swung across, through the curled index.
HandPose ThumbThroughTheIndex() {
  HandPose pose = PoseLibrary::Builtin().Get("s").pose;
  pose.thumb_cmc_flex() = 32;
  pose.thumb_cmc_abd() = 0;
  pose.thumb_mcp_flex() = 0;
  pose.thumb_ip_flex() = 0;
  return pose;
}

TEST_F(CollisionTest, FingersDrivenThroughEachOtherAreDeep) {
  HandPose through;  // index and middle swung into each other
  through.angle(kIndexMcpAbd) = -15;
  through.angle(kMiddleMcpAbd) = 15;
  EXPECT_TRUE(checker_.Collides(through));
  const Penetration p = checker_.Deepest(through);
  EXPECT_EQ(FingerOfJoint(p.joint_a), Finger::kIndex);
  EXPECT_EQ(FingerOfJoint(p.joint_b), Finger::kMiddle);
  // A fist whose straight thumb is swung across, through the curled index.
  const HandPose thumb_in = ThumbThroughTheIndex();
  EXPECT_TRUE(checker_.Collides(thumb_in));
  EXPECT_EQ(FingerOfJoint(checker_.Deepest(thumb_in).joint_a), Finger::kThumb);
}

TEST_F(CollisionTest, AThumbDeepInAFingerIsMovedOutAsLittleAsItTakes) {
  const HandPose thumb_in = ThumbThroughTheIndex();
  ASSERT_TRUE(checker_.Collides(thumb_in));
  double moved_deg = 0;
  const HandPose out = ThumbOutOfDeepCollision(checker_, thumb_in, &moved_deg);
  EXPECT_FALSE(checker_.Collides(out));
  EXPECT_NO_THROW(out.Check());  // within the joint limits
  EXPECT_GT(moved_deg, 0);
  EXPECT_LT(moved_deg, 30);  // out of the finger, not off to the thumb's limits
  for (int d = kIndexMcpFlex; d < kNumFingerDofs; ++d)
    EXPECT_EQ(out.angles_deg[d], thumb_in.angles_deg[d]) << d;  // the fingers stay
  // Still in contact: as little as it takes, not clear of the hand.
  EXPECT_GT(checker_.Deepest(out).depth_m, 0);
  // A pose free already comes back as it was.
  const HandPose s = PoseLibrary::Builtin().Get("s").pose;
  EXPECT_EQ(ThumbOutOfDeepCollision(checker_, s, &moved_deg).angles_deg, s.angles_deg);
  EXPECT_EQ(moved_deg, 0);
}

TEST_F(CollisionTest, EveryLibraryPoseAndFormIsFreeOfDeepCollisions) {
  for (const LibraryPose& entry : PoseLibrary::Builtin().entries()) {
    const Penetration p = checker_.Deepest(entry.pose);
    EXPECT_FALSE(checker_.IsDeep(p))
        << entry.name << ": " << JointName(p.joint_a) << " into " << JointName(p.joint_b)
        << " by " << 1000 * p.depth_m << " mm";
  }
  for (const LibraryPose& form : PoseLibrary::BuiltinForms().entries())
    EXPECT_FALSE(checker_.IsDeep(checker_.Deepest(form.pose))) << form.name;
  // Contact is allowed: the thumb tip meets the index tip in o and f.
  for (const char* name : {"o", "f"})
    EXPECT_GT(checker_.Deepest(PoseLibrary::Builtin().Get(name).pose).depth_m, 0) << name;
}

}  // namespace
}  // namespace sleight
