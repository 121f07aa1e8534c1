#include "fit/face_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "fit/synthetic_photo.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/cv_image.h"
#include "tests/support/test_support.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace {

const glm::dvec3 kSkin{0.82, 0.6, 0.48};

Image8 Wall(int width, int height) {
  Image8 wall(width, height, 3);
  for (size_t i = 0; i < wall.pixels.size(); i += 3) {
    wall.pixels[i] = 150;
    wall.pixels[i + 1] = 160;
    wall.pixels[i + 2] = 170;
  }
  return wall;
}

// Pixels near the skin colour: the mask a skin detector makes of a drawn face.
cv::Mat SkinOf(const Image8& rgb, const glm::dvec3& skin) {
  cv::Mat mask(rgb.height, rgb.width, CV_8UC1);
  for (int i = 0; i < rgb.width * rgb.height; ++i) {
    double d = 0;
    for (int c = 0; c < 3; ++c) d += std::pow(rgb.pixels[3 * i + c] - 255 * skin[c], 2);
    mask.data[i] = d < 30 * 30 ? 255 : 0;
  }
  return mask;
}

TEST(FaceDetector, FindsADrawnFaceAndItsSkin) {
  const FaceDetector& detector = FaceDetector::Shared();
  for (const double height : {160.0, 220.0, 300.0}) {
    SCOPED_TRACE(height);
    Image8 frame = Wall(640, 480);
    DrawFace(&frame, 400, 240, height, kSkin);
    const std::vector<FaceBox> faces = detector.Detect(frame);
    ASSERT_EQ(faces.size(), 1u);
    EXPECT_NEAR(faces[0].cx(), 400, 0.15 * height);
    EXPECT_NEAR(faces[0].cy(), 240, 0.2 * height);
    EXPECT_GT(faces[0].width, 0.4 * height);
    cv::Mat skin = SkinOf(frame, kSkin);
    EXPECT_TRUE(HasFaceSkin(faces[0], 1, skin));
    // At the tracker's working size too.
    cv::Mat small;
    cv::resize(skin, small, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
    EXPECT_TRUE(HasFaceSkin(faces[0], 0.5, small));
    EXPECT_EQ(EraseFaces(faces, 0.5, &small), 1);
    EXPECT_LT(cv::countNonZero(small),
              0.05 * height * height / 4);  // hardly a face's skin is left
  }
}

TEST(FaceDetector, FindsNoFaceInHands) {
  // Rendered open hands and fists, turned, on a wall.
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const FaceDetector& detector = FaceDetector::Shared();
  int faces = 0, photos = 0;
  for (const char* letter : {"5", "a", "s", "o", "b"})
    for (unsigned seed = 1; seed <= 4; ++seed, ++photos) {
      SyntheticPhotoOptions options;
      options.width = options.height = 400;
      faces +=
          int(detector
                  .Detect(MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get(letter).pose,
                                             PhotoCamera{}, options, seed)
                              .rgb)
                  .size());
    }
  EXPECT_EQ(faces, 0) << "of " << photos << " rendered hands";
}

TEST(FaceDetector, FindsNoFaceInRealHandPhotos) {
  // A quarter of the Massey photos (two people, 36 classes, five lightings): real hands,
  // which a face detector must leave alone.
  const std::string data = testing::SharedDataDir();
  if (data.empty() && std::getenv("CI")) FAIL() << "../shared/data is missing under CI";
  if (data.empty()) GTEST_SKIP() << "../shared/data is missing";
  std::ifstream index(data + "/massey/index.csv");
  ASSERT_TRUE(index.good());
  std::string line;
  std::getline(index, line);  // header
  int photos = 0, boxes = 0, faces = 0, row = 0;
  while (std::getline(index, line)) {
    if (row++ % 4 != 0) continue;  // a quarter of them: 450 photos in a few seconds
    const std::string path = data + "/massey/" + line.substr(0, line.find(','));
    const Image8 photo = ReadImage8(path, 3);
    const std::vector<FaceBox> found = FaceDetector::Shared().Detect(photo);
    boxes += !found.empty();
    // The hands are cut out onto black: what is not near-black is skin.
    cv::Mat grey, skin;
    cv::cvtColor(View(photo), grey, cv::COLOR_RGB2GRAY);
    cv::threshold(grey, skin, 40, 255, cv::THRESH_BINARY);
    for (const FaceBox& f : found)
      if (HasFaceSkin(f, 1, skin)) {
        ++faces;
        std::printf("a face in %s\n", path.c_str());
        break;
      }
    ++photos;
  }
  std::printf(
      "the cascade's boxes in %d of %d real hand photos; with a face's skin: %d\n", boxes,
      photos, faces);
  EXPECT_GT(photos, 400);
  EXPECT_LE(faces, photos / 200);  // at most half a percent
}

TEST(FaceDetector, ErasesTheFacesSkinAndNotTheHands) {
  cv::Mat skin = cv::Mat::zeros(200, 300, CV_8UC1);
  cv::ellipse(skin, cv::Point(200, 100), cv::Size(40, 55), 0, 0, 360, cv::Scalar(255),
              -1);  // a face
  for (int side : {-1, 1})
    cv::ellipse(skin, cv::Point(200 + 15 * side, 93), cv::Size(7, 4), 0, 0, 360,
                cv::Scalar(0), -1);
  cv::rectangle(skin, cv::Rect(20, 60, 60, 80), cv::Scalar(255), -1);  // a palm
  const FaceBox face{323, 115, 154, 154};  // found at twice the mask's size
  const FaceBox on_wall{10, 10, 40, 40};   // a chance box off the skin
  const FaceBox on_palm{25 * 2.0, 70 * 2.0, 50 * 2.0, 50 * 2.0};  // a palm has no eyes
  EXPECT_FALSE(HasFaceSkin(on_palm, 0.5, skin));
  EXPECT_TRUE(HasFaceSkin(face, 0.5, skin));
  EXPECT_EQ(EraseFaces({face, on_wall, on_palm}, 0.5, &skin), 1);
  EXPECT_EQ(cv::countNonZero(skin(cv::Rect(150, 30, 100, 140))), 0);  // the face is gone
  EXPECT_EQ(cv::countNonZero(skin(cv::Rect(20, 60, 60, 80))),
            60 * 80);  // the palm is whole
}

TEST(FaceDetector, BadCascadeAndOptionsAreErrors) {
  const std::string dir = testing::TempDir("faces");
  EXPECT_NE(testing::ErrorOf([&] {
              FaceDetector(FaceOptions{}, dir + "/missing.xml");
            }).find("missing.xml"),
            std::string::npos);
  std::ofstream(dir + "/bad.xml") << "<opencv_storage>nothing</opencv_storage>";
  EXPECT_NE(testing::ErrorOf([&] {
              FaceDetector(FaceOptions{}, dir + "/bad.xml");
            }).find("bad.xml"),
            std::string::npos);
  FaceOptions small;
  small.min_face_px = 10;
  EXPECT_NE(testing::ErrorOf([&] { small.Check(); }).find("min_face_px"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
