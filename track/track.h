// A track: the tracker's output for a video (paper, sections 2 and 7), one
// TrackFrame a frame, with what a reader needs to use it: the frame rate,
// the tracked hand's side and the video camera, as typed fields. track.json
// is its one file, written and read here.
//
// Frames: every pose is in the track's world frame, which the camera's
// cam_from_world maps to the video camera's (camera.h: looking down -Z, +Y
// up). The tracker's world is the camera's: cam_from_world is the identity,
// the one placement this reader accepts (every consumer renders the poses
// as seen by the video camera).
#pragma once

#include <string>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "render/camera.h"
#include "render/landmarks.h"
#include "track/hand_regions.h"
#include "util/json_file.h"

namespace sleight {

struct TrackFrame {
  int index = 0;
  bool found = false;     // a hand region in the frame
  std::string raw;        // the nearest view's letter ("" if no hand or unfamiliar)
  std::string letter;     // after the frame decisions ("" = unfamiliar: interpolated)
  bool familiar = false;  // `letter` is set
  double distance = 0;    // to the nearest view
  Circle circle;
  HandPose pose;  // all 26 parameters
  // The pose's 21 MediaPipe keypoints (render/landmarks.h), and how much to
  // trust them: 0 without a hand, 1 for an exact match, falling linearly
  // with the match distance to 0.5 at the model's unfamiliar threshold.
  bool has_landmarks = false;  // false in tracks written before version 2
  HandLandmarks landmarks;
  double confidence = 0;
  // The palm (true) or the back of the hand faces the camera, as the pose
  // shows it (PalmFacesCamera of its keypoints); with refinement's side
  // decision on, the side it chose (track/refine.h).
  bool palm = true;
  // The turned pose's refined silhouette cost less the tracked one's, this
  // frame alone (positive: the tracked side fits better; 0 where
  // refinement did not compare the two sides).
  double side_evidence = 0;
  // The shading cue's (RefineOptions::shading_weight): the frame's
  // luminance's correlation with the tracked side's render less with the
  // turned one's (0 where not compared).
  double shading_evidence = 0;
};

struct Track {
  double fps = 30;
  int width = 0, height = 0;  // the video's frames, pixels
  Side hand = Side::kRight;   // the tracked hand (the rig's side), as the person has it
  // The video camera: VideoCamera(width, height, vertical_fov_deg)
  // (render/camera_json.h), the world its own. SetCamera keeps the two in step.
  double vertical_fov_deg = kDefaultVerticalFovDeg;
  Camera camera;
  std::vector<std::string>
      labels;  // the model's: every frame's raw and letter is one of them or ""
  std::vector<TrackFrame> frames;
  Json provenance;  // video, model, profile, options

  // The frame size and the camera of that size and field of view.
  void SetCamera(int width, int height, double vertical_fov_deg);
  // OptionError ("track: ...") if the camera is not the video camera of
  // the track's size and field of view.
  void Check() const;
  int frames_with_hand() const;
  int familiar_frames() const;
};

// FileError naming `source` if the track was made for the other hand than
// `profile_hand` (a track animated or exported with the wrong profile).
void CheckTrackHand(const Track& track, Side profile_hand, const std::string& source);

// track.json: {"format": "sleight-track", "version": 5, "fps", "width",
//  "height", "hand": "left"|"right", "labels": [the model's],
//  "camera": <the video camera block, render/camera_json.h>,
//  "landmark_names": [21 names], "provenance": {...}, "frames": [{"index",
//  "found", "raw", "letter", "familiar", "distance", "circle": [cx, cy, r],
//  "pose": <sleight-pose>, "confidence", "landmarks_px": [[u, v] x 21],
//  "landmarks_m": [[x, y, z] x 21], "facing": "palm"|"back",
//  "side_evidence", "shading_evidence"}]}. Still read: version 4 (no facing: the
//  keypoints' side, or the palm without them), version 3 (the camera as
//  {"vertical_fov_deg", "cam_from_world": "identity"}), version 2 (no
//  labels) and version 1 (no hand but the provenance's, no confidence or
//  landmarks).
inline constexpr int kTrackVersion = 5;
void WriteTrack(const std::string& path,
                const Track& track);       // atomic; Check()s the track
Track ReadTrack(const std::string& path);  // FileError naming the file and key
Track TrackFromJson(const JsonView& j);
// One frame as track.json holds it (what `track --stream` prints a line of).
Json TrackFrameToJson(const TrackFrame& frame);

}  // namespace sleight
