#include "track/hand_regions.h"

#include <gtest/gtest.h>

#include <random>

#include "fit/skin_segmentation.h"
#include "models/basic_poses.h"
#include "models/rig_loader.h"
#include "render/renderer.h"
#include "tests/support/test_support.h"

namespace sleight {
namespace {

// A photo of a skin-coloured rendered hand over a blue wall and a floor of
// a chrominance near the skin's but darker, as a wooden floor is (outside
// the segmentation's prior, so that the photo's hand is the hand alone).
Image8 HandOverFloor(Image8* hand_mask) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = BasicPose("open");
  request.camera = MakeCamera(240, 320, ViewPlacement{});
  request.outputs = kOutputMask;
  *hand_mask = renderer.Render(request).mask;
  std::mt19937 rng(testing::kTestSeed);
  std::normal_distribution<double> noise(0, 3);
  Image8 rgb(240, 320, 3);
  const uint8_t skin[3] = {205, 160, 140}, wall[3] = {90, 180, 210},
                floor[3] = {
                    114, 93,
                    100};  // Y 100, Cr 138, Cb 128; the skin: Y 170, Cr 153, Cb 111
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const uint8_t* c = hand_mask->at(x, y) ? skin : y < rgb.height / 2 ? wall : floor;
      for (int k = 0; k < 3; ++k)
        rgb.at(x, y, k) = uint8_t(std::clamp(c[k] + noise(rng), 0.0, 255.0));
    }
  return rgb;
}

TEST(HandRegions, TheProfilePhotosBackgroundIsRemembered) {
  Image8 hand;
  const Segmentation s = SegmentSkin(HandOverFloor(&hand));
  ASSERT_FALSE(s.skin.background.fraction.empty());
  EXPECT_TRUE(s.skin.BackgroundLikelier(100, 138, 128));   // the floor
  EXPECT_FALSE(s.skin.BackgroundLikelier(170, 153, 111));  // the hand
  EXPECT_FALSE(s.skin.BackgroundLikelier(100, 153, 111));  // the hand in shadow
  const SkinColorModel back =
      SkinModelFromJson(JsonView(SkinModelToJson(s.skin), "profile.json"));
  ASSERT_EQ(back.background.fraction.size(), s.skin.background.fraction.size());
  for (size_t i = 0; i < back.background.fraction.size(); ++i)
    ASSERT_NEAR(back.background.fraction[i], s.skin.background.fraction[i], 1e-6);
  EXPECT_DOUBLE_EQ(back.background.hand_fraction, s.skin.background.hand_fraction);
}

// A skin model as broad as a hand's shading makes it takes the floor in by
// chrominance; the photo's background takes it out again.
TEST(HandRegions, TheProfilePhotosBackgroundIsNotSkin) {
  Image8 hand;
  const Image8 photo = HandOverFloor(&hand);
  SkinColorModel skin;
  skin.mean_cr = 153, skin.mean_cb = 111, skin.var_cr = 64, skin.var_cb = 64;
  ASSERT_LT(skin.Distance2(138, 128), 9.0);
  skin.background = SegmentSkin(photo).skin.background;
  long hand_px = 0;
  for (uint8_t v : hand.pixels) hand_px += v != 0;
  RegionOptions options;
  options.work_side = 0;
  const std::vector<HandRegion> with = HandRegionFinder(skin, options).Find(photo);
  ASSERT_FALSE(with.empty());
  EXPECT_NEAR(with[0].area_px, hand_px, 0.1 * hand_px);
  options.use_background = false;
  const std::vector<HandRegion> without = HandRegionFinder(skin, options).Find(photo);
  ASSERT_FALSE(without.empty());
  EXPECT_GT(without[0].area_px, 2 * hand_px);
}

// A phone's exposure follows what it films: the same floor a third
// brighter than in the profile's photo falls two brightness bins above it,
// beyond the neighbours the photo's histogram is smoothed into.
// `background_spread` counts the bins either side as the colour's own.
Image8 WithTheFloorBrighter(const Image8& photo, const Image8& hand, double gain) {
  Image8 brighter = photo;
  for (int y = brighter.height / 2; y < brighter.height; ++y)
    for (int x = 0; x < brighter.width; ++x)
      if (!hand.at(x, y))
        for (int k = 0; k < 3; ++k)
          brighter.at(x, y, k) = uint8_t(std::min(255.0, photo.at(x, y, k) * gain));
  return brighter;
}

TEST(HandRegions, ABackgroundBrightenedByTheExposureIsStillNotSkin) {
  Image8 hand;
  const Image8 photo = HandOverFloor(&hand);
  SkinColorModel skin;
  skin.mean_cr = 153, skin.mean_cb = 111, skin.var_cr = 64, skin.var_cb = 64;
  skin.background = SegmentSkin(photo).skin.background;
  long hand_px = 0;
  for (uint8_t v : hand.pixels) hand_px += v != 0;
  RegionOptions options;
  options.work_side = 0;
  const Image8 brighter = WithTheFloorBrighter(photo, hand, 1.35);  // Y 100 -> 135
  const std::vector<HandRegion> exact = HandRegionFinder(skin, options).Find(brighter);
  ASSERT_FALSE(exact.empty());
  EXPECT_GT(exact[0].area_px, 2 * hand_px);
  options.background_spread = 1;
  const HandRegionFinder spread(skin, options);
  for (const Image8* frame : {&brighter, &photo}) {  // the hand itself stays
    const std::vector<HandRegion> regions = spread.Find(*frame);
    ASSERT_FALSE(regions.empty());
    EXPECT_NEAR(regions[0].area_px, hand_px, 0.1 * hand_px);
  }
  options.background_spread = 16;
  EXPECT_NE(testing::ErrorOf([&] { options.Check(); }).find("background_spread"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
