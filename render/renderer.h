// The off-screen hand renderer: skinned mesh, OSMesa context, framebuffer
// object, any subset of {mask, grey, colour, depth, part labels} in one pass.
#pragma once

#include <memory>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "render/camera.h"
#include "util/image.h"

namespace sleight {

enum RenderOutput : unsigned {
  kOutputMask = 1u << 0,   // 1 channel, 255 on the hand, 0 elsewhere
  kOutputGrey = 1u << 1,   // 1 channel, shaded luminance of the colour image
  kOutputColor = 1u << 2,  // 3 channels RGB, shaded skin colour or texture
  kOutputDepth =
      1u << 3,  // 1 float channel, metres along the viewing axis; +inf off the hand
  kOutputLabels = 1u << 4,  // 1 channel, part label (joints.h), 0 off the hand
};

// A directional light fixed to the camera.
struct Lighting {
  glm::dvec3 direction_in_cam{-0.35, 0.45,
                              1.0};  // toward the light; normalised when used
  double ambient = 0.30;             // light from everywhere, fraction of the albedo
  double intensity = 0.80;           // the directional light's strength

  void Check() const;  // OptionError: ambient and intensity in [0, 4], direction non-zero
};

struct Appearance {
  glm::dvec3 skin_rgb{0.87, 0.67, 0.55};     // albedo when there is no texture, 0..1
  std::shared_ptr<const Image8> texture;     // RGB albedo through the rig's UVs, or null
  glm::dvec3 albedo_gain{1.0, 1.0, 1.0};     // multiplies the albedo (skin-tone jitter)
  glm::dvec3 background_rgb{0.0, 0.0, 0.0};  // colour and grey outputs off the hand, 0..1
};

struct RenderRequest {
  HandPose pose;
  HandShape shape;
  Camera camera;
  Lighting lighting;
  Appearance appearance;
  unsigned outputs = kOutputMask;  // RenderOutput bits
};

// Images are width x height of the request's camera, top row first. Only
// the requested ones are filled.
struct RenderResult {
  Image8 mask;
  Image8 grey;
  Image8 color;
  ImageF depth;
  Image8 labels;
};

struct RendererOptions {
  bool cull_back_faces = true;  // the rig winds outward faces counter-clockwise
  // Mask-only requests rasterised on the CPU (render/silhouette_raster.h),
  // several times faster than through llvmpipe; false draws them with
  // OpenGL as every other output is (the path `bench render` compares).
  bool cpu_silhouettes = true;
};

// Bound to the thread that constructs it (its OSMesa context is current
// there); use one Renderer per thread, or RenderPool. The rig must outlive it.
class Renderer {
 public:
  explicit Renderer(const HandRig& rig, RendererOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Throws OptionError for a bad camera, lighting, pose (a non-finite value)
  // or texture, or an empty output set.
  RenderResult Render(const RenderRequest& request);
  // The same, reusing `result`'s buffers.
  void Render(const RenderRequest& request, RenderResult* result);
  std::vector<RenderResult> RenderBatch(const std::vector<RenderRequest>& requests);

  const HandRig& rig() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Validates a request as Render() would, without rendering.
void CheckRenderRequest(const RenderRequest& request);

}  // namespace sleight
