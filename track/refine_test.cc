#include "track/refine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "models/basic_poses.h"
#include "models/rig_loader.h"
#include "render/cv_image.h"
#include "render/landmarks.h"
#include "render/renderer.h"
#include "track/tracker.h"
#include "util/error.h"

namespace sleight {
namespace {

constexpr int kWidth = 320, kHeight = 240;

HandPose TruePose() {
  HandPose p;
  p.translation_m = {0.02, -0.07, -0.55};
  p.roll_deg = 15;
  p.yaw_deg = 10;
  for (Finger f : {Finger::kMiddle, Finger::kRing}) {
    p.mcp_flex(f) = 40;
    p.pip_flex(f) = 50;
  }
  return p;
}

Image8 RenderFrameMask(const HandRig& rig, const HandPose& pose) {
  Renderer renderer(rig);
  RenderRequest request;
  request.pose = pose;
  request.camera.intrinsics = IntrinsicsFromFov(kWidth, kHeight, kDefaultVerticalFovDeg);
  request.camera.cam_from_world = glm::dmat4(1.0);
  return renderer.Render(request).mask;
}

// The frame's mask as the region finder gives it: the box at a working
// resolution of `scale` work pixels per frame pixel.
RegionSilhouette SilhouetteOf(const Image8& frame_mask, double scale, int side) {
  cv::Mat work;
  cv::resize(View(frame_mask), work, cv::Size(), scale, scale, cv::INTER_AREA);
  work = work >= 128;
  const cv::Rect box = cv::boundingRect(work);
  return MakeRegionSilhouette(ToImage(work(box)), box.x, box.y, scale, side);
}

double MeanLandmarkError(const HandLandmarks& a, const HandLandmarks& b) {
  double sum = 0;
  for (int i = 0; i < kNumLandmarks; ++i)
    sum += glm::length(a.image_px[i] - b.image_px[i]);
  return sum / kNumLandmarks;
}

// A basic pose half a metre in front of the camera, turned a little.
HandPose Placed(const char* name) {
  HandPose pose = BasicPose(name);
  pose.translation_m = {0.0, -0.06, -0.5};
  pose.yaw_deg = 10;
  return pose;
}

// Frames whose regions all show `Placed("open")`, tracked as `poses`.
void TrackedOnOpenHand(const HandRig& rig, const std::vector<HandPose>& poses,
                       Track* track, std::vector<FrameObservation>* observations) {
  const int n = int(poses.size());
  track->width = kWidth;
  track->height = kHeight;
  track->frames.assign(n, TrackFrame{});
  observations->assign(n, FrameObservation{});
  const RegionSilhouette open =
      SilhouetteOf(RenderFrameMask(rig, Placed("open")), 0.75, 96);
  for (int k = 0; k < n; ++k) {
    RegionCandidate candidate;
    candidate.circle = {150, 100, 40.0 + k};
    candidate.silhouette = open;
    (*observations)[k].candidates = {candidate};
    track->frames[k].found = true;
    track->frames[k].circle = candidate.circle;
    track->frames[k].pose = poses[k];
  }
}

TEST(RegionSilhouette, MapsMaskPixelsBackToTheFrame) {
  // A 40x20 work mask at half resolution, its corner at work pixel (10, 30).
  const RegionSilhouette s =
      MakeRegionSilhouette(Image8(40, 20, 1, 255), 10, 30, 0.5, 96, 0.25);
  // Padded by 10 work pixels on every side: 60x40, below 96, not reduced.
  EXPECT_EQ(s.mask.width, 60);
  EXPECT_EQ(s.mask.height, 40);
  EXPECT_DOUBLE_EQ(s.scale, 0.5);
  EXPECT_DOUBLE_EQ(s.x0, 0.0);   // (10 - 10) / 0.5
  EXPECT_DOUBLE_EQ(s.y0, 40.0);  // (30 - 10) / 0.5
  EXPECT_EQ(s.mask.at(5, 5), 0);
  EXPECT_EQ(s.mask.at(30, 20), 255);
  // Reduced to a longer side of 30: half again.
  const RegionSilhouette small =
      MakeRegionSilhouette(Image8(40, 20, 1, 255), 10, 30, 0.5, 30, 0.25);
  EXPECT_EQ(small.mask.width, 30);
  EXPECT_DOUBLE_EQ(small.scale, 0.25);
  EXPECT_DOUBLE_EQ(small.x0, 0.0);
}

TEST(PoseRefiner, RecoversAMisplacedBentHandFromItsSilhouette) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const HandPose truth = TruePose();
  const Intrinsics camera = IntrinsicsFromFov(kWidth, kHeight, kDefaultVerticalFovDeg);
  // What the tracker might say: the hand a little off, too far away,
  // turned, with the bent fingers straight.
  HandPose tracked = truth;
  tracked.translation_m += glm::dvec3(0.012, 0.008, 0);
  tracked.translation_m *= 1.12;
  tracked.roll_deg += 12;
  for (Finger f : {Finger::kMiddle, Finger::kRing}) {
    tracked.mcp_flex(f) = 0;
    tracked.pip_flex(f) = 0;
  }
  const RegionSilhouette target = SilhouetteOf(RenderFrameMask(rig, truth), 0.75, 96);
  RefineOptions options;
  options.enabled = true;
  PoseRefiner refiner(rig, HandShape{}, options);
  double before = 0, after = 0;
  int evaluations = 0;
  const HandPose refined =
      refiner.Refine(tracked, target, camera, &before, &after, &evaluations);
  EXPECT_LT(before, 0.75);
  EXPECT_GT(after, 0.88);
  EXPECT_GT(evaluations, 50);
  EXPECT_LE(evaluations, options.wrist_evaluations + options.full_evaluations +
                             options.finger_evaluations + 6);
  const HandLandmarks true_points = ComputeLandmarks(rig, HandShape{}, truth, camera);
  const double error_before =
      MeanLandmarkError(ComputeLandmarks(rig, HandShape{}, tracked, camera), true_points);
  const double error_after =
      MeanLandmarkError(ComputeLandmarks(rig, HandShape{}, refined, camera), true_points);
  EXPECT_LT(error_after, 0.5 * error_before)
      << error_before << " -> " << error_after << " px";
  // The bent fingers bend again.
  HandPose bent = refined;
  EXPECT_GT(bent.mcp_flex(Finger::kMiddle) + bent.pip_flex(Finger::kMiddle), 40);
}

// `tracked` refined with the default options against `truth`'s silhouette.
HandPose RefinedAgainstTruth(const HandRig& rig, const HandPose& truth,
                             const HandPose& tracked) {
  const Intrinsics camera = IntrinsicsFromFov(kWidth, kHeight, kDefaultVerticalFovDeg);
  const RegionSilhouette target = SilhouetteOf(RenderFrameMask(rig, truth), 0.75, 96);
  RefineOptions options;
  options.enabled = true;
  PoseRefiner refiner(rig, HandShape{}, options);
  return refiner.Refine(tracked, target, camera);
}

// A ring finger held against the middle one while the others stay spread
// (what the spread alone cannot follow: it moves the index, ring and little
// fingers together) takes its own abduction, and stays straight.
TEST(PoseRefiner, MovesOneFingerSidewaysOnItsOwn) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandPose truth = TruePose();
  for (Finger f : {Finger::kIndex, Finger::kMiddle, Finger::kRing, Finger::kPinky})
    truth.mcp_flex(f) = truth.pip_flex(f) = truth.dip_flex(f) = 0;
  truth.mcp_abd(Finger::kIndex) = 10;
  truth.mcp_abd(Finger::kRing) = -6;
  truth.mcp_abd(Finger::kPinky) = 20;
  HandPose tracked = truth;
  tracked.mcp_abd(Finger::kRing) = 10;  // as the open hand `5` has it
  HandPose refined = RefinedAgainstTruth(rig, truth, tracked);
  EXPECT_LT(refined.mcp_abd(Finger::kRing), 2) << "the ring finger did not move in";
  EXPECT_NEAR(refined.mcp_abd(Finger::kIndex), 10, 5);
  EXPECT_LT(refined.mcp_flex(Finger::kRing), 15) << "the ring finger bent";
}

// The fingers' spread and the thumb's abduction are refined too: a spread
// hand tracked with its fingers together spreads them again, and a thumb
// held out from the palm moves out (from 5 to about 11 of its 40 degrees:
// the thumb barely changes the outline from the front).
TEST(PoseRefiner, SpreadsTheFingersAndTheThumbAsTheSilhouetteDoes) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  HandPose truth = TruePose();
  for (Finger f : {Finger::kMiddle, Finger::kRing})
    truth.mcp_flex(f) = truth.pip_flex(f) = 0;
  truth.mcp_abd(Finger::kIndex) = 12;
  truth.mcp_abd(Finger::kRing) = 10;
  truth.mcp_abd(Finger::kPinky) = 20;
  truth.thumb_cmc_abd() = 40;
  HandPose tracked = truth;
  for (Finger f : {Finger::kIndex, Finger::kRing, Finger::kPinky}) tracked.mcp_abd(f) = 0;
  tracked.thumb_cmc_abd() = 5;
  HandPose refined = RefinedAgainstTruth(rig, truth, tracked);
  EXPECT_GT(refined.mcp_abd(Finger::kPinky), 8) << "the fingers did not spread";
  EXPECT_GT(refined.thumb_cmc_abd(), 9) << "the thumb did not move out";
}

TEST(RefineTrack, RefinesFramesWithARegionAndLeavesTheRest) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const HandPose truth = TruePose();
  Track track;
  track.width = kWidth;
  track.height = kHeight;
  track.frames.resize(2);
  std::vector<FrameObservation> observations(2);
  RegionCandidate candidate;
  candidate.circle = {150, 100, 40};
  candidate.silhouette = SilhouetteOf(RenderFrameMask(rig, truth), 0.75, 64);
  observations[0].candidates = {candidate};
  HandPose off = truth;
  off.translation_m.x += 0.015;
  track.frames[0].found = true;
  track.frames[0].circle = candidate.circle;
  track.frames[0].pose = off;
  track.frames[1].pose = off;  // no hand: left alone
  RefineOptions options;
  options.enabled = true;
  options.side = 64;
  options.threads = 2;
  const RefineSummary summary =
      RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_EQ(summary.frames, 1);
  EXPECT_GT(summary.mean_iou_after, summary.mean_iou_before);
  EXPECT_LT(std::abs(track.frames[0].pose.translation_m.x - truth.translation_m.x),
            0.006);
  EXPECT_TRUE(track.frames[1].pose == off);
  const Intrinsics camera = IntrinsicsFromFov(kWidth, kHeight, kDefaultVerticalFovDeg);
  EXPECT_LT(
      MeanLandmarkError(track.frames[0].landmarks,
                        ComputeLandmarks(rig, HandShape{}, track.frames[0].pose, camera)),
      1e-9);
}

// Palm or back (issue 14): a left hand's open back, tracked as its palm
// (what a database of front views gives), is turned; a palm tracked as a
// palm stays one. Without the decision both stay palms; with the default
// window (the mean over both frames) both sides are one.
TEST(RefineTrack, DecidesPalmOrBackFromBothSides) {
  const HandRig rig = LoadDefaultRig(Side::kLeft);
  HandPose palm = BasicPose("open");
  palm.translation_m = {0.0, -0.06, -0.5};
  palm.roll_deg = 10;
  palm.yaw_deg = 15;
  const HandPose back = TurnedPose(palm);
  EXPECT_DOUBLE_EQ(back.yaw_deg, -165);
  EXPECT_DOUBLE_EQ(TurnedPose(back).yaw_deg, 15);
  Track track;
  track.width = kWidth;
  track.height = kHeight;
  track.hand = Side::kLeft;
  track.frames.resize(2);
  std::vector<FrameObservation> observations(2);
  const HandPose truths[2] = {back, palm};
  for (int k = 0; k < 2; ++k) {
    RegionCandidate candidate;
    candidate.circle = {150, 100, 40.0 + k};
    candidate.silhouette = SilhouetteOf(RenderFrameMask(rig, truths[k]), 0.75, 96);
    observations[k].candidates = {candidate};
    track.frames[k].found = true;
    track.frames[k].circle = candidate.circle;
    track.frames[k].pose = palm;
    track.frames[k].pose.yaw_deg = 5;  // a little off, as a database view is
  }
  const Track tracked = track;
  RefineOptions options;
  options.enabled = true;
  options.threads = 2;
  options.decide_side = false;
  options.side_window = 1;  // each frame alone: the two frames show different sides
  RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_TRUE(track.frames[0].palm);
  EXPECT_TRUE(track.frames[1].palm);
  EXPECT_EQ(track.frames[0].side_evidence, 0);
  track = tracked;
  options.decide_side = true;
  RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_FALSE(track.frames[0].palm);
  EXPECT_LT(track.frames[0].side_evidence, 0);  // the turned pose fits better
  EXPECT_TRUE(track.frames[1].palm);
  EXPECT_GT(track.frames[1].side_evidence, 0);
  const Intrinsics camera = IntrinsicsFromFov(kWidth, kHeight, kDefaultVerticalFovDeg);
  EXPECT_EQ(PalmFacesCamera(
                ComputeLandmarks(rig, HandShape{}, track.frames[0].pose, camera).image_px,
                Side::kLeft),
            false);
  track = tracked;
  options.side_window = RefineOptions{}.side_window;
  RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_EQ(track.frames[0].palm, track.frames[1].palm);
}

// A frame that classification got wrong (a fist among open hands) is out
// of reach of its own refinement, which keeps the fingers within 70
// degrees of the tracked pose; refined again from its neighbours' poses
// (RefineOptions::neighbour_passes) it takes theirs.
TEST(RefineTrack, FramesTakeTheirNeighboursPosesWhereTheyFitBetter) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const HandPose open = Placed("open"), fist = Placed("fist");
  Track track;
  std::vector<FrameObservation> observations;
  TrackedOnOpenHand(rig, {open, fist, open}, &track, &observations);
  const Track tracked = track;
  RefineOptions options;
  options.enabled = true;
  options.threads = 2;
  options.decide_side = false;
  options.neighbour_passes = 0;
  const RefineSummary alone =
      RefineTrack(rig, HandShape{}, observations, options, &track);
  const auto flexion = [](HandPose p) { return p.mcp_flex(Finger::kMiddle); };
  EXPECT_GT(flexion(track.frames[1].pose), 30) << "the test shows nothing";
  track = tracked;
  options.neighbour_passes = 1;
  const RefineSummary passed =
      RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_LT(flexion(track.frames[1].pose), 15);
  EXPECT_GT(passed.mean_iou_after, alone.mean_iou_after);
  EXPECT_GT(passed.evaluations, alone.evaluations);
  // Here the first pass leaves every frame's start as it was in that pass,
  // so later passes refine nothing again: the same poses, no evaluation
  // more.
  const Track once = track;
  track = tracked;
  options.neighbour_passes = 4;
  const RefineSummary four = RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_EQ(four.evaluations, passed.evaluations);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(track.frames[k].pose, once.frames[k].pose) << k;
}

// A frame tracked as a fist whose region is an open hand, alone (no
// neighbour to take a pose from): its own refinement stays closed; given
// the open configuration as an alternate start (RefineOptions::alternates,
// what the tracker keeps of the runner-up labels), it opens.
TEST(RefineTrack, AlternateConfigurationsReachWhatClassificationMissed) {
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const HandPose open = Placed("open"), fist = Placed("fist");
  Track track;
  std::vector<FrameObservation> observations;
  TrackedOnOpenHand(rig, {fist}, &track, &observations);
  observations[0].candidates[0].alternates = {BasicPose("relaxed"), open};
  const Track tracked = track;
  RefineOptions options;
  options.enabled = true;
  options.threads = 2;
  options.neighbour_passes = 0;
  const RefineSummary alone =
      RefineTrack(rig, HandShape{}, observations, options, &track);
  const auto flexion = [](HandPose p) { return p.mcp_flex(Finger::kMiddle); };
  EXPECT_GT(flexion(track.frames[0].pose), 30) << "the test shows nothing";
  track = tracked;
  options.alternates = 2;
  const RefineSummary with = RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_LT(flexion(track.frames[0].pose), 15);
  EXPECT_TRUE(track.frames[0].palm);
  EXPECT_GT(with.mean_iou_after, alone.mean_iou_after + 0.1);
  EXPECT_GT(with.evaluations, 2 * alone.evaluations);
  // The option reads at most as many alternates as the region has.
  track = tracked;
  options.alternates = 1;
  RefineTrack(rig, HandShape{}, observations, options, &track);
  EXPECT_GT(flexion(track.frames[0].pose), 15);
}

// Keypoints smoothed over time: a frame whose fingertip is off by 30
// pixels among four that agree takes their position; a frame without a
// hand breaks the run, and stays as it was; a window of 1 changes nothing.
TEST(SmoothKeypoints, TakeTheMedianOfTheConsecutiveFramesAround) {
  Track track;
  track.frames.resize(7);
  for (int k = 0; k < 7; ++k) {
    TrackFrame& f = track.frames[k];
    f.found = k != 5;
    for (int l = 0; l < kNumLandmarks; ++l) {
      f.landmarks.image_px[l] = {100.0 + l + k, 200.0};
      f.landmarks.camera_m[l] = {0.01 * l, 0.0, -0.5};
    }
  }
  track.frames[2].landmarks.image_px[8].y += 30;
  track.frames[2].landmarks.camera_m[8].z += 0.1;
  track.frames[5].landmarks.image_px[8].y = -7;
  Track same = track;
  SmoothKeypoints(1, &same);
  EXPECT_EQ(same.frames[2].landmarks.image_px[8].y, 230.0);
  SmoothKeypoints(5, &track);
  EXPECT_DOUBLE_EQ(track.frames[2].landmarks.image_px[8].y, 200.0);
  EXPECT_DOUBLE_EQ(track.frames[2].landmarks.camera_m[8].z, -0.5);
  EXPECT_DOUBLE_EQ(track.frames[2].landmarks.image_px[8].x, 110.0);  // frames 0-4
  // Frame 4's run is frames 2-4 (5 has no hand): x 102, 103, 104.
  EXPECT_DOUBLE_EQ(track.frames[4].landmarks.image_px[0].x, 103.0);
  EXPECT_EQ(track.frames[5].landmarks.image_px[8].y, -7.0);
  // Frame 6 is alone beyond the gap.
  EXPECT_DOUBLE_EQ(track.frames[6].landmarks.image_px[0].x, 106.0);
}

// The shading cue on a rendered frame: the hand's own luminance correlates
// with its render in the true pose better than with the render of the
// other side, fist and open hand alike (the cue the side decision may
// weigh; off by default, README).
TEST(PoseRefiner, ShadingPrefersTheSideShown) {
  const HandRig rig = LoadDefaultRig(Side::kLeft);
  const Intrinsics camera = IntrinsicsFromFov(kWidth, kHeight, kDefaultVerticalFovDeg);
  RefineOptions options;
  PoseRefiner refiner(rig, HandShape{}, options);
  for (const char* name : {"fist", "open"}) {
    for (double yaw : {10.0, 190.0}) {
      HandPose truth = BasicPose(name);
      truth.translation_m = {0.0, -0.06, -0.5};
      truth.yaw_deg = yaw;
      Renderer renderer(rig);
      RenderRequest request;
      request.pose = truth;
      request.camera.intrinsics = camera;
      request.camera.cam_from_world = glm::dmat4(1.0);
      request.outputs = kOutputMask | kOutputGrey;
      const RenderResult frame = renderer.Render(request);
      cv::Mat mask, grey;
      cv::resize(View(frame.mask), mask, cv::Size(), 0.75, 0.75, cv::INTER_AREA);
      cv::resize(View(frame.grey), grey, cv::Size(), 0.75, 0.75, cv::INTER_AREA);
      mask = mask >= 128;
      const cv::Rect box = cv::boundingRect(mask);
      const Image8 grey_box = ToImage(grey(box).clone());
      const RegionSilhouette target = MakeRegionSilhouette(
          ToImage(mask(box).clone()), box.x, box.y, 0.75, 96, 0.25, &grey_box);
      ASSERT_EQ(target.grey.width, target.mask.width);
      const double shown = refiner.Shading(truth, target, camera);
      const double other = refiner.Shading(TurnedPose(truth), target, camera);
      EXPECT_GT(shown, 0.8) << name << " yaw " << yaw;
      EXPECT_GT(shown, other + 0.1) << name << " yaw " << yaw;
    }
  }
}

TEST(RefineOptions, NameTheFieldThatIsWrong) {
  RefineOptions o;
  o.side = 4;
  try {
    o.Check();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "side");
  }
  o = {};
  o.prior_weight = -1;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.side_window = 0;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.neighbour_passes = -1;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.keypoint_window = 4;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.alternates = -1;
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace sleight
