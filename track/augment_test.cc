#include "track/augment.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "models/basic_poses.h"
#include "models/rig_loader.h"
#include "render/cv_image.h"
#include "render/renderer.h"
#include "track/features.h"
#include "util/error.h"

namespace sleight {
namespace {

GreyAndMask RenderedHand() {
  static const GreyAndMask hand = [] {
    const HandRig rig = LoadDefaultRig(Side::kRight);
    Renderer renderer(rig);
    RenderRequest request;
    request.pose = BasicPose("open");
    request.camera = MakeCamera(320, 240, ViewPlacement{});
    request.outputs = kOutputGrey | kOutputMask;
    RenderResult r = renderer.Render(request);
    return GreyAndMask{r.grey, r.mask};
  }();
  return hand;
}

long Area(const Image8& mask) {
  long n = 0;
  for (uint8_t m : mask.pixels) n += m != 0;
  return n;
}

TEST(AugmentHand, VariantsAreTheSameHandMovedALittle) {
  const GreyAndMask hand = RenderedHand();
  AugmentOptions options;
  options.variants = 12;
  const std::vector<GreyAndMask> variants = AugmentHand(hand.grey, hand.mask, options);
  ASSERT_EQ(variants.size(), 12u);
  const std::vector<float> original = InvariantFeature(hand.grey, hand.mask);
  double farthest = 0;
  for (const GreyAndMask& v : variants) {
    ASSERT_EQ(v.grey.width, v.mask.width);
    // Squashed by at most 15% and an edge moved by two pixels: the area stays close.
    EXPECT_GT(Area(v.mask), 0.7 * Area(hand.mask));
    EXPECT_LT(Area(v.mask), 1.3 * Area(hand.mask));
    const std::vector<float> f = InvariantFeature(v.grey, v.mask);
    ASSERT_EQ(f.size(), original.size());
    double d = 0;
    for (size_t i = 0; i < f.size(); ++i)
      d += (f[i] - original[i]) * (f[i] - original[i]);
    farthest = std::max(farthest, d);
  }
  // They differ from the photo (else they add nothing) ...
  EXPECT_GT(farthest, 0);
  // ... and are deterministic in the seed, and change with it.
  const std::vector<GreyAndMask> again = AugmentHand(hand.grey, hand.mask, options);
  EXPECT_EQ(again[5].grey.pixels, variants[5].grey.pixels);
  options.seed = 2;
  EXPECT_NE(AugmentHand(hand.grey, hand.mask, options)[5].grey.pixels,
            variants[5].grey.pixels);
  // One variant alone is the same image as among the others.
  options.seed = 1;
  GreyAndMask alone;
  ASSERT_TRUE(AugmentVariant(hand.grey, hand.mask, options, 5, &alone));
  EXPECT_EQ(alone.grey.pixels, variants[5].grey.pixels);
  EXPECT_EQ(alone.mask.pixels, variants[5].mask.pixels);
}

TEST(AugmentHand, NoChangeAskedForGivesThePhotoBack) {
  const GreyAndMask hand = RenderedHand();
  AugmentOptions none;
  none.variants = 1;
  none.roll_deg = none.squash = none.gain = none.gamma = none.blur_sigma_max =
      none.noise_sigma_max = 0;
  none.mask_edge_px = 0;
  const std::vector<GreyAndMask> v = AugmentHand(hand.grey, hand.mask, none);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(double(Area(v[0].mask)), double(Area(hand.mask)), 0.01 * Area(hand.mask));
}

// A shadow hole in the rendered hand's mask (a disc in its palm): variants
// with fill_holes 1 have none, with 0 all keep it, and a half fills some.
TEST(AugmentHand, FillHolesClosesEnclosedHolesInTheAskedFraction) {
  GreyAndMask hand = RenderedHand();
  const cv::Moments m = cv::moments(View(hand.mask), /*binaryImage=*/true);
  cv::Mat mask = View(hand.mask).clone();
  const long before = cv::countNonZero(mask);
  cv::circle(mask, {int(m.m10 / m.m00), int(m.m01 / m.m00)}, 6, 0, cv::FILLED);
  const long hole = before - cv::countNonZero(mask);
  ASSERT_GT(hole, 60);
  hand.mask = ToImage(mask);
  auto filled = [&](double fraction) {
    AugmentOptions o;
    o.variants = 20;
    o.mask_edge_px = 0;
    o.fill_holes = fraction;
    int n = 0;
    for (const GreyAndMask& v : AugmentHand(hand.grey, hand.mask, o)) {
      std::vector<std::vector<cv::Point>> outlines;
      std::vector<cv::Vec4i> tree;
      cv::findContours(View(v.mask).clone(), outlines, tree, cv::RETR_CCOMP,
                       cv::CHAIN_APPROX_SIMPLE);
      bool has_hole = false;
      for (const cv::Vec4i& t : tree) has_hole |= t[3] >= 0;  // a contour inside another
      n += !has_hole;
    }
    return n;
  };
  EXPECT_EQ(filled(0), 0);
  EXPECT_EQ(filled(1), 20);
  const int half = filled(0.5);
  EXPECT_GT(half, 3);
  EXPECT_LT(half, 17);
}

TEST(AugmentHand, AnEmptyMaskHasNoVariantsAndBadOptionsAreNamed) {
  const GreyAndMask hand = RenderedHand();
  EXPECT_TRUE(
      AugmentHand(hand.grey, Image8(hand.mask.width, hand.mask.height, 1)).empty());
  AugmentOptions bad;
  bad.squash = 0.95;
  try {
    AugmentHand(hand.grey, hand.mask, bad);
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("squash"), std::string::npos);
  }
  bad = AugmentOptions{};
  bad.fill_holes = 1.5;
  EXPECT_THROW(AugmentHand(hand.grey, hand.mask, bad), OptionError);
}

}  // namespace
}  // namespace sleight
