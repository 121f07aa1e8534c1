// Each stage of Tracker::Solve on inputs made by hand (tracker_stages.h).
#include "track/tracker_stages.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sleight {
namespace {

// A frame whose chosen region matched `sample` at `distance`.
FrameObservation Matched(long sample, int label, double distance = 0.1) {
  FrameObservation f;
  f.found = true;
  f.match.sample = sample;
  f.match.label = label;
  f.match.distance = distance;
  f.circle = {320, 240, 50};
  return f;
}

// A sample of `label` seen at 0.5 m by a camera of focal length 500 px, its
// circle of radius 50 px at (100, 100), the wrist 40 px below the centre.
SampleRecord Sample(int label, int view = 0) {
  SampleRecord s;
  s.label = label;
  s.view = view;
  s.has_pose = true;
  s.pose_in_camera.translation_m = {0, 0, -0.5};
  s.focal_px = 500;
  s.circle = {100, 100, 50};
  s.wrist_u = 100;
  s.wrist_v = 140;
  s.ellipse.major = 60;
  s.ellipse.minor = 30;  // axis ratio 2: the full rotation gain
  return s;
}

TEST(MajorityFilter, NeedsAnAbsoluteMajorityOfTheWindow) {
  // 5 a's, then noise, then 5 b's; window 5.
  const std::vector<int> raw{0, 0, 0, 0, 0, 1, -1, 2, 1, 1, 1, 1, 1};
  const std::vector<int> f = MajorityFilter(raw, 5);
  EXPECT_EQ(f[2], 0);
  EXPECT_EQ(f[6], -1);  // window {0, 1, -1, 2, 1}: no letter has 3 of 5
  EXPECT_EQ(f[10], 1);
  // An isolated wrong frame inside a run is outvoted.
  const std::vector<int> g = MajorityFilter({0, 0, 0, 3, 0, 0, 0}, 5);
  EXPECT_EQ(g[3], 0);
}

TEST(MinimumTransition, WidensAbruptChanges) {
  std::vector<int> l{0, 0, 0, 0, 0, 1, 1, 1, 1, 1};  // a -> b with no frame between
  EnforceMinimumTransition(&l, 4);
  EXPECT_EQ(l, (std::vector<int>{0, 0, 0, -1, -1, -1, -1, 1, 1, 1}));
  std::vector<int> slow{0, 0, -1, -1, -1, -1, 1, 1};  // already 4 frames: unchanged
  EnforceMinimumTransition(&slow, 4);
  EXPECT_EQ(slow, (std::vector<int>{0, 0, -1, -1, -1, -1, 1, 1}));
  std::vector<int> same{0, 0, -1, 0, 0};  // the same letter again is no transition
  EnforceMinimumTransition(&same, 4);
  EXPECT_EQ(same, (std::vector<int>{0, 0, -1, 0, 0}));
}

TEST(DecideFrames, AmbiguousViewsKeepThePreviousLetterUntilAnUnfamiliarFrame) {
  TrackModel model;
  model.labels = {"w", "v"};
  model.samples = {Sample(0), Sample(1, 0), Sample(1, 1)};
  model.ambiguous_views[{1, 0}] = {0};  // v's view 0 looks like a w
  // w, v's ambiguous view (stays w), no hand, the ambiguous view again (v:
  // nothing carried across), v's other view, a match too far.
  std::vector<FrameObservation> frames{Matched(0, 0), Matched(1, 1), FrameObservation{},
                                       Matched(1, 1), Matched(2, 1), Matched(2, 1, 5.0)};
  const FrameDecisions d = DecideFrames(frames, model, 1.0, 1, 0);
  EXPECT_EQ(d.raw, (std::vector<int>{0, 1, -1, 1, 1, -1}));
  EXPECT_EQ(d.letters, (std::vector<int>{0, 0, -1, 1, 1, -1}));
  // The filters run after: the w -> v change widened to 2 frames.
  const FrameDecisions filtered = DecideFrames(frames, model, 1.0, 3, 2);
  EXPECT_EQ(filtered.raw, d.raw);
  EXPECT_EQ(filtered.letters, (std::vector<int>{0, -1, -1, 1, 1, -1}));
}

TEST(FamiliarConfigurations, TheLettersOrTheMatchedSamplesOwn) {
  const PoseLibrary& library = PoseLibrary::Builtin();
  TrackModel model;
  model.labels = {"a", "b", "mine"};  // "mine" is no library entry
  model.samples = {Sample(0), Sample(1), Sample(2)};
  for (SampleRecord& s : model.samples) s.pose_in_camera.angles_deg[3] = 11 + s.label;
  const std::vector<FrameObservation> frames{Matched(0, 0), Matched(0, 0), Matched(2, 2),
                                             FrameObservation{}};
  const std::vector<int> letters{0, 1, 2,
                                 -1};  // frame 1 became b though its match is an a
  const std::vector<HandPose> library_poses =
      FamiliarConfigurations(frames, letters, model, library, false);
  EXPECT_EQ(library_poses[0].angles_deg, library.Get("a").pose.angles_deg);
  EXPECT_EQ(library_poses[1].angles_deg, library.Get("b").pose.angles_deg);
  EXPECT_EQ(library_poses[2].angles_deg[3], 13);  // not in the library: the sample's own
  EXPECT_EQ(library_poses[3].angles_deg, HandPose{}.angles_deg);
  const std::vector<HandPose> sample_poses =
      FamiliarConfigurations(frames, letters, model, library, true);
  EXPECT_EQ(sample_poses[0].angles_deg[3], 11);
  EXPECT_EQ(sample_poses[1].angles_deg,
            library.Get("b").pose.angles_deg);  // the sample is not a b
}

// A change of letter between frames 1 and 7 with a planned key between
// them; `plan_calls` counts the planner's calls.
struct Transition {
  HandPose a, via, b;
  TransitionPlan plan;
  int plan_calls = 0;
  std::vector<int> letters{-1, 0, -1, -1, -1, -1, -1, 1, -1};
  Transition() {
    via.angles_deg[0] = 40;
    b.angles_deg[0] = 20;
    plan.keys = {HandPose{}, via, HandPose{}};  // its ends give way to the frames' own
  }
  std::vector<HandPose> Interpolated() {
    std::vector<HandPose> config(letters.size());
    config[1] = a;
    config[7] = b;
    InterpolateConfigurations(
        letters,
        [this](int from, int to) -> const TransitionPlan& {
          EXPECT_EQ(from, 0);
          EXPECT_EQ(to, 1);
          ++plan_calls;
          return plan;
        },
        HandPose{}, &config);
    return config;
  }
};

// Section 3 and the README: between two letters the fingers pass through
// the planned key, key i of m at frame round(1 + 6 i / m) (here frame 4);
// the ends are held.
TEST(InterpolateConfigurations, ThroughThePlannedKeysAndHeldAtTheEnds) {
  Transition t;
  const std::vector<HandPose> config = t.Interpolated();
  EXPECT_EQ(t.plan_calls, 1);
  const std::vector<double> expected{0,         0,        40.0 / 3, 80.0 / 3, 40,
                                     100.0 / 3, 80.0 / 3, 20,       20};
  for (size_t k = 0; k < config.size(); ++k)
    EXPECT_NEAR(config[k].angles_deg[0], expected[k], 1e-9) << k;
  // The same letter again: straight, no plan.
  std::vector<HandPose> straight{t.a, HandPose{}, t.a};
  straight[2].angles_deg[0] = 10;
  InterpolateConfigurations(
      {0, -1, 0},
      [](int, int) -> const TransitionPlan& {
        ADD_FAILURE() << "a plan for no change of letter";
        static const TransitionPlan none;
        return none;
      },
      HandPose{}, &straight);
  EXPECT_NEAR(straight[1].angles_deg[0], 5, 1e-9);
  // No letter anywhere: the rest configuration.
  std::vector<HandPose> none(3);
  InterpolateConfigurations({-1, -1, -1}, nullptr, t.via, &none);
  for (const HandPose& p : none) EXPECT_EQ(p.angles_deg[0], 40);
}

TEST(MatchViews, ReadsTheSamplesGeometryWhereTheMatchIsTheLetter) {
  std::vector<SampleRecord> samples{Sample(0), Sample(1)};
  samples[0].pose_in_camera.yaw_deg = 30;
  samples[0].pose_in_camera.roll_deg = 10;
  samples[0].ellipse.angle_deg = 80;
  std::vector<FrameObservation> frames{Matched(0, 0), Matched(1, 1), Matched(0, 0)};
  frames[0].ellipse.angle_deg = 100;  // turned 20 degrees from the view's
  frames[2].ellipse.angle_deg = 175;  // -85 degrees: an axis has no direction
  const MatchedViews views = MatchViews(frames, {0, 0, 0}, samples, 1.15, 1.8);
  EXPECT_EQ(views.matched,
            (std::vector<bool>{true, false, true}));  // frame 1's match is no a
  const ViewGeometry& g = views.geometry[0];
  EXPECT_EQ(g.yaw, 30);
  EXPECT_NEAR(g.size, 0.5 * 50 / 500, 1e-12);
  EXPECT_NEAR(g.offset_u, 0, 1e-12);
  EXPECT_NEAR(g.offset_v, 0.8, 1e-12);
  EXPECT_EQ(g.rotation_gain, 1);  // axis ratio 2 >= 1.8
  EXPECT_NEAR(views.roll_target_deg[0], 30, 1e-12);
  EXPECT_NEAR(views.roll_target_deg[2], 10 - 85, 1e-12);
  samples[0].ellipse.minor = 60;  // round: no rotation gain
  EXPECT_EQ(MatchViews(frames, {0, 0, 0}, samples, 1.15, 1.8).geometry[0].rotation_gain,
            0);
}

TEST(FillViews, InterpolatesOrFacesTheCameraAtTheTypicalSize) {
  MatchedViews views{{false, true, false, true},
                     std::vector<ViewGeometry>(4),
                     std::vector<double>(4, 0)};
  views.geometry[1].yaw = 170;
  views.geometry[3].yaw = -170;  // the shorter way round, through 180
  views.geometry[1].size = 0.04;
  views.geometry[3].size = 0.06;
  const std::vector<ViewGeometry> filled = FillViews(views, {});
  EXPECT_EQ(filled[0].yaw, 170);
  EXPECT_NEAR(filled[2].yaw, 180, 1e-12);
  EXPECT_NEAR(filled[2].size, 0.05, 1e-12);
  EXPECT_NEAR(filled[3].size, 0.06, 1e-12);
  const MatchedViews none{
      {false, false}, std::vector<ViewGeometry>(2), std::vector<double>(2, 0)};
  const std::vector<ViewGeometry> front =
      FillViews(none, {Sample(0), Sample(0), Sample(1)});
  EXPECT_NEAR(front[1].size, 0.05, 1e-12);
  EXPECT_EQ(front[1].offset_v, 0.7);
  EXPECT_EQ(FillViews(none, {})[0].size, 0.06);
}

TEST(InPlaneRotation, FollowsTheTargetsByTheGainAndInterpolates) {
  MatchedViews views{
      {true, false, true, true}, std::vector<ViewGeometry>(4), {10, 0, 90, 90}};
  views.geometry[2].rotation_gain = 0.5;
  views.geometry[3].rotation_gain = 0.5;
  const std::vector<double> w = InPlaneRotation(views);
  EXPECT_NEAR(w[0], 10, 1e-12);  // the first matched frame takes its target
  EXPECT_NEAR(w[2], 50, 1e-12);  // halfway to 90
  EXPECT_NEAR(w[3], 70, 1e-12);
  EXPECT_NEAR(w[1], 30, 1e-12);  // interpolated
  // Across +-180 the shorter way: from 170 halfway to -170 is 180.
  const MatchedViews wrap{{true, true}, std::vector<ViewGeometry>(2), {170, -170}};
  MatchedViews half = wrap;
  half.geometry[1].rotation_gain = 0.5;
  EXPECT_NEAR(InPlaneRotation(half)[1], 180, 1e-12);
  EXPECT_EQ(InPlaneRotation(MatchedViews{{false}, {ViewGeometry{}}, {45}})[0], 0);
}

TEST(WristPositions, DepthFromTheRadiusAndTheOffsetTurnedInThePlane) {
  const Intrinsics camera = IntrinsicsFromFov(640, 480, 30);
  std::vector<FrameObservation> frames(3);
  frames[0] = Matched(0, 0);
  frames[0].circle = {camera.cx, camera.cy, 50};
  frames[2] = frames[0];
  frames[2].circle.radius = 25;  // twice as far
  ViewGeometry g;
  g.size = 0.05;
  g.offset_v = 1;  // the wrist one radius below the centre in the view
  const std::vector<ViewGeometry> views(3, g);
  const double z = 0.05 * camera.fy / 50;
  const std::vector<glm::dvec3> w = WristPositions(frames, views, {0, 0, 0}, camera);
  EXPECT_NEAR(w[0].z, -z, 1e-12);
  EXPECT_NEAR(w[0].x, 0, 1e-12);
  EXPECT_NEAR(w[0].y, -50 / camera.fy * z, 1e-12);  // below: image v down, camera y up
  EXPECT_NEAR(w[2].z, -2 * z, 1e-12);
  EXPECT_NEAR(w[1].z, -1.5 * z, 1e-12);  // no hand: interpolated
  // Turned 90 degrees counter-clockwise on screen, the wrist is to the right of the
  // centre.
  const std::vector<glm::dvec3> turned =
      WristPositions(frames, views, {90, 90, 90}, camera);
  EXPECT_NEAR(turned[0].x, 50 / camera.fx * z, 1e-12);
  EXPECT_NEAR(turned[0].y, 0, 1e-12);
  const std::vector<glm::dvec3> none =
      WristPositions(std::vector<FrameObservation>(2), views, {0, 0}, camera);
  EXPECT_EQ(none[1], glm::dvec3(0, 0, -kDefaultCameraDistanceM));
}

TEST(SmoothGeometry, ExponentialAndTheShorterWayRound) {
  ViewGeometry a, b;
  a.yaw = 170;
  b.yaw = -170;
  const std::vector<SmoothedGeometry> s = SmoothGeometry(
      {glm::dvec3(0, 0, -1), glm::dvec3(0, 0, -0.5)}, {a, b}, {0, 20}, 0.5);
  EXPECT_EQ(s[0].wrist_m, glm::dvec3(0, 0, -1));  // the first frame as it is
  EXPECT_NEAR(s[1].wrist_m.z, -0.75, 1e-12);
  EXPECT_NEAR(s[1].roll_deg, 10, 1e-12);
  EXPECT_NEAR(s[1].yaw_deg, 180, 1e-12);  // 170 + half of 20, not 0
  const std::vector<SmoothedGeometry> none =
      SmoothGeometry({glm::dvec3(0), glm::dvec3(1)}, {a, b}, {0, 20}, 0);
  EXPECT_EQ(none[1].wrist_m, glm::dvec3(1));
  EXPECT_NEAR(none[1].yaw_deg, -170, 1e-12);
}

}  // namespace
}  // namespace sleight
