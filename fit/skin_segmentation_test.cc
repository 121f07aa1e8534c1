#include "fit/skin_segmentation.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fit/hand_fitter.h"
#include "fit/synthetic_photo.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "tests/support/test_support.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace {

std::string RequireSharedData() {
  const std::string data = testing::SharedDataDir();
  if (data.empty() && std::getenv("CI"))
    ADD_FAILURE() << "../shared/data is missing under CI";
  return data;
}

TEST(SkinSegmentation, FindsARenderedHandOnANeutralWall) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  for (unsigned seed : {1u, 2u, 3u}) {
    const SyntheticPhoto photo =
        MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose, PhotoCamera{},
                           SyntheticPhotoOptions{}, seed);
    const Segmentation s = SegmentSkin(photo.rgb);
    EXPECT_GT(MaskIoU(s.mask, photo.mask), 0.97) << seed;
    EXPECT_TRUE(s.warning.empty()) << s.warning;
    // The refined model sits on the hand's own colour.
    EXPECT_LT(s.skin.Distance2(s.skin.mean_cr, s.skin.mean_cb), 1e-9);
  }
}

TEST(SkinSegmentation, NoHandAndTwoHands) {
  Image8 wall(200, 150, 3, 140);
  const Segmentation none = SegmentSkin(wall);
  EXPECT_NE(none.warning.find("no hand"), std::string::npos);
  long set = 0;
  for (uint8_t m : none.mask.pixels) set += m != 0;
  EXPECT_EQ(set, 0);

  // Two hands: the same photo twice, side by side.
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const SyntheticPhoto photo =
      MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose, PhotoCamera{},
                         SyntheticPhotoOptions{}, 4);
  Image8 two(photo.rgb.width * 2, photo.rgb.height, 3);
  for (int y = 0; y < photo.rgb.height; ++y)
    for (int x = 0; x < two.width; ++x)
      for (int c = 0; c < 3; ++c)
        two.at(x, y, c) = photo.rgb.at(x % photo.rgb.width, y, c);
  const Segmentation both = SegmentSkin(two);
  EXPECT_NE(both.warning.find("two hands"), std::string::npos) << both.warning;
}

TEST(SkinSegmentation, LeavesTheFaceOutAndFindsTheHand) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  for (unsigned seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    const SyntheticPhoto photo = MakeHandBesideAFace(rig, seed);
    const Segmentation s = SegmentSkin(photo.rgb);
    EXPECT_EQ(s.faces, 1);
    EXPECT_GT(MaskIoU(s.mask, photo.mask), 0.9);
    EXPECT_NE(s.warning.find("a face was left out"), std::string::npos) << s.warning;
    // Without the face detector the face is the largest skin region.
    SegmentationOptions blind;
    blind.erase_faces = false;
    EXPECT_LT(MaskIoU(SegmentSkin(photo.rgb, {}, blind).mask, photo.mask), 0.3);
  }
}

TEST(SkinSegmentation, SkinFillingTheImageOrATinyImageIsNoHand) {
  // A beige wall, or a close-up of skin: skin touching every border.
  const Image8 skin(320, 240, 3);
  Image8 wall = skin;
  for (size_t i = 0; i < wall.pixels.size(); i += 3) {
    wall.pixels[i] = 200;
    wall.pixels[i + 1] = 150;
    wall.pixels[i + 2] = 130;
  }
  const Segmentation s = SegmentSkin(wall);
  EXPECT_NE(
      s.warning.find("no hand found (the skin-coloured region covers most of the image"),
      std::string::npos)
      << s.warning;
  EXPECT_EQ(s.area_fraction, 0);
  // A frame of skin with a darker middle: no more than 90%, but on every border.
  Image8 frame = wall;
  for (int y = 60; y < 180; ++y)
    for (int x = 60; x < 260; ++x)
      for (int c = 0; c < 3; ++c) frame.at(x, y, c) = 40;
  const Segmentation f = SegmentSkin(frame);
  EXPECT_NE(f.warning.find("touches every border"), std::string::npos) << f.warning;
  // Too small to hold a hand.
  Image8 tiny(3, 3, 3);
  for (size_t i = 0; i < tiny.pixels.size(); ++i) tiny.pixels[i] = wall.pixels[i];
  EXPECT_NE(SegmentSkin(tiny).warning.find("too small to hold a hand"),
            std::string::npos);
  EXPECT_EQ(SegmentSkin(tiny).area_fraction, 0);
}

TEST(SkinSegmentation, SkinModelJson) {
  SkinColorModel m;
  m.mean_cr = 150;
  m.var_cb = 90;
  const Json json = SkinModelToJson(m);
  const SkinColorModel back = SkinModelFromJson(JsonView(json, "skin.json"));
  EXPECT_EQ(back.mean_cr, 150);
  EXPECT_EQ(back.var_cb, 90);
  Json bad = json;
  bad["covariance_crcb"] = {1, 5, 1};
  EXPECT_THROW(SkinModelFromJson(JsonView(bad, "skin.json")), FileError);
  // From the hostile run (#18 item 8): colours outside 8 bits, background
  // fractions adding up to 500, a bin twice.
  const auto error = [&](const Json& j) {
    return testing::ErrorOf([&] { SkinModelFromJson(JsonView(j, "skin.json")); });
  };
  bad = json;
  bad["mean_rgb"] = {-1000, 100, 100};
  EXPECT_NE(error(bad).find("key 'mean_rgb': value -1000 is outside [0, 255]"),
            std::string::npos)
      << error(bad);
  bad = json;
  bad["mean_crcb"] = {1e300, 100};
  EXPECT_NE(error(bad).find("key 'mean_crcb'"), std::string::npos) << error(bad);
  bad = json;
  bad["background"] = {
      {"bins", "y/16,cr/8,cb/8"}, {"hand_fraction", 0.5}, {"fractions", Json::array()}};
  for (int bin = 0; bin < 500; ++bin)
    bad["background"]["fractions"].push_back({bin, 1.0});
  EXPECT_NE(error(bad).find(
                "key 'background.fractions': the fractions add up to 500, more than 1"),
            std::string::npos)
      << error(bad);
  bad["background"]["fractions"] = {{3, 0.25}, {3, 0.25}};
  EXPECT_NE(error(bad).find("bin 3 is listed twice"), std::string::npos) << error(bad);
  bad["background"]["fractions"] = {{3, 0.5}, {4, 0.5}};
  EXPECT_NO_THROW(SkinModelFromJson(JsonView(bad, "skin.json")));
}

TEST(SkinSegmentation, ThePriorSeparatesTheUciSkinSamples) {
  const std::string data = RequireSharedData();
  if (data.empty()) GTEST_SKIP() << "../shared/data/skin is not here";
  std::ifstream in(data + "/skin/uci-skin-bgr.txt");
  ASSERT_TRUE(in);
  const SkinColorModel prior;
  long skin = 0, skin_hit = 0, other = 0, other_hit = 0;
  int b, g, r, label;
  while (in >> b >> g >> r >> label) {
    const double y = 0.299 * r + 0.587 * g + 0.114 * b;
    const double cr = (r - y) * 0.713 + 128, cb = (b - y) * 0.564 + 128;
    const bool hit =
        y > 30 && prior.Distance2(cr, cb) < SegmentationOptions{}.prior_threshold;
    if (label == 1)
      ++skin, skin_hit += hit;
    else
      ++other, other_hit += hit;
  }
  ASSERT_EQ(skin, 50859);
  EXPECT_GT(double(skin_hit) / skin, 0.85);    // most skin is found
  EXPECT_LT(double(other_hit) / other, 0.15);  // little else
}

TEST(SkinSegmentation, MasseyPhotosOnBlack) {
  const std::string data = RequireSharedData();
  if (data.empty()) GTEST_SKIP() << "../shared/data/massey is not here";
  for (const char* name :
       {"5/hand1_5_dif_seg_1_cropped.jpeg", "5/hand2_5_bot_seg_3_cropped.jpeg",
        "a/hand1_a_left_seg_2_cropped.jpeg"}) {
    const Image8 photo = ReadImage8(data + "/massey/" + name, 3);
    // Reference: the photos are cut out onto black, so a near-black threshold
    // gives an approximate mask.
    Image8 reference(photo.width, photo.height, 1);
    for (int y = 0; y < photo.height; ++y)
      for (int x = 0; x < photo.width; ++x)
        reference.at(x, y) =
            photo.at(x, y, 0) + photo.at(x, y, 1) + photo.at(x, y, 2) > 60 ? 255 : 0;
    const Image8 full = SegmentSkin(photo).mask;
    EXPECT_GT(MaskIoU(full, reference), 0.9) << name;
    // GrabCut on a smaller copy finds nearly the same hand.
    SegmentationOptions small;
    small.grabcut_hand_side_px = 160;
    const Image8 reduced = SegmentSkin(photo, {}, small).mask;
    EXPECT_GT(MaskIoU(reduced, reference), 0.9) << name;
    EXPECT_GT(MaskIoU(reduced, full), 0.95) << name;
  }
}

TEST(SkinSegmentation, GrabCutSideIsChecked) {
  SegmentationOptions options;
  options.grabcut_hand_side_px = 8;
  EXPECT_THROW(options.Check(), OptionError);
  options.grabcut_hand_side_px = 0;
  EXPECT_NO_THROW(options.Check());
}

}  // namespace
}  // namespace sleight
