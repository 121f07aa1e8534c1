// Random perturbations of the configurations of interest (paper, section 8:
// "these perturbations must be designed with care for realism; fingers that
// tend to move together for a particular configuration must be perturbed in
// similar ways"), and of everything else a camera sees.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <random>
#include <string>
#include <vector>

#include "models/collision.h"
#include "models/hand_pose.h"
#include "models/hand_shape.h"
#include "models/pose_library.h"
#include "render/camera.h"

namespace sleight {

struct PerturbationOptions {
  double group_sigma_deg = 6.0;    // flexion offset shared by fingers that curl alike
  double joint_sigma_deg = 2.5;    // independent, per joint
  double spread_sigma_deg = 3.0;   // abduction offset shared by all fingers (spread)
  double thumb_sigma_deg = 5.0;    // per thumb DoF
  double shape_sigma = 0.03;       // per shape multiplier but the overall scale, relative
  double light_angle_deg = 25.0;   // light direction within this of the default
  double intensity_jitter = 0.15;  // relative
  double ambient_jitter = 0.10;    // relative
  double skin_jitter = 0.06;       // per colour channel of the texture, relative
  double background_jitter = 0.15;  // grey level of the background, absolute (0..1)
  double noise_sigma_max = 6.0;     // camera noise, grey levels, uniform in [0, max]
  double defocus_sigma_max = 1.2;   // Gaussian defocus, pixels, uniform in [0, max]
  double motion_blur_max_px =
      6.0;                 // motion blur length, uniform in [0, max], random direction
  double roll_deg = 15.0;  // in-plane rotation within +- this
  double scale_jitter = 0.08;  // camera distance within +- this, relative
  int max_attempts = 20;       // draws before falling back to the unperturbed letter
  void Check() const;          // OptionError naming the field
};

// Everything needed to render one sample again, exactly.
struct SampleParams {
  uint64_t seed = 0;
  int label = 0;  // index into the database's labels
  int view = 0;   // index into its views
  double view_yaw_deg = 0, view_pitch_deg = 0;
  HandPose pose;  // the perturbed configuration and wrist
  HandShape shape;
  glm::dvec3 light_direction{0, 0, 1};
  double ambient = 0.3, intensity = 0.8;
  glm::dvec3 skin_gain{1, 1, 1};  // multiplies the profile's texture
  double background = 0.5;        // grey level
  double camera_roll_deg = 0, camera_distance_m = kDefaultCameraDistanceM;
  double noise_sigma = 0, defocus_sigma = 0, motion_length = 0, motion_angle_deg = 0;

  // A flat record of doubles (the database's per-sample manifest).
  static constexpr int kNumValues = 14 + HandPose::kNumParams + 12;
  std::array<double, kNumValues> ToValues() const;
  static SampleParams FromValues(const std::array<double, kNumValues>& values,
                                 uint64_t seed, int label, int view);
  // The name of each of ToValues' values, with its unit where it has one:
  // "view_yaw_deg", "shape_scale", ..., "pose_tx_m", "pose_yaw_deg",
  // "pose_index_mcp_flex_deg", ..., "motion_angle_deg" (the manifest's
  // "values", so that another program reads a sample without this code).
  static const std::array<std::string, kNumValues>& ValueNames();
};

// Draws a perturbation of `letter` (its finger angles and wrist orientation)
// that stays within the joint limits, free of deep collisions, and nearer to
// its own letter than to any other of `letters` of another configuration
// (by joint angles).
HandPose PerturbConfiguration(const HandPose& letter, int letter_index,
                              const std::vector<HandPose>& letters,
                              const CollisionChecker& checker,
                              const PerturbationOptions& options, std::mt19937_64& rng);

// The full sample: configuration, shape around `base_shape`, light, skin,
// camera and image degradations.
SampleParams DrawSample(uint64_t seed, int label, int view, double yaw_deg,
                        double pitch_deg, const std::vector<HandPose>& letters,
                        const HandShape& base_shape, double base_distance_m,
                        const CollisionChecker& checker,
                        const PerturbationOptions& options);

// Squared distance in joint angles (degrees^2) between configurations.
double ConfigurationDistance2(const HandPose& a, const HandPose& b);

}  // namespace sleight
