// The tracker's speed on 640x480 video and on a real one (one core,
// decoding excluded and included) and its classifiers compared (paper, section 5: the
// VQPCA tree against exact nearest neighbour) for accuracy and speed at several database
// sizes, on rendered samples of known truth.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sleight {

struct TrackBenchOptions {
  std::vector<long> sizes{3600,
                          36000};  // training database sizes (rounded to letters x views)
  long test_samples = 2400;        // held-out samples (another seed)
  double seconds = 2.0;            // per speed record
  int width = 640, height = 480;
  bool classifiers = true;  // the comparison (the slow part)
  // Real footage measured in the same run (the issue on real video): the
  // demo's pipeline fits frame 0 and renders the video set for it; the
  // frames are decoded first, so decoding is excluded.
  std::string real_video;
  void Check() const;
};

struct TrackSpeed {
  int frames = 0, width = 0, height = 0;  // upright
  double observe_fps = 0;  // region, feature, classification: decoding excluded
  // What `sleight track` does a frame, decoding excluded: faces looked for
  // every face_interval frames, then observed (regions, features, matches).
  double track_fps = 0;
  double decode_observe_fps = 0;  // the same with decoding the mp4
  double solve_ms_per_frame = 0;  // frame decisions and interpolation, per frame
  double accuracy = 0;            // of the rendered word, as a sanity check
};

struct ClassifierRow {
  std::string name;
  long database = 0;
  double accuracy = 0;       // letters of the held-out samples
  double view_accuracy = 0;  // right letter and view within one step
  double queries_per_s = 0;
  double train_s = 0;
  double candidates = 0;  // samples compared per query, mean
  int leaves = 0;
};

struct TrackBenchResult {
  TrackSpeed speed;
  TrackSpeed real;  // frames 0 without --real
  std::vector<ClassifierRow> classifiers;
};

TrackBenchResult RunTrackBench(
    const TrackBenchOptions& options,
    const std::function<void(const std::string&)>& log = nullptr);

}  // namespace sleight
