#include "track/tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "fit/synthetic_photo.h"
#include "fit/user_profile.h"
#include "models/collision.h"
#include "models/rig_loader.h"
#include "render/cv_image.h"
#include "synth/generator.h"
#include "synth/sequence.h"
#include "tests/support/test_support.h"
#include "track/silhouette_net.h"
#include "util/error.h"
#include "util/json_file.h"

namespace sleight {
namespace {

// The acceptance test of the tracker on footage of known motion: a user's
// made-up hand, a database rendered with it, a spelled word rendered with a
// seed the database never saw, at 30 fps with fast transitions and noise.
class SyntheticSequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rig_ = new HandRig(LoadDefaultRig(Side::kRight));
    profile_ = new UserProfile(SyntheticProfile(Side::kRight, testing::kTestSeed % 1000));
    const std::string dir = testing::TempDir("tracker-db");
    db_ = new std::string(dir);
    SynthOptions synth;
    synth.per_view = 6;
    synth.seed = testing::kTestSeed;
    // The words are rendered from the library's own letters: its renders
    // alone, as the demo's (another signer's forms are for real hands).
    synth.builtin_forms = false;
    GenerateDatabase(*rig_, *profile_, PoseLibrary::Builtin(), synth, dir);
    model_ = new TrackModel(TrainFromDatabase(*rig_, dir, TrainOptions{}));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete db_;
    delete profile_;
    delete rig_;
  }
  struct Run {
    std::vector<SequenceFrame> truth;
    Track track;
    std::vector<FrameObservation> observed;
  };
  // `paint` (optional) draws on each frame before it is tracked.
  Run TrackWord(const std::string& word, uint64_t seed,
                const TrackerOptions& options = {},
                const std::function<void(Image8*)>& paint = nullptr, int width = 640,
                const TrackModel* model = nullptr, bool back = false) {
    SequenceOptions s;
    s.width = width;
    s.word = word;
    s.seed = seed;
    s.transition_frames = 5;  // fast: a sixth of a second
    const CollisionChecker checker(*rig_, profile_->shape);
    Run run;
    run.truth = PlanSequence(PoseLibrary::Builtin(), checker, s);
    if (back)  // the same motion with the back of the hand to the camera
      for (SequenceFrame& f : run.truth) f.pose = TurnedPose(f.pose);
    const Tracker tracker(model ? *model : *model_, PoseLibrary::Builtin(), checker,
                          profile_->skin, options);
    std::vector<FrameObservation> observed;
    std::vector<FaceBox> faces;
    RenderSequence(*rig_, *profile_, run.truth, s, [&](int k, const Image8& rendered) {
      Image8 rgb = rendered;
      if (paint) paint(&rgb);
      if (k % options.face_interval == 0)
        faces = tracker.DetectFaces(rgb);  // as TrackVideoFile does
      observed.push_back(tracker.Observe(rgb, faces));
    });
    run.track = tracker.Solve(observed, s.width, s.height, s.fps);
    run.observed = std::move(observed);
    return run;
  }
  static std::vector<std::string> Labels(const std::vector<SequenceFrame>& truth) {
    std::vector<std::string> l;
    for (const SequenceFrame& f : truth) l.push_back(f.label);
    return l;
  }
  static double JointRms(const Run& run) {
    double sum = 0;
    long n = 0;
    for (size_t k = 0; k < run.truth.size(); ++k)
      for (int d = 0; d < kNumFingerDofs; ++d, ++n)
        sum += std::pow(
            run.track.frames[k].pose.angles_deg[d] - run.truth[k].pose.angles_deg[d], 2);
    return std::sqrt(sum / n);
  }
  static HandRig* rig_;
  static UserProfile* profile_;
  static TrackModel* model_;
  static std::string* db_;
};
std::string* SyntheticSequence::db_ = nullptr;
HandRig* SyntheticSequence::rig_ = nullptr;
UserProfile* SyntheticSequence::profile_ = nullptr;
TrackModel* SyntheticSequence::model_ = nullptr;

TEST_F(SyntheticSequence, SpelledWordsAreTrackedWithinTheAcceptance) {
  // One word under the sanitizers: the same code on other letters.
  const std::vector<std::string> words =
      testing::kUnderSanitizers ? std::vector<std::string>{"today"}
                                : std::vector<std::string>{"today", "vowel", "shrimp"};
  for (const std::string& word : words) {
    SCOPED_TRACE(word);
    const Run run = TrackWord(word, testing::kTestSeed + 99);
    ASSERT_EQ(run.track.frames.size(), run.truth.size());
    EXPECT_EQ(run.track.frames_with_hand(), int(run.truth.size()));
    const LabelComparison c = CompareLabels(run.track, Labels(run.truth));
    std::printf("%s\n  %s\n  %s\n  accuracy %.3f, recall %.3f, joint RMS %.2f deg\n",
                c.desired.c_str(), c.raw.c_str(), c.filtered.c_str(), c.accuracy(),
                c.recall(), JointRms(run));
    EXPECT_GE(c.accuracy(), 0.95);
    EXPECT_GE(c.recall(), 0.6);  // most held frames get their letter
    EXPECT_LE(JointRms(run), 10.0);
    // The four easy parameters: the wrist within a couple of centimetres
    // and the depth within a few percent on average (weak perspective on a
    // circle that changes with the configuration is approximate).
    double xy = 0, depth = 0, worst_xy = 0, worst_depth = 0, roll = 0;
    for (size_t k = 0; k < run.truth.size(); ++k) {
      roll +=
          std::abs(std::remainder(
              run.track.frames[k].pose.roll_deg - run.truth[k].pose.roll_deg, 360.0)) /
          run.truth.size();
      const glm::dvec3 a = run.track.frames[k].pose.translation_m,
                       b = run.truth[k].pose.translation_m;
      const double e_xy = std::hypot(a.x - b.x, a.y - b.y),
                   e_depth = std::abs(a.z / b.z - 1);
      xy += e_xy / run.truth.size();
      depth += e_depth / run.truth.size();
      worst_xy = std::max(worst_xy, e_xy);
      worst_depth = std::max(worst_depth, e_depth);
    }
    std::printf(
        "  wrist: mean %.1f mm in the image plane (worst %.1f), depth %.1f%% (worst "
        "%.1f%%); in-plane "
        "rotation %.1f degrees\n",
        xy * 1000, worst_xy * 1000, depth * 100, worst_depth * 100, roll);
    EXPECT_LT(roll, 8.0);
    EXPECT_LT(xy, 0.02);
    EXPECT_LT(depth, 0.06);
    EXPECT_LT(worst_xy, 0.06);
    EXPECT_LT(worst_depth, 0.25);
    // The 21 keypoints against the true pose's, in fractions of the true
    // hand's size (wrist to middle-finger MCP), as `eval video` judges them.
    const Intrinsics camera =
        IntrinsicsFromFov(run.track.width, run.track.height, run.track.vertical_fov_deg);
    std::vector<double> errors;
    for (size_t k = 0; k < run.truth.size(); ++k) {
      ASSERT_TRUE(run.track.frames[k].has_landmarks);
      const HandLandmarks truth =
          ComputeLandmarks(*rig_, profile_->shape, run.truth[k].pose, camera);
      const double size =
          glm::distance(truth.image_px[0], truth.image_px[kMiddleMcpLandmark]);
      for (int i = 0; i < kNumLandmarks; ++i)
        errors.push_back(
            glm::distance(run.track.frames[k].landmarks.image_px[i], truth.image_px[i]) /
            size);
    }
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    std::printf("  keypoints: median error %.3f of the hand's size\n",
                errors[errors.size() / 2]);
    EXPECT_LT(errors[errors.size() / 2], 0.15);
  }
}

// The mean distance of the tracked wrist from the true one, in the image
// plane (metres).
double MeanWristError(const std::vector<SequenceFrame>& truth, const Track& track) {
  double sum = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    const glm::dvec3 a = track.frames[k].pose.translation_m,
                     b = truth[k].pose.translation_m;
    sum += std::hypot(a.x - b.x, a.y - b.y) / truth.size();
  }
  return sum;
}

TEST_F(SyntheticSequence, SilhouetteNetworksTrackTheWordToo) {
  // A model with a silhouette network beside the nearest neighbour: the
  // tracker asks it for every frame's regions at once, and the word is
  // still spelled.
  if (!HaveSilhouetteNets()) GTEST_SKIP() << "built without libtorch";
  TrainOptions train;
  train.nets.networks = 1;
  train.nets.epochs = 2;
  train.nets.threads = 2;
  // One network of two epochs (about half its augmented samples right) is
  // much weaker than the default five of four epochs, whose temperature 2
  // gives the networks more weight (those spell the word without a fault,
  // but train for 31 s). At 0.5 the nearest neighbour settles what so weak
  // a network gets wrong; at 2 it spelled 0.885.
  train.nets.temperature = 0.5;
  const TrackModel with_nets = TrainFromDatabase(*rig_, *db_, train);
  ASSERT_FALSE(with_nets.nets.empty());
  std::printf("%s\n", with_nets.nets.summary().ToString().c_str());
  const Run run =
      TrackWord("today", testing::kTestSeed + 99, {}, nullptr, 640, &with_nets);
  const LabelComparison c = CompareLabels(run.track, Labels(run.truth));
  std::printf("%s\n  %s\n  accuracy %.3f\n", c.desired.c_str(), c.filtered.c_str(),
              c.accuracy());
  EXPECT_GE(c.accuracy(), 0.9);
  EXPECT_LE(JointRms(run), 12.0);
}

TEST_F(SyntheticSequence, FollowsTheHandAndNotAFaceBesideIt) {
  // A person filming themselves: their face, larger than the hand and of
  // the same skin, beside it in every frame (issue 14).
  const glm::dvec3 skin(profile_->skin.mean_rgb[0] / 255,
                        profile_->skin.mean_rgb[1] / 255,
                        profile_->skin.mean_rgb[2] / 255);
  // The hand in the middle of a wide frame, the face at the left: larger
  // than the hand, not touching it.
  const auto face = [&](Image8* rgb) { DrawFace(rgb, 140, 240, 250, skin); };
  const Run plain = TrackWord("today", testing::kTestSeed + 11, {}, nullptr, 800);
  const Run beside = TrackWord("today", testing::kTestSeed + 11, {}, face, 800);
  TrackerOptions blind;  // what the tracker did before: the largest skin region
  blind.erase_faces = false;
  blind.candidates = 1;
  const Run taken = TrackWord("today", testing::kTestSeed + 11, blind, face, 800);
  const auto labels = Labels(plain.truth);
  const double a_plain = CompareLabels(plain.track, labels).accuracy();
  const double a_beside = CompareLabels(beside.track, labels).accuracy();
  const double a_taken = CompareLabels(taken.track, labels).accuracy();
  const double w_plain = MeanWristError(plain.truth, plain.track),
               w_beside = MeanWristError(beside.truth, beside.track),
               w_taken = MeanWristError(taken.truth, taken.track);
  std::printf(
      "alone: accuracy %.3f, wrist %.1f mm; beside a face: %.3f, %.1f mm; the largest "
      "region: %.3f, "
      "%.1f mm\n",
      a_plain, 1000 * w_plain, a_beside, 1000 * w_beside, a_taken, 1000 * w_taken);
  EXPECT_GE(a_beside, a_plain - 0.05);
  EXPECT_LT(w_beside, w_plain + 0.005);
  EXPECT_GT(w_taken, 0.05) << "the face was not taken for the hand without the face "
                              "detector: the test shows nothing";
}

TEST_F(SyntheticSequence, FollowsTheHandAndNotALargerSkinColouredThing) {
  // No face to find: a skin-coloured oval (a bare shoulder, a beige
  // cushion) larger than the hand. The database distance and the path's
  // continuity choose the hand.
  const cv::Scalar colour(profile_->skin.mean_rgb[0], profile_->skin.mean_rgb[1],
                          profile_->skin.mean_rgb[2]);
  const auto oval = [&](Image8* rgb) {
    cv::Mat image = View(*rgb);
    cv::ellipse(image, cv::Point(560, 300), cv::Size(75, 150), 10, 0, 360, colour, -1,
                cv::LINE_AA);
  };
  const Run plain = TrackWord("vowel", testing::kTestSeed + 12);
  const Run beside = TrackWord("vowel", testing::kTestSeed + 12, {}, oval);
  TrackerOptions largest;
  largest.candidates = 1;
  const Run taken = TrackWord("vowel", testing::kTestSeed + 12, largest, oval);
  const auto labels = Labels(plain.truth);
  const double a_plain = CompareLabels(plain.track, labels).accuracy();
  const double a_beside = CompareLabels(beside.track, labels).accuracy();
  const double w_beside = MeanWristError(beside.truth, beside.track),
               w_taken = MeanWristError(taken.truth, taken.track);
  std::printf(
      "alone: accuracy %.3f; beside an oval: %.3f, wrist %.1f mm; the largest region: "
      "wrist %.1f mm\n",
      a_plain, a_beside, 1000 * w_beside, 1000 * w_taken);
  EXPECT_GE(a_beside, a_plain - 0.05);
  EXPECT_LT(w_beside, MeanWristError(plain.truth, plain.track) + 0.01);
  EXPECT_GT(w_taken, 0.05)
      << "the oval was not the largest region: the test shows nothing";
}

TEST(SelectHandRegions, PrefersTheRegionThatContinuesAndLooksLikeAHand) {
  // Two regions a frame: a hand moving slowly on the left (close matches)
  // and a larger blob on the right (far from every view).
  std::vector<FrameObservation> frames(6);
  for (int k = 0; k < 6; ++k) {
    RegionCandidate blob, hand;
    blob.circle = {500, 200, 90};
    blob.area_px = 20000;
    blob.match.sample = 0;
    blob.match.distance = 2.5;
    hand.circle = {100 + 3.0 * k, 200, 50};
    hand.area_px = 8000;
    hand.match.sample = 1;
    hand.match.distance = k == 3 ? 2.8 : 0.4;  // one frame where the hand looks odd
    frames[k].candidates = {blob, hand};
    frames[k].Choose(0);
  }
  SelectHandRegions(&frames, 1.0, TrackerOptions{});
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(frames[k].chosen, 1) << "frame " << k;
    EXPECT_DOUBLE_EQ(frames[k].circle.cx, 100 + 3.0 * k);
  }
  // A frame with no region breaks the path; a lone region is taken.
  frames[2].candidates.clear();
  frames[2].found = false;
  SelectHandRegions(&frames, 1.0, TrackerOptions{});
  EXPECT_FALSE(frames[2].found);
  EXPECT_EQ(frames[3].chosen, 1);
}

// The fraction of found frames whose tracked hand shows the camera its palm.
double PalmFraction(const Track& track) {
  long found = 0, palm = 0;
  for (const TrackFrame& f : track.frames)
    if (f.found) ++found, palm += f.palm ? 1 : 0;
  return found ? double(palm) / found : 0;
}

TEST_F(SyntheticSequence, MirroredMatchesShowTheBackOfTheHand) {
  // Issue 14 item 2: the database holds palm views only. A word spelled
  // with the back of the hand to the camera is matched mirrored, and the
  // track shows the back; as it is, the track shows the palm.
  TrackerOptions mirror, as_it_is;
  mirror.mirror_views = true;
  as_it_is.mirror_views = false;
  const uint64_t seed = testing::kTestSeed + 13;
  const Run as_is = TrackWord("today", seed, as_it_is, nullptr, 640, nullptr, true);
  const Run mirrored = TrackWord("today", seed, mirror, nullptr, 640, nullptr, true);
  const Run palm = TrackWord("today", seed, mirror);
  const auto labels = Labels(as_is.truth);
  std::printf(
      "palm shown: back sequence %.3f as it is, %.3f mirrored; palm sequence %.3f\n",
      PalmFraction(as_is.track), PalmFraction(mirrored.track), PalmFraction(palm.track));
  EXPECT_GT(PalmFraction(as_is.track), 0.7) << "the test shows nothing";
  EXPECT_LT(PalmFraction(mirrored.track), 0.3);
  EXPECT_GT(PalmFraction(palm.track), 0.7);
  EXPECT_GE(CompareLabels(mirrored.track, labels).accuracy(),
            CompareLabels(as_is.track, labels).accuracy() - 0.05);
  // Unset, the option follows the side decision: on without refinement
  // (the tracker above), off where refinement decides over a window, on
  // again for a stream, which refines each frame alone.
  TrackerOptions refined;
  refined.refine.enabled = true;
  EXPECT_TRUE(MirrorsViews(TrackerOptions{}, false));
  EXPECT_FALSE(MirrorsViews(refined, false));
  EXPECT_TRUE(MirrorsViews(refined, true));
  refined.refine.side_window = 1;
  EXPECT_TRUE(MirrorsViews(refined, false));
  refined.mirror_views = false;
  EXPECT_FALSE(MirrorsViews(refined, true));
}

// RefineOptions::alternates: with refinement on, each region keeps the
// configurations of the runner-up labels, none the match's own.
TEST_F(SyntheticSequence, RegionsKeepTheRunnerUpConfigurationsForRefinement) {
  TrackerOptions options;
  options.refine.enabled = true;
  options.refine.alternates = 2;
  const Run run = TrackWord("ab", testing::kTestSeed + 17, options);
  int regions = 0;
  for (const FrameObservation& o : run.observed)
    for (const RegionCandidate& c : o.candidates) {
      if (c.match.sample < 0) continue;
      ++regions;
      ASSERT_EQ(c.alternates.size(), 2u);
      // Each is a database view's pose, of another label than the match's.
      for (const HandPose& a : c.alternates) {
        const auto view =
            std::find_if(model_->samples.begin(), model_->samples.end(),
                         [&](const SampleRecord& s) { return s.pose_in_camera == a; });
        ASSERT_NE(view, model_->samples.end());
        EXPECT_NE(view->label, c.match.label);
      }
    }
  EXPECT_GT(regions, 10);
  options.refine.alternates = 0;
  const Run none = TrackWord("ab", testing::kTestSeed + 17, options);
  for (const FrameObservation& o : none.observed)
    for (const RegionCandidate& c : o.candidates) EXPECT_TRUE(c.alternates.empty());
}

TEST_F(SyntheticSequence, FiltersMatter) {
  // Without the majority filter and the minimum transition, more frames are
  // wrong: the filters are doing the work the paper gives them.
  TrackerOptions raw;
  raw.majority_window = 1;
  raw.f_min = 0;
  const Run unfiltered = TrackWord("today", testing::kTestSeed + 5, raw);
  const Run filtered = TrackWord("today", testing::kTestSeed + 5);
  const auto labels = Labels(filtered.truth);
  EXPECT_LE(CompareLabels(unfiltered.track, labels).accuracy(),
            CompareLabels(filtered.track, labels).accuracy());
  // Every transition the tracker makes takes at least f_min frames.
  const auto& frames = filtered.track.frames;
  for (size_t k = 1; k < frames.size(); ++k) {
    if (!frames[k - 1].letter.empty() && !frames[k].letter.empty()) {
      EXPECT_EQ(frames[k - 1].letter, frames[k].letter) << "abrupt change at frame " << k;
    }
  }
}

TEST_F(SyntheticSequence, StreamedFramesAreFinalAfterTheLatencyAndMatchTheWholeVideo) {
  // Issue 14 item 6: live tracking. Each frame comes out window / 2 + f_min
  // frames after it went in, with the letter the whole video gives it and
  // nearly the same pose.
  const Run run = TrackWord("today", testing::kTestSeed + 11);
  const CollisionChecker checker(*rig_, profile_->shape);
  const Tracker tracker(*model_, PoseLibrary::Builtin(), checker, profile_->skin);
  StreamingSolver stream(tracker, 640, 480, 30);
  EXPECT_EQ(stream.latency(),
            TrackerOptions{}.majority_window / 2 + TrackerOptions{}.f_min);
  std::vector<TrackFrame> out;
  for (size_t k = 0; k < run.observed.size(); ++k) {
    const std::vector<TrackFrame> now = stream.Add(run.observed[k]);
    // Nothing for the first `latency` frames, then exactly one: frame k - latency.
    ASSERT_EQ(now.size(), k < size_t(stream.latency()) ? 0u : 1u) << k;
    for (const TrackFrame& f : now) {
      EXPECT_EQ(f.index, int(k) - stream.latency());
      out.push_back(f);
    }
  }
  for (const TrackFrame& f : stream.Finish()) out.push_back(f);
  ASSERT_EQ(out.size(), run.track.frames.size());
  int close = 0;
  double worst_mm = 0;
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].letter, run.track.frames[k].letter) << "frame " << k;
    const double mm = 1000 * glm::distance(out[k].pose.translation_m,
                                           run.track.frames[k].pose.translation_m);
    worst_mm = std::max(worst_mm, mm);
    close += mm < 2;
  }
  EXPECT_GE(close, int(0.9 * out.size())) << "worst " << worst_mm << " mm";
  EXPECT_EQ(stream.track().frames.size(), out.size());
  EXPECT_EQ(stream.track().labels, model_->labels);
}

TEST_F(SyntheticSequence, TrackFilesRoundTrip) {
  const Run run = TrackWord("ab", testing::kTestSeed + 7);
  const std::string path = testing::TempDir("track-file") + "/t.json";
  WriteTrack(path, run.track);
  const Track back = ReadTrack(path);
  ASSERT_EQ(back.frames.size(), run.track.frames.size());
  for (size_t k = 0; k < back.frames.size(); ++k) {
    EXPECT_EQ(back.frames[k].letter, run.track.frames[k].letter);
    EXPECT_NEAR(back.frames[k].pose.translation_m.z,
                run.track.frames[k].pose.translation_m.z, 1e-9);
    EXPECT_NEAR(back.frames[k].confidence, run.track.frames[k].confidence, 1e-9);
    ASSERT_TRUE(back.frames[k].has_landmarks);
    for (int i = 0; i < kNumLandmarks; ++i)
      EXPECT_NEAR(glm::distance(back.frames[k].landmarks.image_px[i],
                                run.track.frames[k].landmarks.image_px[i]),
                  0, 1e-9);
  }
  EXPECT_EQ(back.hand, run.track.hand);
  EXPECT_EQ(back.labels, model_->labels);
  // From the hostile run (#18 item 8): an unknown key, a letter the model
  // cannot give, a camera in another frame, a label twice; each names the key.
  const Json good = ReadJsonFile(path);
  const auto error = [&](const std::function<void(Json&)>& edit) {
    Json j = good;
    edit(j);
    return testing::ErrorOf([&] { TrackFromJson(JsonView(j, "t.json")); });
  };
  EXPECT_NE(
      error([](Json& j) { j["colour"] = 1; }).find("t.json: key 'colour': unknown key"),
      std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["frames"][0]["extra"] = 1;
            }).find("key 'frames[0].extra': unknown key"),
            std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["frames"][3]["letter"] = "j";
            }).find("key 'frames[3].letter': 'j' is not one of the track's labels (a, b"),
            std::string::npos);
  EXPECT_NE(
      error([](Json& j) { j["frames"][0]["raw"] = "zz"; }).find("'zz' is not one of"),
      std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["camera"]["cam_from_world"][0][3] = 0.1;
            }).find("key 'camera.cam_from_world': expected the identity"),
            std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["labels"].push_back("a");
            }).find("the label 'a' is listed twice"),
            std::string::npos);
  // A labels file: a byte-order mark is not part of the first label, and a
  // label the model cannot give (uppercase, or another letter) names its line.
  EXPECT_EQ(ParseLabels("\xEF\xBB\xBF"
                        "a\n-\nb\n",
                        "l.txt"),
            (std::vector<std::string>{"a", "", "b"}));
  EXPECT_NO_THROW(CheckLabelsKnown({"a", "", "b"}, model_->labels, "l.txt"));
  EXPECT_NE(testing::ErrorOf([&] {
              CheckLabelsKnown({"a", "", "A"}, model_->labels, "l.txt");
            }).find("l.txt: line 3: 'A' is not one of the model's labels (a, b"),
            std::string::npos);
  // A model written and read back tracks the same.
  const std::string model_path = testing::TempDir("model-file") + "/m.bin";
  model_->Write(model_path);
  const TrackModel again = TrackModel::Read(model_path);
  EXPECT_EQ(again.samples.size(), model_->samples.size());
  EXPECT_EQ(again.ambiguous_views, model_->ambiguous_views);
}

}  // namespace
}  // namespace sleight
