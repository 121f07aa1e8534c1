#include "synth/sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "models/kinematics.h"
#include "models/rig_loader.h"
#include "models/transitions.h"
#include "synth/perturbation.h"
#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

class SequenceTest : public ::testing::Test {
 protected:
  SequenceTest()
      : rig_(LoadDefaultRig(Side::kRight)),
        profile_(SyntheticProfile(Side::kRight, 3)),
        checker_(rig_, profile_.shape) {
    options_.seed = testing::kTestSeed;
  }
  std::vector<SequenceFrame> Plan(const SequenceOptions& options) const {
    return PlanSequence(PoseLibrary::Builtin(), checker_, options);
  }
  // The palm centre (wrist and knuckles) of a pose, in the world.
  glm::dvec3 Palm(const HandPose& pose) const {
    const PosedSkeleton s = PoseSkeleton(rig_, profile_.shape, pose);
    glm::dvec3 knuckles(0.0);
    for (int j : {kIndexProximal, kMiddleProximal, kRingProximal, kPinkyProximal})
      knuckles += s.joint_in_world(j) / 4.0;
    return 0.5 * (s.joint_in_world(kWrist) + knuckles);
  }
  HandRig rig_;
  UserProfile profile_;
  CollisionChecker checker_;
  SequenceOptions options_;
};

// The letters of consecutive runs of one label, transitions ("") left out.
std::string Spelled(const std::vector<SequenceFrame>& frames) {
  std::string word;
  std::string last = "";
  for (const SequenceFrame& f : frames) {
    if (!f.label.empty() && f.label != last) word += f.label;
    last = f.label;
  }
  return word;
}

TEST_F(SequenceTest, FramesAndLabelsInOrder) {
  const std::vector<SequenceFrame> frames =
      Plan(options_);  // "today", 10 held, 6 between, 6 lead
  ASSERT_EQ(frames.size(), size_t(5 * 10 + 2 * 6 + 4 * 6));
  EXPECT_EQ(Spelled(frames), "today");
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].index, int(i));
  for (int i = 0; i < 16; ++i) EXPECT_EQ(frames[i].label, "t");
  for (int i = 16; i < 22; ++i) EXPECT_EQ(frames[i].label, "") << i;
  EXPECT_EQ(frames[22].label, "o");
  for (size_t i = frames.size() - 16; i < frames.size(); ++i)
    EXPECT_EQ(frames[i].label, "y");
  // A hold keeps its configuration; only the view drifts.
  for (int i = 1; i < 16; ++i)
    EXPECT_EQ(frames[i].pose.angles_deg, frames[0].pose.angles_deg);
  EXPECT_NE(frames[0].pose.translation_m, frames[15].pose.translation_m);
  const std::string labels = SequenceLabelsText(frames);
  EXPECT_EQ(labels.substr(0, 4), "t\nt\n");
  EXPECT_EQ(std::count(labels.begin(), labels.end(), '\n'), long(frames.size()));

  SequenceOptions one = options_;
  one.word = "a";
  EXPECT_EQ(Plan(one).size(), size_t(10 + 2 * 6));
  one.word = "hello";  // a double letter moves between its two occurrences too
  EXPECT_EQ(Spelled(Plan(one)), "hello");
}

TEST_F(SequenceTest, LibraryLettersExactlyWithoutPerturbation) {
  SequenceOptions o = options_;
  o.word = "gl";
  o.perturbation_scale = 0;
  const std::vector<SequenceFrame> frames = Plan(o);
  const PoseLibrary& library = PoseLibrary::Builtin();
  EXPECT_EQ(frames.front().pose.angles_deg, library.Get("g").pose.angles_deg);
  EXPECT_EQ(frames.back().pose.angles_deg, library.Get("l").pose.angles_deg);
  // g is signed pointing sideways (roll 90); the drift adds at most roll_range_deg.
  EXPECT_NEAR(frames.front().pose.roll_deg, library.Get("g").pose.roll_deg,
              o.roll_range_deg + 1e-9);
  EXPECT_NEAR(frames.back().pose.roll_deg, library.Get("l").pose.roll_deg,
              o.roll_range_deg + 1e-9);
  // The palm centre stays about straight ahead at the asked distance.
  for (const SequenceFrame& f : frames) {
    const glm::dvec3 palm = Palm(f.pose);
    EXPECT_NEAR(-palm.z, o.distance_m, o.distance_m * o.distance_jitter + 1e-6);
    EXPECT_LT(std::abs(palm.x), 0.1);
  }
}

TEST_F(SequenceTest, TransitionsPassThroughDisengagements) {
  SequenceOptions o = options_;
  o.word = "to";
  o.perturbation_scale = 0;
  o.transition_frames = 9;
  const std::vector<SequenceFrame> frames = Plan(o);
  const PoseLibrary& library = PoseLibrary::Builtin();
  const HandPose t = library.Get("t").pose, o_pose = library.Get("o").pose,
                 out = library.Get("t-out").pose;
  double nearest = INFINITY, straight = INFINITY;
  int transition = 0;
  for (const SequenceFrame& f : frames) {
    if (!f.label.empty()) continue;
    nearest = std::min(nearest, std::sqrt(ConfigurationDistance2(f.pose, out)));
    const double s = double(++transition) / (o.transition_frames + 1);
    straight = std::min(
        straight, std::sqrt(ConfigurationDistance2(Interpolate(t, o_pose, s), out)));
  }
  EXPECT_EQ(transition, o.transition_frames);
  // Some frame is close to t-out, much closer than a straight t -> o path comes.
  EXPECT_LT(nearest, 0.25 * straight)
      << "nearest " << nearest << " deg, straight " << straight << " deg";
  // And no transition frame collides deeply.
  for (const SequenceFrame& f : frames)
    EXPECT_FALSE(checker_.Collides(f.pose)) << f.index;
}

TEST_F(SequenceTest, SameSeedSamePlanOtherSeedOther) {
  const std::vector<SequenceFrame> a = Plan(options_), b = Plan(options_);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].pose, b[i].pose);
  SequenceOptions other = options_;
  other.seed = options_.seed + 1;
  const std::vector<SequenceFrame> c = Plan(other);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(a[0].pose.angles_deg, c[0].pose.angles_deg);
  EXPECT_NE(a[0].pose.translation_m, c[0].pose.translation_m);
}

TEST_F(SequenceTest, BadOptionsNameTheField) {
  for (const char* word : {"jam", "zoo", "Hi", "a b", ""}) {
    SequenceOptions o = options_;
    o.word = word;
    const std::string error = testing::ErrorOf([&] { Plan(o); });
    EXPECT_NE(error.find("word: "), std::string::npos) << word << ": " << error;
    EXPECT_THROW(Plan(o), OptionError);
  }
  SequenceOptions o = options_;
  o.word = "jam";
  EXPECT_NE(testing::ErrorOf([&] { o.Check(); }).find("'j'"), std::string::npos);
  // A letter outside ASCII is named whole, not as a lone invalid byte (#18 item 10).
  o.word =
      "\xC3\xA4"
      "b";  // "äb"
  EXPECT_NE(testing::ErrorOf([&] { o.Check(); }).find("word: '\xC3\xA4' is not a letter"),
            std::string::npos);
  o = options_;
  o.hold_frames = 0;
  EXPECT_NE(testing::ErrorOf([&] { o.Check(); }).find("hold_frames"), std::string::npos);
  o = options_;
  o.fps = 0;
  EXPECT_NE(testing::ErrorOf([&] { o.Check(); }).find("fps"), std::string::npos);
}

TEST_F(SequenceTest, RenderedHandIsWhereTheTruthSays) {
  SequenceOptions o = options_;
  o.word = "gap";  // sideways, upright, pointing down
  o.width = 192;
  o.height = 144;
  o.hold_frames = 2;
  o.transition_frames = 3;
  o.lead_frames = 0;
  const std::vector<SequenceFrame> planned = Plan(o);
  // The truth file carries what was rendered.
  const std::string path = testing::TempDir("sequence") + "/truth.json";
  WriteSequenceTruth(path, MakeSequenceTruth(o, profile_, planned));
  const SequenceTruth truth = ReadSequenceTruth(path);
  ASSERT_EQ(truth.frames.size(), planned.size());
  EXPECT_EQ(truth.word, "gap");
  EXPECT_EQ(truth.camera.cam_from_world, glm::dmat4(1.0));
  EXPECT_EQ(truth.camera.intrinsics.width, 192);
  for (size_t i = 0; i < planned.size(); ++i) {
    EXPECT_EQ(truth.frames[i].pose, planned[i].pose);
    EXPECT_EQ(truth.frames[i].label, planned[i].label);
  }

  int rendered = 0;
  RenderSequence(rig_, profile_, planned, o, [&](int index, const Image8& rgb) {
    ++rendered;
    ASSERT_EQ(rgb.width, 192);
    ASSERT_EQ(rgb.height, 144);
    ASSERT_EQ(rgb.channels, 3);
    // The background is the colour of the corners; the hand is what differs.
    const uint8_t* corner = &rgb.at(0, 0);
    long hand = 0;
    double cu = 0, cv = 0;
    Image8 mask(rgb.width, rgb.height, 1);
    for (int y = 0; y < rgb.height; ++y)
      for (int x = 0; x < rgb.width; ++x) {
        int diff = 0;
        for (int c = 0; c < 3; ++c)
          diff += std::abs(int(rgb.at(x, y, c)) - int(corner[c]));
        if (diff > 45) {
          mask.at(x, y) = 255;
          ++hand, cu += x, cv += y;
        }
      }
    const double fraction = double(hand) / (rgb.width * rgb.height);
    EXPECT_GT(fraction, 0.03) << "frame " << index << " is (nearly) blank";
    EXPECT_LT(fraction, 0.6) << "frame " << index;
    const glm::dvec2 palm = truth.camera.Project(Palm(truth.frames[index].pose));
    const int u = int(palm.x), v = int(palm.y);
    ASSERT_TRUE(u >= 0 && v >= 0 && u < rgb.width && v < rgb.height) << "frame " << index;
    bool on_hand = false;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx)
        on_hand |= mask.at(std::clamp(u + dx, 0, rgb.width - 1),
                           std::clamp(v + dy, 0, rgb.height - 1)) != 0;
    EXPECT_TRUE(on_hand) << "frame " << index << ": palm projects to " << u << "," << v;
    EXPECT_LT(std::hypot(cu / hand - palm.x, cv / hand - palm.y), 0.25 * rgb.height)
        << "frame " << index;
  });
  EXPECT_EQ(rendered, int(planned.size()));
}

TEST_F(SequenceTest, MalformedTruthNamesTheKey) {
  SequenceOptions o = options_;
  o.word = "ab";
  o.hold_frames = 1;
  o.transition_frames = 1;
  o.lead_frames = 0;
  const std::string dir = testing::TempDir("sequence");
  WriteSequenceTruth(dir + "/t.json", MakeSequenceTruth(o, profile_, Plan(o)));
  Json json = ReadJsonFile(dir + "/t.json");
  json["frames"][1]["index"] = 5;
  WriteJsonFile(dir + "/bad-index.json", json);
  std::string error =
      testing::ErrorOf([&] { ReadSequenceTruth(dir + "/bad-index.json"); });
  EXPECT_NE(error.find("bad-index.json"), std::string::npos) << error;
  EXPECT_NE(error.find("frames[1].index"), std::string::npos) << error;
  json = ReadJsonFile(dir + "/t.json");
  json.erase("camera");
  WriteJsonFile(dir + "/no-camera.json", json);
  error = testing::ErrorOf([&] { ReadSequenceTruth(dir + "/no-camera.json"); });
  EXPECT_NE(error.find("camera"), std::string::npos) << error;
  EXPECT_THROW(ReadSequenceTruth(dir + "/no-camera.json"), FileError);
  EXPECT_THROW(ReadSequenceTruth(dir + "/missing.json"), FileError);
}

}  // namespace
}  // namespace sleight
