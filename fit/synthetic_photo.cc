#include "fit/synthetic_photo.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "render/renderer.h"
#include "util/error.h"

namespace sleight {

Image8 MakeSkinTexture(int size, const glm::dvec3& base_rgb, unsigned seed) {
  std::mt19937 rng(seed);
  // Blotches: smoothed noise at a coarse scale; grain: per-texel noise.
  cv::Mat blotch(size, size, CV_32F);
  cv::theRNG().state = seed;  // cv::randn uses OpenCV's generator: seed it for determinism
  cv::randn(blotch, 0, 1);
  cv::GaussianBlur(blotch, blotch, cv::Size(), size / 24.0);
  double lo, hi;
  cv::minMaxLoc(blotch, &lo, &hi);
  std::normal_distribution<double> grain(0, 0.025);
  Image8 texture(size, size, 3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double b = hi > lo ? (blotch.at<float>(y, x) - lo) / (hi - lo) - 0.5 : 0;
      const double g = grain(rng);
      const double tint[3] = {0.10 * b, 0.06 * b, 0.04 * b};  // redder blotches
      for (int c = 0; c < 3; ++c)
        texture.at(x, y, c) = uint8_t(std::clamp(255 * (base_rgb[c] * (1 + g) + tint[c]), 0.0, 255.0));
    }
  return texture;
}

void SyntheticPhotoOptions::Check() const {
  if (width < 32 || height < 32 || width > 4096 || height > 4096)
    throw OptionError("synthetic photo: size must be 32..4096");
  if (scale_range < 0 || scale_range > 0.5 || finger_length_range < 0 || finger_length_range > 0.3)
    throw OptionError("synthetic photo: shape ranges too wide");
  if (noise_sigma < 0 || noise_sigma > 64) throw OptionError("synthetic photo: noise sigma 0..64");
}

SyntheticPhoto MakeSyntheticPhoto(const HandRig& rig, const HandPose& configuration,
                                  const PhotoCamera& camera, const SyntheticPhotoOptions& options,
                                  unsigned seed) {
  options.Check();
  std::mt19937 rng(seed);
  auto uniform = [&](double range) { return std::uniform_real_distribution<double>(-range, range)(rng); };
  SyntheticPhoto photo;
  photo.shape.scale = 1 + uniform(options.scale_range);
  for (double& l : photo.shape.finger_length) l = 1 + uniform(options.finger_length_range);
  photo.pose = configuration;
  photo.pose.translation_m = {uniform(options.translation_m), uniform(options.translation_m), 0.0};
  photo.pose.roll_deg = uniform(options.roll_deg);
  photo.pose.yaw_deg = uniform(options.yaw_deg);
  photo.pose.pitch_deg = uniform(options.pitch_deg);
  const glm::dvec3 skin(0.80 + uniform(0.08), 0.60 + uniform(0.08), 0.50 + uniform(0.06));

  Renderer renderer(rig);
  RenderRequest request;
  request.pose = photo.pose;
  request.shape = photo.shape;
  request.camera = camera.ForImage(options.width, options.height);
  request.appearance.texture = std::make_shared<Image8>(MakeSkinTexture(256, skin, seed));
  request.appearance.background_rgb = options.background_rgb;
  request.lighting.ambient = 0.45;  // a room's soft light
  request.lighting.intensity = 0.65;
  request.outputs = kOutputColor | kOutputMask;
  RenderResult result = renderer.Render(request);
  std::normal_distribution<double> noise(0, options.noise_sigma);
  for (uint8_t& p : result.color.pixels) p = uint8_t(std::clamp(p + noise(rng), 0.0, 255.0));
  photo.rgb = std::move(result.color);
  photo.mask = std::move(result.mask);
  return photo;
}

}  // namespace sleight
