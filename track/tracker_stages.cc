#include "track/tracker_stages.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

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

// Fills the unset entries of `values` by linear interpolation between set
// ones and by copying the nearest set one at the ends (section 7: the ends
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
        (*values)[j] = lerp((*values)[previous], (*values)[k],
                            double(j - previous) / (k - previous));
    }
    previous = k;
  }
  if (previous < 0) return false;
  for (int j = previous + 1; j < n; ++j) (*values)[j] = (*values)[previous];
  return true;
}

// The configurations strictly between familiar frames `previous` and `k`,
// through `keys` (the first and last are theirs).
void InterpolateThroughKeys(const std::vector<HandPose>& keys, int previous, int k,
                            std::vector<HandPose>* configurations) {
  // Key i of m at frame round(previous + (k - previous) i / m): one
  // disengagement lands on the rounded midpoint, as in the paper.
  const int m = int(keys.size()) - 1;
  std::vector<int> at(m + 1);
  for (int i = 0; i <= m; ++i)
    at[i] = int(std::lround(previous + double(k - previous) * i / m));
  for (int j = previous + 1; j < k; ++j) {
    int i = 0;
    while (i + 1 < m && at[i + 1] <= j) ++i;
    const double span = at[i + 1] - at[i];
    (*configurations)[j] =
        span > 0 ? Interpolate(keys[i], keys[i + 1], (j - at[i]) / span) : keys[i + 1];
  }
}

}  // namespace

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
    if (!runs.empty() && runs.back().second == k - 1 && l[runs.back().first] == l[k])
      runs.back().second = k;
    else
      runs.push_back({k, k});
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

FrameDecisions DecideFrames(const std::vector<FrameObservation>& frames,
                            const TrackModel& model, double familiar_distance,
                            int majority_window, int f_min) {
  const int n = int(frames.size());
  FrameDecisions d;
  d.raw.assign(n, -1);
  std::vector<int> interpreted(n, -1);
  int last_unambiguous = -1;
  for (int k = 0; k < n; ++k) {
    const FrameObservation& f = frames[k];
    if (!f.found || f.match.sample < 0 || f.match.distance > familiar_distance) {
      last_unambiguous =
          -1;  // the interpretation does not carry across unfamiliar frames
      continue;
    }
    d.raw[k] = f.match.label;
    // Section 6: a view known to be ambiguous with the previous unambiguous
    // interpretation keeps it.
    const SampleRecord& s = model.samples[f.match.sample];
    const auto cell = model.ambiguous_views.find({s.label, s.view});
    const bool ambiguous = cell != model.ambiguous_views.end();
    if (ambiguous && last_unambiguous >= 0 && cell->second.count(last_unambiguous)) {
      interpreted[k] = last_unambiguous;
    } else {
      interpreted[k] = f.match.label;
      if (!ambiguous) last_unambiguous = f.match.label;
    }
  }
  d.letters = MajorityFilter(interpreted, majority_window);
  EnforceMinimumTransition(&d.letters, f_min);
  return d;
}

std::vector<HandPose> FamiliarConfigurations(const std::vector<FrameObservation>& frames,
                                             const std::vector<int>& letters,
                                             const TrackModel& model,
                                             const PoseLibrary& library,
                                             bool from_sample) {
  std::vector<HandPose> config(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    if (letters[k] < 0) continue;
    const std::string& name = model.labels[letters[k]];
    const Prediction& m = frames[k].match;
    const SampleRecord* s = m.sample >= 0 ? &model.samples[m.sample] : nullptr;
    const bool own_sample = s != nullptr && s->label == letters[k] && s->has_pose;
    if (from_sample && own_sample)
      config[k] = s->pose_in_camera;
    else if (library.Has(name))
      config[k] = library.Get(name).pose;
    else if (own_sample)
      config[k] = s->pose_in_camera;
  }
  return config;
}

void InterpolateConfigurations(const std::vector<int>& letters,
                               const TransitionPlanner& plan, const HandPose& rest,
                               std::vector<HandPose>* configurations) {
  std::vector<HandPose>& config = *configurations;
  const int n = int(letters.size());
  std::vector<bool> is_key(n, false);
  int previous = -1;
  for (int k = 0; k < n; ++k) {
    if (letters[k] < 0) continue;
    is_key[k] = true;
    if (previous >= 0 && k > previous + 1) {
      std::vector<HandPose> keys{config[previous], config[k]};
      if (letters[previous] != letters[k]) {
        const TransitionPlan& p = plan(letters[previous], letters[k]);
        if (p.keys.size() > 2) {
          keys = p.keys;
          keys.front() = config[previous];
          keys.back() = config[k];
        }
      }
      InterpolateThroughKeys(keys, previous, k, &config);
    }
    previous = k;
  }
  const auto first = std::find(is_key.begin(), is_key.end(), true);
  if (first == is_key.end()) {
    std::fill(config.begin(), config.end(), rest);
    return;
  }
  const int a = int(first - is_key.begin()), b = previous;
  for (int j = 0; j < a; ++j) config[j] = config[a];
  for (int j = b + 1; j < n; ++j) config[j] = config[b];
}

ViewGeometry LerpView(const ViewGeometry& a, const ViewGeometry& b, double t) {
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

MatchedViews MatchViews(const std::vector<FrameObservation>& frames,
                        const std::vector<int>& letters,
                        const std::vector<SampleRecord>& samples, double ratio_low,
                        double ratio_high) {
  const size_t n = frames.size();
  MatchedViews views{std::vector<bool>(n, false), std::vector<ViewGeometry>(n),
                     std::vector<double>(n, 0)};
  for (size_t k = 0; k < n; ++k) {
    const Prediction& m = frames[k].match;
    if (letters[k] < 0 || m.sample < 0) continue;
    const SampleRecord& s = samples[m.sample];
    if (s.label != letters[k] || !s.has_pose || s.focal_px <= 0 || s.circle.radius <= 0)
      continue;
    ViewGeometry& g = views.geometry[k];
    g.yaw = s.pose_in_camera.yaw_deg;
    g.pitch = s.pose_in_camera.pitch_deg;
    g.roll = s.pose_in_camera.roll_deg;
    g.size = -s.pose_in_camera.translation_m.z * s.circle.radius / s.focal_px;
    g.offset_u = (s.wrist_u - s.circle.cx) / s.circle.radius;
    g.offset_v = (s.wrist_v - s.circle.cy) / s.circle.radius;
    double sample_axis_deg = s.ellipse.angle_deg;
    if (frames[k].mirrored) {
      // The sample's view turned 180 degrees about the camera's vertical
      // axis: Ry(180) Rz(roll) Rx(pitch) Ry(yaw) = Rz(-roll) Rx(-pitch)
      // Ry(yaw + 180), and its silhouette mirrored left to right.
      g.yaw = Wrap180(g.yaw + 180);
      g.pitch = -g.pitch;
      g.roll = -g.roll;
      g.offset_u = -g.offset_u;
      sample_axis_deg = 180 - sample_axis_deg;
    }
    const double ratio = s.ellipse.axis_ratio();
    g.rotation_gain =
        std::clamp((ratio - ratio_low) / (ratio_high - ratio_low), 0.0, 1.0);
    views.matched[k] = true;
    views.roll_target_deg[k] =
        g.roll + Wrap90(frames[k].ellipse.angle_deg - sample_axis_deg);
  }
  return views;
}

std::vector<ViewGeometry> FillViews(const MatchedViews& views,
                                    const std::vector<SampleRecord>& samples) {
  std::vector<ViewGeometry> view = views.geometry;
  if (FillGaps(&view, views.matched, LerpView)) return view;
  // Nothing familiar: a front view at the database's typical size.
  ViewGeometry g;
  std::vector<double> sizes;
  for (const SampleRecord& s : samples)
    if (s.has_pose && s.focal_px > 0)
      sizes.push_back(-s.pose_in_camera.translation_m.z * s.circle.radius / s.focal_px);
  std::sort(sizes.begin(), sizes.end());
  g.size = sizes.empty() ? 0.06 : sizes[sizes.size() / 2];
  g.offset_v = 0.7;  // the wrist below the centre
  std::fill(view.begin(), view.end(), g);
  return view;
}

std::vector<double> InPlaneRotation(const MatchedViews& views) {
  const size_t n = views.matched.size();
  std::vector<double> omega(n, 0);
  double w = 0;
  bool started = false;
  for (size_t k = 0; k < n; ++k) {
    if (!views.matched[k]) continue;
    const double target = views.roll_target_deg[k];
    w = started ? w + views.geometry[k].rotation_gain * Wrap180(target - w) : target;
    started = true;
    omega[k] = w;
  }
  FillGaps(&omega, views.matched,
           [](double a, double b, double t) { return a + t * Wrap180(b - a); });
  return omega;
}

std::vector<glm::dvec3> WristPositions(const std::vector<FrameObservation>& frames,
                                       const std::vector<ViewGeometry>& views,
                                       const std::vector<double>& roll_deg,
                                       const Intrinsics& camera) {
  const size_t n = frames.size();
  std::vector<glm::dvec3> wrist(n);
  std::vector<bool> found(n);
  for (size_t k = 0; k < n; ++k) {
    found[k] = frames[k].found;
    if (!found[k]) continue;
    const Circle& c = frames[k].circle;
    const ViewGeometry& g = views[k];
    const double z = g.size * camera.fy / c.radius;
    // The view's wrist offset, turned on screen by the frame's in-plane
    // angle less the view's own.
    const double a = Wrap180(roll_deg[k] - g.roll) * M_PI / 180;
    const double du = g.offset_u * std::cos(a) + g.offset_v * std::sin(a);
    const double dv = -g.offset_u * std::sin(a) + g.offset_v * std::cos(a);
    const double u = c.cx + du * c.radius, v = c.cy + dv * c.radius;
    wrist[k] = {(u - camera.cx) / camera.fx * z, -(v - camera.cy) / camera.fy * z, -z};
  }
  if (!FillGaps(&wrist, found, [](const glm::dvec3& a, const glm::dvec3& b, double t) {
        return a + t * (b - a);
      }))
    std::fill(wrist.begin(), wrist.end(), glm::dvec3(0, 0, -kDefaultCameraDistanceM));
  return wrist;
}

std::vector<SmoothedGeometry> SmoothGeometry(const std::vector<glm::dvec3>& wrist,
                                             const std::vector<ViewGeometry>& views,
                                             const std::vector<double>& roll_deg,
                                             double rho) {
  std::vector<SmoothedGeometry> out(wrist.size());
  std::array<double, 6> s{};
  for (size_t k = 0; k < wrist.size(); ++k) {
    const std::array<double, 6> q{wrist[k].x,   wrist[k].y,     wrist[k].z,
                                  views[k].yaw, views[k].pitch, roll_deg[k]};
    for (int i = 0; i < 6; ++i) {
      if (k == 0) {
        s[i] = q[i];
        continue;
      }
      const double target = i >= 3 ? s[i] + Wrap180(q[i] - s[i]) : q[i];
      s[i] = (1 - rho) * target + rho * s[i];
    }
    out[k].wrist_m = {s[0], s[1], s[2]};
    out[k].yaw_deg = Wrap180(s[3]);
    out[k].pitch_deg = Wrap180(s[4]);
    out[k].roll_deg = Wrap180(s[5]);
  }
  return out;
}

}  // namespace sleight
