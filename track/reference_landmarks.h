// Judging a track's keypoints against another tracker's: the per-frame
// MediaPipe Hands landmarks of a video ("reference-landmarks" files, as the
// test videos come with), scored in fractions of the reference hand's
// size, the measure MediaPipe's own evaluations use.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "render/landmarks.h"
#include "track/tracker.h"
#include "util/json_file.h"

namespace sleight {

struct ReferenceFrame {
  bool hand = false;  // the reference sees a hand
  std::array<glm::dvec2, kNumLandmarks> points_px{};
  std::string
      handedness;  // its label ("Left", "Right"; MediaPipe's assume a mirrored image)
  double score = 0;
};

// {"format": "reference-landmarks", "version": 1, "width", "height",
//  "per_frame": [{"frame": i, "points_px": [[x, y] x 21], "handedness",
//  "score", ...} or {"frame": i, "hand": null}]}: pixels in the upright
// frame as a player shows it. FileError naming the file and key.
struct ReferenceLandmarks {
  std::string source;  // who made them
  int width = 0, height = 0;
  std::vector<ReferenceFrame> frames;
};
ReferenceLandmarks ReadReferenceLandmarks(const std::string& path);
// The person's hand in the reference: its majority handedness label,
// swapped (MediaPipe's labels assume a mirrored image; these frames are
// not); `fallback` if no frame carries a label.
Side ReferenceHand(const ReferenceLandmarks& reference, Side fallback);
ReferenceLandmarks ReferenceFromJson(const JsonView& json);

struct LandmarkScore {
  double threshold = 0.2;  // PCK's, in hand sizes
  long frames = 0;
  long reference_hands = 0;  // frames where the reference sees a hand
  long found = 0;            // ... and the track finds one
  long reference_empty = 0;  // frames where the reference sees none
  long false_hands = 0;      // ... and the track reports one
  long compared_points = 0;  // 21 per frame both see a hand in
  double found_fraction() const {
    return reference_hands ? double(found) / reference_hands : 0;
  }
  double false_fraction() const {
    return reference_empty ? double(false_hands) / reference_empty : 0;
  }
  // Over the points of the frames both see a hand in: the median distance
  // in reference hand sizes (wrist to middle-finger MCP), and the fraction
  // within `threshold`.
  double median_error = 0;
  double pck = 0;
  std::array<double, kNumLandmarks> landmark_median{};
  std::array<double, kNumLandmarks> landmark_pck{};
  double wrist_and_tips_pck = 0;  // the six points of kWristAndTips together
  // Palm or back to the camera (PalmFacesCamera), ours from our keypoints
  // and our hand, the reference's from its points and ReferenceHand, over
  // the frames both see a hand in.
  long reference_backs = 0;  // the reference shows the back
  long track_backs = 0;      // ours does
  long sides_agree = 0;      // the two agree
  double side_agreement() const { return found ? double(sides_agree) / found : 0; }
  // Per frame, the median error of its 21 points (-1 where not compared).
  std::vector<double> frame_median;
};

// FileError if the reference's frame count or size is not the track's.
LandmarkScore CompareLandmarks(const Track& track, const ReferenceLandmarks& reference,
                               const std::string& reference_path, double threshold = 0.2);

// The bones between landmarks, as MediaPipe draws them.
const std::vector<std::pair<int, int>>& LandmarkConnections();

// A contact sheet of `tiles` evenly spaced frames of the video with the
// reference's skeleton (green) and the track's (magenta), each captioned
// with the frame's median error.
Image8 LandmarkSheet(const std::string& video, const Track& track,
                     const ReferenceLandmarks& reference, const LandmarkScore& score,
                     int tiles);

}  // namespace sleight
