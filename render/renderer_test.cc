#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "models/basic_poses.h"
#include "models/kinematics.h"
#include "models/rig_loader.h"
#include "render/render_pool.h"
#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

long Area(const Image8& mask) {
  long area = 0;
  for (uint8_t m : mask.pixels) area += m > 0;
  return area;
}

Image8 FlipHorizontally(const Image8& image) {
  Image8 flipped = image;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < image.channels; ++c)
        flipped.at(x, y, c) = image.at(image.width - 1 - x, y, c);
  return flipped;
}

std::vector<HandPose> RandomPoses(int count) {
  std::mt19937 rng(testing::kTestSeed);
  std::vector<HandPose> poses(count);
  for (HandPose& pose : poses) {
    for (int d = 0; d < kNumFingerDofs; ++d) {
      const DofLimit& l = DofLimits(d);
      pose.angles_deg[d] =
          std::uniform_real_distribution<double>(l.min_deg, l.max_deg)(rng);
    }
    pose.yaw_deg = std::uniform_real_distribution<double>(-40, 40)(rng);
  }
  return poses;
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    right_ = new HandRig(LoadDefaultRig(Side::kRight));
    left_ = new HandRig(LoadDefaultRig(Side::kLeft));
    renderer_ = new Renderer(*right_);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete right_;
    delete left_;
  }
  static RenderRequest Request(const HandPose& pose, int size = 128,
                               unsigned outputs = kOutputMask,
                               const ViewPlacement& view = {}) {
    RenderRequest request;
    request.pose = pose;
    request.camera = MakeCamera(size, size, view);
    request.outputs = outputs;
    return request;
  }
  static HandRig* right_;
  static HandRig* left_;
  static Renderer* renderer_;
};
HandRig* RendererTest::right_ = nullptr;
HandRig* RendererTest::left_ = nullptr;
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, SilhouetteAreaIsPlausibleAndFallsWithDistanceSquared) {
  // At 0.55 m with a 30-degree field of view, 256 px: 868 px per metre at the
  // palm. A hand's palmar surface, fingers included, is about 0.8% of an
  // adult's body surface (the burns "rule of palm"), about 0.0144 m^2: some
  // 10,900 px for this 17.8 cm hand.
  const long near_area = Area(renderer_->Render(Request(BasicPose("rest"), 256)).mask);
  EXPECT_GT(near_area, 8000);
  EXPECT_LT(near_area, 14000);
  const long far_area = Area(renderer_
                                 ->Render(Request(BasicPose("rest"), 256, kOutputMask,
                                                  ViewPlacement{.distance_m = 1.1}))
                                 .mask);
  EXPECT_NEAR(double(far_area) / near_area, 0.25, 0.025);
}

TEST_F(RendererTest, AFistCoversLessThanAnOpenHand) {
  const long open = Area(renderer_->Render(Request(BasicPose("rest"))).mask);
  HandPose fist;
  for (int d = 0; d < kNumFingerDofs; ++d)
    if (!IsAbduction(d)) fist.angles_deg[d] = 0.8 * DofLimits(d).max_deg;
  const long closed = Area(renderer_->Render(Request(fist)).mask);
  EXPECT_LT(closed, 0.7 * open);
  EXPECT_GT(closed, 0.2 * open);
}

TEST_F(RendererTest, LeftHandIsTheMirrorOfTheRight) {
  Renderer left_renderer(*left_);
  for (const char* name : {"rest", "relaxed", "point"}) {
    const RenderResult right = renderer_->Render(Request(BasicPose(name), 160));
    const RenderResult left = left_renderer.Render(Request(BasicPose(name), 160));
    EXPECT_GT(MaskIoU(FlipHorizontally(left.mask), right.mask), 0.95) << name;
    EXPECT_LT(MaskIoU(left.mask, right.mask), 0.85) << name;  // not simply the same image
  }
}

TEST_F(RendererTest, DepthIsFiniteExactlyWhereTheMaskIsSet) {
  for (const char* name : {"rest", "fist"}) {
    const RenderResult r =
        renderer_->Render(Request(BasicPose(name), 128, kOutputMask | kOutputDepth));
    ASSERT_EQ(r.depth.pixels.size(), r.mask.pixels.size());
    for (size_t i = 0; i < r.mask.pixels.size(); ++i) {
      const float d = r.depth.pixels[i];
      ASSERT_EQ(std::isfinite(d), r.mask.pixels[i] > 0) << i;
      if (std::isfinite(d)) {
        EXPECT_GT(d, 0.55 - 0.12);
        EXPECT_LT(d, 0.55 + 0.12);
      }
    }
  }
}

TEST_F(RendererTest, DepthMatchesTheCameraAtTheWrist) {
  // A wrist pushed back by 0.2 m reads 0.2 m deeper at its pixel.
  HandPose back = BasicPose("rest");
  back.translation_m.z = -0.2;
  const RenderRequest near_request =
      Request(BasicPose("rest"), 128, kOutputDepth | kOutputMask);
  const RenderRequest far_request = Request(back, 128, kOutputDepth | kOutputMask);
  const RenderResult near = renderer_->Render(near_request);
  const RenderResult far = renderer_->Render(far_request);
  float near_min = INFINITY, far_min = INFINITY;
  for (float d : near.depth.pixels) near_min = std::min(near_min, d);
  for (float d : far.depth.pixels) far_min = std::min(far_min, d);
  EXPECT_NEAR(far_min - near_min, 0.2, 0.01);
}

TEST_F(RendererTest, SameInputRendersIdenticalBytes) {
  const unsigned all =
      kOutputMask | kOutputGrey | kOutputColor | kOutputDepth | kOutputLabels;
  const RenderRequest request =
      Request(BasicPose("relaxed"), 96, all, ViewPlacement{.yaw_deg = 20});
  const RenderResult a = renderer_->Render(request);
  renderer_->Render(Request(BasicPose("fist"), 200, all));  // something else in between
  const RenderResult b = renderer_->Render(request);
  Renderer other(*right_);
  const RenderResult c = other.Render(request);
  for (const RenderResult* r : {&b, &c}) {
    EXPECT_EQ(a.mask.pixels, r->mask.pixels);
    EXPECT_EQ(a.grey.pixels, r->grey.pixels);
    EXPECT_EQ(a.color.pixels, r->color.pixels);
    EXPECT_EQ(a.labels.pixels, r->labels.pixels);
    EXPECT_EQ(0, std::memcmp(a.depth.pixels.data(), r->depth.pixels.data(),
                             a.depth.pixels.size() * sizeof(float)));
  }
}

TEST_F(RendererTest, TwoThreadsRenderTheSameImagesAsOne) {
  std::vector<RenderRequest> requests;
  for (const HandPose& pose : RandomPoses(24))
    requests.push_back(Request(pose, 96, kOutputMask | kOutputGrey));
  RenderPool pool(*right_, 2);
  EXPECT_EQ(pool.num_threads(), 2);
  const std::vector<RenderResult> parallel = pool.RenderAll(requests);
  ASSERT_EQ(parallel.size(), requests.size());
  for (size_t i = 0; i < requests.size(); ++i) {
    const RenderResult single = renderer_->Render(requests[i]);
    EXPECT_EQ(single.mask.pixels, parallel[i].mask.pixels) << i;
    EXPECT_EQ(single.grey.pixels, parallel[i].grey.pixels) << i;
  }
}

TEST_F(RendererTest, PoolReportsTheFirstError) {
  RenderPool pool(*right_, 2);
  std::vector<RenderRequest> requests(4, Request(BasicPose("rest"), 32));
  requests[2].camera.intrinsics.width = 0;
  EXPECT_THROW(pool.RenderAll(requests), OptionError);
  EXPECT_NO_THROW(pool.RenderAll({Request(BasicPose("rest"), 32)}));  // still usable
}

TEST_F(RendererTest, PartLabelsPartitionTheMask) {
  const RenderResult r =
      renderer_->Render(Request(BasicPose("open"), 256, kOutputMask | kOutputLabels));
  std::set<int> seen;
  for (size_t i = 0; i < r.mask.pixels.size(); ++i) {
    const int label = r.labels.pixels[i];
    ASSERT_EQ(label > 0, r.mask.pixels[i] > 0) << i;
    ASSERT_LT(label, kNumParts);
    if (label) seen.insert(label);
  }
  // The open palm shows the palm and all fifteen phalanges.
  EXPECT_EQ(seen.size(), size_t(kNumParts - 1));
}

TEST_F(RendererTest, MaskProgramAgreesWithTheShadedPass) {
  Renderer opengl(*right_, RendererOptions{.cpu_silhouettes = false});
  for (const HandPose& pose : RandomPoses(6)) {
    const Image8 alone = opengl.Render(Request(pose, 128, kOutputMask)).mask;
    const Image8 shaded =
        opengl.Render(Request(pose, 128, kOutputMask | kOutputGrey)).mask;
    EXPECT_EQ(alone.pixels, shaded.pixels);
  }
}

// The CPU silhouettes against llvmpipe's: the same pixels but for centres
// within rounding of an edge (about one pixel in 300,000 set ones when
// measured over 512 poses at 32 to 256 pixels).
TEST_F(RendererTest, CpuSilhouettesAgreeWithOpenGl) {
  for (bool culled : {true, false}) {
    Renderer opengl(*right_,
                    RendererOptions{.cull_back_faces = culled, .cpu_silhouettes = false});
    Renderer cpu(*right_, RendererOptions{.cull_back_faces = culled});
    for (Projection projection :
         {Projection::kPerspective, Projection::kWeakPerspective}) {
      long differing = 0, set = 0;
      double worst_iou = 1;
      std::mt19937 rng(testing::kTestSeed);
      for (const HandPose& random : RandomPoses(24)) {
        HandPose pose = random;
        pose.roll_deg = std::uniform_real_distribution<double>(-90, 90)(rng);
        pose.translation_m.x = std::uniform_real_distribution<double>(-0.12, 0.12)(rng);
        for (int size : {40, 128, 256}) {
          RenderRequest request = Request(pose, size);
          request.camera = MakeCamera(size, size + 8, ViewPlacement{}, projection);
          const Image8 a = opengl.Render(request).mask, b = cpu.Render(request).mask;
          ASSERT_EQ(a.width, b.width);
          ASSERT_EQ(a.height, b.height);
          for (size_t i = 0; i < a.pixels.size(); ++i) {
            differing += a.pixels[i] != b.pixels[i];
            set += a.pixels[i] != 0;
          }
          worst_iou = std::min(worst_iou, MaskIoU(a, b));
        }
      }
      EXPECT_GT(set, 100000);
      EXPECT_LE(differing, set / 20000) << "culled " << culled;
      EXPECT_GE(worst_iou, 0.995) << "culled " << culled;
    }
  }
}

TEST_F(RendererTest, CpuSilhouettesLeaveWhatOpenGlMustClipToOpenGl) {
  // A camera inside the hand: vertices behind it and across the near plane,
  // which the CPU path does not clip; the request is drawn with OpenGL.
  RenderRequest inside = Request(BasicPose("rest"), 64);
  inside.camera = MakeCamera(
      64, 64, ViewPlacement{.distance_m = 0.001, .target_in_world = {0.0, 0.045, 0.0}});
  inside.camera.near_m = 0.0002;
  Renderer opengl(*right_,
                  RendererOptions{.cull_back_faces = false, .cpu_silhouettes = false});
  Renderer cpu(*right_, RendererOptions{.cull_back_faces = false});
  const Image8 expected = opengl.Render(inside).mask;
  EXPECT_GT(Area(expected), 0.95 * 64 * 64);
  EXPECT_EQ(cpu.Render(inside).mask.pixels, expected.pixels);
}

TEST_F(RendererTest, CullingHidesOnlyTheFacesAwayFromTheCamera) {
  // If the winding were taken backwards, culling would show the inside of the
  // mesh and the shaded image would change.
  Renderer unculled(*right_, RendererOptions{.cull_back_faces = false});
  for (const char* name : {"rest", "fist"}) {
    const RenderRequest request =
        Request(BasicPose(name), 128, kOutputGrey | kOutputMask);
    const RenderResult a = renderer_->Render(request), b = unculled.Render(request);
    EXPECT_EQ(a.mask.pixels, b.mask.pixels);
    long differing = 0;
    for (size_t i = 0; i < a.grey.pixels.size(); ++i)
      differing += std::abs(int(a.grey.pixels[i]) - int(b.grey.pixels[i])) > 2;
    EXPECT_LT(differing, 10) << name;
  }
}

TEST_F(RendererTest, BackFacesAreCulled) {
  // From inside the palm every palm triangle faces away: culled, they vanish
  // and the view is mostly empty; drawn, they fill it.
  RenderRequest inside = Request(BasicPose("rest"), 64);
  inside.camera = MakeCamera(
      64, 64, ViewPlacement{.distance_m = 0.001, .target_in_world = {0.0, 0.045, 0.0}});
  inside.camera.near_m = 0.0002;
  Renderer unculled(*right_, RendererOptions{.cull_back_faces = false});
  const long culled_area = Area(renderer_->Render(inside).mask);
  const long unculled_area = Area(unculled.Render(inside).mask);
  EXPECT_GT(unculled_area, 0.95 * 64 * 64);
  EXPECT_LT(culled_area, 0.5 * unculled_area);
}

TEST_F(RendererTest, PartLabelsSitOnTheirParts) {
  const RenderRequest request = Request(BasicPose("open"), 256, kOutputLabels);
  const RenderResult r = renderer_->Render(request);
  const PosedSkeleton skeleton = PoseSkeleton(*right_, {}, request.pose);
  // A point a little inside each distal phalanx, and the palm's centre.
  auto label_at = [&](int joint, int toward) {
    const glm::dvec3 p =
        0.7 * skeleton.joint_in_world(joint) + 0.3 * skeleton.joint_in_world(toward);
    const glm::dvec2 uv = request.camera.Project(p);
    return int(r.labels.at(int(uv.x), int(uv.y)));
  };
  EXPECT_EQ(label_at(kThumbTip, kThumbDistal), PartOfJoint(kThumbDistal));
  EXPECT_EQ(label_at(kIndexTip, kIndexDistal), PartOfJoint(kIndexDistal));
  EXPECT_EQ(label_at(kMiddleTip, kMiddleDistal), PartOfJoint(kMiddleDistal));
  EXPECT_EQ(label_at(kRingIntermediate, kRingProximal), PartOfJoint(kRingProximal));
  EXPECT_EQ(label_at(kPinkyTip, kPinkyDistal), PartOfJoint(kPinkyDistal));
  EXPECT_EQ(label_at(kMiddleProximal, kMiddleMetacarpal), 1);  // the upper palm
}

TEST_F(RendererTest, AReusedResultHoldsOnlyWhatWasAsked) {
  RenderResult result;
  renderer_->Render(Request(BasicPose("rest"), 48, kOutputColor | kOutputMask), &result);
  renderer_->Render(Request(BasicPose("rest"), 48, kOutputMask), &result);
  EXPECT_TRUE(result.color.empty());
  RenderPool pool(*right_, 1);
  const auto results = pool.RenderAll({Request(BasicPose("rest"), 48, kOutputColor),
                                       Request(BasicPose("rest"), 48, kOutputMask)});
  EXPECT_TRUE(results[1].color.empty());
  EXPECT_FALSE(results[0].color.empty());
}

TEST_F(RendererTest, WeakPerspectiveDepthIsMetric) {
  RenderRequest request = Request(BasicPose("rest"), 96, kOutputDepth);
  request.camera = MakeCamera(96, 96, ViewPlacement{}, Projection::kWeakPerspective);
  float nearest = INFINITY;
  for (float d : renderer_->Render(request).depth.pixels) nearest = std::min(nearest, d);
  request.pose.translation_m.z = -0.1;
  float pushed = INFINITY;
  for (float d : renderer_->Render(request).depth.pixels) pushed = std::min(pushed, d);
  EXPECT_NEAR(nearest, 0.50, 0.05);  // the palm lies a few cm in front of the target
  EXPECT_NEAR(pushed - nearest, 0.1, 0.005);
}

TEST_F(RendererTest, GreyIsTheLuminanceOfColour) {
  RenderRequest request = Request(BasicPose("relaxed"), 96, kOutputGrey | kOutputColor);
  request.appearance.background_rgb = {0.2, 0.4, 0.6};
  const RenderResult r = renderer_->Render(request);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const double lum = 0.299 * r.color.at(x, y, 0) + 0.587 * r.color.at(x, y, 1) +
                         0.114 * r.color.at(x, y, 2);
      ASSERT_NEAR(r.grey.at(x, y), lum, 1.5);
    }
}

TEST_F(RendererTest, ATextureOfOneColourLooksLikeThatSkinColour) {
  RenderRequest plain = Request(BasicPose("rest"), 96, kOutputColor);
  plain.appearance.skin_rgb = {0.6, 0.3, 0.2};
  RenderRequest textured = plain;
  auto texture = std::make_shared<Image8>(16, 16, 3);
  for (size_t i = 0; i < texture->pixels.size(); i += 3) {
    texture->pixels[i] = 153;  // 0.6
    texture->pixels[i + 1] = 77;
    texture->pixels[i + 2] = 51;
  }
  textured.appearance.texture = texture;
  const Image8 a = renderer_->Render(plain).color, b = renderer_->Render(textured).color;
  for (size_t i = 0; i < a.pixels.size(); ++i) ASSERT_NEAR(a.pixels[i], b.pixels[i], 2);
}

TEST_F(RendererTest, LightingDirectionChangesShading) {
  RenderRequest lit = Request(BasicPose("rest"), 96, kOutputGrey);
  lit.lighting.direction_in_cam = {0, 0, 1};
  RenderRequest side = lit;
  side.lighting.direction_in_cam = {1, 0, 0.1};
  long lit_sum = 0, side_sum = 0;
  for (uint8_t g : renderer_->Render(lit).grey.pixels) lit_sum += g;
  for (uint8_t g : renderer_->Render(side).grey.pixels) side_sum += g;
  EXPECT_GT(lit_sum, 1.2 * side_sum);  // the palm faces the camera
}

TEST_F(RendererTest, BadRequestsAreOptionErrors) {
  EXPECT_THROW(renderer_->Render(Request(BasicPose("rest"), 0)), OptionError);
  RenderRequest none = Request(BasicPose("rest"));
  none.outputs = 0;
  EXPECT_THROW(renderer_->Render(none), OptionError);
  RenderRequest nan = Request(BasicPose("rest"));
  nan.pose.angle(kIndexMcpFlex) = NAN;
  EXPECT_THROW(renderer_->Render(nan), OptionError);
  RenderRequest grey_texture = Request(BasicPose("rest"), 32, kOutputColor);
  grey_texture.appearance.texture = std::make_shared<Image8>(4, 4, 1);
  EXPECT_THROW(renderer_->Render(grey_texture), OptionError);
}

}  // namespace
}  // namespace sleight
