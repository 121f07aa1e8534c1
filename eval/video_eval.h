// A video tracked (by the demo's pipeline, eval/demo.h, or a given track)
// against per-frame reference landmarks from another tracker (MediaPipe
// Hands, as the test videos come with): how often the hand is found, how often
// a hand is reported where the reference sees none, and the 21 keypoints'
// error in fractions of the reference hand's size. What `sleight eval
// video` runs.
#pragma once

#include <string>

#include "eval/demo.h"
#include "track/reference_landmarks.h"
#include "util/json_file.h"

namespace sleight {

struct VideoEvalOptions {
  std::string video;
  std::string reference;  // the reference landmarks (reference-landmarks JSON)
  std::string track;      // judge this track instead of tracking the video anew ("")
  std::string out_dir = "eval-video-out";  // the pipeline's outputs and the pictures
  double pck_threshold = 0.2;              // in hand sizes (wrist to middle-finger MCP)
  // The pipeline's options without a track (out_dir, video and sheets are set here).
  DemoOptions demo;
  void Check() const;  // OptionError naming the field (pck_threshold, the demo's)
};

struct VideoEvalSummary {
  std::string video, reference, track;  // the track judged
  LandmarkScore score;
  std::string sheet, plot;  // the pictures written
  // Four lines: hand found (and false hands), the keypoints' median error
  // and PCK, palm or back against the reference, each point's PCK.
  std::string Report() const;
  Json ToJson() const;  // the report file (format sleight-eval-video, version 1)
};

// FileError naming the reference if its frame size or count is not the
// video's, before the pipeline runs.
VideoEvalSummary EvaluateVideo(const VideoEvalOptions& options);

}  // namespace sleight
