#include "track/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "models/transitions.h"
#include "render/contact_sheet.h"
#include "track/tracker_stages.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/choices.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {

std::string Name(const TrackModel& model, int label) {
  return label < 0 ? "" : model.labels[label];
}

}  // namespace

namespace {
constexpr NamedChoice<FingerConfiguration> kConfigurations[] = {
    {FingerConfiguration::kLetter, "letter"}, {FingerConfiguration::kSample, "sample"}};
}  // namespace

FingerConfiguration ParseFingerConfiguration(const std::string& name) {
  return ParseChoice<FingerConfiguration>(kConfigurations, name, "configuration");
}
const char* FingerConfigurationName(FingerConfiguration configuration) {
  return ChoiceName<FingerConfiguration>(kConfigurations, configuration);
}

void TrackerOptions::Check() const {
  regions.Check();
  WithinField("refine", [&] { refine.Check(); });
  if (!(familiar_scale > 0 && familiar_scale <= 100))
    throw OptionError("familiar_scale", "must be in (0, 100]");
  if (majority_window < 1 || majority_window > 301 || majority_window % 2 == 0)
    throw OptionError("majority_window", "must be odd, 1..301 (centred on the frame)");
  if (f_min < 0 || f_min > 100) throw OptionError("f_min", "must be 0..100");
  if (!(smoothing >= 0 && smoothing < 1))
    throw OptionError("smoothing", "must be in [0, 1)");
  if (!(rotation_ratio_low >= 1 && rotation_ratio_high > rotation_ratio_low))
    throw OptionError("tracker: rotation ratios must satisfy 1 <= low < high");
  if (!(vertical_fov_deg > 1 && vertical_fov_deg < 170))
    throw OptionError("vertical_fov_deg", "must be in (1, 170) degrees");
  if (face_interval < 1 || face_interval > 300)
    throw OptionError("face_interval", "must be 1..300 frames");
  if (candidates < 1 || candidates > 16)
    throw OptionError("candidates", "must be 1..16 regions");
  if (!(area_weight >= 0 && area_weight <= 100))
    throw OptionError("area_weight", "must be in [0, 100]");
  if (!(continuity_weight >= 0 && continuity_weight <= 100))
    throw OptionError("continuity_weight", "must be in [0, 100]");
}

bool MirrorsViews(const TrackerOptions& options, bool streaming) {
  if (options.mirror_views) return *options.mirror_views;
  const RefineOptions& r = options.refine;
  const bool window_decides =
      r.enabled && r.decide_side && r.side_window > 1 && !streaming;
  return !window_decides;
}

void FrameObservation::Choose(int candidate) {
  SLEIGHT_ASSERT(candidate >= 0 && candidate < int(candidates.size()),
                 "Choose: no such candidate");
  const RegionCandidate& c = candidates[candidate];
  chosen = candidate;
  found = true;
  circle = c.circle;
  ellipse = c.ellipse;
  area_px = c.area_px;
  match = c.match;
  mirrored = c.mirrored;
}

namespace {

// How far a region jumps from the previous frame's: centre distance in the
// previous radius, plus the log of the radius ratio.
double Jump(const Circle& from, const Circle& to) {
  const double r = std::max(1.0, from.radius);
  return std::hypot(to.cx - from.cx, to.cy - from.cy) / r +
         std::abs(std::log(std::max(1.0, to.radius) / r));
}

}  // namespace

void SelectHandRegions(std::vector<FrameObservation>* frames, double familiar_distance,
                       const TrackerOptions& options) {
  std::vector<FrameObservation>& f = *frames;
  const int n = int(f.size());
  const double unit = std::max(familiar_distance, 1e-9);
  const auto own_cost = [&](const FrameObservation& o, int i) {
    const RegionCandidate& c = o.candidates[i];
    const double largest = o.candidates[0].area_px;
    const double distance =
        c.match.sample < 0 ? 3.0 : std::min(3.0, c.match.distance / unit);
    return distance + options.area_weight *
                          std::log(std::max(1.0, largest) / std::max(1.0, c.area_px));
  };
  // Runs of frames with regions; each run is a Viterbi path of its own.
  for (int start = 0; start < n;) {
    if (f[start].candidates.empty()) {
      ++start;
      continue;
    }
    int end = start;
    while (end + 1 < n && !f[end + 1].candidates.empty()) ++end;
    std::vector<std::vector<double>> cost(end - start + 1);
    std::vector<std::vector<int>> back(end - start + 1);
    for (int k = start; k <= end; ++k) {
      const int m = int(f[k].candidates.size()), j = k - start;
      cost[j].assign(m, 0);
      back[j].assign(m, 0);
      for (int i = 0; i < m; ++i) {
        double best = 0;
        if (j > 0) {
          best = std::numeric_limits<double>::infinity();
          for (int p = 0; p < int(f[k - 1].candidates.size()); ++p) {
            const double c =
                cost[j - 1][p] + options.continuity_weight *
                                     std::min(4.0, Jump(f[k - 1].candidates[p].circle,
                                                        f[k].candidates[i].circle));
            if (c < best) best = c, back[j][i] = p;
          }
        }
        cost[j][i] = best + own_cost(f[k], i);
      }
    }
    int i = int(std::min_element(cost.back().begin(), cost.back().end()) -
                cost.back().begin());
    for (int k = end; k >= start; --k) {
      f[k].Choose(i);
      i = back[k - start][i];
    }
    start = end + 1;
  }
}

Tracker::Tracker(const TrackModel& model, const PoseLibrary& library,
                 const CollisionChecker& checker, const SkinColorModel& skin,
                 const TrackerOptions& options)
    : model_(model),
      library_(library),
      checker_(checker),
      options_(options),
      finder_(skin, WithCandidates(options)) {
  options.Check();
  if (options.erase_faces) faces_ = &FaceDetector::Shared();
  familiar_distance_ = model.familiar_distance * options.familiar_scale;
  mirror_views_ = MirrorsViews(options, false);
}

RegionOptions Tracker::WithCandidates(const TrackerOptions& options) {
  RegionOptions regions = options.regions;
  regions.max_regions =
      std::clamp(std::max(regions.max_regions, options.candidates), 1, 16);
  return regions;
}

std::vector<std::vector<float>> Tracker::NetworksOf(
    const std::vector<HandRegion>& regions,
    const std::vector<std::vector<float>>& features,
    const std::vector<char>& mirrored) const {
  if (model_.nets.empty()) return {};
  // One call for every region of the frame (an empty silhouette for a region
  // without a feature: its row is not read).
  std::vector<std::vector<uint8_t>> silhouettes(regions.size());
  for (size_t i = 0; i < regions.size(); ++i) {
    if (!features[i].empty()) silhouettes[i] = CanonicalSilhouette(regions[i].mask);
    if (silhouettes[i].empty())
      silhouettes[i].assign(size_t(kSilhouetteSide) * kSilhouetteSide, 0);
    if (mirrored[i])
      for (int y = 0; y < kSilhouetteSide; ++y)
        std::reverse(silhouettes[i].begin() + y * kSilhouetteSide,
                     silhouettes[i].begin() + (y + 1) * kSilhouetteSide);
  }
  return silhouettes.empty() ? std::vector<std::vector<float>>{}
                             : model_.nets.LogProbabilities(silhouettes);
}

Prediction Tracker::NearerSide(const std::vector<float>& feature, bool* mirrored) const {
  const Prediction as_is = model_.classifier.Predict(feature);
  *mirrored = false;
  if (!mirror_views_) return as_is;
  const Prediction turned =
      model_.classifier.Predict(MirroredFeature(feature, model_.features));
  *mirrored = turned.sample >= 0 && turned.distance < as_is.distance;
  return *mirrored ? turned : as_is;
}

std::vector<HandPose> Tracker::Alternates(const std::vector<float>& feature,
                                          int label) const {
  const int count = options_.refine.alternates;
  if (count <= 0) return {};
  std::vector<Prediction> nearest =
      model_.classifier.NearestOfEachLabel(feature.data(), int(model_.labels.size()));
  std::sort(nearest.begin(), nearest.end(), [](const Prediction& a, const Prediction& b) {
    return a.distance < b.distance;
  });
  std::vector<HandPose> alternates;
  for (const Prediction& p : nearest) {
    if (int(alternates.size()) == count) break;
    if (p.sample < 0 || p.label == label) continue;
    const SampleRecord& s = model_.samples[p.sample];
    const std::string& name = model_.labels[p.label];
    if (s.has_pose)
      alternates.push_back(s.pose_in_camera);
    else if (library_.Has(name))
      alternates.push_back(library_.Get(name).pose);
  }
  return alternates;
}

FrameObservation Tracker::Observe(const Image8& rgb,
                                  const std::vector<FaceBox>& faces) const {
  FrameObservation o;
  const std::vector<HandRegion> regions = finder_.Find(rgb, faces, &o.faces);
  const size_t n = regions.size();
  std::vector<std::vector<float>> features(n);
  for (size_t i = 0; i < n; ++i)
    features[i] = InvariantFeature(regions[i].grey, regions[i].mask, model_.features);
  // The nearest neighbour decides each region's side (mirror_views_); the
  // networks, if any, then score the side chosen, in one call for the frame.
  std::vector<Prediction> nearest(n);
  std::vector<char> mirrored(n, 0);
  const bool networks = !model_.nets.empty();
  for (size_t i = 0; i < n; ++i) {
    if (features[i].empty() || (networks && !mirror_views_)) continue;
    bool m = false;
    nearest[i] = NearerSide(features[i], &m);
    mirrored[i] = m;
  }
  const std::vector<std::vector<float>> log_p = NetworksOf(regions, features, mirrored);
  for (size_t i = 0; i < n; ++i) {
    const HandRegion& r = regions[i];
    if (features[i].empty()) continue;
    RegionCandidate c{r.circle,         r.ellipse, r.area_px, nearest[i],
                      mirrored[i] != 0, {},        {}};
    // The feature of the side matched, for the networks and the alternates.
    std::vector<float> mirror;
    if (c.mirrored && (networks || options_.refine.enabled))
      mirror = MirroredFeature(features[i], model_.features);
    const std::vector<float>& side = c.mirrored ? mirror : features[i];
    if (networks) c.match = model_.PredictCombined(side, log_p[i]);
    if (options_.refine.enabled) {
      c.silhouette = MakeRegionSilhouette(
          r.mask, r.work_x, r.work_y, r.work_scale, options_.refine.side, 0.25,
          options_.refine.shading_weight > 0 ? &r.grey : nullptr);
      c.alternates = Alternates(side, c.match.label);
    }
    o.candidates.push_back(std::move(c));
  }
  if (!o.candidates.empty()) o.Choose(0);
  return o;
}

std::vector<FaceBox> Tracker::DetectFaces(const Image8& rgb) const {
  return faces_ ? faces_->Detect(rgb) : std::vector<FaceBox>{};
}

const TransitionPlan& Tracker::Plan(int from, int to) const {
  const auto key = std::make_pair(from, to);
  std::lock_guard<std::mutex> lock(plans_mutex_);
  auto it = plans_.find(key);
  if (it == plans_.end()) {
    const std::string& a = model_.labels[from];
    const std::string& b = model_.labels[to];
    TransitionPlan plan;
    if (library_.Has(a) && library_.Has(b))
      plan = PlanTransition(library_, checker_, a, b);
    it = plans_.emplace(key, std::move(plan)).first;
  }
  return it->second;
}

Track Tracker::Solve(const std::vector<FrameObservation>& observed, int width, int height,
                     double fps) const {
  std::vector<FrameObservation> frames = observed;
  SelectHandRegions(&frames, familiar_distance_, options_);
  const int n = int(frames.size());
  Track track;
  track.labels = model_.labels;
  track.fps = fps;
  track.SetCamera(width, height, options_.vertical_fov_deg);
  track.hand = checker_.rig().side;
  track.frames.resize(n);
  if (n == 0) return track;
  const FrameDecisions decisions = DecideFrames(frames, model_, familiar_distance_,
                                                options_.majority_window, options_.f_min);
  const std::vector<int>& letters = decisions.letters;
  std::vector<HandPose> configurations =
      FamiliarConfigurations(frames, letters, model_, library_,
                             options_.configuration == FingerConfiguration::kSample);
  const HandPose rest =
      library_.Has("relaxed") ? library_.Get("relaxed").pose : HandPose{};
  InterpolateConfigurations(
      letters,
      [this](int from, int to) -> const TransitionPlan& { return Plan(from, to); }, rest,
      &configurations);
  const MatchedViews matched =
      MatchViews(frames, letters, model_.samples, options_.rotation_ratio_low,
                 options_.rotation_ratio_high);
  const std::vector<double> roll = InPlaneRotation(matched);
  const std::vector<ViewGeometry> views = FillViews(matched, model_.samples);
  const Intrinsics& camera = track.camera.intrinsics;
  const std::vector<glm::dvec3> wrist = WristPositions(frames, views, roll, camera);
  const std::vector<SmoothedGeometry> smoothed =
      SmoothGeometry(wrist, views, roll, options_.smoothing);
  for (int k = 0; k < n; ++k)
    track.frames[k] = MakeFrame(k, frames[k], decisions.raw[k], letters[k],
                                configurations[k], smoothed[k], camera);
  return track;
}

TrackFrame Tracker::MakeFrame(int k, const FrameObservation& frame, int raw, int letter,
                              const HandPose& configuration,
                              const SmoothedGeometry& geometry,
                              const Intrinsics& camera) const {
  TrackFrame out;
  out.index = k;
  out.found = frame.found;
  out.raw = Name(model_, raw);
  out.letter = Name(model_, letter);
  out.familiar = letter >= 0;
  out.distance = frame.found ? frame.match.distance : 0;
  out.circle = frame.circle;
  HandPose pose = configuration;
  pose.translation_m = geometry.wrist_m;
  pose.yaw_deg = geometry.yaw_deg;
  pose.pitch_deg = geometry.pitch_deg;
  pose.roll_deg = geometry.roll_deg;
  pose.Clamp();
  out.pose = pose;
  out.landmarks = ComputeLandmarks(checker_.rig(), checker_.shape(), pose, camera);
  out.has_landmarks = true;
  out.palm = PalmFacesCamera(out.landmarks.image_px, checker_.rig().side);
  out.confidence =
      out.found ? std::clamp(1 - 0.5 * out.distance / familiar_distance_, 0.0, 1.0) : 0.0;
  return out;
}

Track TrackVideoFile(const Tracker& tracker, const std::string& path,
                     const std::function<void(long, long)>& per_frame,
                     double* observe_seconds, RefineSummary* refined,
                     const RefineProgress& refine_progress) {
  VideoReader reader(path);
  std::vector<FrameObservation> frames;
  Image8 rgb;
  double seconds = 0;
  std::vector<FaceBox> faces;
  while (reader.Read(&rgb)) {
    const auto t0 = std::chrono::steady_clock::now();
    if (frames.size() % tracker.options().face_interval == 0)
      faces = tracker.DetectFaces(rgb);
    frames.push_back(tracker.Observe(rgb, faces));
    seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (per_frame) per_frame(long(frames.size()), reader.frame_count());
  }
  if (observe_seconds) *observe_seconds = seconds;
  if (frames.empty()) throw FileError(path, "no frame could be decoded");
  Track track = tracker.Solve(frames, reader.width(), reader.height(), reader.fps());
  if (tracker.options().refine.enabled) {
    const RefineSummary summary =
        RefineTrack(tracker.checker().rig(), tracker.checker().shape(), frames,
                    tracker.options().refine, &track, refine_progress);
    if (refined) *refined = summary;
  }
  if (track.frames_with_hand() == 0)
    throw FileError(path,
                    "no hand found in any of its " + std::to_string(frames.size()) +
                        " frames (is the profile's skin colour right for this light?)");
  return track;
}

StreamingSolver::StreamingSolver(const Tracker& tracker, int width, int height,
                                 double fps, int history)
    : tracker_(tracker),
      width_(width),
      height_(height),
      fps_(fps),
      history_(std::max(0, history)),
      latency_(tracker.options().majority_window / 2 + tracker.options().f_min) {
  track_ = tracker.Solve({}, width, height, fps);  // the header: labels, camera, hand
}

std::vector<TrackFrame> StreamingSolver::Add(FrameObservation observation) {
  window_.push_back(std::move(observation));
  std::vector<TrackFrame> out;
  while (next_ + latency_ < first_ + long(window_.size()))
    out.push_back(Finalize(next_++));
  return out;
}

std::vector<TrackFrame> StreamingSolver::Finish() {
  std::vector<TrackFrame> out;
  while (next_ < first_ + long(window_.size())) out.push_back(Finalize(next_++));
  return out;
}

TrackFrame StreamingSolver::Finalize(long k) {
  // Frames older than the history are no longer needed.
  const long keep_from = std::max(first_, k - history_);
  window_.erase(window_.begin(), window_.begin() + (keep_from - first_));
  first_ = keep_from;
  const long to = std::min(first_ + long(window_.size()), k + latency_ + 1);
  const std::vector<FrameObservation> part(window_.begin(),
                                           window_.begin() + (to - first_));
  const Track solved = tracker_.Solve(part, width_, height_, fps_);
  TrackFrame frame = solved.frames[size_t(k - first_)];
  if (tracker_.options().refine.enabled && frame.found) {
    // The one frame that is final: the track's refinement of it alone.
    if (!refiner_)
      refiner_ = std::make_unique<PoseRefiner>(tracker_.checker().rig(),
                                               tracker_.checker().shape(),
                                               tracker_.options().refine);
    const TrackFrame* before = track_.frames.empty() ? nullptr : &track_.frames.back();
    const bool follows = before && before->found && before->index == k - 1;
    RefineFrame(*refiner_, part[size_t(k - first_)],
                IntrinsicsFromFov(width_, height_, solved.vertical_fov_deg), &frame,
                nullptr, nullptr, nullptr, follows ? &before->pose : nullptr);
  }
  frame.index = int(k);
  track_.frames.push_back(frame);
  return frame;
}

Track TrackVideoStream(
    const Tracker& tracker, const std::string& path,
    const std::function<void(const Track& track, const TrackFrame& frame)>& emit,
    double* observe_seconds) {
  VideoReader reader(path);
  StreamingSolver stream(tracker, reader.width(), reader.height(), reader.fps());
  Image8 rgb;
  double seconds = 0;
  long read = 0;
  std::vector<FaceBox> faces;
  const auto next = [&] {
    try {
      return reader.Read(&rgb);
    } catch (const FileError&) {
      // A stream that breaks (a frame of another size, a file cut short):
      // the frames read so far go out first, then the one error line.
      for (const TrackFrame& f : stream.Finish()) emit(stream.track(), f);
      throw;
    }
  };
  while (next()) {
    const auto t0 = std::chrono::steady_clock::now();
    if (read % tracker.options().face_interval == 0) faces = tracker.DetectFaces(rgb);
    const std::vector<TrackFrame> final_frames = stream.Add(tracker.Observe(rgb, faces));
    seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++read;
    for (const TrackFrame& f : final_frames) emit(stream.track(), f);
  }
  for (const TrackFrame& f : stream.Finish()) emit(stream.track(), f);
  if (observe_seconds) *observe_seconds = seconds;
  if (read == 0) throw FileError(path, "no frame could be decoded");
  Track track = stream.track();
  if (track.frames_with_hand() == 0)
    throw FileError(path,
                    "no hand found in any of its " + std::to_string(read) +
                        " frames (is the profile's skin colour right for this light?)");
  return track;
}

std::vector<std::string> ReadLabels(const std::string& path) {
  return ParseLabels(ReadFileBytes(path), path);
}

std::vector<std::string> ParseLabels(std::string text, const std::string& source) {
  std::vector<std::string> labels;
  // A UTF-8 byte-order mark (some editors write one) is not part of the first label.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  int line_number = 0;
  for (std::string line : SplitString(text, '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty())
      throw FileError(source, "line " + std::to_string(line_number) +
                                  ": empty (write - for a frame without a letter)");
    if (line.find_first_of(" \t,") != std::string::npos)
      throw FileError(source, "line " + std::to_string(line_number) +
                                  ": expected one label (or -) per line");
    labels.push_back(line == "-" ? "" : line);
  }
  if (labels.empty()) throw FileError(source, "no labels");
  return labels;
}

void CheckLabelsKnown(const std::vector<std::string>& labels,
                      const std::vector<std::string>& known, const std::string& source) {
  if (known.empty()) return;
  for (size_t k = 0; k < labels.size(); ++k)
    if (!labels[k].empty() &&
        std::find(known.begin(), known.end(), labels[k]) == known.end())
      throw FileError(source, "line " + std::to_string(k + 1) + ": '" + labels[k] +
                                  "' is not one of the model's labels (" +
                                  JoinStrings(known, ", ") + ")");
}

LabelComparison CompareLabels(const Track& track,
                              const std::vector<std::string>& desired) {
  if (desired.size() != track.frames.size())
    throw OptionError("labels", std::to_string(desired.size()) + " labels for " +
                                    std::to_string(track.frames.size()) + " frames");
  LabelComparison c;
  const int n = int(desired.size());
  auto letter = [](const std::string& s) { return s.empty() ? '-' : s[0]; };
  for (int k = 0; k < n; ++k) {
    c.desired += letter(desired[k]);
    c.raw += letter(track.frames[k].raw);
    c.filtered += letter(track.frames[k].letter);
    const std::string& got = track.frames[k].letter;
    if (!desired[k].empty()) {
      ++c.desired_letters;
      c.recovered += got == desired[k];
    }
    if (got.empty()) continue;
    ++c.labelled;
    if (!desired[k].empty()) {
      c.correct += got == desired[k];
      continue;
    }
    // A transition frame: right if it is either letter the hand moves between.
    std::string before, after;
    for (int j = k; j >= 0 && before.empty(); --j) before = desired[j];
    for (int j = k; j < n && after.empty(); ++j) after = desired[j];
    c.correct += got == before || got == after;
  }
  return c;
}

PoseComparison ComparePoses(const Track& track, const std::vector<HandPose>& truth) {
  if (truth.size() != track.frames.size())
    throw OptionError("truth", std::to_string(truth.size()) + " true poses for " +
                                   std::to_string(track.frames.size()) + " frames");
  PoseComparison c;
  double sum = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    const HandPose& a = track.frames[k].pose;
    double frame = 0;
    for (int d = 0; d < kNumFingerDofs; ++d)
      frame += std::pow(a.angles_deg[d] - truth[k].angles_deg[d], 2);
    sum += frame;
    c.frame_joint_rms_deg.push_back(std::sqrt(frame / kNumFingerDofs));
    const glm::dvec3 t = truth[k].translation_m;
    c.wrist_mm += 1000 * std::hypot(a.translation_m.x - t.x, a.translation_m.y - t.y) /
                  truth.size();
    c.depth_error +=
        (t.z != 0 ? std::abs(a.translation_m.z / t.z - 1) : 0) / truth.size();
  }
  c.joint_rms_deg = truth.empty() ? 0 : std::sqrt(sum / (truth.size() * kNumFingerDofs));
  return c;
}

// A contact sheet of evenly spaced frames with the hand regions drawn on
// them and each frame's letter: what the skin detector and the forearm cut
// found.
Image8 RegionSheet(const std::string& video, const Tracker& tracker, const Track& track,
                   int tiles) {
  VideoReader reader(video);
  const size_t n = track.frames.size(),
               step = std::max<size_t>(1, (n + tiles - 1) / tiles);
  const int tile_width = 320;
  std::vector<SheetTile> sheet;
  Image8 rgb;
  for (size_t k = 0; k < n && reader.Read(&rgb); ++k) {
    if (k % step != step / 2) continue;
    const TrackFrame& f = track.frames[k];
    // The faces this frame's own look finds (the track looked every
    // face_interval frames), those whose skin was left out.
    const std::vector<FaceBox> found = tracker.DetectFaces(rgb);
    std::vector<FaceBox> erased;
    int count = 0;
    const std::vector<HandRegion> regions = tracker.finder().Find(rgb, found, &count);
    if (count > 0) erased = found;
    sheet.push_back(
        {DrawRegions(rgb, regions, tile_width, erased),
         "frame " + std::to_string(k) + (f.letter.empty() ? "" : ": " + f.letter) +
             (f.raw.empty() || f.raw == f.letter ? "" : " (raw " + f.raw + ")")});
  }
  return ComposeContactSheet(
      sheet, 4,
      "hand regions: outline, circum-circle, ellipse axis; faces left out in red");
}

}  // namespace sleight
