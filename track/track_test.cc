// The typed track and its one file, track.json (track.h), on tracks made by hand.
#include "track/track.h"

#include <gtest/gtest.h>

#include <functional>

#include "render/camera_json.h"
#include "synth/sequence.h"
#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

Track HandMadeTrack() {
  Track t;
  t.fps = 25;
  t.hand = Side::kLeft;
  t.SetCamera(320, 240, 40);
  t.labels = {"a", "b"};
  t.provenance = {{"video", "v.mp4"}};
  for (int k = 0; k < 3; ++k) {
    TrackFrame f;
    f.index = k;
    f.found = k != 1;
    f.letter = k == 2 ? "b" : "";
    f.familiar = k == 2;
    f.pose.translation_m = {0.01 * k, 0, -0.5};
    f.has_landmarks = true;
    f.confidence = 0.5;
    t.frames.push_back(f);
  }
  return t;
}

TEST(Track, WrittenAndReadBackWithItsHandAndCamera) {
  const Track t = HandMadeTrack();
  const std::string path = testing::TempDir("track") + "/t.json";
  WriteTrack(path, t);
  const Json json = ReadJsonFile(path);
  EXPECT_EQ(json["version"], kTrackVersion);
  const Track back = ReadTrack(path);
  EXPECT_EQ(back.hand, Side::kLeft);
  EXPECT_EQ(back.fps, 25);
  EXPECT_EQ(back.vertical_fov_deg, 40);
  EXPECT_EQ(back.camera.intrinsics.fy, t.camera.intrinsics.fy);
  EXPECT_EQ(back.camera.intrinsics.cx, 160);
  EXPECT_EQ(back.camera.cam_from_world, glm::dmat4(1.0));
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_EQ(back.frames[2].letter, "b");
  EXPECT_EQ(back.frames[2].pose.translation_m, t.frames[2].pose.translation_m);
  EXPECT_NO_THROW(CheckTrackHand(back, Side::kLeft, path));
  EXPECT_NE(testing::ErrorOf([&] {
              CheckTrackHand(back, Side::kRight, path);
            }).find("t.json: made for a left hand; the profile is a right hand"),
            std::string::npos);
}

TEST(Track, SharesTheCameraBlockWithTheSequenceTruth) {
  SequenceOptions s;
  s.width = 320;
  s.height = 240;
  s.vertical_fov_deg = 40;
  const std::string path = testing::TempDir("track-camera") + "/t.json";
  WriteTrack(path, HandMadeTrack());
  EXPECT_EQ(ReadJsonFile(path)["camera"],
            VideoCameraToJson(SequenceCamera(s), s.vertical_fov_deg));
}

TEST(Track, OlderVersionsAreStillRead) {
  Json j = TrackFrameToJson(HandMadeTrack().frames[0]);
  for (const char* key : {"confidence", "landmarks_px", "landmarks_m", "facing",
                          "side_evidence", "shading_evidence"})
    j.erase(key);
  const Json v1{{"format", "sleight-track"},
                {"version", 1},
                {"fps", 30},
                {"width", 64},
                {"height", 48},
                {"camera", {{"vertical_fov_deg", 35}, {"cam_from_world", "identity"}}},
                {"provenance", {{"hand", "left"}}},
                {"frames", {j}}};
  const Track one = TrackFromJson(JsonView(v1, "v1.json"));
  EXPECT_EQ(one.hand, Side::kLeft);  // from the provenance
  EXPECT_FALSE(one.frames[0].has_landmarks);
  EXPECT_NO_THROW(one.Check());
  EXPECT_EQ(one.camera.intrinsics.width, 64);
  EXPECT_EQ(one.camera.intrinsics.fy, VideoCamera(64, 48, 35).intrinsics.fy);
  Json v3 = ReadJsonFile([] {
    const std::string path = testing::TempDir("track-v3") + "/t.json";
    WriteTrack(path, HandMadeTrack());
    return path;
  }());
  v3["version"] = 3;
  v3["camera"] = {{"vertical_fov_deg", 40}, {"cam_from_world", "identity"}};
  const Track three = TrackFromJson(JsonView(v3, "v3.json"));
  EXPECT_EQ(three.camera.intrinsics.fx, HandMadeTrack().camera.intrinsics.fx);
  v3["camera"]["cam_from_world"] = "other";
  EXPECT_NE(testing::ErrorOf([&] {
              TrackFromJson(JsonView(v3, "v3.json"));
            }).find("key 'camera.cam_from_world': expected \"identity\""),
            std::string::npos);
}

// Version 5 carries palm or back; version 4's frames take their keypoints'.
TEST(Track, CarriesPalmOrBack) {
  Track t = HandMadeTrack();
  t.frames[2].palm = false;
  t.frames[2].side_evidence = 0.25;
  // A left hand's palm: the index MCP left of the pinky's, fingers up.
  t.frames[0].landmarks.image_px[5] = {90, 160};
  t.frames[0].landmarks.image_px[17] = {120, 165};
  t.frames[0].landmarks.image_px[0] = {100, 200};
  const std::string path = testing::TempDir("track-facing") + "/t.json";
  WriteTrack(path, t);
  Json json = ReadJsonFile(path);
  EXPECT_EQ(json["frames"][2]["facing"], "back");
  const Track back = TrackFromJson(JsonView(json, "t.json"));
  EXPECT_TRUE(back.frames[0].palm);
  EXPECT_FALSE(back.frames[2].palm);
  EXPECT_EQ(back.frames[2].side_evidence, 0.25);
  json["frames"][2]["facing"] = "side";
  EXPECT_NE(testing::ErrorOf([&] {
              TrackFromJson(JsonView(json, "t.json"));
            }).find("'side' is not palm or back"),
            std::string::npos);
  json["version"] = 4;
  for (Json& f : json["frames"])
    for (const char* key : {"facing", "side_evidence", "shading_evidence"}) f.erase(key);
  const Track four = TrackFromJson(JsonView(json, "v4.json"));
  EXPECT_TRUE(four.frames[0].palm);
  EXPECT_FALSE(four.frames[1].palm);  // every keypoint at the origin: no palm to see
}

TEST(Track, ACameraThatIsNotTheVideoCamerasNamesItsKey) {
  const std::string path = testing::TempDir("track-bad-camera") + "/t.json";
  WriteTrack(path, HandMadeTrack());
  const Json good = ReadJsonFile(path);
  const auto error = [&](const std::function<void(Json&)>& edit) {
    Json j = good;
    edit(j);
    return testing::ErrorOf([&] { TrackFromJson(JsonView(j, "t.json")); });
  };
  EXPECT_NE(error([](Json& j) {
              j["camera"]["fx"] = 100.0;
            }).find("key 'camera': fx, fy, cx and cy must be"),
            std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["camera"]["width"] = 640;
            }).find("key 'camera.width': the camera's size"),
            std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["camera"]["cam_from_world"][1][3] = 0.2;
            }).find("key 'camera.cam_from_world': expected the identity"),
            std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["camera"]["skew"] = 0;
            }).find("key 'camera.skew': unknown key"),
            std::string::npos);
  EXPECT_NE(error([](Json& j) {
              j["camera"]["projection"] = "orthographic";
            }).find("expected \"perspective\""),
            std::string::npos);
}

TEST(Track, ACameraOutOfStepIsABugTheWriterRefuses) {
  Track t = HandMadeTrack();
  t.width = 640;  // without SetCamera
  const std::string path = testing::TempDir("track-unchecked") + "/t.json";
  EXPECT_NE(testing::ErrorOf([&] {
              WriteTrack(path, t);
            }).find("track: the camera is 320x240, the frames 640x240"),
            std::string::npos);
  t = HandMadeTrack();
  t.camera.cam_from_world[3][0] = 1;
  EXPECT_THROW(t.Check(), OptionError);
}

}  // namespace
}  // namespace sleight
