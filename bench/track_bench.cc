#include "bench/track_bench.h"

#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstring>
#include <filesystem>
#include <opencv2/core/utility.hpp>

#include "anim/animate.h"
#include "bench/bench_support.h"
#include "fit/photo_fit.h"
#include "fit/user_profile.h"
#include "models/collision.h"
#include "models/rig_loader.h"
#include "synth/generator.h"
#include "synth/sequence.h"
#include "track/model.h"
#include "track/tracker.h"
#include "track/video.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {

using bench::ScratchDir;
using bench::SecondsSince;
using Clock = bench::Clock;

ModelBuilder Features(const HandRig& rig, const UserProfile& profile, long samples,
                      uint64_t seed, const std::string& dir, const TrainOptions& train) {
  SynthOptions synth;
  synth.per_view = int(std::max(1L, (samples + 359) / 360));
  synth.seed = seed;
  synth.builtin_forms = false;  // held-out renders of the library's letters, as before
  GenerateDatabase(rig, profile, PoseLibrary::Builtin(), synth, dir);
  ModelBuilder builder(train);
  AddDatabase(rig, dir, &builder);
  fs::remove_all(dir);
  return builder;
}

FeatureMatrix Matrix(const ModelBuilder& b) {
  const auto& f = b.features();
  FeatureMatrix m(long(f.size()), long(f[0].size()));
  for (size_t i = 0; i < f.size(); ++i)
    std::memcpy(m.row(long(i)).data(), f[i].data(), sizeof(float) * m.cols());
  return m;
}

// Frames a second of the tracker's whole per-frame work on decoded frames.
double TrackFps(const Tracker& tracker, const std::vector<Image8>& frames,
                double seconds) {
  long n = 0;
  const auto start = Clock::now();
  while (SecondsSince(start) < seconds) {
    std::vector<FaceBox> faces;
    for (size_t k = 0; k < frames.size(); ++k) {
      if (k % size_t(tracker.options().face_interval) == 0)
        faces = tracker.DetectFaces(frames[k]);
      tracker.Observe(frames[k], faces);
    }
    n += long(frames.size());
  }
  return n / SecondsSince(start);
}

// The demo's pipeline on a real video (fit frame 0 with either hand, the
// video configuration set, the roll a user's hand turns through), then its
// speed on the decoded frames.
TrackSpeed MeasureRealSpeed(const TrackBenchOptions& o, const ScratchDir& scratch) {
  std::vector<Image8> frames;
  {
    VideoReader reader(o.real_video);
    Image8 rgb;
    while (reader.Read(&rgb)) frames.push_back(rgb);
  }
  if (frames.empty()) throw FileError(o.real_video, "no frames");
  const std::string photo = scratch / "frame0.png";
  WriteImage(photo, frames[0]);
  const HandRig right = LoadDefaultRig(Side::kRight), left = LoadDefaultRig(Side::kLeft);
  FitProfileOptions fit;
  fit.library = &PoseLibrary::Builtin();
  const FitProfileResult fitted = FitProfileEitherHand(photo, right, left, fit);
  const HandRig& rig = fitted.profile.hand == Side::kLeft ? left : right;
  SynthOptions synth;
  synth.per_view = 8;
  synth.letters = ConfigurationSet("video");
  synth.perturbation.roll_deg = 90;
  synth.builtin_forms = false;  // as demo --video's database
  GenerateDatabase(rig, fitted.profile, PoseLibrary::Builtin(), synth,
                   scratch / "real-db");
  const TrackModel model = TrainFromDatabase(rig, scratch / "real-db", TrainOptions{});
  const CollisionChecker checker(rig, fitted.profile.shape);
  const Tracker tracker(model, PoseLibrary::Builtin(), checker, fitted.profile.skin);
  TrackSpeed speed;
  speed.frames = int(frames.size());
  speed.width = frames[0].width;
  speed.height = frames[0].height;
  long n = 0;
  const auto start = Clock::now();
  while (SecondsSince(start) < o.seconds) {
    for (const Image8& f : frames) tracker.Observe(f);
    n += long(frames.size());
  }
  speed.observe_fps = n / SecondsSince(start);
  speed.track_fps = TrackFps(tracker, frames, o.seconds);
  return speed;
}

// The word "today" planned and rendered at the options' size, and written
// to `video` as the tracker's input.
std::vector<Image8> RenderTestWord(const HandRig& rig, const UserProfile& profile,
                                   const CollisionChecker& checker,
                                   const SequenceOptions& s, const std::string& video,
                                   std::vector<SequenceFrame>* plan) {
  *plan = PlanSequence(PoseLibrary::Builtin(), checker, s);
  std::vector<Image8> frames;
  RenderSequence(rig, profile, *plan, s,
                 [&](int, const Image8& rgb) { frames.push_back(rgb); });
  FrameSink sink(video, s.fps, VideoUse::kTrack);
  for (const Image8& f : frames) sink.Write(f);
  sink.Finish();
  return frames;
}

// Frames a second observed while decoding the video, for `seconds` at least.
double DecodeObserveFps(const Tracker& tracker, const std::string& video,
                        double seconds) {
  long n = 0;
  const auto start = Clock::now();
  while (SecondsSince(start) < seconds) {
    VideoReader reader(video);
    Image8 rgb;
    while (reader.Read(&rgb)) {
      tracker.Observe(rgb);
      ++n;
    }
  }
  return n / SecondsSince(start);
}

// Milliseconds a frame (of `frames`) to solve the observations, over half a
// second at least; the last track in `track`.
double SolveMsPerFrame(const Tracker& tracker,
                       const std::vector<FrameObservation>& observed,
                       const SequenceOptions& s, size_t frames, Track* track) {
  const auto start = Clock::now();
  int solves = 0;
  while (SecondsSince(start) < 0.5 || solves == 0) {
    *track = tracker.Solve(observed, s.width, s.height, s.fps);
    ++solves;
  }
  return 1000 * SecondsSince(start) / (solves * double(frames));
}

TrackSpeed MeasureSpeed(const HandRig& rig, const UserProfile& profile,
                        const TrackBenchOptions& o, const ScratchDir& scratch) {
  SynthOptions synth;
  synth.per_view = 10;
  synth.builtin_forms = false;  // the word is the library's letters, as the demo's
  GenerateDatabase(rig, profile, PoseLibrary::Builtin(), synth, scratch / "speed-db");
  const TrackModel model = TrainFromDatabase(rig, scratch / "speed-db", TrainOptions{});
  const CollisionChecker checker(rig, profile.shape);
  SequenceOptions s;
  s.word = "today";
  s.width = o.width;
  s.height = o.height;
  s.seed = 99;
  std::vector<SequenceFrame> plan;
  const std::string video = scratch / "today.mp4";
  const std::vector<Image8> frames =
      RenderTestWord(rig, profile, checker, s, video, &plan);
  const Tracker tracker(model, PoseLibrary::Builtin(), checker, profile.skin);
  TrackSpeed speed;
  speed.frames = int(frames.size());
  speed.width = o.width;
  speed.height = o.height;
  std::vector<FrameObservation> observed;
  long n = 0;
  const auto start = Clock::now();
  while (SecondsSince(start) < o.seconds) {
    observed.clear();
    for (const Image8& f : frames) observed.push_back(tracker.Observe(f));
    n += long(frames.size());
  }
  speed.observe_fps = n / SecondsSince(start);
  speed.track_fps = TrackFps(tracker, frames, o.seconds);
  speed.decode_observe_fps = DecodeObserveFps(tracker, video, o.seconds);
  Track track;
  speed.solve_ms_per_frame = SolveMsPerFrame(tracker, observed, s, frames.size(), &track);
  std::vector<std::string> labels;
  for (const SequenceFrame& f : plan) labels.push_back(f.label);
  speed.accuracy = CompareLabels(track, labels).accuracy();
  return speed;
}

struct Config {
  std::string name;
  ClassifierOptions options;
};

std::vector<Config> Configs() {
  std::vector<Config> configs;
  ClassifierOptions nearest;
  nearest.project_dims = 0;
  configs.push_back({"nearest, exact", nearest});
  nearest.project_dims = 128;
  configs.push_back({"nearest, PCA 128 (default)", nearest});
  ClassifierOptions tree =
      ClassifierOptions::Paper();  // 16-D, residual 0.1, through the origin, one leaf
  configs.push_back({"tree (paper)", tree});
  tree.centre_subspaces = true;
  configs.push_back({"tree, centred", tree});
  tree.search_leaves = 4;
  configs.push_back({"tree, centred, 4 leaves", tree});
  tree.project_dims = 64;
  tree.residual_threshold = 0.05;
  configs.push_back({"tree, PCA 64, centred, 4 leaves, residual 0.05", tree});
  return configs;
}

// One classifier trained on the database and queried with the held-out
// samples: training time, leaves, accuracy (of the letter, and of the view
// within one), queries a second and candidates.
ClassifierRow BenchClassifier(const Config& config, const FeatureMatrix& x,
                              const std::vector<int>& labels, const ModelBuilder& db,
                              const ModelBuilder& test) {
  ClassifierRow row;
  row.name = config.name;
  row.database = x.rows();
  auto start = Clock::now();
  const Classifier c = Classifier::Train(x, labels, config.options);
  row.train_s = SecondsSince(start);
  row.leaves = c.summary().leaves;
  long right = 0, right_view = 0;
  double candidates = 0;
  start = Clock::now();
  const auto& features = test.features();
  for (size_t i = 0; i < features.size(); ++i) {
    const Prediction p = c.Predict(features[i]);
    const SampleRecord& truth = test.records()[i];
    right += p.label == truth.label;
    right_view +=
        p.label == truth.label && std::abs(db.records()[p.sample].view - truth.view) <= 1;
    candidates += double(p.candidates);
  }
  row.queries_per_s = features.size() / SecondsSince(start);
  row.accuracy = double(right) / features.size();
  row.view_accuracy = double(right_view) / features.size();
  row.candidates = candidates / features.size();
  return row;
}

void LogClassifierRow(const ClassifierRow& row,
                      const std::function<void(const std::string&)>& log) {
  if (!log) return;
  char line[256];
  std::snprintf(line, sizeof line,
                "  %-48s acc %.3f view %.3f %9.0f q/s %9.0f cand %5d leaves train %.1f s",
                row.name.c_str(), row.accuracy, row.view_accuracy, row.queries_per_s,
                row.candidates, row.leaves, row.train_s);
  log(line);
}

}  // namespace

void TrackBenchOptions::Check() const {
  if (!real_video.empty() && !fs::is_regular_file(real_video))
    throw FileError(real_video, "no such video");
  if (sizes.empty()) throw OptionError("--sizes: at least one size");
  for (long s : sizes)
    if (s < 360 || s > 2000000) throw OptionError("--sizes: each must be 360..2000000");
  if (test_samples < 360 || test_samples > 1000000)
    throw OptionError("--test-samples: must be 360..1000000");
  if (!(seconds > 0 && seconds <= 600))
    throw OptionError("--seconds: must be in (0, 600]");
  if (width < 64 || height < 64 || width > 4096 || height > 4096 || width % 2 ||
      height % 2)
    throw OptionError("--size: even, 64..4096");
}

TrackBenchResult RunTrackBench(const TrackBenchOptions& o,
                               const std::function<void(const std::string&)>& log) {
  o.Check();
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const UserProfile profile = SyntheticProfile(Side::kRight, 1);
  const ScratchDir scratch("track");
  TrackBenchResult result;
  // One core: OpenCV's own threads would otherwise share the frame's work.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  struct RestoreThreads {
    int n;
    ~RestoreThreads() { cv::setNumThreads(n); }
  } restore{cv_threads};
  if (log) log("tracking speed on rendered 640x480 video");
  result.speed = MeasureSpeed(rig, profile, o, scratch);
  if (!o.real_video.empty()) {
    if (log)
      log("tracking speed on " + o.real_video +
          " (fit, database, then the decoded frames)");
    result.real = MeasureRealSpeed(o, scratch);
  }
  if (!o.classifiers) return result;

  TrainOptions train;
  train.stream_above = LONG_MAX;  // raw features: the table compares configurations with
                                  // and without the PCA
  if (log) log("held-out samples: " + std::to_string(o.test_samples));
  const ModelBuilder test =
      Features(rig, profile, o.test_samples, 2, scratch / "test-db", train);
  for (long size : o.sizes) {
    if (log) log("database of " + std::to_string(size) + " samples");
    const ModelBuilder db = Features(rig, profile, size, 1, scratch / "train-db", train);
    const FeatureMatrix x = Matrix(db);
    std::vector<int> labels;
    for (const SampleRecord& r : db.records()) labels.push_back(r.label);
    for (const Config& config : Configs()) {
      result.classifiers.push_back(BenchClassifier(config, x, labels, db, test));
      LogClassifierRow(result.classifiers.back(), log);
    }
  }
  return result;
}

}  // namespace sleight
