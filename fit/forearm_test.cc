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

HandAndArm RenderHandAndArm(const std::string& pose, double roll_deg,
                            double elbow_to_wrist_width = 1) {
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
  const double width = 2 * glm::length(side - wrist);
  if (elbow_to_wrist_width == 1) {
    cv::line(View(out.with_arm), cv::Point(int(wrist.x), int(wrist.y)),
             cv::Point(int(elbow.x), int(elbow.y)), cv::Scalar(255), int(width));
    return out;
  }
  // A forearm widening toward the elbow, as one nearer the camera than the
  // hand is drawn.
  const glm::dvec2 along = glm::normalize(elbow - wrist);
  const glm::dvec2 across(-along.y, along.x);
  const glm::dvec2 w = 0.5 * width * across, e = elbow_to_wrist_width * w;
  const std::vector<cv::Point> arm{cv::Point(int(wrist.x + w.x), int(wrist.y + w.y)),
                                   cv::Point(int(elbow.x + e.x), int(elbow.y + e.y)),
                                   cv::Point(int(elbow.x - e.x), int(elbow.y - e.y)),
                                   cv::Point(int(wrist.x - w.x), int(wrist.y - w.y))};
  cv::fillConvexPoly(View(out.with_arm), arm, cv::Scalar(255));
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

// A real forearm's skin is not one piece where it leaves the frame: its
// shadowed, hairy middle falls outside the skin colours (palm-to-thumbs-up,
// frames 21-28: two runs of 20-31 pixels with 30-50 between them, each
// narrower than a wrist, so the arm passed for fingers leaving the frame and
// stayed whole). The two runs are one crossing, and the arm is cut.
TEST(ForearmCut, AForearmSplitByItsShadowIsStillCut) {
  for (const auto& [pose, roll] :
       {std::pair<std::string, double>{"open", 0}, {"open", 15}, {"fist", -15}}) {
    SCOPED_TRACE(pose + " roll " + std::to_string(roll));
    HandAndArm h = RenderHandAndArm(pose, roll, 1.6);
    Image8 whole = h.with_arm;
    ASSERT_TRUE(CutForearmOfFrameMask(&whole, kForearmCutRadii));
    // A dark band down the arm's middle, a third of its width where it
    // leaves the frame, from half way along it out past the frame's edge.
    int left = -1, right = -1;
    const int bottom = h.with_arm.height - 1;
    for (int x = 0; x < h.with_arm.width; ++x)
      if (h.with_arm.at(x, bottom)) {
        if (left < 0) left = x;
        right = x;
      }
    ASSERT_GE(left, 0) << "the arm should leave the frame at its bottom";
    cv::Mat arm_only;
    cv::subtract(View(h.with_arm), View(h.hand), arm_only);
    const cv::Moments m = cv::moments(arm_only, true);
    const cv::Point middle(int(m.m10 / m.m00), int(m.m01 / m.m00));
    Image8 split = h.with_arm;
    cv::line(View(split), middle, cv::Point((left + right) / 2, bottom + 20),
             cv::Scalar(0), std::max(3, (right - left + 1) / 3));
    int runs = 0;
    for (int x = 0; x < split.width; ++x)
      runs += split.at(x, bottom) && (x == 0 || !split.at(x - 1, bottom));
    ASSERT_EQ(runs, 2) << "the band should split the arm where it leaves the frame";
    ASSERT_TRUE(CutForearmOfFrameMask(&split, kForearmCutRadii));
    EXPECT_GT(MaskIoU(split, h.hand), 0.85);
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
  // Just the tips, then the fingers to about their middles, where four
  // runs of like widths cross the edge side by side.
  for (int depth : {12, 30, 45}) {
    SCOPED_TRACE("fingers " + std::to_string(depth) + " px across the edge");
    Image8 shifted(h.hand.width, h.hand.height, 1);
    const int shift = top + depth;
    for (int y = 0; y + shift < h.hand.height; ++y)
      std::copy_n(h.hand.row(y + shift), h.hand.width, shifted.row(y));
    Image8 cut = shifted;
    EXPECT_FALSE(CutForearmOfFrameMask(&cut, kForearmCutRadii));
    EXPECT_EQ(cut.pixels, shifted.pixels);
  }
}

// The walk along the border starts at the top left corner: an arm leaving
// across that corner, its shadow over the corner pixel, is one crossing
// too (the last run of the walk and the first).
TEST(ForearmCut, ACrossingOverTheWalksStartIsOne) {
  Image8 mask(100, 100, 1);
  // Skin along the left edge (rows 4-23) and the top edge (columns 5-26),
  // joined inside; the corner itself is not skin.
  cv::Mat m = View(mask);
  cv::fillConvexPoly(m,
                     std::vector<cv::Point>{{0, 4}, {0, 23}, {40, 40}, {26, 0}, {5, 0}},
                     cv::Scalar(255));
  cv::rectangle(m, cv::Rect(0, 0, 3, 3), cv::Scalar(0), cv::FILLED);
  ASSERT_EQ(mask.at(0, 0), 0);
  double x = 0, y = 0, width = 0;
  ASSERT_TRUE(BorderEntry(m, cv::Rect(0, 0, 100, 100), m.size(), &x, &y, &width));
  EXPECT_NEAR(width, 20 + 22, 2);
  EXPECT_LT(x, 15);
  EXPECT_LT(y, 15);
}

TEST(ForearmCut, ARegionAwayFromTheBorderIsLeftAlone) {
  HandAndArm h = RenderHandAndArm("open", 0);
  Image8 cut = h.hand;
  EXPECT_FALSE(CutForearmOfFrameMask(&cut, kForearmCutRadii));
  EXPECT_EQ(cut.pixels, h.hand.pixels);
}

}  // namespace
}  // namespace sleight
