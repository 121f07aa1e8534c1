#include "track/reference_landmarks.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

// A reference hand: the wrist at (100, 200), the middle MCP 50 px above it
// (a hand size of 50 px), every other point beside them.
Json ReferenceFrameJson(int frame, bool hand) {
  if (!hand) return {{"frame", frame}, {"hand", nullptr}};
  Json points = Json::array();
  for (int i = 0; i < kNumLandmarks; ++i)
    points.push_back({i == kMiddleMcpLandmark ? 100.0 : 100.0 + i,
                      i == kMiddleMcpLandmark ? 150.0 : 200.0});
  return {
      {"frame", frame}, {"handedness", "Right"}, {"score", 0.9}, {"points_px", points}};
}

Json ReferenceJson(int frames, int without_hand) {
  Json per_frame = Json::array();
  for (int k = 0; k < frames; ++k)
    per_frame.push_back(ReferenceFrameJson(k, k != without_hand));
  return {{"format", "reference-landmarks"},
          {"version", 1},
          {"width", 320},
          {"height", 240},
          {"per_frame", per_frame}};
}

TEST(ReferenceLandmarks, ScoresInHandSizes) {
  const Json json = ReferenceJson(4, 3);
  const ReferenceLandmarks ref = ReferenceFromJson(JsonView(json, "ref.json"));
  ASSERT_EQ(ref.frames.size(), 4u);
  EXPECT_FALSE(ref.frames[3].hand);
  Track track;
  track.width = 320;
  track.height = 240;
  track.frames.resize(4);
  for (int k = 0; k < 4; ++k) {
    TrackFrame& f = track.frames[k];
    f.found =
        k != 2;  // frame 2: the hand missed; frame 3: a hand the reference does not see
    f.has_landmarks = true;
    for (int i = 0; i < kNumLandmarks; ++i)
      f.landmarks.image_px[i] = ref.frames[0].points_px[i];
    // Frame 1: every point 5 px off (0.1 hand sizes) but the wrist, 20 px (0.4).
    if (k == 1)
      for (int i = 0; i < kNumLandmarks; ++i)
        f.landmarks.image_px[i].x += i == 0 ? 20 : 5;
  }
  const LandmarkScore s = CompareLandmarks(track, ref, "ref.json");
  EXPECT_EQ(s.reference_hands, 3);
  EXPECT_EQ(s.found, 2);
  EXPECT_NEAR(s.found_fraction(), 2.0 / 3, 1e-12);
  EXPECT_EQ(s.reference_empty, 1);
  EXPECT_EQ(s.false_hands, 1);
  EXPECT_EQ(s.compared_points, 2 * kNumLandmarks);
  EXPECT_NEAR(s.frame_median[0], 0, 1e-12);
  EXPECT_NEAR(s.frame_median[1], 0.1, 1e-12);
  EXPECT_EQ(s.frame_median[2], -1);
  EXPECT_NEAR(s.pck, (2.0 * kNumLandmarks - 1) / (2 * kNumLandmarks),
              1e-12);  // the one wrist beyond 0.2
  EXPECT_NEAR(s.landmark_pck[0], 0.5, 1e-12);
  EXPECT_NEAR(s.wrist_and_tips_pck, 11.0 / 12, 1e-12);
}

// MediaPipe's "Right" on an unmirrored frame is the person's left hand;
// its palm has the index MCP left of the pinky's, fingers up.
TEST(ReferenceLandmarks, ComparesPalmOrBack) {
  Json json = ReferenceJson(3, -1);
  for (Json& f : json["per_frame"]) {
    f["points_px"][5] = {90.0, 160.0};
    f["points_px"][17] = {120.0, 165.0};
  }
  const ReferenceLandmarks ref = ReferenceFromJson(JsonView(json, "ref.json"));
  EXPECT_EQ(ReferenceHand(ref, Side::kRight), Side::kLeft);
  EXPECT_TRUE(PalmFacesCamera(ref.frames[0].points_px, Side::kLeft));
  EXPECT_FALSE(PalmFacesCamera(ref.frames[0].points_px, Side::kRight));
  Track track;
  track.width = 320;
  track.height = 240;
  track.hand = Side::kLeft;
  track.frames.resize(3);
  for (int k = 0; k < 3; ++k) {
    TrackFrame& f = track.frames[k];
    f.found = true;
    f.has_landmarks = true;
    f.landmarks.image_px = ref.frames[0].points_px;
    // Frame 1 mirrored about the wrist's column: the back of the left hand.
    if (k == 1)
      for (glm::dvec2& p : f.landmarks.image_px) p.x = 200 - p.x;
  }
  const LandmarkScore s = CompareLandmarks(track, ref, "ref.json");
  EXPECT_EQ(s.reference_backs, 0);
  EXPECT_EQ(s.track_backs, 1);
  EXPECT_EQ(s.sides_agree, 2);
  EXPECT_NEAR(s.side_agreement(), 2.0 / 3, 1e-12);
  // The same points read as a right hand's: every frame disagrees but frame 1.
  track.hand = Side::kRight;
  EXPECT_EQ(CompareLandmarks(track, ref, "ref.json").sides_agree, 1);
}

TEST(ReferenceLandmarks, MismatchesAndBadFilesNameTheFile) {
  const Json json = ReferenceJson(3, -1);
  const ReferenceLandmarks ref = ReferenceFromJson(JsonView(json, "ref.json"));
  Track track;
  track.width = 320;
  track.height = 240;
  track.frames.resize(2);
  EXPECT_THROW(CompareLandmarks(track, ref, "ref.json"), FileError);
  track.frames.resize(3);
  track.height = 480;
  EXPECT_THROW(CompareLandmarks(track, ref, "ref.json"), FileError);

  Json short_points = json;
  short_points["per_frame"][1]["points_px"].erase(0);
  Json wrong_order = json;
  wrong_order["per_frame"][1]["frame"] = 5;
  Json no_size = json;
  no_size["per_frame"][0]["points_px"][kMiddleMcpLandmark] = {100.0, 200.0};
  for (const Json& bad : {short_points, wrong_order, no_size}) {
    try {
      ReferenceFromJson(JsonView(bad, "ref.json"));
      ADD_FAILURE() << "accepted";
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("ref.json"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sleight
