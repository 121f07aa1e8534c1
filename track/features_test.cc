#include "track/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "render/contact_sheet.h"
#include "render/renderer.h"
#include "util/error.h"

namespace sleight {
namespace {

double RelativeDistance(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0, n = 0;
  for (size_t i = 0; i < a.size(); ++i) d += std::pow(a[i] - b[i], 2), n += a[i] * a[i];
  return std::sqrt(d / n);
}

// An image turned by `degrees` about `centre`, scaled by `scale`, and moved.
Image8 Transform(const Image8& image, double degrees, double scale, cv::Point2f shift,
                 int interpolation) {
  cv::Mat in(image.height, image.width, CV_8UC1,
             const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat m = cv::getRotationMatrix2D(
      cv::Point2f(image.width / 2.0f, image.height / 2.0f), degrees, scale);
  m.at<double>(0, 2) += shift.x;
  m.at<double>(1, 2) += shift.y;
  cv::Mat out;
  cv::warpAffine(in, out, m, in.size(), interpolation, cv::BORDER_CONSTANT, 0);
  Image8 result(image.width, image.height, 1);
  std::memcpy(result.pixels.data(), out.data, result.pixels.size());
  return result;
}

class FeaturesTest : public ::testing::Test {
 protected:
  FeaturesTest() : rig_(LoadDefaultRig(Side::kRight)), renderer_(rig_) {}
  RenderResult Render(const std::string& letter, int size = 200) {
    RenderRequest request;
    request.pose = PoseLibrary::Builtin().Get(letter).pose;
    ViewPlacement view;
    view.target_in_world = HandCentre(rig_, {}, request.pose);
    view.distance_m = 0.7;  // room to turn and move inside the frame
    request.camera = MakeCamera(size, size, view);
    request.outputs = kOutputGrey | kOutputMask;
    return renderer_.Render(request);
  }
  // The feature of the rendered letter after an in-image transform.
  std::vector<float> Feature(const RenderResult& r, double degrees = 0, double scale = 1,
                             cv::Point2f shift = {0, 0},
                             const FeatureOptions& options = FeatureOptions::Paper()) {
    return InvariantFeature(Transform(r.grey, degrees, scale, shift, cv::INTER_LINEAR),
                            Transform(r.mask, degrees, scale, shift, cv::INTER_NEAREST),
                            options);
  }
  HandRig rig_;
  Renderer renderer_;
};

TEST(CircumCircle, OfADisc) {
  Image8 mask(100, 80, 1);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 100; ++x)
      mask.at(x, y) = std::hypot(x + 0.5 - 40, y + 0.5 - 30) < 20 ? 255 : 0;
  const Circle c = CircumCircle(mask);
  EXPECT_NEAR(c.cx, 40, 0.7);
  EXPECT_NEAR(c.cy, 30, 0.7);
  EXPECT_NEAR(c.radius, 20, 1.0);
  EXPECT_EQ(CircumCircle(Image8(10, 10, 1)).radius, 0);
}

TEST_F(FeaturesTest, HasThePapersDimension) {
  EXPECT_EQ(FeatureOptions::Paper().dimension(), 1050);
  EXPECT_EQ(Feature(Render("b"), 0, 1, {0, 0}, FeatureOptions::Paper()).size(), 1050u);
  EXPECT_EQ(Feature(Render("b"), 0, 1, {0, 0}, FeatureOptions{}).size(),
            size_t(FeatureOptions{}.dimension()));
  EXPECT_TRUE(InvariantFeature(Image8(32, 32, 1), Image8(32, 32, 1)).empty());
  FeatureOptions bad;
  bad.circles = 0;
  EXPECT_THROW(InvariantFeature(Image8(32, 32, 1), Image8(32, 32, 1), bad), OptionError);
}

TEST_F(FeaturesTest, InvariantToTranslationScaleAndInPlaneRotation) {
  for (const char* letter : {"b", "l", "y", "a"}) {
    SCOPED_TRACE(letter);
    const RenderResult r = Render(letter);
    const std::vector<float> base = Feature(r);
    const double moved = RelativeDistance(base, Feature(r, 0, 1, {17, -11}));
    const double turned = RelativeDistance(base, Feature(r, 50, 1));
    const double smaller = RelativeDistance(base, Feature(r, 0, 0.7));
    EXPECT_LT(moved, 0.05);
    EXPECT_LT(turned, 0.15);  // resampling the turned image costs a little
    EXPECT_LT(smaller, 0.15);
    // ...while another letter is far.
    const std::vector<float> other =
        Feature(Render(std::string(letter) == "b" ? "l" : "b"));
    EXPECT_GT(RelativeDistance(base, other), 2 * std::max({moved, turned, smaller}));
  }
}

// An image mirrored left to right.
Image8 Mirror(const Image8& image) {
  cv::Mat in(image.height, image.width, CV_8UC1,
             const_cast<uint8_t*>(image.pixels.data()));
  cv::Mat out;
  cv::flip(in, out, 1);
  Image8 result(image.width, image.height, 1);
  std::memcpy(result.pixels.data(), out.data, result.pixels.size());
  return result;
}

TEST_F(FeaturesTest, MirroredFeatureIsTheMirroredHandsFeature) {
  const FeatureOptions options;  // every channel the mirror changes: grid, orientation
  for (const char* letter : {"l", "y", "5"}) {
    SCOPED_TRACE(letter);
    const RenderResult r = Render(letter);
    const std::vector<float> base = InvariantFeature(r.grey, r.mask, options);
    const std::vector<float> mirrored =
        InvariantFeature(Mirror(r.grey), Mirror(r.mask), options);
    const double from_feature =
        RelativeDistance(mirrored, MirroredFeature(base, options));
    EXPECT_LT(from_feature, 0.12);  // 0.055-0.079 here: resampling, as a turn costs
    // The thumb's side shows: the mirror is far from the hand as it is.
    EXPECT_GT(RelativeDistance(mirrored, base), 4 * from_feature);
  }
  EXPECT_TRUE(MirroredFeature({}, options).empty());
}

}  // namespace
}  // namespace sleight
