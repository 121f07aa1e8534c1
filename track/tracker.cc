#include "track/tracker.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <fstream>
#include <limits>
#include <set>

#include "models/transitions.h"
#include "render/contact_sheet.h"
#include "track/video.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {

// An undirected axis's angle difference, in (-90, 90].
double Wrap90(double degrees) {
  double d = std::fmod(degrees, 180.0);
  if (d > 90) d -= 180;
  if (d <= -90) d += 180;
  return d;
}
// An angle difference in (-180, 180].
double Wrap180(double degrees) {
  double d = std::fmod(degrees, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

// The geometric parameters a familiar frame reads off its matched view, and
// the unfamiliar ones interpolate.
struct ViewGeometry {
  double yaw = 0, pitch = 0, roll = 0;  // the hand in the camera, degrees (roll before the in-plane correction)
  double size = 0;                      // wrist depth x circum-radius / focal (metres): depth = size * f / r
  double offset_u = 0, offset_v = 0;    // (wrist - circle centre) / circum-radius, in the view's image
  double rotation_gain = 0;             // section 2.1's rho for this view
};

ViewGeometry Lerp(const ViewGeometry& a, const ViewGeometry& b, double t) {
  ViewGeometry g;
  g.yaw = a.yaw + t * Wrap180(b.yaw - a.yaw);
  g.pitch = a.pitch + t * Wrap180(b.pitch - a.pitch);
  g.roll = a.roll + t * Wrap180(b.roll - a.roll);
  g.size = a.size + t * (b.size - a.size);
  g.offset_u = a.offset_u + t * (b.offset_u - a.offset_u);
  g.offset_v = a.offset_v + t * (b.offset_v - a.offset_v);
  g.rotation_gain = a.rotation_gain + t * (b.rotation_gain - a.rotation_gain);
  return g;
}

// Fills the unset entries of `values` by linear interpolation between set
// ones and by copying the nearest set one at the ends (section 3: the ends
// of a sequence are extrapolated). False if none is set.
template <typename T, typename LerpFn>
bool FillGaps(std::vector<T>* values, const std::vector<bool>& set, LerpFn lerp) {
  const int n = int(values->size());
  int previous = -1;
  for (int k = 0; k < n; ++k) {
    if (!set[k]) continue;
    if (previous < 0) {
      for (int j = 0; j < k; ++j) (*values)[j] = (*values)[k];
    } else {
      for (int j = previous + 1; j < k; ++j)
        (*values)[j] = lerp((*values)[previous], (*values)[k], double(j - previous) / (k - previous));
    }
    previous = k;
  }
  if (previous < 0) return false;
  for (int j = previous + 1; j < n; ++j) (*values)[j] = (*values)[previous];
  return true;
}

std::string Name(const TrackModel& model, int label) { return label < 0 ? "" : model.labels[label]; }

}  // namespace

void TrackerOptions::Check() const {
  regions.Check();
  refine.Check();
  if (!(familiar_factor > 0 && familiar_factor <= 100)) throw OptionError("--familiar-factor: must be in (0, 100]");
  if (majority_window < 1 || majority_window > 301 || majority_window % 2 == 0)
    throw OptionError("--window: must be odd, 1..301 (centred on the frame)");
  if (f_min < 0 || f_min > 100) throw OptionError("--f-min: must be 0..100");
  if (!(smoothing >= 0 && smoothing < 1)) throw OptionError("--smoothing: must be in [0, 1)");
  if (!(rotation_ratio_low >= 1 && rotation_ratio_high > rotation_ratio_low))
    throw OptionError("tracker: rotation ratios must satisfy 1 <= low < high");
  if (!(vertical_fov_deg > 1 && vertical_fov_deg < 170)) throw OptionError("--fov: must be in (1, 170) degrees");
  if (configuration != "letter" && configuration != "sample")
    throw OptionError("--configuration: expected letter or sample, got '" + configuration + "'");
  if (face_interval < 1 || face_interval > 300) throw OptionError("tracker: face_interval must be 1..300 frames");
  if (candidates < 1 || candidates > 16) throw OptionError("tracker: candidates must be 1..16 regions");
  if (!(area_weight >= 0 && area_weight <= 100)) throw OptionError("tracker: area_weight must be in [0, 100]");
  if (!(continuity_weight >= 0 && continuity_weight <= 100))
    throw OptionError("tracker: continuity_weight must be in [0, 100]");
}

void FrameObservation::Choose(int candidate) {
  SLEIGHT_ASSERT(candidate >= 0 && candidate < int(candidates.size()), "Choose: no such candidate");
  const RegionCandidate& c = candidates[candidate];
  chosen = candidate;
  found = true;
  circle = c.circle;
  ellipse = c.ellipse;
  area_px = c.area_px;
  match = c.match;
}

namespace {

// How far a region jumps from the previous frame's: centre distance in the
// previous radius, plus the log of the radius ratio.
double Jump(const Circle& from, const Circle& to) {
  const double r = std::max(1.0, from.radius);
  return std::hypot(to.cx - from.cx, to.cy - from.cy) / r + std::abs(std::log(std::max(1.0, to.radius) / r));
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
    const double distance = c.match.sample < 0 ? 3.0 : std::min(3.0, c.match.distance / unit);
    return distance + options.area_weight * std::log(std::max(1.0, largest) / std::max(1.0, c.area_px));
  };
  // Runs of frames with regions; each run is a Viterbi path of its own.
  for (int start = 0; start < n;) {
    if (f[start].candidates.empty()) { ++start; continue; }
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
            const double c = cost[j - 1][p] + options.continuity_weight *
                                                  std::min(4.0, Jump(f[k - 1].candidates[p].circle, f[k].candidates[i].circle));
            if (c < best) best = c, back[j][i] = p;
          }
        }
        cost[j][i] = best + own_cost(f[k], i);
      }
    }
    int i = int(std::min_element(cost.back().begin(), cost.back().end()) - cost.back().begin());
    for (int k = end; k >= start; --k) {
      f[k].Choose(i);
      i = back[k - start][i];
    }
    start = end + 1;
  }
}

int TrackResult::frames_with_hand() const {
  return int(std::count_if(frames.begin(), frames.end(), [](const TrackFrame& f) { return f.found; }));
}
int TrackResult::familiar_frames() const {
  return int(std::count_if(frames.begin(), frames.end(), [](const TrackFrame& f) { return f.familiar; }));
}

Tracker::Tracker(const TrackModel& model, const PoseLibrary& library, const CollisionChecker& checker,
                 const SkinColorModel& skin, const TrackerOptions& options)
    : model_(model),
      library_(library),
      checker_(checker),
      options_(options),
      finder_(skin, WithCandidates(options)) {
  options.Check();
  if (options.erase_faces) faces_ = &FaceDetector::Shared();
  familiar_distance_ = model.familiar_distance * options.familiar_factor;
}

RegionOptions Tracker::WithCandidates(const TrackerOptions& options) {
  RegionOptions regions = options.regions;
  regions.max_regions = std::clamp(std::max(regions.max_regions, options.candidates), 1, 16);
  return regions;
}

FrameObservation Tracker::Observe(const Image8& rgb, const std::vector<FaceBox>& faces) const {
  FrameObservation o;
  const std::vector<HandRegion> regions = finder_.Find(rgb, faces, &o.faces);
  for (const HandRegion& r : regions) {
    const std::vector<float> feature = InvariantFeature(r.grey, r.mask, model_.features);
    if (feature.empty()) continue;
    o.candidates.push_back({r.circle, r.ellipse, r.area_px, model_.classifier.Predict(feature), {}});
    if (options_.refine.enabled)
      o.candidates.back().silhouette =
          MakeRegionSilhouette(r.mask, r.work_x, r.work_y, r.work_scale, options_.refine.side);
  }
  if (!o.candidates.empty()) o.Choose(0);
  return o;
}

std::vector<FaceBox> Tracker::DetectFaces(const Image8& rgb) const {
  return faces_ ? faces_->Detect(rgb) : std::vector<FaceBox>{};
}

std::vector<int> MajorityFilter(const std::vector<int>& labels, int window) {
  const int n = int(labels.size()), half = window / 2;
  std::vector<int> out(n, -1);
  std::map<int, int> counts;
  for (int k = 0; k < n; ++k) {
    counts.clear();
    const int lo = std::max(0, k - half), hi = std::min(n - 1, k + half);
    for (int j = lo; j <= hi; ++j)
      if (labels[j] >= 0) ++counts[labels[j]];
    for (const auto& [label, count] : counts)
      if (2 * count > hi - lo + 1) out[k] = label;  // an absolute majority of the window
  }
  return out;
}

void EnforceMinimumTransition(std::vector<int>* labels, int f_min) {
  std::vector<int>& l = *labels;
  const int n = int(l.size());
  // Runs of one letter: [start, end].
  std::vector<std::pair<int, int>> runs;
  for (int k = 0; k < n; ++k) {
    if (l[k] < 0) continue;
    if (!runs.empty() && runs.back().second == k - 1 && l[runs.back().first] == l[k]) runs.back().second = k;
    else runs.push_back({k, k});
  }
  for (size_t i = 0; i + 1 < runs.size(); ++i) {
    auto& a = runs[i];
    auto& b = runs[i + 1];
    if (l[a.first] == l[b.first]) continue;
    const int gap = b.first - a.second - 1;
    if (gap >= f_min) continue;
    // Widen the gap about its middle, keeping a frame of each letter.
    const int need = f_min - gap;
    const int from_a = std::min((need + 1) / 2, a.second - a.first);
    const int from_b = std::min(need - from_a, b.second - b.first);
    for (int k = 0; k < from_a; ++k) l[a.second - k] = -1;
    for (int k = 0; k < from_b; ++k) l[b.first + k] = -1;
    a.second -= from_a;
    b.first += from_b;
  }
}

std::vector<int> Tracker::DecideLetters(const std::vector<FrameObservation>& frames, std::vector<int>* raw) const {
  const int n = int(frames.size());
  raw->assign(n, -1);
  std::vector<int> interpreted(n, -1);
  int last_unambiguous = -1;
  for (int k = 0; k < n; ++k) {
    const FrameObservation& f = frames[k];
    if (!f.found || f.match.sample < 0 || f.match.distance > familiar_distance_) {
      last_unambiguous = -1;  // the interpretation does not carry across unfamiliar frames
      continue;
    }
    (*raw)[k] = f.match.label;
    // Section 6: a view known to be ambiguous with the previous unambiguous
    // interpretation keeps it.
    const SampleRecord& s = model_.samples[f.match.sample];
    const auto cell = model_.ambiguous_views.find({s.label, s.view});
    const bool ambiguous = cell != model_.ambiguous_views.end();
    if (ambiguous && last_unambiguous >= 0 && cell->second.count(last_unambiguous)) {
      interpreted[k] = last_unambiguous;
    } else {
      interpreted[k] = f.match.label;
      if (!ambiguous) last_unambiguous = f.match.label;
    }
  }
  std::vector<int> filtered = MajorityFilter(interpreted, options_.majority_window);
  EnforceMinimumTransition(&filtered, options_.f_min);
  return filtered;
}

const TransitionPlan& Tracker::Plan(int from, int to) const {
  const auto key = std::make_pair(from, to);
  std::lock_guard<std::mutex> lock(plans_mutex_);
  auto it = plans_.find(key);
  if (it == plans_.end()) {
    const std::string& a = model_.labels[from];
    const std::string& b = model_.labels[to];
    TransitionPlan plan;
    if (library_.Has(a) && library_.Has(b)) plan = PlanTransition(library_, checker_, a, b);
    it = plans_.emplace(key, std::move(plan)).first;
  }
  return it->second;
}

TrackResult Tracker::Solve(const std::vector<FrameObservation>& observed, int width, int height,
                           double fps) const {
  std::vector<FrameObservation> frames = observed;
  SelectHandRegions(&frames, familiar_distance_, options_);
  const int n = int(frames.size());
  TrackResult result;
  result.labels = model_.labels;
  result.fps = fps;
  result.width = width;
  result.height = height;
  result.vertical_fov_deg = options_.vertical_fov_deg;
  result.hand = checker_.rig().side;
  result.frames.resize(n);
  if (n == 0) return result;
  std::vector<int> raw;
  const std::vector<int> letters = DecideLetters(frames, &raw);
  const Intrinsics camera = IntrinsicsFromFov(width, height, options_.vertical_fov_deg);

  // Configurations of the familiar frames (section 2.2), then interpolated
  // between them through the planned keys (section 3).
  std::vector<HandPose> config(n);
  std::vector<bool> is_key(n, false);
  for (int k = 0; k < n; ++k) {
    if (letters[k] < 0) continue;
    const std::string& name = model_.labels[letters[k]];
    const Prediction& m = frames[k].match;
    const SampleRecord* s = m.sample >= 0 ? &model_.samples[m.sample] : nullptr;
    const bool own_sample = s != nullptr && s->label == letters[k] && s->has_pose;
    if (options_.configuration == "sample" && own_sample) config[k] = s->pose_in_camera;
    else if (library_.Has(name)) config[k] = library_.Get(name).pose;
    else if (own_sample) config[k] = s->pose_in_camera;
    is_key[k] = true;
  }
  int previous = -1;
  for (int k = 0; k < n; ++k) {
    if (!is_key[k]) continue;
    if (previous >= 0 && k > previous + 1) {
      std::vector<HandPose> keys{config[previous], config[k]};
      if (letters[previous] != letters[k]) {
        const TransitionPlan& plan = Plan(letters[previous], letters[k]);
        if (plan.keys.size() > 2) {
          keys = plan.keys;
          keys.front() = config[previous];
          keys.back() = config[k];
        }
      }
      // Key i of m at frame round(previous + (k - previous) i / m): one
      // disengagement lands on the rounded midpoint, as in the paper.
      const int m = int(keys.size()) - 1;
      std::vector<int> at(m + 1);
      for (int i = 0; i <= m; ++i) at[i] = int(std::lround(previous + double(k - previous) * i / m));
      for (int j = previous + 1; j < k; ++j) {
        int i = 0;
        while (i + 1 < m && at[i + 1] <= j) ++i;
        const double span = at[i + 1] - at[i];
        config[j] = span > 0 ? Interpolate(keys[i], keys[i + 1], (j - at[i]) / span) : keys[i + 1];
      }
    }
    previous = k;
  }
  if (!FillGaps(&config, is_key, [](const HandPose& a, const HandPose& b, double t) { return Interpolate(a, b, t); })) {
    const HandPose rest = library_.Has("relaxed") ? library_.Get("relaxed").pose : HandPose{};
    std::fill(config.begin(), config.end(), rest);
  }

  // The geometry of the matched views, where the match is the frame's
  // letter and the view has a pose, then interpolated.
  std::vector<ViewGeometry> view(n);
  std::vector<bool> has_view(n, false);
  // Section 2.1: the in-plane rotation w_k = w_{k-1} + rho (alpha' - w_{k-1}),
  // where alpha' is the matched view's own roll turned by the angle between
  // the frame's and the view's major axes, and rho grows with the view's
  // elongation (a round view says little about rotation).
  std::vector<double> omega(n, 0);
  std::vector<bool> has_omega(n, false);
  double w = 0;
  bool started = false;
  for (int k = 0; k < n; ++k) {
    const Prediction& m = frames[k].match;
    if (letters[k] < 0 || m.sample < 0) continue;
    const SampleRecord& s = model_.samples[m.sample];
    if (s.label != letters[k] || !s.has_pose || s.focal_px <= 0 || s.circle.radius <= 0) continue;
    ViewGeometry& g = view[k];
    g.yaw = s.pose_in_camera.yaw_deg;
    g.pitch = s.pose_in_camera.pitch_deg;
    g.roll = s.pose_in_camera.roll_deg;
    g.size = -s.pose_in_camera.translation_m.z * s.circle.radius / s.focal_px;
    g.offset_u = (s.wrist_u - s.circle.cx) / s.circle.radius;
    g.offset_v = (s.wrist_v - s.circle.cy) / s.circle.radius;
    const double ratio = s.ellipse.axis_ratio();
    g.rotation_gain = std::clamp(
        (ratio - options_.rotation_ratio_low) / (options_.rotation_ratio_high - options_.rotation_ratio_low), 0.0, 1.0);
    has_view[k] = true;
    const double target = g.roll + Wrap90(frames[k].ellipse.angle_deg - s.ellipse.angle_deg);
    w = started ? w + g.rotation_gain * Wrap180(target - w) : target;
    started = true;
    omega[k] = w;
    has_omega[k] = true;
  }
  const auto lerp_angle = [](double a, double b, double t) { return a + t * Wrap180(b - a); };
  FillGaps(&omega, has_omega, lerp_angle);
  if (!FillGaps(&view, has_view, Lerp)) {
    // Nothing familiar: a front view at the database's typical size.
    ViewGeometry g;
    std::vector<double> sizes;
    for (const SampleRecord& s : model_.samples)
      if (s.has_pose && s.focal_px > 0) sizes.push_back(-s.pose_in_camera.translation_m.z * s.circle.radius / s.focal_px);
    std::sort(sizes.begin(), sizes.end());
    g.size = sizes.empty() ? 0.06 : sizes[sizes.size() / 2];
    g.offset_v = 0.7;  // the wrist below the centre
    std::fill(view.begin(), view.end(), g);
  }

  // Translation from the circle (section 2.1: its bottom point moves with the
  // hand; its centre, which also turns with it, anchors the view's wrist
  // offset) and depth from its radius (weak perspective); frames without a
  // hand interpolate.
  std::vector<glm::dvec3> wrist(n);
  std::vector<bool> found(n);
  for (int k = 0; k < n; ++k) {
    found[k] = frames[k].found;
    if (!found[k]) continue;
    const Circle& c = frames[k].circle;
    const ViewGeometry& g = view[k];
    const double z = g.size * camera.fy / c.radius;
    // The view's wrist offset, turned on screen by the frame's in-plane
    // angle less the view's own.
    const double a = Wrap180(omega[k] - g.roll) * M_PI / 180;
    const double du = g.offset_u * std::cos(a) + g.offset_v * std::sin(a);
    const double dv = -g.offset_u * std::sin(a) + g.offset_v * std::cos(a);
    const double u = c.cx + du * c.radius, v = c.cy + dv * c.radius;
    wrist[k] = {(u - camera.cx) / camera.fx * z, -(v - camera.cy) / camera.fy * z, -z};
  }
  if (!FillGaps(&wrist, found, [](const glm::dvec3& a, const glm::dvec3& b, double t) { return a + t * (b - a); }))
    std::fill(wrist.begin(), wrist.end(), glm::dvec3(0, 0, -kDefaultCameraDistanceM));

  // Section 6's exponential smoother on the geometric parameters.
  const double rho = options_.smoothing;
  std::array<double, 6> s{};
  for (int k = 0; k < n; ++k) {
    const std::array<double, 6> q{wrist[k].x, wrist[k].y, wrist[k].z, view[k].yaw, view[k].pitch, omega[k]};
    for (int i = 0; i < 6; ++i) {
      if (k == 0) { s[i] = q[i]; continue; }
      const double target = i >= 3 ? s[i] + Wrap180(q[i] - s[i]) : q[i];
      s[i] = (1 - rho) * target + rho * s[i];
    }
    TrackFrame& out = result.frames[k];
    out.index = k;
    out.found = frames[k].found;
    out.raw = Name(model_, raw[k]);
    out.letter = Name(model_, letters[k]);
    out.familiar = letters[k] >= 0;
    out.distance = frames[k].found ? frames[k].match.distance : 0;
    out.circle = frames[k].circle;
    HandPose pose = config[k];
    pose.translation_m = {s[0], s[1], s[2]};
    pose.yaw_deg = Wrap180(s[3]);
    pose.pitch_deg = Wrap180(s[4]);
    pose.roll_deg = Wrap180(s[5]);
    pose.Clamp();
    out.pose = pose;
    out.landmarks = ComputeLandmarks(checker_.rig(), checker_.shape(), pose, camera);
    out.has_landmarks = true;
    out.confidence = out.found ? std::clamp(1 - 0.5 * out.distance / familiar_distance_, 0.0, 1.0) : 0.0;
  }
  return result;
}

TrackResult TrackVideoFile(const Tracker& tracker, const std::string& path,
                           const std::function<void(long, long)>& per_frame, double* observe_seconds,
                           RefineSummary* refined) {
  VideoReader reader(path);
  std::vector<FrameObservation> frames;
  Image8 rgb;
  double seconds = 0;
  std::vector<FaceBox> faces;
  while (reader.Read(&rgb)) {
    const auto t0 = std::chrono::steady_clock::now();
    if (frames.size() % tracker.options().face_interval == 0) faces = tracker.DetectFaces(rgb);
    frames.push_back(tracker.Observe(rgb, faces));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (per_frame) per_frame(long(frames.size()), reader.frame_count());
  }
  if (observe_seconds) *observe_seconds = seconds;
  if (frames.empty()) throw FileError(path, "no frame could be decoded");
  TrackResult track = tracker.Solve(frames, reader.width(), reader.height(), reader.fps());
  if (tracker.options().refine.enabled) {
    const RefineSummary summary =
        RefineTrack(tracker.checker().rig(), tracker.checker().shape(), frames, tracker.options().refine, &track);
    if (refined) *refined = summary;
  }
  if (track.frames_with_hand() == 0)
    throw FileError(path, "no hand found in any of its " + std::to_string(frames.size()) +
                              " frames (is the profile's skin colour right for this light?)");
  return track;
}

StreamingSolver::StreamingSolver(const Tracker& tracker, int width, int height, double fps, int history)
    : tracker_(tracker), width_(width), height_(height), fps_(fps), history_(std::max(0, history)),
      latency_(tracker.options().majority_window / 2 + tracker.options().f_min) {
  track_ = tracker.Solve({}, width, height, fps);  // the header: labels, camera, hand
}

std::vector<TrackFrame> StreamingSolver::Add(FrameObservation observation) {
  window_.push_back(std::move(observation));
  std::vector<TrackFrame> out;
  while (next_ + latency_ < first_ + long(window_.size())) out.push_back(Finalize(next_++));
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
  const std::vector<FrameObservation> part(window_.begin(), window_.begin() + (to - first_));
  const TrackResult solved = tracker_.Solve(part, width_, height_, fps_);
  TrackFrame frame = solved.frames[size_t(k - first_)];
  if (tracker_.options().refine.enabled && frame.found) {
    // The one frame that is final: the track's refinement of it alone.
    if (!refiner_)
      refiner_ = std::make_unique<PoseRefiner>(tracker_.checker().rig(), tracker_.checker().shape(),
                                               tracker_.options().refine);
    RefineFrame(*refiner_, part[size_t(k - first_)], IntrinsicsFromFov(width_, height_, solved.vertical_fov_deg),
                &frame);
  }
  frame.index = int(k);
  track_.frames.push_back(frame);
  return frame;
}

TrackResult TrackVideoStream(const Tracker& tracker, const std::string& path,
                             const std::function<void(const TrackResult& track, const TrackFrame& frame)>& emit,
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
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++read;
    for (const TrackFrame& f : final_frames) emit(stream.track(), f);
  }
  for (const TrackFrame& f : stream.Finish()) emit(stream.track(), f);
  if (observe_seconds) *observe_seconds = seconds;
  if (read == 0) throw FileError(path, "no frame could be decoded");
  TrackResult track = stream.track();
  if (track.frames_with_hand() == 0)
    throw FileError(path, "no hand found in any of its " + std::to_string(read) +
                              " frames (is the profile's skin colour right for this light?)");
  return track;
}

namespace {

HandLandmarks LandmarksFromJson(const JsonView& px, const JsonView& m) {
  HandLandmarks l;
  const std::vector<JsonView> pixels = px.Elements(), metres = m.Elements();
  if (pixels.size() != kNumLandmarks) px.Fail("expected " + std::to_string(kNumLandmarks) + " points");
  if (metres.size() != kNumLandmarks) m.Fail("expected " + std::to_string(kNumLandmarks) + " points");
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

}  // namespace

Json TrackFrameToJson(const TrackFrame& f) {
  Json frame{{"index", f.index}, {"found", f.found}, {"raw", f.raw}, {"letter", f.letter},
             {"familiar", f.familiar}, {"distance", f.distance},
             {"circle", {f.circle.cx, f.circle.cy, f.circle.radius}}, {"pose", PoseToJson(f.pose)}};
  if (f.has_landmarks) {
    frame["confidence"] = f.confidence;
    frame["landmarks_px"] = ImagePointsJson(f.landmarks);
    frame["landmarks_m"] = CameraPointsJson(f.landmarks);
  }
  return frame;
}

void WriteTrack(const std::string& path, const TrackResult& track) {
  Json frames = Json::array();
  for (const TrackFrame& f : track.frames) frames.push_back(TrackFrameToJson(f));
  const Json j{{"format", "sleight-track"}, {"version", 3}, {"fps", track.fps}, {"width", track.width},
               {"height", track.height}, {"hand", SideName(track.hand)}, {"labels", track.labels},
               {"camera", {{"vertical_fov_deg", track.vertical_fov_deg}, {"cam_from_world", "identity"}}},
               {"landmark_names", LandmarkNamesJson()}, {"provenance", track.provenance}, {"frames", frames}};
  WriteJsonFile(path, j);
}

TrackResult ReadTrack(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return TrackFromJson(JsonView(json, path));
}

TrackResult TrackFromJson(const JsonView& j) {
  const int version = j.CheckFormat("sleight-track", 3);
  j.RejectUnknownKeys({"format", "version", "fps", "width", "height", "hand", "labels", "camera", "landmark_names",
                       "provenance", "frames"});
  TrackResult t;
  t.fps = j.At("fps").NumberIn(0.01, 1000);
  t.width = j.At("width").IntIn(1, 16384);
  t.height = j.At("height").IntIn(1, 16384);
  const JsonView camera = j.At("camera");
  camera.RejectUnknownKeys({"vertical_fov_deg", "cam_from_world"});
  t.vertical_fov_deg = camera.At("vertical_fov_deg").NumberIn(1, 170);
  // Poses are in the camera's frame: the world is the camera (the one value
  // written); anything else would need a transform this reader does not apply.
  if (const auto world = camera.Find("cam_from_world"); world && world->String() != "identity")
    world->Fail("expected \"identity\" (poses are in the camera's frame), got \"" + world->String() + "\"");
  // Version 3 names the model's labels; every frame's letter is one of them.
  std::set<std::string> labels;
  if (version >= 3) {
    for (const JsonView& label : j.At("labels").Elements()) {
      const std::string name = label.String();
      if (name.empty()) label.Fail("an empty label");
      if (!labels.insert(name).second) label.Fail("the label '" + name + "' is listed twice");
      t.labels.push_back(name);
    }
    if (t.labels.empty()) j.At("labels").Fail("no labels");
  }
  const auto label_of = [&](const JsonView& v) {
    const std::string text = v.String();
    if (!text.empty() && version >= 3 && !labels.count(text))
      v.Fail("'" + text + "' is not one of the track's labels (" + JoinStrings(t.labels, ", ") + ")");
    return text;
  };
  t.provenance = j.Has("provenance") ? j.At("provenance").json() : Json::object();
  // The side through the view, so that a bad one is a FileError naming the
  // file and key (ParseSide's OptionError names an option).
  const auto side = [](const JsonView& v) {
    const std::string text = v.String();
    if (text != "left" && text != "right") v.Fail("'" + text + "' is not left or right");
    return ParseSide(text);
  };
  if (version >= 2) {
    t.hand = side(j.At("hand"));
  } else if (j.Has("provenance") && j.At("provenance").IsObject() && j.At("provenance").Has("hand") &&
             j.At("provenance").At("hand").json().is_string()) {
    t.hand = side(j.At("provenance").At("hand"));
  }
  int index = 0;
  for (const JsonView& f : j.At("frames").Elements()) {
    f.RejectUnknownKeys({"index", "found", "raw", "letter", "familiar", "distance", "circle", "pose", "confidence",
                         "landmarks_px", "landmarks_m"});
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
    }
    t.frames.push_back(frame);
    ++index;
  }
  if (t.frames.empty()) j.At("frames").Fail("no frames");
  return t;
}

std::vector<std::string> ReadLabels(const std::string& path) { return ParseLabels(ReadFileBytes(path), path); }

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
      throw FileError(source, "line " + std::to_string(line_number) + ": empty (write - for a frame without a letter)");
    if (line.find_first_of(" \t,") != std::string::npos)
      throw FileError(source, "line " + std::to_string(line_number) + ": expected one label (or -) per line");
    labels.push_back(line == "-" ? "" : line);
  }
  if (labels.empty()) throw FileError(source, "no labels");
  return labels;
}

void CheckLabelsKnown(const std::vector<std::string>& labels, const std::vector<std::string>& known,
                      const std::string& source) {
  if (known.empty()) return;
  for (size_t k = 0; k < labels.size(); ++k)
    if (!labels[k].empty() && std::find(known.begin(), known.end(), labels[k]) == known.end())
      throw FileError(source, "line " + std::to_string(k + 1) + ": '" + labels[k] +
                                  "' is not one of the model's labels (" + JoinStrings(known, ", ") + ")");
}

LabelComparison CompareLabels(const TrackResult& track, const std::vector<std::string>& desired) {
  if (desired.size() != track.frames.size())
    throw OptionError("--labels: " + std::to_string(desired.size()) + " labels for " +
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

PoseComparison ComparePoses(const TrackResult& track, const std::vector<HandPose>& truth) {
  if (truth.size() != track.frames.size())
    throw OptionError("--truth: " + std::to_string(truth.size()) + " true poses for " +
                      std::to_string(track.frames.size()) + " frames");
  PoseComparison c;
  double sum = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    const HandPose& a = track.frames[k].pose;
    double frame = 0;
    for (int d = 0; d < kNumFingerDofs; ++d) frame += std::pow(a.angles_deg[d] - truth[k].angles_deg[d], 2);
    sum += frame;
    c.frame_joint_rms_deg.push_back(std::sqrt(frame / kNumFingerDofs));
    const glm::dvec3 t = truth[k].translation_m;
    c.wrist_mm += 1000 * std::hypot(a.translation_m.x - t.x, a.translation_m.y - t.y) / truth.size();
    c.depth_error += (t.z != 0 ? std::abs(a.translation_m.z / t.z - 1) : 0) / truth.size();
  }
  c.joint_rms_deg = truth.empty() ? 0 : std::sqrt(sum / (truth.size() * kNumFingerDofs));
  return c;
}

// A contact sheet of evenly spaced frames with the hand regions drawn on
// them and each frame's letter: what the skin detector and the forearm cut
// found.
Image8 RegionSheet(const std::string& video, const Tracker& tracker, const TrackResult& track, int tiles) {
  VideoReader reader(video);
  const size_t n = track.frames.size(), step = std::max<size_t>(1, (n + tiles - 1) / tiles);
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
    sheet.push_back({DrawRegions(rgb, regions, tile_width, erased), "frame " + std::to_string(k) + (f.letter.empty() ? "" : ": " + f.letter) +
                         (f.raw.empty() || f.raw == f.letter ? "" : " (raw " + f.raw + ")")});
  }
  return ComposeContactSheet(sheet, 4, "hand regions: outline, circum-circle, ellipse axis; faces left out in red");
}

}  // namespace sleight
