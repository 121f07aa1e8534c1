#include "fit/synthetic_photo.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "models/pose_library.h"
#include "render/cv_image.h"
#include "render/renderer.h"
#include "util/error.h"

namespace sleight {

Image8 MakeSkinTexture(int size, const glm::dvec3& base_rgb, unsigned seed) {
  std::mt19937 rng(seed);
  // Blotches: smoothed noise at a coarse scale; grain: per-texel noise.
  cv::Mat blotch(size, size, CV_32F);
  cv::theRNG().state =
      seed;  // cv::randn uses OpenCV's generator: seed it for determinism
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
        texture.at(x, y, c) =
            uint8_t(std::clamp(255 * (base_rgb[c] * (1 + g) + tint[c]), 0.0, 255.0));
    }
  return texture;
}

void SyntheticPhotoOptions::Check() const {
  if (width < 32 || height < 32 || width > 4096 || height > 4096)
    throw OptionError("size", "must be 32..4096");
  if (scale_range < 0 || scale_range > 0.5 || finger_length_range < 0 ||
      finger_length_range > 0.3)
    throw OptionError("synthetic photo: shape ranges too wide");
  if (noise_sigma < 0 || noise_sigma > 64)
    throw OptionError("synthetic photo: noise sigma 0..64");
}

SyntheticPhoto MakeSyntheticPhoto(const HandRig& rig, const HandPose& configuration,
                                  const PhotoCamera& camera,
                                  const SyntheticPhotoOptions& options, unsigned seed) {
  options.Check();
  std::mt19937 rng(seed);
  auto uniform = [&](double range) {
    return std::uniform_real_distribution<double>(-range, range)(rng);
  };
  SyntheticPhoto photo;
  photo.shape.scale = 1 + uniform(options.scale_range);
  for (double& l : photo.shape.finger_length)
    l = 1 + uniform(options.finger_length_range);
  photo.pose = configuration;
  photo.pose.translation_m = {uniform(options.translation_m),
                              uniform(options.translation_m), 0.0};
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
  for (uint8_t& p : result.color.pixels)
    p = uint8_t(std::clamp(p + noise(rng), 0.0, 255.0));
  photo.rgb = std::move(result.color);
  photo.mask = std::move(result.mask);
  return photo;
}

void DrawFace(Image8* rgb, double cx, double cy, double height,
              const glm::dvec3& skin_rgb) {
  SLEIGHT_ASSERT(rgb->channels == 3, "DrawFace needs an RGB image");
  cv::Mat image = View(*rgb);
  const double h = height;
  const auto at = [&](double dx, double dy) {
    return cv::Point(int(std::lround(cx + dx * h)), int(std::lround(cy + dy * h)));
  };
  const auto size = [&](double a, double b) {
    return cv::Size(int(std::lround(a * h)), int(std::lround(b * h)));
  };
  const auto thick = [&](double t) { return std::max(1, int(std::lround(t * h))); };
  const cv::Scalar skin(255 * skin_rgb.x, 255 * skin_rgb.y, 255 * skin_rgb.z);
  const cv::Scalar shade = skin * 0.75, hair(40, 30, 30), white(240, 240, 240),
                   pupil(30, 30, 40);
  // Drawn on a copy of the face's box, blurred a little, then pasted back:
  // a camera's softness, and no sharp edges the cascade never saw.
  const cv::Rect box =
      cv::Rect(at(-0.45, -0.62), at(0.45, 0.55)) & cv::Rect(0, 0, image.cols, image.rows);
  if (box.area() == 0) return;
  cv::Mat work = image.clone();
  cv::ellipse(work, at(0, 0), size(0.368, 0.5), 0, 0, 360, skin, -1, cv::LINE_AA);
  cv::ellipse(work, at(0, -0.5), size(0.395, 0.184), 0, 180, 360, hair, -1, cv::LINE_AA);
  for (int side : {-1, 1}) {
    cv::ellipse(work, at(side * 0.147, -0.105), size(0.074, 0.037), 0, 0, 360, white, -1,
                cv::LINE_AA);
    cv::circle(work, at(side * 0.147, -0.105), int(std::lround(0.032 * h)), pupil, -1,
               cv::LINE_AA);
    cv::line(work, at(side * 0.074, -0.19), at(side * 0.232, -0.2), hair, thick(0.026),
             cv::LINE_AA);
  }
  cv::line(work, at(0, -0.053), at(-0.032, 0.105), shade, thick(0.021), cv::LINE_AA);
  cv::ellipse(work, at(0, 0.237), size(0.116, 0.037), 0, 0, 180, shade * 0.8,
              thick(0.021), cv::LINE_AA);
  cv::Mat patch = work(box);
  cv::GaussianBlur(patch, patch, cv::Size(), std::max(0.5, 0.01 * h));
  patch.copyTo(image(box));
}

SyntheticPhoto MakeHandBesideAFace(const HandRig& rig, unsigned seed) {
  SyntheticPhotoOptions options;
  options.width = 1000;
  options.height = 400;
  options.translation_m = 0.01;
  SyntheticPhoto photo = MakeSyntheticPhoto(rig, PoseLibrary::Builtin().Get("5").pose,
                                            PhotoCamera{}, options, seed);
  glm::dvec3 mean(0);
  long n = 0;
  for (int i = 0; i < photo.mask.width * photo.mask.height; ++i)
    if (photo.mask.pixels[i]) {
      mean += glm::dvec3(photo.rgb.pixels[3 * i], photo.rgb.pixels[3 * i + 1],
                         photo.rgb.pixels[3 * i + 2]);
      ++n;
    }
  DrawFace(&photo.rgb, 170, 200, 300, mean / (255.0 * std::max(1L, n)));
  return photo;
}

}  // namespace sleight
