#include "synth/perturbation.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"
#include "util/random.h"
#include "util/strings.h"

namespace sleight {
namespace {

double Gauss(std::mt19937_64& rng, double sigma) {
  return sigma > 0 ? std::normal_distribution<double>(0, sigma)(rng) : 0.0;
}
// Fingers whose three flexions are within 20 degrees of each other's curl
// alike in this configuration (the curled fingers of a fist, the straight
// ones of a V) and share their flexion offset.
std::array<int, 4> FingerGroups(const HandPose& pose) {
  std::array<int, 4> group{0, 1, 2, 3};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < a; ++b) {
      double worst = 0;
      for (int k : {0, 2, 3})
        worst = std::max(worst, std::abs(pose.angles_deg[FingerDof(Finger(a + 1), k)] -
                                         pose.angles_deg[FingerDof(Finger(b + 1), k)]));
      if (worst < 20) {
        group[a] = group[b];
        break;
      }
    }
  return group;
}

}  // namespace

void PerturbationOptions::Check() const {
  auto in = [](double v, double lo, double hi, const char* name) {
    if (!(v >= lo && v <= hi))
      throw OptionError(
          name, "must be in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  };
  in(group_sigma_deg, 0, 30, "group_sigma_deg");
  in(joint_sigma_deg, 0, 30, "joint_sigma_deg");
  in(spread_sigma_deg, 0, 30, "spread_sigma_deg");
  in(thumb_sigma_deg, 0, 30, "thumb_sigma_deg");
  in(shape_sigma, 0, 0.3, "shape_sigma");
  in(light_angle_deg, 0, 90, "light_angle_deg");
  in(intensity_jitter, 0, 1, "intensity_jitter");
  in(ambient_jitter, 0, 1, "ambient_jitter");
  in(skin_jitter, 0, 0.5, "skin_jitter");
  in(background_jitter, 0, 0.5, "background_jitter");
  in(noise_sigma_max, 0, 64, "noise_sigma_max");
  in(defocus_sigma_max, 0, 10, "defocus_sigma_max");
  in(motion_blur_max_px, 0, 40, "motion_blur_max_px");
  in(roll_deg, 0, 180, "roll_deg");
  in(scale_jitter, 0, 0.5, "scale_jitter");
  if (max_attempts < 1 || max_attempts > 1000)
    throw OptionError("max_attempts", "must be 1..1000");
}

double ConfigurationDistance2(const HandPose& a, const HandPose& b) {
  double d = 0;
  for (int k = 0; k < kNumFingerDofs; ++k)
    d += std::pow(a.angles_deg[k] - b.angles_deg[k], 2);
  return d;
}

HandPose PerturbConfiguration(const HandPose& letter, int letter_index,
                              const std::vector<HandPose>& letters,
                              const CollisionChecker& checker,
                              const PerturbationOptions& options, std::mt19937_64& rng) {
  const std::array<int, 4> groups = FingerGroups(letter);
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    HandPose pose = letter;
    std::array<double, 4> group_offset{};
    for (double& o : group_offset) o = Gauss(rng, options.group_sigma_deg);
    const double spread = Gauss(rng, options.spread_sigma_deg);
    for (int f = 0; f < 4; ++f) {
      const Finger finger = Finger(f + 1);
      const double shared = group_offset[groups[f]];
      // A finger curls from the knuckle outward: the shared offset acts most
      // at the MCP and less beyond.
      pose.mcp_flex(finger) += shared + Gauss(rng, options.joint_sigma_deg);
      pose.pip_flex(finger) += 0.8 * shared + Gauss(rng, options.joint_sigma_deg);
      pose.dip_flex(finger) += 0.5 * shared + Gauss(rng, options.joint_sigma_deg);
      pose.mcp_abd(finger) += (finger == Finger::kMiddle ? 0.0 : spread) +
                              Gauss(rng, options.joint_sigma_deg);
    }
    for (int d = kThumbCmcFlex; d <= kThumbIpFlex; ++d)
      pose.angles_deg[d] += Gauss(rng, options.thumb_sigma_deg);
    pose.Clamp();
    if (checker.Collides(pose)) continue;
    const double own = ConfigurationDistance2(pose, letter);
    bool nearest = true;
    // Letters of the same configuration (g and q, k and p differ by the wrist
    // alone) do not count as others.
    for (size_t k = 0; k < letters.size() && nearest; ++k)
      if (int(k) != letter_index && ConfigurationDistance2(letters[k], letter) > 1e-6 &&
          ConfigurationDistance2(pose, letters[k]) <= own)
        nearest = false;
    if (nearest) return pose;
  }
  return letter;
}

SampleParams DrawSample(uint64_t seed, int label, int view, double yaw_deg,
                        double pitch_deg, const std::vector<HandPose>& letters,
                        const HandShape& base_shape, double base_distance_m,
                        const CollisionChecker& checker,
                        const PerturbationOptions& options) {
  std::mt19937_64 rng(seed);
  SampleParams s;
  s.seed = seed;
  s.label = label;
  s.view = view;
  s.view_yaw_deg = yaw_deg;
  s.view_pitch_deg = pitch_deg;
  s.pose = PerturbConfiguration(letters[label], label, letters, checker, options, rng);
  s.shape = base_shape;
  auto jitter = [&](double v) {
    return std::clamp(v * (1 + Gauss(rng, options.shape_sigma)), 0.5, 2.0);
  };
  s.shape.palm_width = jitter(s.shape.palm_width);
  s.shape.palm_length = jitter(s.shape.palm_length);
  s.shape.thickness = jitter(s.shape.thickness);
  for (double& l : s.shape.finger_length) l = jitter(l);
  // Light: the default direction turned by up to light_angle_deg.
  const glm::dvec3 base = glm::normalize(glm::dvec3(-0.35, 0.45, 1.0));
  const double tilt = glm::radians(Uniform(rng, 0, options.light_angle_deg));
  const double around = Uniform(rng, 0, 2 * M_PI);
  const glm::dvec3 side = glm::normalize(glm::cross(base, glm::dvec3(0, 1, 0)));
  const glm::dvec3 up = glm::cross(side, base);
  s.light_direction = std::cos(tilt) * base +
                      std::sin(tilt) * (std::cos(around) * side + std::sin(around) * up);
  s.ambient = 0.3 * (1 + Uniform(rng, -options.ambient_jitter, options.ambient_jitter));
  s.intensity =
      0.8 * (1 + Uniform(rng, -options.intensity_jitter, options.intensity_jitter));
  for (int c = 0; c < 3; ++c)
    s.skin_gain[c] = 1 + Uniform(rng, -options.skin_jitter, options.skin_jitter);
  s.background =
      0.5 + Uniform(rng, -options.background_jitter, options.background_jitter);
  s.camera_roll_deg = Uniform(rng, -options.roll_deg, options.roll_deg);
  s.camera_distance_m =
      base_distance_m * (1 + Uniform(rng, -options.scale_jitter, options.scale_jitter));
  s.noise_sigma = Uniform(rng, 0, options.noise_sigma_max);
  s.defocus_sigma = Uniform(rng, 0, options.defocus_sigma_max);
  s.motion_length = Uniform(rng, 0, options.motion_blur_max_px);
  s.motion_angle_deg = Uniform(rng, 0, 180);
  return s;
}

std::array<double, SampleParams::kNumValues> SampleParams::ToValues() const {
  std::array<double, kNumValues> v{};
  int i = 0;
  v[i++] = view_yaw_deg;
  v[i++] = view_pitch_deg;
  v[i++] = shape.scale;
  v[i++] = shape.palm_width;
  v[i++] = shape.palm_length;
  v[i++] = shape.thickness;
  for (double l : shape.finger_length) v[i++] = l;
  v[i++] = ambient;
  v[i++] = intensity;
  v[i++] = background;
  for (double p : pose.ToVector()) v[i++] = p;
  for (int c = 0; c < 3; ++c) v[i++] = light_direction[c];
  for (int c = 0; c < 3; ++c) v[i++] = skin_gain[c];
  v[i++] = camera_roll_deg;
  v[i++] = camera_distance_m;
  v[i++] = noise_sigma;
  SLEIGHT_ASSERT(i == kNumValues - 3, "SampleParams layout");
  v[i++] = defocus_sigma;
  v[i++] = motion_length;
  v[i++] = motion_angle_deg;
  return v;
}

const std::array<std::string, SampleParams::kNumValues>& SampleParams::ValueNames() {
  static const std::array<std::string, kNumValues> names = [] {
    std::array<std::string, kNumValues> n;
    int i = 0;
    for (const char* name : {"view_yaw_deg", "view_pitch_deg", "shape_scale",
                             "shape_palm_width", "shape_palm_length", "shape_thickness"})
      n[i++] = name;
    for (int f = 0; f < kNumFingers; ++f)
      n[i++] = std::string("shape_finger_length_") + FingerName(Finger(f));
    for (const char* name : {"ambient", "intensity", "background"}) n[i++] = name;
    for (int p = 0; p < HandPose::kNumParams; ++p)
      n[i++] = std::string("pose_") + HandPose::ParamName(p) + (p < 3 ? "_m" : "_deg");
    for (const char* name :
         {"light_direction_x", "light_direction_y", "light_direction_z", "skin_gain_r",
          "skin_gain_g", "skin_gain_b", "camera_roll_deg", "camera_distance_m",
          "noise_sigma", "defocus_sigma_px", "motion_length_px", "motion_angle_deg"})
      n[i++] = name;
    SLEIGHT_ASSERT(i == kNumValues, "SampleParams::ValueNames layout");
    return n;
  }();
  return names;
}

SampleParams SampleParams::FromValues(const std::array<double, kNumValues>& v,
                                      uint64_t seed, int label, int view) {
  SampleParams s;
  s.seed = seed;
  s.label = label;
  s.view = view;
  int i = 0;
  s.view_yaw_deg = v[i++];
  s.view_pitch_deg = v[i++];
  s.shape.scale = v[i++];
  s.shape.palm_width = v[i++];
  s.shape.palm_length = v[i++];
  s.shape.thickness = v[i++];
  for (double& l : s.shape.finger_length) l = v[i++];
  s.ambient = v[i++];
  s.intensity = v[i++];
  s.background = v[i++];
  std::array<double, HandPose::kNumParams> p{};
  for (double& x : p) x = v[i++];
  s.pose = HandPose::FromVector(p);
  for (int c = 0; c < 3; ++c) s.light_direction[c] = v[i++];
  for (int c = 0; c < 3; ++c) s.skin_gain[c] = v[i++];
  s.camera_roll_deg = v[i++];
  s.camera_distance_m = v[i++];
  s.noise_sigma = v[i++];
  s.defocus_sigma = v[i++];
  s.motion_length = v[i++];
  s.motion_angle_deg = v[i++];
  return s;
}

}  // namespace sleight
