// Fitting the hand model to one photo's silhouette (paper, section 8 and
// figure 9): Nelder-Mead over shape, wrist pose and configuration so that the
// rendered silhouette overlaps the photo's.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/camera.h"
#include "util/image.h"
#include "util/optimize.h"

namespace sleight {

// What is assumed of the photo's camera: where the hand is and how wide the
// view is. The hand's absolute size is only as right as these.
struct PhotoCamera {
  double vertical_fov_deg = kDefaultVerticalFovDeg;  // of the whole photo
  double distance_m = kDefaultCameraDistanceM;       // from the camera to the palm
  void Check() const;
  // The camera for an image of this size (the photo or a scaled copy).
  Camera ForImage(int width, int height) const;
};

struct FitOptions {
  // Coarse to fine: the longer image side, pixels. A finest stage of 320
  // fits hand1's Massey open hands closer (median IoU 0.936 against 0.930)
  // but its profiles did worse downstream (hand1's sim2real 0.602 against
  // 0.605, open-close-rotate's PCK 0.719 against 0.751; README), so 192.
  std::vector<int> resolutions{64, 128, 192};
  int restarts = 3;  // extra starts at the finest resolution, perturbed from the best
  int max_evaluations = 16000;  // over all stages
  double edge_weight = 1.0;     // weight of the distance-transform term against 1 - IoU
  // Weight of a weak pull of the configuration toward the start and of the
  // shape toward the rig's: it settles what the silhouette cannot tell apart
  // (a longer finger bent toward the camera looks like a shorter straight one).
  double prior_weight = 0.02;
  unsigned seed = 1;  // for the restarts' perturbations
  // Silhouettes rasterised on the CPU (RendererOptions::cpu_silhouettes);
  // false draws them with OpenGL, the path `bench fit` compares.
  bool cpu_silhouettes = true;
  PhotoCamera camera;
  void Check() const;
};

struct FitSummary {
  std::string termination;  // of the last stage
  double initial_cost = 0, final_cost = 0;
  double initial_iou = 0, final_iou = 0;  // at the finest fitting resolution
  double photo_iou = 0;                   // at the photo's resolution
  int evaluations = 0;
  double seconds = 0;
  std::vector<std::string> stages;  // one line per stage
  std::string OneLine() const;
};

struct FitResult {
  HandShape shape;
  HandPose pose;
  Camera camera;       // the photo's camera, at the photo's resolution
  Image8 fitted_mask;  // rendered at the photo's resolution
  FitSummary summary;
};

// Called now and then with the stage, the evaluations so far, the cost of
// the best point found and 1 - that cost: the silhouette IoU less the edge
// term's penalty (a lower bound on the IoU, which is not computed here).
using FitProgress =
    std::function<void(int stage, int evaluations, double cost, double score)>;

// `target_mask` is the photo's hand (255) at the photo's resolution; `start`
// the configuration to start from (the open hand "5" of the library by default).
// Throws OptionError if the mask is empty or has under 64 hand pixels.
FitResult FitHand(const HandRig& rig, const Image8& target_mask, const HandPose& start,
                  const FitOptions& options = {}, const FitProgress& progress = nullptr);

// Fitting one letter's configuration to a photo of it (enrolment, the
// issue on rendered databases): the user's shape is kept (its scale still
// moves, standing in for the unknown distance); the wrist's placement and
// orientation, each finger's flexion (MCP, and PIP with DIP following) and
// spread, and the thumb's four joints move away from the letter's library
// configuration, within the joint limits, pulled back to it by a weak prior,
// and kept out of deep collision between fingers.
struct ConfigurationFitOptions {
  std::vector<int> resolutions{64, 128};  // coarse to fine, the longer image side
  int max_evaluations = 10000;
  double edge_weight = 1.0;
  double prior_weight = 0.05;      // per 30 degrees of change, mean over the angles
  double collision_penalty = 0.2;  // added while two fingers' phalanges overlap deeply
  PhotoCamera camera;
  void Check() const;  // OptionError naming the field
};

// The fitted pose keeps `start`'s angles where the fit does not move them.
FitResult FitConfiguration(const HandRig& rig, const Image8& target_mask,
                           const HandShape& shape, const HandPose& start,
                           const ConfigurationFitOptions& options = {});

// The photo with the fitted silhouette's outline (green) and the photo's
// mask outline (magenta) drawn over it.
Image8 DrawFitOverlay(const Image8& photo_rgb, const Image8& fitted_mask,
                      const Image8& photo_mask);

}  // namespace sleight
