#include "track/refine.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "render/cv_image.h"
#include "render/landmarks.h"
#include "render/renderer.h"
#include "track/tracker.h"
#include "util/error.h"
#include "util/optimize.h"
#include "util/parallel.h"

namespace sleight {
namespace {

// The refined parameters, as changes from the tracked pose.
enum RefineParam {
  kDx,
  kDy,        // the wrist in the image plane, metres at its depth
  kLogDepth,  // the whole hand along the wrist's ray: depth * exp(.)
  kDRoll,
  kDYaw,
  kDPitch,
  kDIndex,
  kDMiddle,
  kDRing,
  kDPinky,  // each finger's flexion, degrees
  kDThumb,
  kDSpread,    // the fingers' abduction away from the middle finger, degrees
  kDThumbAbd,  // the thumb's abduction at its base, degrees
  // The index, ring and little fingers' own abductions beyond the spread,
  // degrees: a real hand holds one finger nearer its neighbour than the
  // spread allows, and a finger that cannot follow the outline sideways
  // bends to shorten its error (README, "eval video").
  kDIndexAbd,
  kDRingAbd,
  kDPinkyAbd,
  kNumRefineParams
};
constexpr int kNumWristParams = kDPitch + 1;
// The prior is the mean over the first two stages' parameters: the third
// stage's own abductions add to the sum without weakening the rest.
constexpr int kNumPriorParams = kDIndexAbd;

// What one unit of each parameter is worth to the prior.
constexpr double kPriorUnit[kNumRefineParams] = {0.02, 0.02, 0.2, 30, 30, 30, 30, 30,
                                                 30,   30,   30,  15, 20, 15, 15, 15};

HandPose ApplyChange(const HandPose& start, const std::vector<double>& v) {
  HandPose pose = start;
  const double depth = std::exp(v[kLogDepth]);
  pose.translation_m = (start.translation_m + glm::dvec3(v[kDx], v[kDy], 0)) * depth;
  pose.roll_deg += v[kDRoll];
  pose.yaw_deg += v[kDYaw];
  pose.pitch_deg += v[kDPitch];
  const Finger fingers[4] = {Finger::kIndex, Finger::kMiddle, Finger::kRing,
                             Finger::kPinky};
  for (int f = 0; f < 4; ++f) {
    const double d = v[kDIndex + f];
    pose.mcp_flex(fingers[f]) += d;
    pose.pip_flex(fingers[f]) += d;
    pose.dip_flex(fingers[f]) += 0.67 * d;  // the distal joint follows the middle one
  }
  pose.thumb_cmc_flex() += 0.5 * v[kDThumb];
  pose.thumb_mcp_flex() += v[kDThumb];
  pose.thumb_ip_flex() += v[kDThumb];
  pose.mcp_abd(Finger::kIndex) += v[kDSpread];
  pose.mcp_abd(Finger::kRing) += v[kDSpread];
  pose.mcp_abd(Finger::kPinky) += 1.5 * v[kDSpread];
  pose.thumb_cmc_abd() += v[kDThumbAbd];
  pose.mcp_abd(Finger::kIndex) += v[kDIndexAbd];
  pose.mcp_abd(Finger::kRing) += v[kDRingAbd];
  pose.mcp_abd(Finger::kPinky) += v[kDPinkyAbd];
  pose.Clamp();
  return pose;
}

double Prior(const std::vector<double>& v) {
  double sum = 0;
  for (int i = 0; i < kNumRefineParams; ++i)
    sum += (v[i] / kPriorUnit[i]) * (v[i] / kPriorUnit[i]);
  return sum / double(kNumPriorParams);
}

// 1 - IoU plus the disagreeing pixels' mean distance to the other
// silhouette in radii of the target (smooth where IoU is piecewise
// constant), as the fitter's cost.
class CropCost {
 public:
  CropCost(Renderer& renderer, const HandShape& shape, const RegionSilhouette& target,
           const Intrinsics& frame, double edge_weight)
      : renderer_(renderer), edge_weight_(edge_weight) {
    target_ = View(target.mask) >= 128;
    cv::distanceTransform(target_ == 0, distance_to_target_, cv::DIST_L2, 3);
    target_area_ = cv::countNonZero(target_);
    radius_ = std::sqrt(std::max(1L, target_area_) / M_PI);
    Intrinsics& k = request_.camera.intrinsics;
    k.width = target.mask.width;
    k.height = target.mask.height;
    k.fx = frame.fx * target.scale;
    k.fy = frame.fy * target.scale;
    k.cx = (frame.cx - target.x0) * target.scale;
    k.cy = (frame.cy - target.y0) * target.scale;
    request_.camera.cam_from_world =
        glm::dmat4(1.0);  // tracked poses are in the camera's frame
    request_.shape = shape;
    request_.outputs = kOutputMask;
  }

  double operator()(const HandPose& pose, double* iou_out = nullptr) {
    ++evaluations_;
    request_.pose = pose;
    renderer_.Render(request_, &result_);
    const cv::Mat rendered = View(result_.mask);
    long both = 0, either = 0, rendered_area = 0;
    double outside_sum = 0;
    for (int y = 0; y < target_.rows; ++y) {
      const uint8_t* r = rendered.ptr(y);
      const uint8_t* t = target_.ptr(y);
      const float* d = distance_to_target_.ptr<float>(y);
      for (int x = 0; x < target_.cols; ++x) {
        both += r[x] && t[x];
        either += r[x] || t[x];
        rendered_area += r[x] != 0;
        if (r[x] && !t[x]) outside_sum += d[x];
      }
    }
    const double iou = either ? double(both) / either : 0.0;
    if (iou_out) *iou_out = iou;
    double missed_sum = 0;
    if (both < target_area_ && rendered_area > 0) {
      cv::distanceTransform(rendered == 0, distance_to_rendered_, cv::DIST_L2, 3);
      for (int y = 0; y < target_.rows; ++y) {
        const uint8_t* r = rendered.ptr(y);
        const uint8_t* t = target_.ptr(y);
        const float* d = distance_to_rendered_.ptr<float>(y);
        for (int x = 0; x < target_.cols; ++x)
          if (t[x] && !r[x]) missed_sum += d[x];
      }
    } else if (rendered_area == 0) {
      missed_sum = double(target_area_) *
                   radius_;  // nothing in view: as bad as a radius everywhere
    }
    const double edge = (outside_sum + missed_sum) / (std::max(1L, either) * radius_);
    return 1 - iou + edge_weight_ * edge;
  }

  int evaluations() const { return evaluations_; }

 private:
  Renderer& renderer_;
  double edge_weight_;
  cv::Mat target_, distance_to_target_, distance_to_rendered_;
  long target_area_ = 0;
  double radius_ = 1;
  RenderRequest request_;
  RenderResult result_;
  int evaluations_ = 0;
};

}  // namespace

RegionSilhouette MakeRegionSilhouette(const Image8& work_mask, int work_x, int work_y,
                                      double work_scale, int side, double margin,
                                      const Image8* work_grey) {
  SLEIGHT_ASSERT(
      work_mask.channels == 1 && !work_mask.empty() && work_scale > 0 && side > 0,
      "MakeRegionSilhouette needs a mask, a scale and a side");
  const int pad = int(std::ceil(margin * std::max(work_mask.width, work_mask.height)));
  cv::Mat padded;
  cv::copyMakeBorder(View(work_mask), padded, pad, pad, pad, pad, cv::BORDER_CONSTANT, 0);
  const double reduce = std::min(1.0, double(side) / std::max(padded.cols, padded.rows));
  cv::Mat small = padded;
  if (reduce < 1) {
    const int w = std::max(4, int(std::lround(padded.cols * reduce)));
    const int h = std::max(4, int(std::lround(padded.rows * reduce)));
    cv::resize(padded, small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  }
  RegionSilhouette s;
  s.mask = ToImage(small >= 128);
  if (work_grey && !work_grey->empty()) {
    SLEIGHT_ASSERT(work_grey->channels == 1 && work_grey->width == work_mask.width &&
                       work_grey->height == work_mask.height,
                   "MakeRegionSilhouette needs a grey box of the mask's size");
    cv::Mat grey;
    cv::copyMakeBorder(View(*work_grey), grey, pad, pad, pad, pad, cv::BORDER_REPLICATE);
    if (reduce < 1) cv::resize(grey, grey, small.size(), 0, 0, cv::INTER_AREA);
    s.grey = ToImage(grey);
  }
  // Reduced pixels per work pixel, the same both ways up to rounding.
  const double to_small = double(small.cols) / padded.cols;
  s.scale = work_scale * to_small;
  s.x0 = (work_x - pad) / work_scale;
  s.y0 = (work_y - pad) / work_scale;
  return s;
}

void RefineOptions::Check() const {
  if (side < 16 || side > 1024)
    throw OptionError("side", "must be between 16 and 1024 pixels");
  if (!(std::abs(side_margin) <= 10))
    throw OptionError("side_margin", "must be between -10 and 10");
  if (!(shading_weight >= 0 && shading_weight <= 100))
    throw OptionError("shading_weight", "must be between 0 and 100");
  if (side_window < 1 || side_window > 301)
    throw OptionError("side_window", "must be between 1 and 301 frames");
  if (keypoint_window < 1 || keypoint_window > 301 || keypoint_window % 2 == 0)
    throw OptionError("keypoint_window", "must be an odd number of frames from 1 to 301");
  if (alternates < 0 || alternates > 100)
    throw OptionError("alternates", "must be between 0 and 100");
  if (neighbour_passes < 0 || neighbour_passes > 1000)
    throw OptionError("neighbour_passes", "must be between 0 and 1000");
  if (wrist_evaluations < 0 || wrist_evaluations > 100000)
    throw OptionError("wrist_evaluations", "must be between 0 and 100000");
  if (full_evaluations < 0 || full_evaluations > 100000)
    throw OptionError("full_evaluations", "must be between 0 and 100000");
  if (finger_evaluations < 0 || finger_evaluations > 100000)
    throw OptionError("finger_evaluations", "must be between 0 and 100000");
  if (!(edge_weight >= 0 && edge_weight <= 100))
    throw OptionError("edge_weight", "must be between 0 and 100");
  if (!(prior_weight >= 0 && prior_weight <= 100))
    throw OptionError("prior_weight", "must be between 0 and 100");
  if (!(max_turn_deg >= 0 && max_turn_deg <= 180))
    throw OptionError("max_turn_deg", "must be between 0 and 180");
  if (!(max_flex_deg >= 0 && max_flex_deg <= 180))
    throw OptionError("max_flex_deg", "must be between 0 and 180");
  if (threads < 0 || threads > 256)
    throw OptionError("threads", "must be between 0 and 256");
}

std::string RefineSummary::OneLine() const {
  char line[200];
  std::snprintf(
      line, sizeof line,
      "%d frames refined, silhouette IoU %.3f -> %.3f (means), %ld evaluations, %.1f s",
      frames, mean_iou_before, mean_iou_after, evaluations, seconds);
  return line;
}

PoseRefiner::PoseRefiner(const HandRig& rig, const HandShape& shape,
                         const RefineOptions& options)
    : rig_(rig),
      shape_(shape),
      options_(options),
      renderer_(std::make_unique<Renderer>(rig)) {
  options_.Check();
}

PoseRefiner::~PoseRefiner() = default;

namespace {

// Nelder-Mead over the parameters `free` of `x` (the others held), within
// their bounds, at most `budget` evaluations of `objective`.
void MinimizeOver(const std::vector<int>& free, int budget,
                  const std::vector<double>& lower, const std::vector<double>& upper,
                  const std::vector<double>& step,
                  const std::function<double(const std::vector<double>&)>& objective,
                  std::vector<double>* x) {
  if (budget <= 0) return;
  MinimizeOptions minimize;
  minimize.algorithm = Optimizer::kNelderMead;
  std::vector<double> sub;
  for (int i : free) {
    sub.push_back((*x)[i]);
    minimize.lower.push_back(lower[i]);
    minimize.upper.push_back(upper[i]);
    minimize.initial_step.push_back(step[i]);
  }
  minimize.max_evaluations = budget;
  minimize.relative_tolerance = 1e-4;
  minimize.cost_tolerance = 0;  // IoU is flat over whole steps of the simplex
  std::vector<double> full = *x;
  Minimize(
      [&](const std::vector<double>& v) {
        for (size_t k = 0; k < free.size(); ++k) full[free[k]] = v[k];
        return objective(full);
      },
      &sub, minimize);
  for (size_t k = 0; k < free.size(); ++k) (*x)[free[k]] = sub[k];
}

}  // namespace

HandPose PoseRefiner::Refine(const HandPose& start, const RegionSilhouette& target,
                             const Intrinsics& frame_camera, double* iou_before,
                             double* iou_after, int* evaluations, double* cost_after) {
  SLEIGHT_ASSERT(!target.empty(), "Refine needs a silhouette");
  CropCost cost(*renderer_, shape_, target, frame_camera, options_.edge_weight);
  std::vector<double> x(kNumRefineParams, 0.0), lower(kNumRefineParams),
      upper(kNumRefineParams), step(kNumRefineParams);
  const double depth = std::max(0.05, -start.translation_m.z);
  auto bound = [&](int i, double limit, double s) {
    lower[i] = -limit, upper[i] = limit, step[i] = s;
  };
  bound(kDx, 0.3 * depth, 0.01 * depth);
  bound(kDy, 0.3 * depth, 0.01 * depth);
  bound(kLogDepth, 0.4, 0.06);
  for (int i = kDRoll; i <= kDPitch; ++i) bound(i, options_.max_turn_deg, 8);
  for (int i = kDIndex; i <= kDThumb; ++i) bound(i, options_.max_flex_deg, 15);
  bound(kDSpread, 20, 5);
  bound(kDThumbAbd, 40, 10);
  for (int i = kDIndexAbd; i <= kDPinkyAbd; ++i) bound(i, 15, 5);

  auto objective = [&](const std::vector<double>& v) {
    return cost(ApplyChange(start, v)) + options_.prior_weight * Prior(v);
  };
  if (iou_before) cost(ApplyChange(start, x), iou_before);
  // Stage one moves the wrist alone: a misplaced hand makes every finger's
  // change look wrong. Stage two moves everything but the fingers' own
  // abductions; stage three the fingers alone, each also sideways on its
  // own (in stage two, a simplex of every parameter settles worse).
  auto run = [&](const std::vector<int>& free, int budget) {
    MinimizeOver(free, budget, lower, upper, step, objective, &x);
  };
  auto first = [](int count) {
    std::vector<int> free(count);
    for (int i = 0; i < count; ++i) free[i] = i;
    return free;
  };
  run(first(kNumWristParams), options_.wrist_evaluations);
  run(first(kDIndexAbd), options_.full_evaluations);
  run({kDIndex, kDMiddle, kDRing, kDPinky, kDIndexAbd, kDRingAbd, kDPinkyAbd},
      options_.finger_evaluations);
  const HandPose refined = ApplyChange(start, x);
  if (iou_after || cost_after) {
    const double final_cost = cost(refined, iou_after);
    if (cost_after) *cost_after = final_cost;
  }
  if (evaluations) *evaluations = cost.evaluations();
  return refined;
}

double PoseRefiner::Shading(const HandPose& pose, const RegionSilhouette& target,
                            const Intrinsics& frame) {
  if (target.grey.empty()) return 0;
  RenderRequest request;
  Intrinsics& k = request.camera.intrinsics;
  k.width = target.mask.width;
  k.height = target.mask.height;
  k.fx = frame.fx * target.scale;
  k.fy = frame.fy * target.scale;
  k.cx = (frame.cx - target.x0) * target.scale;
  k.cy = (frame.cy - target.y0) * target.scale;
  request.camera.cam_from_world = glm::dmat4(1.0);
  request.pose = pose;
  request.shape = shape_;
  request.appearance = options_.appearance;
  request.outputs = kOutputMask | kOutputGrey;
  const RenderResult r = renderer_->Render(request);
  double n = 0, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int y = 0; y < k.height; ++y)
    for (int x = 0; x < k.width; ++x) {
      if (!r.mask.at(x, y) || !target.mask.at(x, y)) continue;
      const double a = r.grey.at(x, y), b = target.grey.at(x, y);
      n += 1, sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
    }
  if (n < 16) return 0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return va > 0 && vb > 0 ? (sab - sa * sb / n) / std::sqrt(va * vb) : 0;
}

namespace {

// The region the frame's pose was solved from: the candidate whose circle
// it carries, if its silhouette was kept.
const RegionCandidate* ChosenCandidate(const FrameObservation& o,
                                       const TrackFrame& frame) {
  for (const RegionCandidate& c : o.candidates)
    if (c.circle.cx == frame.circle.cx && c.circle.cy == frame.circle.cy &&
        c.circle.radius == frame.circle.radius)
      return c.silhouette.empty() ? nullptr : &c;
  return nullptr;
}

const RegionSilhouette* ChosenSilhouette(const FrameObservation& o,
                                         const TrackFrame& frame) {
  const RegionCandidate* c = ChosenCandidate(o, frame);
  return c ? &c->silhouette : nullptr;
}

// The frame's starts: its tracked pose, then the tracked pose with the
// fingers of each of its region's first `alternates` alternates
// (RefineOptions::alternates).
std::vector<HandPose> Starts(const FrameObservation& o, const TrackFrame& frame,
                             int alternates) {
  std::vector<HandPose> starts{frame.pose};
  const RegionCandidate* c = ChosenCandidate(o, frame);
  if (!c) return starts;
  const size_t count = std::min(c->alternates.size(), size_t(std::max(0, alternates)));
  for (size_t a = 0; a < count; ++a) {
    HandPose start = frame.pose;
    start.angles_deg = c->alternates[a].angles_deg;
    starts.push_back(start);
  }
  return starts;
}

// One frame refined from its tracked pose (and its alternates) and, for
// the side decision, from the turned ones too.
struct BothSides {
  HandPose kept, turned;
  double kept_cost = 0, turned_cost = 0;
  double kept_iou = 0, turned_iou = 0;
  double kept_shading = 0, turned_shading = 0;  // PoseRefiner::Shading
  bool compared = false;
  // Positive where the tracked side fits better: the silhouette cost's
  // difference and the shading cue's, weighted.
  double Evidence(double shading_weight) const {
    return turned_cost - kept_cost + shading_weight * (kept_shading - turned_shading);
  }
};

// One side's refinement from every start, keeping the lowest silhouette
// cost; `turn` turns each start first.
void RefineOneSide(PoseRefiner& refiner, const std::vector<HandPose>& starts, bool turn,
                   const RegionSilhouette& target, const Intrinsics& frame_camera,
                   double* iou_before, HandPose* best, double* best_cost,
                   double* best_iou, int* evaluations) {
  for (size_t s = 0; s < starts.size(); ++s) {
    double iou = 0, cost = 0;
    int used = 0;
    const HandPose pose =
        refiner.Refine(turn ? TurnedPose(starts[s]) : starts[s], target, frame_camera,
                       s == 0 ? iou_before : nullptr, &iou, &used, &cost);
    *evaluations += used;
    if (s == 0 || cost < *best_cost) *best = pose, *best_cost = cost, *best_iou = iou;
  }
}

// `starts`: the tracked pose first, then any alternates (Starts).
BothSides RefineBothSides(PoseRefiner& refiner, const std::vector<HandPose>& starts,
                          const RegionSilhouette& target, const Intrinsics& frame_camera,
                          bool decide_side, double* iou_before, int* evaluations) {
  BothSides b;
  int used = 0;
  RefineOneSide(refiner, starts, false, target, frame_camera, iou_before, &b.kept,
                &b.kept_cost, &b.kept_iou, &used);
  if (decide_side) {
    RefineOneSide(refiner, starts, true, target, frame_camera, nullptr, &b.turned,
                  &b.turned_cost, &b.turned_iou, &used);
    b.compared = true;
    if (!target.grey.empty()) {
      b.kept_shading = refiner.Shading(b.kept, target, frame_camera);
      b.turned_shading = refiner.Shading(b.turned, target, frame_camera);
    }
  }
  if (evaluations) *evaluations = used;
  return b;
}

// Sets the frame's pose, and its keypoints and side from it.
void SetPose(const HandRig& rig, const HandShape& shape, const HandPose& pose,
             const Intrinsics& frame_camera, TrackFrame* frame) {
  frame->pose = pose;
  frame->landmarks = ComputeLandmarks(rig, shape, pose, frame_camera);
  frame->palm = PalmFacesCamera(frame->landmarks.image_px, rig.side);
}

// Sets the frame's pose to one side's, its keypoints and side.
void ApplySide(const HandRig& rig, const HandShape& shape, const BothSides& b,
               bool turned, const Intrinsics& frame_camera, TrackFrame* frame,
               double* iou_after) {
  SetPose(rig, shape, turned ? b.turned : b.kept, frame_camera, frame);
  frame->side_evidence = b.compared ? b.turned_cost - b.kept_cost : 0;
  frame->shading_evidence = b.compared ? b.kept_shading - b.turned_shading : 0;
  if (iou_after) *iou_after = turned ? b.turned_iou : b.kept_iou;
}

}  // namespace

HandPose TurnedPose(const HandPose& pose) {
  HandPose turned = pose;
  turned.yaw_deg =
      std::fmod(pose.yaw_deg + 360.0, 360.0) - 180.0;  // yaw + 180, within [-180, 180)
  return turned;
}

bool RefineFrame(PoseRefiner& refiner, const FrameObservation& observation,
                 const Intrinsics& frame_camera, TrackFrame* frame, double* iou_before,
                 double* iou_after, int* evaluations, const HandPose* previous) {
  const RegionSilhouette* target =
      frame->found ? ChosenSilhouette(observation, *frame) : nullptr;
  if (!target) return false;
  const RefineOptions& o = refiner.options();
  const BothSides b = RefineBothSides(
      refiner, Starts(observation, *frame, o.alternates), *target, frame_camera,
      o.decide_side && o.side_window == 1, iou_before, evaluations);
  const double margin = b.Evidence(o.shading_weight);
  const bool turned = b.compared && -margin > o.side_margin;
  ApplySide(refiner.rig(), refiner.shape(), b, turned, frame_camera, frame, iou_after);
  if (!previous || o.neighbour_passes == 0) return true;
  double iou = 0, cost = 0;
  int more = 0;
  const HandPose pose =
      refiner.Refine(*previous, *target, frame_camera, nullptr, &iou, &more, &cost);
  if (evaluations) *evaluations += more;
  if (cost >= (turned ? b.turned_cost : b.kept_cost)) return true;
  SetPose(refiner.rig(), refiner.shape(), pose, frame_camera, frame);
  if (iou_after) *iou_after = iou;
  return true;
}

namespace {

// What RefineTrack keeps per refined frame.
struct RefinedFrames {
  std::vector<size_t> todo;                 // the track's frames refined
  std::vector<double> before, after, cost;  // IoUs and the kept pose's silhouette cost
  std::vector<int> evaluations;
  // Per sweep direction (forward, backward) and frame, the pose the last
  // pass's sweep refined that frame from: the same start again gives the
  // same pose, which the frame has already been offered (below).
  std::vector<std::optional<HandPose>> swept_from[2];
  // The progress callback, its calls one at a time.
  const RefineProgress* progress = nullptr;
  long total = 0;
  std::atomic<long> done{0};
  std::mutex mutex;
  void Tick() {
    if (!progress || !*progress) return;
    const long now = ++done;
    std::lock_guard<std::mutex> lock(mutex);
    (*progress)(now, total);
  }
};

// Runs `work(refiner, i)` for every i of `count`, one refiner (and OpenGL
// context) per worker, each taking the next i in turn.
void ForEachFrame(const HandRig& rig, const HandShape& shape,
                  const RefineOptions& options, size_t count,
                  const std::function<void(PoseRefiner&, size_t)>& work) {
  const int threads = ThreadCount(options.threads);
  std::atomic<size_t> next{0};
  ParallelFor(size_t(std::min<size_t>(threads, std::max<size_t>(1, count))), threads,
              [&](size_t) {
                PoseRefiner refiner(rig, shape, options);
                for (size_t i; (i = next++) < count;) work(refiner, i);
              });
}

// Each frame refined from its tracked pose (and turned), and its side
// from the cost differences of the refined frames within half the window.
void RefineBothSidesOfEach(const HandRig& rig, const HandShape& shape,
                           const std::vector<FrameObservation>& observations,
                           const RefineOptions& options, const Intrinsics& camera,
                           Track* track, RefinedFrames* r) {
  const std::vector<size_t>& todo = r->todo;
  std::vector<BothSides> sides(todo.size());
  ForEachFrame(rig, shape, options, todo.size(), [&](PoseRefiner& refiner, size_t i) {
    const TrackFrame& frame = track->frames[todo[i]];
    sides[i] =
        RefineBothSides(refiner, Starts(observations[todo[i]], frame, options.alternates),
                        *ChosenSilhouette(observations[todo[i]], frame), camera,
                        options.decide_side, &r->before[i], &r->evaluations[i]);
    r->Tick();
  });
  const long half = options.side_window / 2;
  for (size_t i = 0; i < todo.size(); ++i) {
    double sum = 0;
    int count = 0;
    for (size_t j = 0; j < todo.size(); ++j)
      if (std::abs(long(todo[j]) - long(todo[i])) <= half)
        sum += sides[j].Evidence(options.shading_weight), ++count;
    const double margin = count ? sum / count : 0;
    const bool turned = options.decide_side && -margin > options.side_margin;
    ApplySide(rig, shape, sides[i], turned, camera, &track->frames[todo[i]],
              &r->after[i]);
    r->cost[i] = turned ? sides[i].turned_cost : sides[i].kept_cost;
  }
}

// One sweep along the frames, forward (`step` 1) or backward (-1): each
// frame refined from the pose the sweep left on the frame before it, and
// kept where its silhouette cost is lower, so a good pose travels as far
// as it fits. `pose`, `cost` and `iou` start as every frame's own and end
// as the sweep's; `evaluations` adds up. A frame whose start is the one in
// `swept_from` (an earlier pass's) is not refined again: that refinement's
// pose was offered to the frame then, and the frame's cost has only fallen
// since, so the pass's result is the same without it.
void Sweep(PoseRefiner& refiner, const std::vector<FrameObservation>& observations,
           const Track& track, const std::vector<size_t>& todo, const Intrinsics& camera,
           int step, std::vector<HandPose>* pose, std::vector<double>* cost,
           std::vector<double>* iou, std::vector<int>* evaluations,
           std::vector<std::optional<HandPose>>* swept_from,
           const std::function<void()>& tick) {
  const long n = long(todo.size());
  tick();  // the first frame has no frame before it
  for (long i = step > 0 ? 1 : n - 2; i >= 0 && i < n; i += step) {
    tick();
    const long j = i - step;
    if (std::abs(long(todo[j]) - long(todo[i])) != 1) continue;
    if ((*swept_from)[i] == (*pose)[j]) continue;
    (*swept_from)[i] = (*pose)[j];
    const RegionSilhouette& target =
        *ChosenSilhouette(observations[todo[i]], track.frames[todo[i]]);
    double fitted_iou = 0, fitted_cost = 0;
    int used = 0;
    const HandPose fitted = refiner.Refine((*pose)[j], target, camera, nullptr,
                                           &fitted_iou, &used, &fitted_cost);
    (*evaluations)[i] += used;
    if (fitted_cost < (*cost)[i])
      (*pose)[i] = fitted, (*cost)[i] = fitted_cost, (*iou)[i] = fitted_iou;
  }
}

// One pass of RefineOptions::neighbour_passes: a forward and a backward
// sweep from the same poses, side by side on two threads, then each
// frame's lowest silhouette cost of its own pose and the two sweeps'.
// The same for any number of threads.
void RefineFromNeighbours(const HandRig& rig, const HandShape& shape,
                          const std::vector<FrameObservation>& observations,
                          const RefineOptions& options, const Intrinsics& camera,
                          Track* track, RefinedFrames* r) {
  const std::vector<size_t>& todo = r->todo;
  const size_t n = todo.size();
  if (n < 2) {
    for (size_t i = 0; i < 2 * n; ++i) r->Tick();
    return;
  }
  std::vector<HandPose> own(n);
  for (size_t i = 0; i < n; ++i) own[i] = track->frames[todo[i]].pose;
  std::vector<HandPose> pose[2] = {own, own};
  std::vector<double> cost[2] = {r->cost, r->cost}, iou[2] = {r->after, r->after};
  std::vector<int> evaluations[2] = {std::vector<int>(n, 0), std::vector<int>(n, 0)};
  ParallelFor(2, std::min(2, ThreadCount(options.threads)), [&](size_t d) {
    PoseRefiner refiner(rig, shape, options);
    Sweep(refiner, observations, *track, todo, camera, d == 0 ? 1 : -1, &pose[d],
          &cost[d], &iou[d], &evaluations[d], &r->swept_from[d], [r] { r->Tick(); });
  });
  for (size_t i = 0; i < n; ++i) {
    r->evaluations[i] += evaluations[0][i] + evaluations[1][i];
    const int d = cost[1][i] < cost[0][i] ? 1 : 0;
    if (!(cost[d][i] < r->cost[i])) continue;
    r->cost[i] = cost[d][i], r->after[i] = iou[d][i];
    SetPose(rig, shape, pose[d][i], camera, &track->frames[todo[i]]);
  }
}

// The median of `values` (the mean of the middle two for an even count).
double Median(std::vector<double> values) {
  const size_t n = values.size(), mid = n / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (n % 2 == 1) return values[mid];
  return 0.5 * (values[mid] + *std::max_element(values.begin(), values.begin() + mid));
}

// Per coordinate, the median of the keypoints of `frames`.
HandLandmarks MedianKeypoints(const std::vector<const HandLandmarks*>& frames) {
  HandLandmarks median;
  std::vector<double> values(frames.size());
  auto of = [&](auto coordinate) {
    for (size_t k = 0; k < frames.size(); ++k) values[k] = coordinate(*frames[k]);
    return Median(values);
  };
  for (int l = 0; l < kNumLandmarks; ++l) {
    for (int c = 0; c < 2; ++c)
      median.image_px[l][c] =
          of([&](const HandLandmarks& h) { return h.image_px[l][c]; });
    for (int c = 0; c < 3; ++c)
      median.camera_m[l][c] =
          of([&](const HandLandmarks& h) { return h.camera_m[l][c]; });
  }
  return median;
}

}  // namespace

void SmoothKeypoints(int window, Track* track) {
  const long n = long(track->frames.size()), half = window / 2;
  if (half <= 0) return;
  std::vector<HandLandmarks> refined(n);
  for (long i = 0; i < n; ++i) refined[i] = track->frames[i].landmarks;
  for (long i = 0; i < n; ++i) {
    if (!track->frames[i].found) continue;
    std::vector<const HandLandmarks*> around{&refined[i]};
    for (long j = i - 1; j >= std::max(0L, i - half) && track->frames[j].found; --j)
      around.push_back(&refined[j]);
    for (long j = i + 1; j <= std::min(n - 1, i + half) && track->frames[j].found; ++j)
      around.push_back(&refined[j]);
    track->frames[i].landmarks = MedianKeypoints(around);
  }
}

RefineSummary RefineTrack(const HandRig& rig, const HandShape& shape,
                          const std::vector<FrameObservation>& observations,
                          const RefineOptions& options, Track* track,
                          const RefineProgress& progress) {
  options.Check();
  SLEIGHT_ASSERT(observations.size() == track->frames.size(),
                 "RefineTrack needs one observation per frame");
  const auto t0 = std::chrono::steady_clock::now();
  const Intrinsics camera =
      IntrinsicsFromFov(track->width, track->height, track->vertical_fov_deg);
  RefinedFrames r;
  for (size_t k = 0; k < track->frames.size(); ++k)
    if (track->frames[k].found && ChosenSilhouette(observations[k], track->frames[k]))
      r.todo.push_back(k);
  const size_t n = r.todo.size();
  r.before.assign(n, 0), r.after.assign(n, 0), r.cost.assign(n, 0);
  r.evaluations.assign(n, 0);
  for (auto& from : r.swept_from) from.assign(n, std::nullopt);
  r.progress = &progress;
  r.total = long(n) * (1 + 2 * options.neighbour_passes);
  RefineBothSidesOfEach(rig, shape, observations, options, camera, track, &r);
  for (int pass = 0; pass < options.neighbour_passes; ++pass)
    RefineFromNeighbours(rig, shape, observations, options, camera, track, &r);
  SmoothKeypoints(options.keypoint_window, track);
  RefineSummary summary;
  summary.frames = int(n);
  for (size_t i = 0; i < n; ++i) {
    summary.mean_iou_before += r.before[i] / n;
    summary.mean_iou_after += r.after[i] / n;
    summary.evaluations += r.evaluations[i];
  }
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace sleight
