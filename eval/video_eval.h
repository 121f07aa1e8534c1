// A video tracked (by the demo's pipeline, eval/demo.h, or a given track)
// against per-frame reference landmarks from another tracker (MediaPipe
// Hands, as the test videos come with): how often the hand is found, how often
// a hand is reported where the reference sees none, and the 21 keypoints'
// error in fractions of the reference hand's size. What `sleight eval
// video` runs.
#pragma once

#include <string>
#include <vector>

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
  // Databases drawn (seeds demo.seed, demo.seed + 1, ...), each tracked and
  // judged in out_dir/seed-S: one database's figures move by a few
  // hundredths with its seed (README), so a lever is judged on their mean.
  int repeats = 1;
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
// video's, before the pipeline runs. Runs one database (options.repeats is
// EvaluateVideoRepeats').
VideoEvalSummary EvaluateVideo(const VideoEvalOptions& options);

// Every draw of options.repeats, and their means.
struct VideoEvalRepeats {
  std::vector<unsigned> seeds;
  std::vector<VideoEvalSummary> draws;
  // The mean, lowest and highest over the draws of "median_error", "pck",
  // "wrist_and_tips_pck", "side_agreement" and "found_fraction".
  struct Figure {
    std::string name;
    double mean = 0, low = 0, high = 0;
  };
  std::vector<Figure> figures;
  std::string Report() const;  // one line per draw, then one of the means
  // The report file: format sleight-eval-video-repeats, version 1, each
  // draw's sleight-eval-video report in "draws", the figures in "mean".
  Json ToJson() const;
};
VideoEvalRepeats EvaluateVideoRepeats(const VideoEvalOptions& options);

}  // namespace sleight
