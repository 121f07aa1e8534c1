#include "fit/hand_fitter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <random>

#include "models/collision.h"
#include "render/cv_image.h"
#include "render/renderer.h"
#include "util/error.h"

namespace sleight {
namespace {

// The fitted parameters, with the first simplex step (their scaling) and bounds.
struct Param {
  const char* name;
  double step, lo, hi;
};
enum : int {
  kTx,
  kTy,
  kRoll,
  kYaw,
  kPitch,
  kScale,
  kPalmWidth,
  kPalmLength,
  kThickness,
  kLength0,                    // five finger lengths, thumb first
  kAbduction0 = kLength0 + 5,  // index, middle, ring, pinky MCP abduction
  kThumbCmcFlexP = kAbduction0 + 4,
  kThumbCmcAbdP,
  kThumbMcpP,
  kThumbIpP,
  kMcpFlex0,  // index..pinky MCP flexion
  kNumParams = kMcpFlex0 + 4,
};

std::vector<Param> Params() {
  std::vector<Param> p(kNumParams);
  p[kTx] = {"tx", 0.01, -0.4, 0.4};
  p[kTy] = {"ty", 0.01, -0.4, 0.4};
  p[kRoll] = {"roll", 8, -180, 180};
  p[kYaw] = {"yaw", 10, -60, 60};
  p[kPitch] = {"pitch", 8, -40, 40};
  p[kScale] = {"scale", 0.06, 0.4, 2.5};
  p[kPalmWidth] = {"palm_width", 0.05, 0.75, 1.3};
  p[kPalmLength] = {"palm_length", 0.05, 0.75, 1.3};
  p[kThickness] = {"thickness", 0.05, 0.8, 1.25};
  for (int f = 0; f < kNumFingers; ++f)
    p[kLength0 + f] = {"finger_length", 0.05, 0.75, 1.3};
  for (int f = 0; f < 4; ++f) {
    const DofLimit& l = DofLimits(FingerDof(Finger(f + 1), 1));
    p[kAbduction0 + f] = {"mcp_abd", 5, l.min_deg, l.max_deg};
    p[kMcpFlex0 + f] = {"mcp_flex", 5, -20, 45};
  }
  p[kThumbCmcFlexP] = {"thumb_cmc_flex", 6, DofLimits(kThumbCmcFlex).min_deg, 40};
  p[kThumbCmcAbdP] = {"thumb_cmc_abd", 6, DofLimits(kThumbCmcAbd).min_deg, 50};
  p[kThumbMcpP] = {"thumb_mcp_flex", 6, DofLimits(kThumbMcpFlex).min_deg, 40};
  p[kThumbIpP] = {"thumb_ip_flex", 6, DofLimits(kThumbIpFlex).min_deg, 40};
  return p;
}

std::vector<double> ToParams(const HandPose& pose, const HandShape& shape) {
  std::vector<double> x(kNumParams);
  x[kTx] = pose.translation_m.x;
  x[kTy] = pose.translation_m.y;
  x[kRoll] = pose.roll_deg;
  x[kYaw] = pose.yaw_deg;
  x[kPitch] = pose.pitch_deg;
  x[kScale] = shape.scale;
  x[kPalmWidth] = shape.palm_width;
  x[kPalmLength] = shape.palm_length;
  x[kThickness] = shape.thickness;
  for (int f = 0; f < kNumFingers; ++f) x[kLength0 + f] = shape.finger_length[f];
  HandPose p = pose;
  for (int f = 0; f < 4; ++f) {
    x[kAbduction0 + f] = p.mcp_abd(Finger(f + 1));
    x[kMcpFlex0 + f] = p.mcp_flex(Finger(f + 1));
  }
  x[kThumbCmcFlexP] = pose.angle(kThumbCmcFlex);
  x[kThumbCmcAbdP] = pose.angle(kThumbCmcAbd);
  x[kThumbMcpP] = pose.angle(kThumbMcpFlex);
  x[kThumbIpP] = pose.angle(kThumbIpFlex);
  return x;
}

void FromParams(const std::vector<double>& x, HandPose* pose, HandShape* shape) {
  pose->translation_m = {x[kTx], x[kTy], 0.0};
  pose->roll_deg = x[kRoll];
  pose->yaw_deg = x[kYaw];
  pose->pitch_deg = x[kPitch];
  shape->scale = x[kScale];
  shape->palm_width = x[kPalmWidth];
  shape->palm_length = x[kPalmLength];
  shape->thickness = x[kThickness];
  for (int f = 0; f < kNumFingers; ++f) shape->finger_length[f] = x[kLength0 + f];
  for (int f = 0; f < 4; ++f) {
    pose->mcp_abd(Finger(f + 1)) = x[kAbduction0 + f];
    pose->mcp_flex(Finger(f + 1)) = x[kMcpFlex0 + f];
  }
  pose->angle(kThumbCmcFlex) = x[kThumbCmcFlexP];
  pose->angle(kThumbCmcAbd) = x[kThumbCmcAbdP];
  pose->angle(kThumbMcpFlex) = x[kThumbMcpP];
  pose->angle(kThumbIpFlex) = x[kThumbIpP];
}

// The silhouette cost at one resolution: 1 - IoU, plus the mean distance of
// the disagreeing pixels to the other silhouette (zero where they agree),
// which is smooth where IoU is piecewise constant.
class SilhouetteCost {
 public:
  SilhouetteCost(Renderer& renderer, const Image8& target_full, int longer_side,
                 const PhotoCamera& camera, double edge_weight)
      : renderer_(renderer), edge_weight_(edge_weight) {
    const double s =
        double(longer_side) / std::max(target_full.width, target_full.height);
    const int w = std::max(8, int(std::lround(target_full.width * s)));
    const int h = std::max(8, int(std::lround(target_full.height * s)));
    cv::Mat small;
    cv::resize(View(target_full), small, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    target_ = small >= 128;
    cv::distanceTransform(target_ == 0, distance_to_target_, cv::DIST_L2, 3);
    target_area_ = cv::countNonZero(target_);
    SLEIGHT_ASSERT(target_area_ > 0, "empty target at the fitting resolution");
    target_box_ = cv::boundingRect(target_);
    radius_ = std::sqrt(target_area_ / M_PI);
    camera_ = camera.ForImage(w, h);
  }

  double operator()(const HandPose& pose, const HandShape& shape,
                    double* iou_out = nullptr) {
    ++evaluations_;
    request_.pose = pose;
    request_.shape = shape;
    request_.camera = camera_;
    request_.outputs = kOutputMask;
    renderer_.Render(request_, &result_);
    const cv::Mat rendered = View(result_.mask);
    // Pixels outside both silhouettes add nothing: only the box around
    // them is read, and the distance transform (the fit's costliest step
    // once silhouettes are rasterised on the CPU) runs on that box alone.
    // Its values there are the whole image's: a 3x3 chamfer path between two
    // pixels of a box stays in the box.
    const cv::Rect rendered_box = cv::boundingRect(rendered);
    const cv::Rect box = rendered_box.empty()
                             ? cv::Rect(0, 0, rendered.cols, rendered.rows)
                             : target_box_ | rendered_box;
    long both = 0, either = 0;
    double outside_sum = 0;
    for (int y = box.y; y < box.y + box.height; ++y) {
      const uint8_t* r = rendered.ptr(y);
      const uint8_t* t = target_.ptr(y);
      const float* d = distance_to_target_.ptr<float>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        both += r[x] && t[x];
        either += r[x] || t[x];
        if (r[x] && !t[x]) outside_sum += d[x];
      }
    }
    const double iou = either ? double(both) / either : 0.0;
    if (iou_out) *iou_out = iou;
    double missed_sum = 0;
    if (both < target_area_) {
      cv::distanceTransform(rendered(box) == 0, distance_to_rendered_, cv::DIST_L2, 3);
      for (int y = box.y; y < box.y + box.height; ++y) {
        const uint8_t* r = rendered.ptr(y);
        const uint8_t* t = target_.ptr(y);
        const float* d = distance_to_rendered_.ptr<float>(y - box.y) - box.x;
        for (int x = box.x; x < box.x + box.width; ++x)
          if (t[x] && !r[x]) missed_sum += d[x];
      }
    }
    return (1 - iou) +
           edge_weight_ * (outside_sum + missed_sum) / (target_area_ * radius_);
  }

  const Camera& camera() const { return camera_; }
  const cv::Mat& target() const { return target_; }
  int evaluations() const { return evaluations_; }
  Image8 LastMask() const { return result_.mask; }

 private:
  Renderer& renderer_;
  double edge_weight_;
  cv::Mat target_, distance_to_target_, distance_to_rendered_;
  cv::Rect target_box_;  // of the target's pixels
  long target_area_ = 0;
  double radius_ = 1;
  Camera camera_;
  RenderRequest request_;
  RenderResult result_;
  int evaluations_ = 0;
};

struct Moments {
  double cx, cy, area, angle_deg;  // angle of the major axis from the image's vertical
};

Moments MomentsOf(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  Moments out{m.m10 / m.m00, m.m01 / m.m00, m.m00, 0};
  out.angle_deg =
      0.5 * std::atan2(2 * m.mu11, m.mu20 - m.mu02) * 180 / M_PI;  // from the x axis
  out.angle_deg -= 90;                                             // from the vertical
  return out;
}

// A first placement from image moments: centroid, area and major axis.
void AlignByMoments(SilhouetteCost& cost, std::vector<double>* x) {
  const Moments target = MomentsOf(cost.target());
  const Camera& camera = cost.camera();
  const double depth = camera.weak_depth_m;
  for (int round = 0; round < 3; ++round) {
    HandPose pose;
    HandShape shape;
    FromParams(*x, &pose, &shape);
    cost(pose, shape);
    const cv::Mat rendered = View(cost.LastMask()) > 0;
    if (cv::countNonZero(rendered) == 0) {
      (*x)[kTx] = (*x)[kTy] = 0;  // lost out of view: recentre
      continue;
    }
    const Moments now = MomentsOf(rendered);
    if (round == 0) {
      (*x)[kScale] =
          std::clamp((*x)[kScale] * std::sqrt(target.area / now.area), 0.4, 2.5);
      double turn = target.angle_deg - now.angle_deg;
      while (turn > 90) turn -= 180;
      while (turn < -90) turn += 180;
      // Image angles run clockwise (v points down): a roll of +a turns the
      // hand counter-clockwise on screen.
      (*x)[kRoll] -= turn;
    }
    (*x)[kTx] += (target.cx - now.cx) * depth / camera.intrinsics.fx;
    (*x)[kTy] -= (target.cy - now.cy) * depth / camera.intrinsics.fy;
  }
}

}  // namespace

void PhotoCamera::Check() const {
  if (!(vertical_fov_deg > 1 && vertical_fov_deg < 170))
    throw OptionError("vertical_fov_deg", "must be between 1 and 170 degrees");
  if (!(distance_m > 0.05 && distance_m < 20))
    throw OptionError("distance_m", "must be between 0.05 and 20 metres");
}

Camera PhotoCamera::ForImage(int width, int height) const {
  ViewPlacement view;
  view.distance_m = distance_m;
  return MakeCamera(width, height, view, Projection::kPerspective, vertical_fov_deg);
}

void FitOptions::Check() const {
  if (resolutions.empty()) throw OptionError("resolutions", "give at least one");
  for (int r : resolutions)
    if (r < 16 || r > 1024) throw OptionError("resolutions", "must be 16..1024");
  if (!std::is_sorted(resolutions.begin(), resolutions.end()))
    throw OptionError("resolutions",
                      "must go coarse to fine (the restarts run at the last)");
  if (restarts < 0 || restarts > 50) throw OptionError("restarts", "must be 0..50");
  if (max_evaluations < 100 || max_evaluations > 10000000)
    throw OptionError("max_evaluations", "must be 100..10000000");
  if (!(edge_weight >= 0 && edge_weight <= 100))
    throw OptionError("edge_weight", "must be in [0, 100]");
  if (!(prior_weight >= 0 && prior_weight <= 100))
    throw OptionError("prior_weight", "must be in [0, 100]");
  camera.Check();
}

std::string FitSummary::OneLine() const {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "IoU %.3f -> %.3f (photo %.3f), cost %.4f -> %.4f, %d evaluations, %.1f s (%s)",
      initial_iou, final_iou, photo_iou, initial_cost, final_cost, evaluations, seconds,
      termination.c_str());
  return line;
}

Image8 DrawFitOverlay(const Image8& photo_rgb, const Image8& fitted_mask,
                      const Image8& photo_mask) {
  SLEIGHT_ASSERT(photo_rgb.channels == 3, "overlay needs an RGB photo");
  cv::Mat canvas(photo_rgb.height, photo_rgb.width, CV_8UC3);
  std::memcpy(canvas.data, photo_rgb.pixels.data(), photo_rgb.pixels.size());
  const int thickness = std::max(1, std::max(photo_rgb.width, photo_rgb.height) / 300);
  for (const auto& [mask, colour] : {std::pair{&photo_mask, cv::Scalar(255, 0, 255)},
                                     std::pair{&fitted_mask, cv::Scalar(0, 255, 0)}}) {
    std::vector<std::vector<cv::Point>> contours;
    cv::Mat binary = View(*mask) > 0;
    cv::findContours(binary, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    cv::drawContours(canvas, contours, -1, colour, thickness, cv::LINE_AA);
  }
  Image8 out(photo_rgb.width, photo_rgb.height, 3);
  std::memcpy(out.pixels.data(), canvas.data, out.pixels.size());
  return out;
}

namespace {

// OptionError unless the mask is one channel and holds a hand to fit.
void CheckTargetMask(const Image8& target_mask) {
  if (target_mask.empty() || target_mask.channels != 1)
    throw OptionError("fit: the target mask must be a non-empty one-channel image");
  long area = 0;
  for (uint8_t m : target_mask.pixels) area += m >= 128;
  if (area < 64)
    throw OptionError("fit: the photo's hand mask is empty or too small to fit");
}

// The fit's result at the photo's resolution: its camera, the fitted mask
// and its IoU with the photo's, and the time since `t0`.
void FinishFit(Renderer& renderer, const Image8& target_mask, const PhotoCamera& camera,
               std::chrono::steady_clock::time_point t0, FitResult* result) {
  result->camera = camera.ForImage(target_mask.width, target_mask.height);
  RenderRequest request;
  request.pose = result->pose;
  request.shape = result->shape;
  request.camera = result->camera;
  request.outputs = kOutputMask;
  result->fitted_mask = renderer.Render(request).mask;
  Image8 target = target_mask;
  for (uint8_t& m : target.pixels) m = m >= 128 ? 255 : 0;
  result->summary.photo_iou = MaskIoU(result->fitted_mask, target);
  result->summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What both fits share: the parameters, their bounds and first steps, the
// evaluations left and used, and the summary each stage adds a line to.
struct StagedSearch {
  std::vector<double> x, lower, upper, step;
  int budget = 0;
  int total_evaluations = 0;
  FitSummary* summary = nullptr;

  // Runs Nelder-Mead over the parameters in `free` (the others held), with
  // `full_cost` of the whole vector, for at most `evaluations` of the budget.
  void Run(const std::function<double(const std::vector<double>&)>& full_cost,
           const std::vector<int>& free, int evaluations, int stage,
           const MinimizeCallback& callback = nullptr) {
    std::vector<double> sub, lo, hi, st;
    for (int i : free) {
      sub.push_back(x[i]);
      lo.push_back(lower[i]);
      hi.push_back(upper[i]);
      st.push_back(step[i]);
    }
    std::vector<double> full = x;
    MinimizeOptions minimize;
    minimize.algorithm = Optimizer::kNelderMead;
    minimize.lower = lo;
    minimize.upper = hi;
    minimize.initial_step = st;
    minimize.max_evaluations = std::max(50, std::min(evaluations, budget));
    // No cost tolerance: IoU is flat over whole steps of the simplex, which
    // would stop the search early; the parameter tolerance and the budget do.
    minimize.relative_tolerance = 1e-4;
    minimize.cost_tolerance = 0;
    const MinimizeSummary s = Minimize(
        [&](const std::vector<double>& v) {
          for (size_t k = 0; k < free.size(); ++k) full[free[k]] = v[k];
          return full_cost(full);
        },
        &sub, minimize, callback);
    for (size_t k = 0; k < free.size(); ++k) x[free[k]] = sub[k];
    budget -= s.evaluations;
    total_evaluations += s.evaluations;
    summary->termination = s.termination;
    summary->stages.push_back("stage " + std::to_string(stage) + ": " + s.OneLine());
  }
};

// Every index of a parameter vector of `n`.
std::vector<int> AllParams(int n) {
  std::vector<int> everything(n);
  for (int i = 0; i < n; ++i) everything[i] = i;
  return everything;
}

// The full fit: the photo's silhouette cost plus a prior that pulls the
// configuration toward the start (per 30 degrees) and the shape toward the
// rig (per 30%); the wrist is free.
class HandSearch {
 public:
  HandSearch(const HandPose& start, const FitOptions& options,
             const FitProgress& progress, FitSummary* summary)
      : params_(Params()), options_(options), progress_(progress) {
    for (const Param& p : params_) {
      search_.lower.push_back(p.lo), search_.upper.push_back(p.hi);
      search_.step.push_back(p.step);
    }
    HandPose start_pose = start;
    start_pose.translation_m = glm::dvec3(0);
    start_pose.yaw_deg = start_pose.pitch_deg = start_pose.roll_deg = 0;
    search_.x = ToParams(start_pose, HandShape{});
    for (int i = 0; i < kNumParams; ++i)
      search_.x[i] = std::clamp(search_.x[i], search_.lower[i], search_.upper[i]);
    x0_ = search_.x;
    search_.budget = options.max_evaluations;
    search_.summary = summary;
  }

  std::vector<double>& x() { return search_.x; }
  int budget() const { return search_.budget; }
  int total_evaluations() const { return search_.total_evaluations; }

  double Prior(const std::vector<double>& v) const {
    double sum = 0;
    for (int i = kScale + 1; i < kNumParams; ++i) {
      const bool angle = i >= kAbduction0;
      const double d = (v[i] - (angle ? x0_[i] : 1.0)) / (angle ? 30.0 : 0.3);
      sum += d * d;
    }
    return options_.prior_weight * sum / (kNumParams - kScale - 1);
  }

  // The cost of the current parameters, and their IoU if `iou`.
  double Evaluate(SilhouetteCost& cost, double* iou) const {
    HandPose pose;
    HandShape shape;
    FromParams(search_.x, &pose, &shape);
    return cost(pose, shape, iou) + Prior(search_.x);
  }

  // One stage of Nelder-Mead over `free` at the cost's resolution, reporting
  // progress every 200 evaluations.
  void Run(SilhouetteCost& cost, const std::vector<int>& free, int evaluations,
           int stage) {
    double best = INFINITY;
    search_.Run(
        [&](const std::vector<double>& full) {
          HandPose pose;
          HandShape shape;
          FromParams(full, &pose, &shape);
          return cost(pose, shape) + Prior(full);
        },
        free, evaluations, stage,
        [&](int n, double c, const std::vector<double>&) {
          best = std::min(best, c);
          if (progress_ && n % 200 == 0)
            progress_(stage, search_.total_evaluations + n, best, 1 - best);
          return true;
        });
  }

  // Every parameter moved by a normal jitter of 0.3 first steps, within bounds.
  void Jitter(std::mt19937* rng) {
    for (int i = 0; i < kNumParams; ++i) {
      std::normal_distribution<double> jitter(0, 0.3 * params_[i].step);
      search_.x[i] =
          std::clamp(search_.x[i] + jitter(*rng), search_.lower[i], search_.upper[i]);
    }
  }

 private:
  const std::vector<Param> params_;
  const FitOptions& options_;
  const FitProgress& progress_;
  StagedSearch search_;
  std::vector<double> x0_;  // the start, the prior's centre
};

// The first placement at the coarsest resolution: moments, then the wrist
// placed from three yaws, the best kept. The silhouette hardly tells a hand
// turned one way about its long axis from one turned the other.
void PlaceFromThreeYaws(SilhouetteCost& cost, HandSearch* search, int* stage,
                        FitSummary* summary) {
  const std::vector<int> placement = {kTx, kTy, kRoll, kScale, kYaw, kPitch};
  std::vector<double>& x = search->x();
  AlignByMoments(cost, &x);
  summary->initial_cost = search->Evaluate(cost, &summary->initial_iou);
  const std::vector<double> aligned = x;
  std::vector<double> best_x = x;
  double best_cost = INFINITY;
  for (double yaw : {0.0, -25.0, 25.0}) {
    x = aligned;
    x[kYaw] = yaw;
    search->Run(cost, placement, search->budget() / 20, (*stage)++);
    const double c = search->Evaluate(cost, nullptr);
    if (c < best_cost) best_cost = c, best_x = x;
  }
  x = best_x;
}

// At the finest resolution: restarts from jittered copies of the best point,
// the best kept, and the final cost.
void RestartFromJitter(SilhouetteCost& cost, const FitOptions& options, std::mt19937* rng,
                       HandSearch* search, int* stage, FitSummary* summary) {
  const std::vector<int> everything = AllParams(kNumParams);
  std::vector<double>& x = search->x();
  std::vector<double> best_x = x;
  double best_cost = search->Evaluate(cost, nullptr);
  for (int r = 0; r < options.restarts && search->budget() > 100; ++r) {
    x = best_x;
    search->Jitter(rng);
    search->Run(cost, everything, search->budget() / (options.restarts - r + 1),
                (*stage)++);
    const double c = search->Evaluate(cost, nullptr);
    if (c < best_cost) best_cost = c, best_x = x;
  }
  x = best_x;
  summary->final_cost = search->Evaluate(cost, &summary->final_iou);
}

}  // namespace

FitResult FitHand(const HandRig& rig, const Image8& target_mask, const HandPose& start,
                  const FitOptions& options, const FitProgress& progress) {
  options.Check();
  CheckTargetMask(target_mask);
  const auto t0 = std::chrono::steady_clock::now();

  Renderer renderer(rig, RendererOptions{.cpu_silhouettes = options.cpu_silhouettes});
  FitResult result;
  FitSummary& summary = result.summary;
  HandSearch search(start, options, progress, &summary);
  std::mt19937 rng(options.seed);
  const std::vector<int> everything = AllParams(kNumParams);

  // Coarse to fine: placement first, then everything, restarts at the finest.
  int stage = 0;
  for (size_t level = 0; level < options.resolutions.size(); ++level) {
    SilhouetteCost cost(renderer, target_mask, options.resolutions[level], options.camera,
                        options.edge_weight);
    if (level == 0) PlaceFromThreeYaws(cost, &search, &stage, &summary);
    const bool finest = level + 1 == options.resolutions.size();
    search.Run(cost, everything,
               finest ? search.budget() / (2 + options.restarts) : search.budget() / 3,
               stage++);
    if (finest) RestartFromJitter(cost, options, &rng, &search, &stage, &summary);
  }
  summary.evaluations = search.total_evaluations();

  FromParams(search.x(), &result.pose, &result.shape);
  FinishFit(renderer, target_mask, options.camera, t0, &result);
  return result;
}

void ConfigurationFitOptions::Check() const {
  if (resolutions.empty()) throw OptionError("resolutions", "give at least one");
  for (int r : resolutions)
    if (r < 16 || r > 1024) throw OptionError("resolutions", "each must be 16..1024");
  if (max_evaluations < 100) throw OptionError("max_evaluations", "must be at least 100");
  if (!(edge_weight >= 0)) throw OptionError("edge_weight", "must be >= 0");
  if (!(prior_weight >= 0)) throw OptionError("prior_weight", "must be >= 0");
  if (!(collision_penalty >= 0)) throw OptionError("collision_penalty", "must be >= 0");
  camera.Check();
}

namespace {

// The configuration fit's parameters: the wrist (absolute), then changes
// to the start's angles.
enum : int {
  kCTx,
  kCTy,
  kCRoll,
  kCYaw,
  kCPitch,
  kCScale,
  kCMcp0,                 // index..pinky MCP flexion change
  kCPip0 = kCMcp0 + 4,    // index..pinky PIP flexion change (DIP follows at 0.7)
  kCAbd0 = kCPip0 + 4,    // index..pinky spread change
  kCThumb0 = kCAbd0 + 4,  // thumb CMC flex, CMC abd, MCP, IP changes
  kCNumParams = kCThumb0 + 4,
};
constexpr int kThumbDofs[4] = {kThumbCmcFlex, kThumbCmcAbd, kThumbMcpFlex, kThumbIpFlex};

HandPose ConfigurationPose(const HandPose& start, const std::vector<double>& x) {
  HandPose pose = start;
  pose.translation_m = {x[kCTx], x[kCTy], 0.0};
  pose.roll_deg = x[kCRoll];
  pose.yaw_deg = x[kCYaw];
  pose.pitch_deg = x[kCPitch];
  auto add = [&](int dof, double change) {
    const DofLimit& l = DofLimits(dof);
    pose.angles_deg[dof] =
        std::clamp(start.angles_deg[dof] + change, l.min_deg, l.max_deg);
  };
  for (int f = 0; f < 4; ++f) {
    const Finger finger = Finger(f + 1);
    add(FingerDof(finger, 0), x[kCMcp0 + f]);
    add(FingerDof(finger, 1), x[kCAbd0 + f]);
    add(FingerDof(finger, 2), x[kCPip0 + f]);
    add(FingerDof(finger, 3), 0.7 * x[kCPip0 + f]);
  }
  for (int k = 0; k < 4; ++k) add(kThumbDofs[k], x[kCThumb0 + k]);
  return pose;
}

// The configuration fit's start (the start's wrist turn, the shape's scale,
// no change to the angles), bounds and first steps.
StagedSearch ConfigurationStart(const HandShape& shape, const HandPose& start, int budget,
                                FitSummary* summary) {
  StagedSearch search;
  search.x.assign(kCNumParams, 0.0);
  search.lower.resize(kCNumParams);
  search.upper.resize(kCNumParams);
  search.step.resize(kCNumParams);
  search.x[kCRoll] = start.roll_deg;
  search.x[kCYaw] = start.yaw_deg;
  search.x[kCPitch] = start.pitch_deg;
  search.x[kCScale] = shape.scale;
  auto bound = [&](int i, double lo, double hi, double s) {
    search.lower[i] = lo, search.upper[i] = hi, search.step[i] = s;
  };
  bound(kCTx, -0.4, 0.4, 0.01);
  bound(kCTy, -0.4, 0.4, 0.01);
  bound(kCRoll, start.roll_deg - 60, start.roll_deg + 60, 8);
  bound(kCYaw, start.yaw_deg - 60, start.yaw_deg + 60, 10);
  bound(kCPitch, start.pitch_deg - 40, start.pitch_deg + 40, 8);
  bound(kCScale, 0.4, 2.5, 0.05 * shape.scale);
  for (int i = kCMcp0; i < kCNumParams; ++i) bound(i, -60, 60, 10);
  for (int f = 0; f < 4; ++f) bound(kCAbd0 + f, -20, 20, 5);
  search.budget = budget;
  search.summary = summary;
  return search;
}

// The configuration fit's cost: the silhouette's, a prior toward no change
// (per 30 degrees), and a penalty if the fingers collide.
class ConfigurationCost {
 public:
  ConfigurationCost(const HandRig& rig, const HandShape& shape, const HandPose& start,
                    const ConfigurationFitOptions& options)
      : collisions_(rig, shape), shape_(shape), start_(start), options_(options) {}

  double operator()(SilhouetteCost& cost, const std::vector<double>& v,
                    double* iou) const {
    const HandPose pose = ConfigurationPose(start_, v);
    HandShape s = shape_;
    s.scale = v[kCScale];
    double prior = 0;
    for (int i = kCMcp0; i < kCNumParams; ++i) prior += (v[i] / 30) * (v[i] / 30);
    double c =
        cost(pose, s, iou) + options_.prior_weight * prior / (kCNumParams - kCMcp0);
    if (options_.collision_penalty > 0 && collisions_.Collides(pose))
      c += options_.collision_penalty;
    return c;
  }

 private:
  const CollisionChecker collisions_;
  const HandShape& shape_;
  const HandPose& start_;
  const ConfigurationFitOptions& options_;
};

// A first placement from the masks' centroids and areas, in three rounds.
void PlaceConfigurationByMoments(SilhouetteCost& cost, const ConfigurationCost& full_cost,
                                 std::vector<double>* x) {
  const Moments target = MomentsOf(cost.target());
  const double depth = cost.camera().weak_depth_m;
  for (int round = 0; round < 3; ++round) {
    full_cost(cost, *x, nullptr);
    const cv::Mat rendered = View(cost.LastMask()) > 0;
    if (cv::countNonZero(rendered) == 0) {
      (*x)[kCTx] = (*x)[kCTy] = 0;
      continue;
    }
    const Moments now = MomentsOf(rendered);
    if (round == 0)
      (*x)[kCScale] =
          std::clamp((*x)[kCScale] * std::sqrt(target.area / now.area), 0.4, 2.5);
    (*x)[kCTx] += (target.cx - now.cx) * depth / cost.camera().intrinsics.fx;
    (*x)[kCTy] -= (target.cy - now.cy) * depth / cost.camera().intrinsics.fy;
  }
}

}  // namespace

FitResult FitConfiguration(const HandRig& rig, const Image8& target_mask,
                           const HandShape& shape, const HandPose& start,
                           const ConfigurationFitOptions& options) {
  options.Check();
  CheckTargetMask(target_mask);
  const auto t0 = std::chrono::steady_clock::now();
  Renderer renderer(rig);
  const ConfigurationCost full_cost(rig, shape, start, options);

  FitResult result;
  FitSummary& summary = result.summary;
  StagedSearch search =
      ConfigurationStart(shape, start, options.max_evaluations, &summary);
  std::vector<double>& x = search.x;
  const std::vector<int> placement = {kCTx, kCTy, kCRoll, kCScale, kCYaw, kCPitch};
  const std::vector<int> everything = AllParams(kCNumParams);
  int stage = 0;
  for (size_t level = 0; level < options.resolutions.size(); ++level) {
    SilhouetteCost cost(renderer, target_mask, options.resolutions[level], options.camera,
                        options.edge_weight);
    const auto at_level = [&](const std::vector<double>& v) {
      return full_cost(cost, v, nullptr);
    };
    if (level == 0) {
      PlaceConfigurationByMoments(cost, full_cost, &x);
      summary.initial_cost = full_cost(cost, x, &summary.initial_iou);
      search.Run(at_level, placement, search.budget / 8, stage++);
    }
    const bool finest = level + 1 == options.resolutions.size();
    if (!finest) {
      search.Run(at_level, everything, search.budget / 2, stage++);
      continue;
    }
    // Nelder-Mead's simplex collapses in 22 dimensions; a fresh one from
    // the best point goes on where the first stalled.
    search.Run(at_level, everything, search.budget / 2, stage++);
    search.Run(at_level, everything, search.budget, stage++);
    summary.final_cost = full_cost(cost, x, &summary.final_iou);
  }
  summary.evaluations = search.total_evaluations;
  result.pose = ConfigurationPose(start, x);
  result.shape = shape;
  result.shape.scale = x[kCScale];
  FinishFit(renderer, target_mask, options.camera, t0, &result);
  return result;
}

}  // namespace sleight
