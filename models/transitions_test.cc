#include "models/transitions.h"

#include <gtest/gtest.h>

#include "models/rig_loader.h"
#include "util/error.h"

namespace sleight {
namespace {

class TransitionsTest : public ::testing::Test {
 protected:
  TransitionsTest()
      : rig_(LoadDefaultRig(Side::kRight)),
        checker_(rig_),
        library_(PoseLibrary::Builtin()) {}
  unsigned Violations(const std::string& name) const {
    return NaturalOrderViolations(checker_, library_.Get(name).pose);
  }
  HandRig rig_;
  CollisionChecker checker_;
  PoseLibrary library_;
};

TEST_F(TransitionsTest, NaturalOrderFromGeometry) {
  EXPECT_TRUE(Violations("t") & kThumbUnderFinger);
  EXPECT_TRUE(Violations("r") & kFingersCrossed);
  for (const char* name : {"5", "b", "l", "y", "s", "a", "c", "v"})
    EXPECT_EQ(Violations(name), 0u) << name;
  std::string detail;
  NaturalOrderViolations(checker_, library_.Get("r").pose, &detail);
  EXPECT_NE(detail.find("crossed index/middle"), std::string::npos) << detail;
}

TEST_F(TransitionsTest, TheOrderDoesNotDependOnTheWrist) {
  HandPose turned = library_.Get("t").pose;
  turned.roll_deg = 120;
  turned.yaw_deg = -40;
  EXPECT_EQ(NaturalOrderViolations(checker_, turned), Violations("t"));
}

TEST_F(TransitionsTest, EveryUnnaturalLetterHasADisengagement) {
  for (const std::string& letter : StaticLetters()) {
    const LibraryPose& entry = library_.Get(letter);
    if (!Violations(letter)) continue;
    ASSERT_FALSE(entry.disengagement.empty()) << letter;
    EXPECT_EQ(library_.Get(entry.disengagement).kind, PoseKind::kDisengagement);
    EXPECT_EQ(NaturalOrderViolations(checker_, library_.Get(entry.disengagement).pose) &
                  kThumbUnderFinger,
              0u)
        << entry.disengagement << " still has the thumb under a finger";
  }
}

TEST_F(TransitionsTest, InterpolateHitsTheEnds) {
  const HandPose& a = library_.Get("a").pose;
  const HandPose& g = library_.Get("g").pose;
  EXPECT_EQ(Interpolate(a, g, 0), a);
  EXPECT_EQ(Interpolate(a, g, 1), g);
  EXPECT_NEAR(Interpolate(a, g, 0.5).roll_deg, 0.5 * (a.roll_deg + g.roll_deg), 1e-12);
}

TEST_F(TransitionsTest, StraightTToOCollidesAndThePlanDoesNot) {
  // The paper's figure 3.
  EXPECT_GE(FirstCollision(checker_, library_.Get("t").pose, library_.Get("o").pose), 0);
  const TransitionPlan plan = PlanTransition(library_, checker_, "t", "o");
  EXPECT_TRUE(plan.collision_free);
  ASSERT_GE(plan.key_names.size(), 3u);
  EXPECT_EQ(plan.key_names.front(), "t");
  EXPECT_EQ(plan.key_names[1], "t-out");
  EXPECT_EQ(plan.key_names.back(), "o");
}

TEST_F(TransitionsTest, AnUnnaturalLetterIsEnteredThroughItsDisengagement) {
  const TransitionPlan plan = PlanTransition(library_, checker_, "b", "t");
  ASSERT_GE(plan.key_names.size(), 3u);
  EXPECT_EQ(plan.key_names[plan.key_names.size() - 2], "t-out");
  const TransitionPlan r_to_t = PlanTransition(library_, checker_, "r", "t");
  EXPECT_EQ(r_to_t.key_names[1], "r-out");
  EXPECT_EQ(r_to_t.key_names[r_to_t.key_names.size() - 2], "t-out");
}

TEST_F(TransitionsTest, WristAnglesTurnTheShorterWay) {
  HandPose a, b;
  a.roll_deg = 170;
  b.roll_deg = -170;
  EXPECT_NEAR(std::remainder(Interpolate(a, b, 0.5).roll_deg, 360.0), 180.0, 1e-9);
}

TEST_F(TransitionsTest, PlannedPathsBetweenEveryPairOfLettersAreCollisionFree) {
  int straight_collisions = 0;
  for (const std::string& from : StaticLetters()) {
    for (const std::string& to : StaticLetters()) {
      if (from == to) continue;
      straight_collisions +=
          FirstCollision(checker_, library_.Get(from).pose, library_.Get(to).pose) >= 0;
      const TransitionPlan plan = PlanTransition(library_, checker_, from, to);
      ASSERT_TRUE(plan.collision_free) << from << " -> " << to;
      ASSERT_EQ(plan.keys.size(), plan.key_names.size());
      // Check every step independently of the planner's own bookkeeping,
      // at a finer spacing than it used.
      for (size_t k = 0; k + 1 < plan.keys.size(); ++k)
        ASSERT_LT(FirstCollision(checker_, plan.keys[k], plan.keys[k + 1], 48), 0)
            << from << " -> " << to << " between " << plan.key_names[k] << " and "
            << plan.key_names[k + 1];
    }
  }
  EXPECT_GT(straight_collisions,
            20);  // without the planner many transitions would collide
}

TEST_F(TransitionsTest, UnknownNamesAreErrors) {
  EXPECT_THROW(PlanTransition(library_, checker_, "t", "zz"), OptionError);
}

}  // namespace
}  // namespace sleight
