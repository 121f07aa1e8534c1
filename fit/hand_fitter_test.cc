#include "fit/hand_fitter.h"

#include <gtest/gtest.h>

#include "fit/skin_segmentation.h"
#include "fit/synthetic_photo.h"
#include "fit/texture_projection.h"
#include "fit/user_profile.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/renderer.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace {

class FitterTest : public ::testing::Test {
 protected:
  FitterTest()
      : rig_(LoadDefaultRig(Side::kRight)), open_(PoseLibrary::Builtin().Get("5").pose) {}
  HandRig rig_;
  HandPose open_;
};

TEST_F(FitterTest, RecoversShapeAndPoseOfRenderedPhotos) {
  // The acceptance case: random shape (scale +-15%, fingers +-10%) and wrist,
  // open hand, textured, neutral wall, camera noise. A few seeds of
  // `sleight bench fit`'s ten.
  // One seed under the sanitizers (each fit is about 40 s there).
  const std::vector<unsigned> seeds = testing::kUnderSanitizers
                                          ? std::vector<unsigned>{100u}
                                          : std::vector<unsigned>{100u, 103u, 106u};
  for (unsigned seed : seeds) {
    const SyntheticPhoto photo =
        MakeSyntheticPhoto(rig_, open_, PhotoCamera{}, SyntheticPhotoOptions{}, seed);
    const Segmentation segmentation = SegmentSkin(photo.rgb);
    int calls = 0;
    const FitResult fit = FitHand(rig_, segmentation.mask, open_, FitOptions{},
                                  [&](int, int, double, double) { ++calls; });
    EXPECT_GE(MaskIoU(fit.fitted_mask, photo.mask), 0.95)
        << seed << ": " << fit.summary.OneLine();
    EXPECT_NEAR(fit.shape.scale / photo.shape.scale, 1.0, 0.05) << seed;
    for (int f = 0; f < kNumFingers; ++f)
      EXPECT_NEAR(fit.shape.finger_length[f] / photo.shape.finger_length[f], 1.0, 0.08)
          << seed << " " << FingerName(Finger(f));
    EXPECT_LT(fit.summary.final_cost, fit.summary.initial_cost);
    EXPECT_GT(fit.summary.final_iou, fit.summary.initial_iou);
    EXPECT_GT(calls, 0);
    EXPECT_FALSE(fit.summary.termination.empty());
    EXPECT_GT(fit.summary.stages.size(), 2u);
  }
}

TEST_F(FitterTest, ConfigurationFitFindsHowThisPersonMakesALetter) {
  // A "v" made the way the library does not: fingers spread wider, the
  // thumb further out, the wrist turned. Rendered as a photo's mask, it is
  // fitted from the library's v with the shape known.
  const HandPose library_v = PoseLibrary::Builtin().Get("v").pose;
  HandPose truth = library_v;
  truth.mcp_abd(Finger::kIndex) += 10;
  truth.mcp_abd(Finger::kMiddle) -= 8;
  truth.angle(kThumbCmcAbd) -= 20;
  truth.roll_deg = 12;
  truth.yaw_deg = 15;
  HandShape shape;
  shape.scale = 1.1;
  Renderer renderer(rig_);
  RenderRequest request;
  request.pose = truth;
  request.shape = shape;
  request.camera = PhotoCamera{}.ForImage(240, 240);
  request.outputs = kOutputMask;
  const Image8 mask = renderer.Render(request).mask;
  request.pose = library_v;
  const double start_iou = MaskIoU(renderer.Render(request).mask, mask);
  const FitResult fit = FitConfiguration(rig_, mask, shape, library_v);
  EXPECT_GE(fit.summary.photo_iou, 0.9) << fit.summary.OneLine();
  EXPECT_GT(fit.summary.photo_iou, start_iou + 0.1);
  EXPECT_LT(fit.summary.final_cost, fit.summary.initial_cost);
  // The spread moves toward the truth (a silhouette leaves some of it to
  // the wrist's turn: the fit recovers half to two thirds of the change).
  const auto abd = [](const HandPose& p, Finger f) {
    return p.angles_deg[FingerDof(f, 1)];
  };
  const double spread = abd(fit.pose, Finger::kIndex) - abd(fit.pose, Finger::kMiddle);
  const double true_spread = abd(truth, Finger::kIndex) - abd(truth, Finger::kMiddle);
  const double library_spread =
      abd(library_v, Finger::kIndex) - abd(library_v, Finger::kMiddle);
  EXPECT_GT(spread, library_spread + 0.4 * (true_spread - library_spread))
      << fit.summary.OneLine();
  EXPECT_LT(spread, true_spread + 5) << fit.summary.OneLine();
  // Within the joint limits everywhere.
  for (int d = 0; d < kNumFingerDofs; ++d) {
    EXPECT_GE(fit.pose.angles_deg[d], DofLimits(d).min_deg) << d;
    EXPECT_LE(fit.pose.angles_deg[d], DofLimits(d).max_deg) << d;
  }
  ConfigurationFitOptions bad;
  bad.max_evaluations = 5;
  EXPECT_THROW(FitConfiguration(rig_, mask, shape, library_v, bad), OptionError);
}

TEST_F(FitterTest, AnEmptyMaskIsAnError) {
  EXPECT_THROW(FitHand(rig_, Image8(100, 100, 1), open_), OptionError);
  FitOptions bad;
  bad.resolutions = {};
  Image8 mask(100, 100, 1, 255);
  EXPECT_THROW(FitHand(rig_, mask, open_, bad), OptionError);
}

TEST_F(FitterTest, TextureSeesThePalmAndFillsTheRest) {
  const SyntheticPhoto photo =
      MakeSyntheticPhoto(rig_, open_, PhotoCamera{}, SyntheticPhotoOptions{}, 7);
  const Camera camera = PhotoCamera{}.ForImage(photo.rgb.width, photo.rgb.height);
  const ProjectedTexture texture =
      ProjectTexture(rig_, photo.shape, photo.pose, camera, photo.rgb, photo.mask,
                     glm::dvec3(10, 20, 30));
  // The front of the hand is about half of its surface.
  EXPECT_GT(texture.coverage, 0.25);
  EXPECT_LT(texture.coverage, 0.75);
  long fill = 0, skin = 0;
  for (size_t i = 0; i < texture.rgb.pixels.size(); i += 3) {
    const uint8_t* p = &texture.rgb.pixels[i];
    fill += p[0] == 10 && p[1] == 20 && p[2] == 30;
    skin += p[0] > 120 && p[0] > p[2];
  }
  EXPECT_GT(fill, 0);
  EXPECT_GT(skin, 1000);
}

// A dark band inside the photo's mask (a shadow on the wall between the
// fingers that the segmentation let in) is not projected onto the hand: its
// texels take the fill colour, unless every masked pixel is taken (0).
TEST_F(FitterTest, TextureLeavesOutDarkPixelsInsideTheMask) {
  SyntheticPhoto photo =
      MakeSyntheticPhoto(rig_, open_, PhotoCamera{}, SyntheticPhotoOptions{}, 7);
  for (int y = photo.rgb.height * 2 / 5; y < photo.rgb.height * 3 / 5; ++y)
    for (int x = 0; x < photo.rgb.width; ++x)
      for (int c = 0; c < 3; ++c) photo.rgb.at(x, y, c) = uint8_t(c == 1 ? 40 : 25);
  const Camera camera = PhotoCamera{}.ForImage(photo.rgb.width, photo.rgb.height);
  auto dark_texels = [](const Image8& rgb) {
    long dark = 0;
    for (size_t i = 0; i < rgb.pixels.size(); i += 3)
      dark += rgb.pixels[i] < 60 && rgb.pixels[i + 1] < 60 && rgb.pixels[i + 2] < 60;
    return dark;
  };
  const glm::dvec3 fill(200, 150, 130);
  const ProjectedTexture clean =
      ProjectTexture(rig_, photo.shape, photo.pose, camera, photo.rgb, photo.mask, fill);
  TextureOptions every_pixel;
  every_pixel.min_relative_brightness = 0;
  const ProjectedTexture stained = ProjectTexture(
      rig_, photo.shape, photo.pose, camera, photo.rgb, photo.mask, fill, every_pixel);
  EXPECT_GT(dark_texels(stained.rgb), 1000);
  EXPECT_EQ(dark_texels(clean.rgb), 0);
  EXPECT_LT(clean.coverage, stained.coverage);
  every_pixel.min_relative_brightness = 1;
  EXPECT_THROW(every_pixel.Check(), OptionError);
}

TEST_F(FitterTest, ProfileRoundTripAndBadProfiles) {
  UserProfile profile;
  profile.hand = Side::kLeft;
  profile.shape.scale = 1.1;
  profile.fitted_pose.roll_deg = 12;
  profile.skin.mean_cr = 149;
  profile.camera.vertical_fov_deg = 40;
  profile.photo = "hand.jpg";
  profile.photo_width = 640;
  profile.photo_height = 480;
  profile.texture = Image8(32, 32, 3, 200);
  profile.texture_coverage = 0.4;
  profile.iou = 0.93;
  profile.warnings = {"photo scaled"};
  const std::string dir = testing::TempDir("profile") + "/p";
  profile.Write(dir);
  const UserProfile back = UserProfile::Read(dir);
  EXPECT_EQ(back.hand, Side::kLeft);
  EXPECT_EQ(back.shape, profile.shape);
  EXPECT_EQ(back.fitted_pose, profile.fitted_pose);
  EXPECT_EQ(back.skin.mean_cr, 149);
  EXPECT_EQ(back.camera.vertical_fov_deg, 40);
  EXPECT_EQ(back.texture.pixels, profile.texture.pixels);
  EXPECT_EQ(back.warnings, profile.warnings);
  // The folder's profile.json stands for the folder; another file is not one.
  EXPECT_EQ(UserProfile::Read(dir + "/profile.json").shape, profile.shape);
  EXPECT_NE(testing::ErrorOf([&] {
              UserProfile::Read(dir + "/texture.png");
            }).find("texture.png: a file, not a profile folder"),
            std::string::npos)
      << testing::ErrorOf([&] { UserProfile::Read(dir + "/texture.png"); });
  // No run time in the file (#18 item 10): the same fit gives the same bytes.
  const std::string bytes = ReadFileBytes(dir + "/profile.json");
  profile.seconds = 12.5;
  profile.Write(dir);
  EXPECT_EQ(ReadFileBytes(dir + "/profile.json"), bytes);
  // A second "hand" is refused, not read as whichever came last (#18 item 8).
  std::string twice = bytes;
  twice.insert(twice.find("\"hand\""), "\"hand\": \"right\",\n  ");
  WriteFileAtomically(dir + "/profile.json", twice);
  EXPECT_NE(
      testing::ErrorOf([&] { UserProfile::Read(dir); }).find("duplicate key 'hand'"),
      std::string::npos)
      << testing::ErrorOf([&] { UserProfile::Read(dir); });

  EXPECT_THROW(UserProfile::Read(dir + "-missing"), FileError);
  WriteFileAtomically(dir + "/profile.json",
                      "{\"format\": \"sleight-profile\", \"version\": 1}");
  try {
    UserProfile::Read(dir);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'hand': missing"), std::string::npos)
        << e.what();
  }
  profile.Write(dir);
  std::filesystem::remove(dir + "/texture.png");
  EXPECT_THROW(UserProfile::Read(dir), FileError);
}

TEST_F(FitterTest, ProfileKeepsTheUsersOwnLetterForms) {
  // sleight enroll's forms: forms.json beside profile.json, read back with
  // the profile; a profile without forms writes no file.
  UserProfile profile = SyntheticProfile(Side::kRight, 1);
  const std::string plain = testing::TempDir("profile-forms") + "/plain";
  profile.Write(plain);
  EXPECT_FALSE(std::filesystem::exists(plain + "/forms.json"));
  EXPECT_TRUE(UserProfile::Read(plain).forms.entries().empty());
  LibraryPose a = PoseLibrary::Builtin().Get("a");
  a.name = "a~own";
  a.pose.angle(Dof::kThumbCmcAbd) += 9;
  a.disengagement.clear();
  profile.forms.Set(a);
  const std::string dir = testing::TempDir("profile-forms") + "/own";
  profile.Write(dir);
  const UserProfile back = UserProfile::Read(dir);
  ASSERT_EQ(back.forms.entries().size(), 1u);
  EXPECT_EQ(back.forms.Get("a~own").pose, a.pose);
  // A missing forms file is the file's error, not an empty set of forms.
  std::filesystem::remove(dir + "/forms.json");
  EXPECT_NE(testing::ErrorOf([&] { UserProfile::Read(dir); }).find("forms.json"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
