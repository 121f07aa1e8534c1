#include "track/track.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "render/camera_json.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {

void Track::SetCamera(int frame_width, int frame_height, double fov_deg) {
  width = frame_width;
  height = frame_height;
  vertical_fov_deg = fov_deg;
  camera = VideoCamera(frame_width, frame_height, fov_deg);
}

void Track::Check() const {
  const Camera video = VideoCamera(width, height, vertical_fov_deg);
  const Intrinsics &k = camera.intrinsics, &v = video.intrinsics;
  if (k.width != width || k.height != height)
    throw OptionError("track: the camera is " + std::to_string(k.width) + "x" +
                      std::to_string(k.height) + ", the frames " + std::to_string(width) +
                      "x" + std::to_string(height) + " (Track::SetCamera)");
  if (k.fx != v.fx || k.fy != v.fy || k.cx != v.cx || k.cy != v.cy ||
      camera.projection != video.projection)
    throw OptionError(
        "track: the camera's intrinsics are not those of its vertical_fov_deg "
        "(Track::SetCamera)");
  if (camera.cam_from_world != video.cam_from_world)
    throw OptionError("cam_from_world",
                      "must be the identity (the poses are in the video camera's frame)");
}

int Track::frames_with_hand() const {
  return int(std::count_if(frames.begin(), frames.end(),
                           [](const TrackFrame& f) { return f.found; }));
}
int Track::familiar_frames() const {
  return int(std::count_if(frames.begin(), frames.end(),
                           [](const TrackFrame& f) { return f.familiar; }));
}

void CheckTrackHand(const Track& track, Side profile_hand, const std::string& source) {
  if (track.hand != profile_hand)
    throw FileError(source, std::string("made for a ") + SideName(track.hand) +
                                " hand; the profile is a " + SideName(profile_hand) +
                                " hand");
}

namespace {

HandLandmarks LandmarksFromJson(const JsonView& px, const JsonView& m) {
  HandLandmarks l;
  const std::vector<JsonView> pixels = px.Elements(), metres = m.Elements();
  if (pixels.size() != kNumLandmarks)
    px.Fail("expected " + std::to_string(kNumLandmarks) + " points");
  if (metres.size() != kNumLandmarks)
    m.Fail("expected " + std::to_string(kNumLandmarks) + " points");
  for (int i = 0; i < kNumLandmarks; ++i) {
    const std::vector<double> p = pixels[i].Numbers(2), q = metres[i].Numbers(3);
    for (double v : p)
      if (!(std::abs(v) < 1e6)) pixels[i].Fail("a pixel coordinate out of range");
    for (double v : q)
      if (!(std::abs(v) < 1e3)) metres[i].Fail("a coordinate in metres out of range");
    l.image_px[i] = {p[0], p[1]};
    l.camera_m[i] = {q[0], q[1], q[2]};
  }
  return l;
}

// The camera: version 4's block (the video camera, nothing else), or
// before it the field of view and the string "identity".
void TrackCameraFromJson(const JsonView& camera, int version, Track* t) {
  if (version >= 4) {
    camera.RejectUnknownKeys({"projection", "vertical_fov_deg", "width", "height", "fx",
                              "fy", "cx", "cy", "cam_from_world"});
    double fov = 0;
    const Camera read = VideoCameraFromJson(camera, t->width, t->height, &fov);
    t->SetCamera(t->width, t->height, camera.At("vertical_fov_deg").NumberIn(1, 170));
    const Intrinsics &k = read.intrinsics, &v = t->camera.intrinsics;
    if (k.fx != v.fx || k.fy != v.fy || k.cx != v.cx || k.cy != v.cy)
      camera.Fail(
          "fx, fy, cx and cy must be those of vertical_fov_deg at the frame size (square "
          "pixels, centred)");
    if (read.cam_from_world != t->camera.cam_from_world)
      camera.At("cam_from_world")
          .Fail("expected the identity (the poses are in the video camera's frame)");
    return;
  }
  camera.RejectUnknownKeys({"vertical_fov_deg", "cam_from_world"});
  t->SetCamera(t->width, t->height, camera.At("vertical_fov_deg").NumberIn(1, 170));
  if (const auto world = camera.Find("cam_from_world");
      world && world->String() != "identity")
    world->Fail("expected \"identity\" (poses are in the camera's frame), got \"" +
                world->String() + "\"");
}

// The side through the view, so that a bad one is a FileError naming the
// file and key (ParseSide's OptionError names an option).
Side TrackSideFromJson(const JsonView& v) {
  const std::string text = v.String();
  if (text != "left" && text != "right") v.Fail("'" + text + "' is not left or right");
  return ParseSide(text);
}

// Everything but the frames.
void TrackHeaderFromJson(const JsonView& j, int version, Track* t) {
  t->fps = j.At("fps").NumberIn(0.01, 1000);
  t->width = j.At("width").IntIn(1, 16384);
  t->height = j.At("height").IntIn(1, 16384);
  TrackCameraFromJson(j.At("camera"), version, t);
  // Version 3 names the model's labels; every frame's letter is one of them.
  std::set<std::string> labels;
  if (version >= 3) {
    for (const JsonView& label : j.At("labels").Elements()) {
      const std::string name = label.String();
      if (name.empty()) label.Fail("an empty label");
      if (!labels.insert(name).second)
        label.Fail("the label '" + name + "' is listed twice");
      t->labels.push_back(name);
    }
    if (t->labels.empty()) j.At("labels").Fail("no labels");
  }
  t->provenance = j.Has("provenance") ? j.At("provenance").json() : Json::object();
  if (version >= 2) {
    t->hand = TrackSideFromJson(j.At("hand"));
  } else if (j.Has("provenance") && j.At("provenance").IsObject() &&
             j.At("provenance").Has("hand") &&
             j.At("provenance").At("hand").json().is_string()) {
    t->hand = TrackSideFromJson(j.At("provenance").At("hand"));
  }
}

TrackFrame TrackFrameFromJson(const JsonView& f, int index, int version,
                              const std::vector<std::string>& labels, Side hand) {
  f.RejectUnknownKeys({"index", "found", "raw", "letter", "familiar", "distance",
                       "circle", "pose", "confidence", "landmarks_px", "landmarks_m",
                       "facing", "side_evidence", "shading_evidence"});
  const auto label_of = [&](const JsonView& v) {
    const std::string text = v.String();
    if (!text.empty() && version >= 3 &&
        std::find(labels.begin(), labels.end(), text) == labels.end())
      v.Fail("'" + text + "' is not one of the track's labels (" +
             JoinStrings(labels, ", ") + ")");
    return text;
  };
  TrackFrame frame;
  frame.index = f.At("index").IntIn(index, index);
  frame.found = f.At("found").Bool();
  frame.raw = label_of(f.At("raw"));
  frame.letter = label_of(f.At("letter"));
  frame.familiar = f.At("familiar").Bool();
  frame.distance = f.At("distance").NumberIn(0, 1e9);
  const std::vector<double> c = f.At("circle").Numbers(3);
  frame.circle = {c[0], c[1], c[2]};
  frame.pose = PoseFromJson(f.At("pose"));
  if (version >= 2) {
    frame.confidence = f.At("confidence").NumberIn(0, 1);
    frame.landmarks = LandmarksFromJson(f.At("landmarks_px"), f.At("landmarks_m"));
    frame.has_landmarks = true;
    frame.palm = PalmFacesCamera(frame.landmarks.image_px, hand);
  }
  if (version >= 5) {
    const std::string facing = f.At("facing").String();
    if (facing != "palm" && facing != "back")
      f.At("facing").Fail("'" + facing + "' is not palm or back");
    frame.palm = facing == "palm";
    frame.side_evidence = f.At("side_evidence").NumberIn(-1e6, 1e6);
    frame.shading_evidence = f.At("shading_evidence").NumberIn(-2, 2);
  }
  return frame;
}

}  // namespace

Json TrackFrameToJson(const TrackFrame& f) {
  Json frame{{"index", f.index},
             {"found", f.found},
             {"raw", f.raw},
             {"letter", f.letter},
             {"familiar", f.familiar},
             {"distance", f.distance},
             {"circle", {f.circle.cx, f.circle.cy, f.circle.radius}},
             {"pose", PoseToJson(f.pose)}};
  if (f.has_landmarks) {
    frame["confidence"] = f.confidence;
    frame["landmarks_px"] = ImagePointsJson(f.landmarks);
    frame["landmarks_m"] = CameraPointsJson(f.landmarks);
  }
  frame["facing"] = f.palm ? "palm" : "back";
  frame["side_evidence"] = f.side_evidence;
  frame["shading_evidence"] = f.shading_evidence;
  return frame;
}

void WriteTrack(const std::string& path, const Track& track) {
  track.Check();
  Json frames = Json::array();
  for (const TrackFrame& f : track.frames) frames.push_back(TrackFrameToJson(f));
  const Json j{{"format", "sleight-track"},
               {"version", kTrackVersion},
               {"fps", track.fps},
               {"width", track.width},
               {"height", track.height},
               {"hand", SideName(track.hand)},
               {"labels", track.labels},
               {"camera", VideoCameraToJson(track.camera, track.vertical_fov_deg)},
               {"landmark_names", LandmarkNamesJson()},
               {"provenance", track.provenance},
               {"frames", frames}};
  WriteJsonFile(path, j);
}

Track ReadTrack(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return TrackFromJson(JsonView(json, path));
}

Track TrackFromJson(const JsonView& j) {
  const int version = j.CheckFormat("sleight-track", kTrackVersion);
  j.RejectUnknownKeys({"format", "version", "fps", "width", "height", "hand", "labels",
                       "camera", "landmark_names", "provenance", "frames"});
  Track t;
  TrackHeaderFromJson(j, version, &t);
  int index = 0;
  for (const JsonView& f : j.At("frames").Elements())
    t.frames.push_back(TrackFrameFromJson(f, index++, version, t.labels, t.hand));
  if (t.frames.empty()) j.At("frames").Fail("no frames");
  return t;
}

}  // namespace sleight
