#include "fit/forearm.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "models/basic_poses.h"
#include "models/rig_loader.h"
#include "render/cv_image.h"
#include "render/renderer.h"
#include "tests/support/test_support.h"

namespace sleight {
namespace {

long Count(const Image8& mask) {
  long n = 0;
  for (uint8_t v : mask.pixels) n += v != 0;
  return n;
}

// A rendered hand (the mesh ends at the wrist) and the same hand with a
// forearm drawn on: a band as wide as a wrist, from the wrist down past the
// frame's bottom edge, as a real arm enters a video.
struct HandAndArm {
  Image8 hand, with_arm;
};

HandAndArm RenderHandAndArm(const std::string& pose, double roll_deg) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = BasicPose(pose);
  request.camera = MakeCamera(
      240, 320,
      ViewPlacement{
          .roll_deg = roll_deg, .distance_m = 0.75, .target_in_world = {0, 0.03, 0}});
  request.outputs = kOutputMask;
  HandAndArm out;
  out.hand = renderer.Render(request).mask;
  out.with_arm = out.hand;
  // The wrist is the model's origin; the forearm runs down its -Y axis.
  const glm::dvec2 wrist = request.camera.Project({0, -0.01, 0});
  const glm::dvec2 elbow = request.camera.Project({0, -0.40, 0});
  const glm::dvec2 side = request.camera.Project({0.028, -0.01, 0});
  const int width = int(2 * glm::length(side - wrist));
  cv::line(View(out.with_arm), cv::Point(int(wrist.x), int(wrist.y)),
           cv::Point(int(elbow.x), int(elbow.y)), cv::Scalar(255), width);
  return out;
}

TEST(ForearmCut, CutsADrawnForearmAtTheRenderedWrist) {
  for (const auto& [pose, roll] : {std::pair<std::string, double>{"open", 0},
                                   {"open", 35},
                                   {"fist", -30},
                                   {"relaxed", 20}}) {
    SCOPED_TRACE(pose + " roll " + std::to_string(roll));
    HandAndArm h = RenderHandAndArm(pose, roll);
    const double before = MaskIoU(h.with_arm, h.hand);
    ASSERT_LT(before, 0.85) << "the drawn forearm should be a large part of the region";
    Image8 cut = h.with_arm;
    ASSERT_TRUE(CutForearmOfFrameMask(&cut, kForearmCutRadii));
    EXPECT_GT(MaskIoU(cut, h.hand), 0.9) << "before the cut " << before;
  }
}

TEST(ForearmCut, FingersLeavingTheFrameAreNotCut) {
  HandAndArm h = RenderHandAndArm("open", 0);
  // Move the hand up until its fingertips cross the top edge.
  int top = 0;
  while (top < h.hand.height && Count([&] {
                                  Image8 row(h.hand.width, 1, 1);
                                  std::copy_n(h.hand.row(top), h.hand.width, row.row(0));
                                  return row;
                                }()) == 0)
    ++top;
  Image8 shifted(h.hand.width, h.hand.height, 1);
  const int shift = top + 12;
  for (int y = 0; y + shift < h.hand.height; ++y)
    std::copy_n(h.hand.row(y + shift), h.hand.width, shifted.row(y));
  Image8 cut = shifted;
  EXPECT_FALSE(CutForearmOfFrameMask(&cut, kForearmCutRadii));
  EXPECT_EQ(cut.pixels, shifted.pixels);
}

TEST(ForearmCut, ARegionAwayFromTheBorderIsLeftAlone) {
  HandAndArm h = RenderHandAndArm("open", 0);
  Image8 cut = h.hand;
  EXPECT_FALSE(CutForearmOfFrameMask(&cut, kForearmCutRadii));
  EXPECT_EQ(cut.pixels, h.hand.pixels);
}

}  // namespace
}  // namespace sleight
