#include "models/hand_pose.h"

#include <gtest/gtest.h>

#include <random>

#include "models/hand_shape.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {

std::string WriteText(const std::string& text) {
  const std::string path = testing::TempDir("pose") + "/p.json";
  WriteFileAtomically(path, text);
  return path;
}

using testing::ErrorOf;

TEST(HandPose, JsonRoundTrip) {
  std::mt19937 rng(testing::kTestSeed);
  for (int trial = 0; trial < 20; ++trial) {
    HandPose pose;
    for (int d = 0; d < kNumFingerDofs; ++d) {
      const DofLimit& l = DofLimits(d);
      pose.angles_deg[d] =
          std::uniform_real_distribution<double>(l.min_deg, l.max_deg)(rng);
    }
    pose.translation_m = {0.1 * trial, -0.2, 0.5};
    pose.yaw_deg = 3.5 * trial;
    pose.pitch_deg = -10;
    pose.roll_deg = 7.25;
    const std::string path = testing::TempDir("pose") + "/rt.json";
    WritePose(path, pose);
    EXPECT_EQ(ReadPose(path), pose);
  }
}

TEST(HandPose, VectorRoundTrip) {
  HandPose pose;
  pose.angle(kRingPipFlex) = 42;
  pose.translation_m.y = 0.3;
  pose.roll_deg = 11;
  const auto v = pose.ToVector();
  EXPECT_EQ(v[1], 0.3);
  EXPECT_EQ(v[5], 11);
  EXPECT_EQ(v[6 + kRingPipFlex], 42);
  EXPECT_EQ(HandPose::FromVector(v), pose);
  EXPECT_STREQ(HandPose::ParamName(6 + kRingPipFlex), "ring_pip_flex");
}

TEST(HandPose, NamedAccessorsReachTheirDofs) {
  HandPose pose;
  pose.pip_flex(Finger::kRing) = 12;
  pose.mcp_abd(Finger::kIndex) = 7;
  pose.thumb_ip_flex() = 33;
  EXPECT_EQ(pose.angle(kRingPipFlex), 12);
  EXPECT_EQ(pose.angle(kIndexMcpAbd), 7);
  EXPECT_EQ(pose.angle(kThumbIpFlex), 33);
}

TEST(HandPose, MissingAnglesAreZero) {
  const HandPose pose = ReadPose(WriteText(
      R"({"format": "sleight-pose", "version": 1, "angles_deg": {"index_mcp_flex": 30}})"));
  EXPECT_EQ(pose.angle(kIndexMcpFlex), 30);
  EXPECT_EQ(pose.angle(kMiddleMcpFlex), 0);
  EXPECT_EQ(pose.translation_m, glm::dvec3(0));
}

TEST(HandPose, UnknownJointNamesTheKey) {
  const std::string path = WriteText(
      R"({"format": "sleight-pose", "version": 1, "angles_deg": {"index_knuckle": 30}})");
  const std::string error = ErrorOf([&] { ReadPose(path); });
  EXPECT_NE(error.find(path), std::string::npos);
  EXPECT_NE(error.find("angles_deg.index_knuckle"), std::string::npos) << error;
}

TEST(HandPose, OutOfRangeAngleNamesTheKeyAndLimits) {
  const std::string error = ErrorOf([&] {
    ReadPose(WriteText(
        R"({"format": "sleight-pose", "version": 1, "angles_deg": {"index_pip_flex": 170}})"));
  });
  EXPECT_NE(error.find("angles_deg.index_pip_flex"), std::string::npos) << error;
  EXPECT_NE(error.find("outside"), std::string::npos) << error;
}

TEST(HandPose, AbsurdWristValuesAreRejected) {
  EXPECT_NE(ErrorOf([&] {
              ReadPose(WriteText(R"({"format": "sleight-pose", "version": 1,
                                    "wrist": {"translation_m": [0, 1e9, 0]}})"));
            }).find("wrist.translation_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ReadPose(WriteText(R"({"format": "sleight-pose", "version": 1,
                                    "wrist": {"yaw_deg": "left"}})"));
            }).find("wrist.yaw_deg"),
            std::string::npos);
}

TEST(HandPose, WrongFormatOrVersionOrSyntax) {
  EXPECT_NE(ErrorOf([&] {
              ReadPose(WriteText(R"({"format": "sleight-shape", "version": 1})"));
            }).find("sleight-pose"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ReadPose(WriteText(R"({"format": "sleight-pose", "version": 2})"));
            }).find("version 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ReadPose(WriteText("{\"format\": \"sleight-pose\",\n"));
            }).find("line"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadPose(WriteText("[1, 2]")); }).find("object"),
            std::string::npos);
}

TEST(HandPose, ClampAndCheck) {
  HandPose pose;
  pose.angle(kIndexMcpFlex) = 150;
  pose.angle(kPinkyMcpAbd) = -80;
  EXPECT_THROW(pose.Check(), OptionError);
  EXPECT_NE(ErrorOf([&] { pose.Check(); }).find("index_mcp_flex"), std::string::npos);
  pose.Clamp();
  EXPECT_EQ(pose.angle(kIndexMcpFlex), DofLimits(kIndexMcpFlex).max_deg);
  EXPECT_EQ(pose.angle(kPinkyMcpAbd), DofLimits(kPinkyMcpAbd).min_deg);
  EXPECT_NO_THROW(pose.Check());
  HandPose low;
  low.angle(kPinkyMcpAbd) = -80;  // only the lower bound is broken
  EXPECT_NE(ErrorOf([&] { low.Check(); }).find("pinky_mcp_abd"), std::string::npos);
  pose.yaw_deg = std::nan("");
  EXPECT_THROW(pose.Check(), OptionError);
  HandPose far;
  far.translation_m.x = 1e6;
  EXPECT_THROW(far.Check(), OptionError);
}

TEST(HandShape, JsonRoundTripAndErrors) {
  HandShape shape;
  shape.scale = 1.1;
  shape.palm_width = 0.9;
  shape.palm_length = 1.05;
  shape.thickness = 0.95;
  for (int f = 0; f < kNumFingers; ++f) shape.finger_length[f] = 0.8 + 0.1 * f;
  const std::string path = testing::TempDir("shape") + "/s.json";
  WriteShape(path, shape);
  EXPECT_EQ(ReadShape(path), shape);

  const std::string bad =
      WriteText(R"({"format": "sleight-shape", "version": 1, "scale": 0})");
  EXPECT_NE(ErrorOf([&] { ReadShape(bad); }).find("key 'scale'"), std::string::npos);
  const std::string finger = WriteText(
      R"({"format": "sleight-shape", "version": 1, "finger_length": {"toe": 1}})");
  EXPECT_NE(ErrorOf([&] { ReadShape(finger); }).find("finger_length.toe"),
            std::string::npos);
  HandShape absurd;
  absurd.thickness = 7;
  EXPECT_NE(ErrorOf([&] { absurd.Check(); }).find("thickness"), std::string::npos);
}

}  // namespace
}  // namespace sleight
